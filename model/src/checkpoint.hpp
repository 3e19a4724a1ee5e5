// Checkpoint IO of SealNet (private header).
//
// Format "seal-model-v2": one torch::serialize archive with
//   format    uint8 text "seal-model-v2"
//   config    uint8 text, seal::model::to_text(ModelConfig)
//   tokenizer uint8 text, TextTokenizer::to_text()
//   meta      uint8 text, "key=value" lines (stage, epoch, step, ...)
//   net       the module's parameters and buffers
//   digest    uint8 text, SHA-256 (hex) of config, tokenizer, meta and every parameter and
//             buffer (name, dtype, shape, bytes) in the network's order (content_digest)
// Written to a temporary file and renamed (atomic). Loading rebuilds the network from the
// stored config, checks every tensor's shape and then the digest, so a corrupt or mismatched
// file gives a CheckpointError that names the file, never a silently wrong model (LibTorch's
// zip reader does not check the archive's CRCs). "seal-model-v1" files (no digest) still load,
// with a warning on stderr that their weights are not verified.
#pragma once

#include <torch/torch.h>

#include <map>
#include <string>

#include "modules.hpp"
#include "seal/model/text_tokenizer.hpp"

namespace seal::model {

inline constexpr const char* kCheckpointFormat = "seal-model-v2";
inline constexpr const char* kCheckpointFormatV1 = "seal-model-v1";  // read only: no digest

struct LoadedModel {
  ModelConfig config;
  TextTokenizer tokenizer;
  nn::SealNet net{nullptr};
  std::map<std::string, std::string> meta;
};

void save_checkpoint(const std::string& path, const ModelConfig& config,
                     const TextTokenizer& tokenizer, nn::SealNet& net,
                     const std::map<std::string, std::string>& meta);

// Loads onto `device` (the network is in eval mode). Throws CheckpointError.
LoadedModel load_checkpoint(const std::string& path, const torch::Device& device);

// True when the file starts like a torch::serialize / TorchScript zip archive.
bool looks_like_zip(const std::string& path);
// True when the archive at `path` holds a "format" record (a seal-train checkpoint), false for
// other archives (e.g. TorchScript modules). Throws CheckpointError when unreadable.
bool is_seal_checkpoint(const std::string& path);

// SHA-256 (hex) of the records and of every tensor of `net` (format above).
[[nodiscard]] std::string content_digest(const std::string& config, const std::string& tokenizer,
                                         const std::string& meta, nn::SealNet& net);

torch::Tensor text_to_tensor(const std::string& text);
std::string tensor_to_text(const torch::Tensor& t);

}  // namespace seal::model
