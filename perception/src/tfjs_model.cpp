// Reads a TFJS graph model: graph JSON (nodes, base64 attributes, weight manifest) and its one
// binary shard (weights back to back in manifest order, float16-quantised floats, int32 ints).
#include "tfjs_model.hpp"

#include <openssl/evp.h>

#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace seal::perception::tfjs {
namespace {

// A model file's bytes; a missing or unreadable file is a ModelError that says how to get it.
std::string read_model_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ModelError("detector model file " + path.string() +
                     ": missing or unreadable (make deps installs it)");
  }
  in.seekg(0, std::ios::end);
  std::string bytes(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in) throw ModelError("detector model file " + path.string() + ": read failed");
  return bytes;
}

void check_digest(const std::filesystem::path& path, std::string_view bytes,
                  const std::string& expected) {
  if (expected.empty()) return;
  const std::string got = sha256_hex(bytes);
  if (got != expected) {
    throw ModelError("detector model file " + path.string() + ": SHA-256 " + got + ", expected " +
                     expected + " (corrupt, truncated or another model; make deps reinstalls it)");
  }
}

// Bytes one element of a manifest entry takes in the shard, and whether it is stored as
// float16; anything else is not a format this model uses.
struct Storage {
  std::size_t bytes = 4;
  bool half = false;
  bool is_int = false;
};

Storage storage_of(const std::filesystem::path& file, const nlohmann::json& spec) {
  const std::string name = spec.at("name").get<std::string>();
  const std::string dtype = spec.at("dtype").get<std::string>();
  Storage s;
  if (spec.contains("quantization")) {
    const std::string q = spec["quantization"].at("dtype").get<std::string>();
    if (q != "float16" || dtype != "float32") {
      throw ModelError(file.string() + ": weight '" + name + "': quantisation " + q + " of " +
                       dtype + " is not supported (float16 of float32 is)");
    }
    return {2, true, false};
  }
  if (dtype == "int32")
    s.is_int = true;
  else if (dtype != "float32") {
    throw ModelError(file.string() + ": weight '" + name + "': dtype " + dtype +
                     " is not supported");
  }
  return s;
}

// Decodes the manifest's weights from the shard, in order; the shard must hold exactly them.
std::unordered_map<std::string, Tensor> decode_shard(const std::filesystem::path& graph_file,
                                                     const std::filesystem::path& shard_file,
                                                     const nlohmann::json& specs,
                                                     std::string_view shard) {
  std::size_t needed = 0;
  for (const auto& spec : specs) {
    std::size_t count = 1;
    for (const auto& d : spec.at("shape")) count *= d.get<std::size_t>();
    needed += count * storage_of(graph_file, spec).bytes;
  }
  if (needed != shard.size()) {
    throw ModelError("detector model file " + shard_file.string() + ": " +
                     std::to_string(shard.size()) + " bytes, but the manifest in " +
                     graph_file.string() + " lists " + std::to_string(needed) +
                     " (truncated or not this model's shard)");
  }
  std::unordered_map<std::string, Tensor> weights;
  std::size_t offset = 0;
  for (const auto& spec : specs) {
    const Storage s = storage_of(graph_file, spec);
    Tensor t;
    t.is_int = s.is_int;
    std::size_t count = 1;
    for (const auto& d : spec.at("shape")) {
      t.shape.push_back(d.get<std::int64_t>());
      count *= d.get<std::size_t>();
    }
    const char* p = shard.data() + offset;
    if (s.half) {
      t.floats.resize(count);
      for (std::size_t i = 0; i < count; ++i) {
        std::uint16_t h;
        std::memcpy(&h, p + 2 * i, 2);
        t.floats[i] = half_to_float(h);
      }
    } else if (s.is_int) {
      t.ints.resize(count);
      std::memcpy(t.ints.data(), p, 4 * count);
    } else {
      t.floats.resize(count);
      std::memcpy(t.floats.data(), p, 4 * count);
    }
    offset += count * s.bytes;
    weights.emplace(spec.at("name").get<std::string>(), std::move(t));
  }
  return weights;
}

// The graph's nodes and its weight manifest, checked for the one-shard layout this loader reads.
Graph parse_graph(const ModelFiles& files, std::string_view text, const std::string& shard) {
  nlohmann::json model;
  try {
    model = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ModelError("detector model file " + files.graph.string() +
                     ": not valid JSON (truncated or corrupt): " + e.what());
  }
  Graph graph;
  graph.file = files.graph;
  try {
    const auto& groups = model.at("weightsManifest");
    if (groups.size() != 1 || groups[0].at("paths").size() != 1) {
      throw ModelError(files.graph.string() +
                       ": the weight manifest must name exactly one shard file");
    }
    for (const auto& n : model.at("modelTopology").at("node")) {
      Node node{n.at("name").get<std::string>(),
                n.at("op").get<std::string>(),
                {},
                n.value("attr", nlohmann::json::object())};
      if (n.contains("input")) node.inputs = n["input"].get<std::vector<std::string>>();
      graph.nodes.push_back(std::move(node));
    }
    graph.weights = decode_shard(files.graph, files.weights, groups[0].at("weights"), shard);
  } catch (const nlohmann::json::exception& e) {
    throw ModelError("detector model file " + files.graph.string() +
                     ": not a TFJS graph model: " + e.what());
  }
  return graph;
}

}  // namespace

Graph load_graph(const ModelFiles& files) {
  const std::string text = read_model_file(files.graph);
  const std::string shard = read_model_file(files.weights);
  check_digest(files.graph, text, files.graph_sha256);
  check_digest(files.weights, shard, files.weights_sha256);
  return parse_graph(files, text, shard);
}

float half_to_float(std::uint16_t half) {
  const std::uint32_t sign = static_cast<std::uint32_t>(half & 0x8000u) << 16;
  std::uint32_t exponent = (half >> 10) & 0x1fu;
  std::uint32_t mantissa = half & 0x3ffu;
  std::uint32_t bits = 0;
  if (exponent == 0x1f) {
    bits = sign | 0x7f800000u | (mantissa << 13);  // infinity or NaN
  } else if (exponent != 0) {
    bits = sign | ((exponent + 112) << 23) | (mantissa << 13);  // rebias 15 -> 127
  } else if (mantissa != 0) {
    // Subnormal half: shift the mantissa up until its leading 1 is the implicit bit.
    exponent = 113;
    while ((mantissa & 0x400u) == 0) {
      mantissa <<= 1;
      --exponent;
    }
    bits = sign | (exponent << 23) | ((mantissa & 0x3ffu) << 13);
  } else {
    bits = sign;  // signed zero
  }
  return std::bit_cast<float>(bits);
}

std::string sha256_hex(std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &size, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed (OpenSSL)");
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xf];
  }
  return hex;
}

std::string base64_decode(std::string_view text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  unsigned int buffer = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) throw std::invalid_argument("not base64");
    buffer = (buffer << 6) | static_cast<unsigned int>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xffu);
    }
  }
  return out;
}

namespace {

[[noreturn]] void bad_attr(const Graph& graph, const Node& node, const char* key,
                           const std::string& what) {
  throw ModelError(graph.file.string() + ": node '" + node.name + "' (" + node.op +
                   "): attribute " + key + ": " + what);
}

}  // namespace

std::string attr_string(const Graph& graph, const Node& node, const char* key,
                        const std::string& fallback) {
  if (!node.attr.contains(key)) return fallback;
  try {
    return base64_decode(node.attr[key].at("s").get<std::string>());
  } catch (const std::exception& e) {
    bad_attr(graph, node, key, std::string("not a base64 string: ") + e.what());
  }
}

std::vector<std::string> attr_strings(const Graph& graph, const Node& node, const char* key) {
  std::vector<std::string> out;
  if (!node.attr.contains(key)) return out;
  try {
    const auto& list = node.attr[key].at("list");
    if (!list.contains("s")) return out;
    for (const auto& s : list["s"]) out.push_back(base64_decode(s.get<std::string>()));
  } catch (const std::exception& e) {
    bad_attr(graph, node, key, std::string("not a list of base64 strings: ") + e.what());
  }
  return out;
}

std::vector<std::int64_t> attr_ints(const Graph& graph, const Node& node, const char* key) {
  std::vector<std::int64_t> out;
  if (!node.attr.contains(key)) return out;
  try {
    const auto& list = node.attr[key].at("list");
    if (!list.contains("i")) return out;
    for (const auto& i : list["i"]) out.push_back(std::stoll(i.get<std::string>()));
  } catch (const std::exception& e) {
    bad_attr(graph, node, key, std::string("not a list of integers: ") + e.what());
  }
  return out;
}

bool attr_bool(const Graph& graph, const Node& node, const char* key, bool fallback) {
  if (!node.attr.contains(key)) return fallback;
  try {
    return node.attr[key].value("b", fallback);
  } catch (const std::exception& e) {
    bad_attr(graph, node, key, std::string("not a boolean: ") + e.what());
  }
}

}  // namespace seal::perception::tfjs
