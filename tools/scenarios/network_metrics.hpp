// TorchScript networks for seal-weather's LPIPS / FID / Semantic IoU (quality.hpp NetworkMetrics),
// run through seal::model::ImageNetwork. Conventions the supplied modules must follow:
//   --lpips-model  forward(x: Tensor[1,3,H,W], y: Tensor[1,3,H,W]) -> Tensor (its mean is the
//                  distance); RGB in [-1, 1] (the LPIPS convention), x original, y transformed;
//   --fid-model    forward(x: Tensor[1,3,H,W]) -> Tensor[1,D] (pooled, e.g. Inception-v3 pool3:
//                  set-level FID only) or Tensor[1,D,h,w] (a feature map: also a per-frame FID
//                  over the h*w positions); RGB in [0, 1];
//   --seg-model    forward(x: Tensor[1,3,H,W]) -> Tensor[1,C,h,w] class scores (argmax over C) or
//                  Tensor[1,h,w] / [h,w] class ids; RGB in [0, 1].
// H x W is the dual-view scoring image (both views side by side at --score-width each); a
// network with a fixed input size must resize inside its forward (as pytorch-fid's Inception
// does). Each network is loaded once and its calls are serialised (one mutex per network).
#pragma once

#include <filesystem>
#include <string>

#include "seal/scenarios/quality.hpp"

namespace seal::tools {

struct NetworkFiles {
  std::filesystem::path lpips, fid, segmentation;  // empty = not supplied
  std::string device = "auto";                     // auto | cpu | cuda
};

// Loads the supplied files; throws seal::model::ImageNetworkError / ConfigError naming the file.
[[nodiscard]] seal::scenarios::NetworkMetrics load_network_metrics(const NetworkFiles& files);

}  // namespace seal::tools
