// A TensorFlow.js graph model read from disk: its nodes and its decoded weights. Plain C++.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "seal/perception/detector.hpp"

namespace seal::perception::tfjs {

// One weight, decoded: float16-quantised entries become float32.
struct Tensor {
  bool is_int = false;
  std::vector<std::int64_t> shape;
  std::vector<float> floats;       // when !is_int
  std::vector<std::int32_t> ints;  // when is_int
};

struct Node {
  std::string name;
  std::string op;
  std::vector<std::string> inputs;  // "node", "node:1" (output 1) or "^node" (control)
  nlohmann::json attr;
};

struct Graph {
  std::filesystem::path file;  // the graph JSON, for messages
  std::vector<Node> nodes;
  std::unordered_map<std::string, Tensor> weights;  // by Const node name
};

// Reads both files, checks their digests, parses the graph and decodes the shard in manifest
// order. Throws ModelError naming the file and what is wrong with it.
[[nodiscard]] Graph load_graph(const ModelFiles& files);

// IEEE 754 half (binary16) to float, subnormals, infinities and NaN included.
[[nodiscard]] float half_to_float(std::uint16_t half);

// SHA-256 of `bytes`, lower-case hex.
[[nodiscard]] std::string sha256_hex(std::string_view bytes);

// Standard base64 (TFJS stores attribute strings so). Throws std::invalid_argument on bad input.
[[nodiscard]] std::string base64_decode(std::string_view text);

// Attribute readers; `fallback` when the attribute is absent. Throw ModelError on a wrong type.
[[nodiscard]] std::string attr_string(const Graph& graph, const Node& node, const char* key,
                                      const std::string& fallback);
[[nodiscard]] std::vector<std::string> attr_strings(const Graph& graph, const Node& node,
                                                    const char* key);
[[nodiscard]] std::vector<std::int64_t> attr_ints(const Graph& graph, const Node& node,
                                                  const char* key);
[[nodiscard]] bool attr_bool(const Graph& graph, const Node& node, const char* key, bool fallback);

}  // namespace seal::perception::tfjs
