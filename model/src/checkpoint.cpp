// Checkpoint IO of SealNet (format in checkpoint.hpp).
#include "checkpoint.hpp"

#include <openssl/evp.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

namespace seal::model {

torch::Tensor text_to_tensor(const std::string& text) {
  auto t = torch::empty({static_cast<std::int64_t>(text.size())}, torch::kByte);
  // An empty tensor's data_ptr is null, and memcpy to null is undefined even for 0 bytes (UBSan
  // caught it on the empty meta record of every checkpoint saved without metadata).
  if (!text.empty()) std::memcpy(t.data_ptr<std::uint8_t>(), text.data(), text.size());
  return t;
}

std::string tensor_to_text(const torch::Tensor& t) {
  auto c = t.to(torch::kCPU).contiguous();
  TORCH_CHECK(c.scalar_type() == torch::kByte && c.dim() == 1, "text record is not a uint8 vector");
  return {reinterpret_cast<const char*>(c.data_ptr<std::uint8_t>()),
          static_cast<std::size_t>(c.numel())};
}

namespace {

std::string meta_to_text(const std::map<std::string, std::string>& meta) {
  std::string s;
  for (const auto& [k, v] : meta) s += k + "=" + v + "\n";
  return s;
}

std::map<std::string, std::string> meta_from_text(const std::string& text) {
  std::map<std::string, std::string> m;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) m[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return m;
}

std::string read_text(torch::serialize::InputArchive& a, const std::string& key,
                      const std::string& path) {
  torch::Tensor t;
  if (!a.try_read(key, t))
    throw CheckpointError(path + ": not a SEAL checkpoint (no '" + key + "' record)");
  return tensor_to_text(t);
}

// Incremental SHA-256 (OpenSSL EVP).
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw CheckpointError("SHA-256 is not available (OpenSSL)");
  }
  void add(const void* data, std::size_t n) { EVP_DigestUpdate(ctx_.get(), data, n); }
  // A length-prefixed string, so that ("ab", "c") and ("a", "bc") differ.
  void add_text(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
  std::string hex() {
    unsigned char d[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    EVP_DigestFinal_ex(ctx_.get(), d, &n);
    static const char* kHex = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < n; ++i) {
      out += kHex[d[i] >> 4];
      out += kHex[d[i] & 15];
    }
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
};

void add_tensor(Sha256& h, const std::string& name, const torch::Tensor& t) {
  const auto c = t.detach().to(torch::kCPU).contiguous();
  h.add_text(name);
  h.add_text(std::string(c10::toString(c.scalar_type())));
  for (const auto s : c.sizes()) h.add(&s, sizeof s);
  h.add(c.data_ptr(), c.numel() * c.element_size());
}

// The network's stored tensors read back, each checked against the shape the config gives.
void check_tensors(const std::string& path, nn::SealNet& net,
                   const std::map<std::string, std::vector<std::int64_t>>& expected) {
  auto check = [&](const std::string& name, const torch::Tensor& t) {
    const auto it = expected.find(name);
    if (it == expected.end() || t.sizes().vec() != it->second) {
      std::ostringstream o;
      o << path << ": tensor '" << name << "' has shape " << t.sizes() << ", the config expects ";
      if (it == expected.end())
        o << "no such tensor";
      else
        o << torch::IntArrayRef(it->second);
      throw CheckpointError(o.str());
    }
    if (t.is_floating_point() && !torch::isfinite(t).all().item<bool>())
      throw CheckpointError(path + ": tensor '" + name + "' holds NaN or Inf");
  };
  for (const auto& p : net->named_parameters()) check(p.key(), p.value());
  for (const auto& p : net->named_buffers()) check(p.key(), p.value());
}

}  // namespace

std::string content_digest(const std::string& config, const std::string& tokenizer,
                           const std::string& meta, nn::SealNet& net) {
  Sha256 h;
  h.add_text(config);
  h.add_text(tokenizer);
  h.add_text(meta);
  for (const auto& p : net->named_parameters()) add_tensor(h, p.key(), p.value());
  for (const auto& p : net->named_buffers()) add_tensor(h, p.key(), p.value());
  return h.hex();
}

void save_checkpoint(const std::string& path, const ModelConfig& config,
                     const TextTokenizer& tokenizer, nn::SealNet& net,
                     const std::map<std::string, std::string>& meta) {
  torch::serialize::OutputArchive archive;
  const std::string config_text = to_text(config);
  const std::string tokenizer_text = tokenizer.to_text();
  const std::string meta_text = meta_to_text(meta);
  archive.write("format", text_to_tensor(kCheckpointFormat));
  archive.write("config", text_to_tensor(config_text));
  archive.write("tokenizer", text_to_tensor(tokenizer_text));
  archive.write("meta", text_to_tensor(meta_text));
  torch::serialize::OutputArchive net_archive;
  net->save(net_archive);
  archive.write("net", net_archive);
  archive.write("digest",
                text_to_tensor(content_digest(config_text, tokenizer_text, meta_text, net)));
  const std::string tmp = path + ".tmp";
  try {
    archive.save_to(tmp);
  } catch (const c10::Error& e) {
    throw CheckpointError("cannot write checkpoint " + tmp + ": " + e.what_without_backtrace());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw CheckpointError("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

bool looks_like_zip(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in && magic[0] == 'P' && magic[1] == 'K' && magic[2] == 3 && magic[3] == 4;
}

bool is_seal_checkpoint(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw CheckpointError(path + ": no such file");
  if (!looks_like_zip(path))
    throw CheckpointError(path + ": not a LibTorch archive (corrupt or wrong file)");
  torch::serialize::InputArchive a;
  try {
    a.load_from(path, torch::kCPU);
  } catch (const c10::Error&) {
    return false;  // a zip archive that torch::serialize cannot read, e.g. TorchScript
  }
  torch::Tensor t;
  return a.try_read("format", t);
}

LoadedModel load_checkpoint(const std::string& path, const torch::Device& device) {
  if (!std::filesystem::is_regular_file(path)) throw CheckpointError(path + ": no such file");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path, torch::kCPU);
  } catch (const c10::Error& e) {
    throw CheckpointError(path + ": cannot read checkpoint (corrupt or not a LibTorch archive): " +
                          e.what_without_backtrace());
  }
  const std::string format = read_text(archive, "format", path);
  const bool v1 = format == kCheckpointFormatV1;
  if (format != kCheckpointFormat && !v1)
    throw CheckpointError(path + ": checkpoint format '" + format + "', expected '" +
                          kCheckpointFormat + "'");
  const std::string config_text = read_text(archive, "config", path);
  const std::string tokenizer_text = read_text(archive, "tokenizer", path);
  const std::string meta_text = read_text(archive, "meta", path);
  LoadedModel m;
  try {
    m.config = model_config_from_text(config_text);
    m.tokenizer = TextTokenizer::from_text(tokenizer_text);
  } catch (const std::exception& e) {
    throw CheckpointError(path + ": bad config or vocabulary record: " + e.what());
  }
  m.meta = meta_from_text(meta_text);
  m.net = nn::SealNet(m.config, static_cast<std::int64_t>(m.tokenizer.vocab_size()));
  std::map<std::string, std::vector<std::int64_t>> expected;
  for (const auto& p : m.net->named_parameters()) expected[p.key()] = p.value().sizes().vec();
  for (const auto& p : m.net->named_buffers()) expected[p.key()] = p.value().sizes().vec();
  try {
    torch::serialize::InputArchive net_archive;
    if (!archive.try_read("net", net_archive))
      throw CheckpointError(path + ": checkpoint has no 'net' record");
    m.net->load(net_archive);
  } catch (const c10::Error& e) {
    throw CheckpointError(
        path + ": network weights do not match the stored config: " + e.what_without_backtrace());
  }
  check_tensors(path, m.net, expected);
  if (v1) {
    std::cerr << "seal-model: " << path << ": format " << kCheckpointFormatV1
              << " has no digest; its weights are not verified\n";
  } else if (read_text(archive, "digest", path) !=
             content_digest(config_text, tokenizer_text, meta_text, m.net)) {
    throw CheckpointError(path +
                          ": content does not match its SHA-256 digest (the file is damaged)");
  }
  m.net->to(device);
  m.net->eval();
  return m;
}

}  // namespace seal::model
