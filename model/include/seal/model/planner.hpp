// SEAL planner inference API. Plain C++ in and out; LibTorch stays behind Planner::Impl.
//
// Usage (vehicle agent):
//   seal::model::Planner planner({.model_path = "models/seal-base.pt"});
//   planner.warm_up();
//   auto r = planner.plan({.vehicle = {rgb, planner.view_height(), planner.view_width()},
//                          .infra_image = infra_view, .description = text,
//                          .scenario_label = label, .label_source = LabelSource::kDescriptor,
//                          .ego_speed = v});
//   if (r.ok()) use(r.plan->waypoints); else count(r.error);
//
// Models: a checkpoint written by seal-train (format "seal-model-v2", checked against its
// digest), or a TorchScript module (torch::jit::save) with this documented signature, so a model
// trained elsewhere plugs in:
//   forward(vehicle: Tensor[1,3,H,W] float32 RGB in [0,1],
//           infra: Tensor[1,3,H,W] float32 (all zeros when absent), infra_present: bool,
//           description: str, scenario_label: int (0 normal, 1 snow, 2 fog, -1 unknown),
//           ego_speed: float [m/s]) -> Tensor[10,2] or [10,3] (x, y[, yaw]) in the ego frame,
//           waypoints every 0.5 s
//   and integer attributes `view_height`, `view_width` (the input size per view).
//   A TorchScript model does not accept visual tokens and has no encode_view.
//
// Per-view encoder: the vehicle and infrastructure views are encoded separately and their
// tokens concatenated. For the convolutional encoder this equals encoding the width-wise
// concatenated dual-view image except at the 1-token seam, where the paper's encoder would
// mix the two views' border pixels. This is what lets the RSU share VisualTokens (its frozen
// encoder output, see encode_view) instead of images.
//
// Threading: a Planner is not thread-safe; use one per thread. `threads` sets LibTorch's
// intra-op thread count, which is process-wide.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "seal/model/config.hpp"
#include "seal/model/trajectory.hpp"

namespace seal::model {

// Version of the LibTorch the model library was built against, e.g. "1.13.1".
[[nodiscard]] std::string libtorch_version();

enum class Device { kAuto, kCpu, kCuda };
[[nodiscard]] const char* device_name(Device d);             // "auto" | "cpu" | "cuda"
[[nodiscard]] Device parse_device(const std::string& name);  // throws ConfigError

struct PlannerOptions {
  std::string model_path;         // seal-train checkpoint or TorchScript file
  Device device = Device::kAuto;  // auto: CUDA when available
  int threads = 1;                // LibTorch intra-op threads (process-wide); <= 0 keeps it
  int warmup_iterations = 3;      // used by warm_up()
};

// An RGB8 image, HWC, rows tightly packed (3 * width bytes), already at the model input size.
struct ImageView {
  const std::uint8_t* data = nullptr;
  int height = 0;
  int width = 0;
};

enum class TokenDType { kFloat16, kInt8 };

// Frozen-encoder output of one view, as carried by idl VisualTokens. fp16: `data` holds
// count * dim IEEE half floats (little-endian); int8: count * dim signed bytes, value =
// byte * scale.
struct VisualTokens {
  int count = 0;
  int dim = 0;
  TokenDType dtype = TokenDType::kFloat16;
  float scale = 1.0f;
  std::vector<std::uint8_t> data;
};

struct PlanInput {
  ImageView vehicle;
  std::optional<ImageView> infra_image;        // the infrastructure view, or
  const VisualTokens* infra_tokens = nullptr;  // its visual tokens (not both); neither = missing
  std::string_view description;                // scene text; must not be empty
  int scenario_label = -1;                     // 0 normal, 1 snow, 2 fog, -1 unknown
  LabelSource label_source = LabelSource::kOracle;  // what scenario_label is
  double ego_speed = 0.0;                           // [m/s]
  double ego_accel = 0.0;                           // [m/s^2] longitudinal (models with ego_motion)
  double ego_yaw_rate = 0.0;                        // [rad/s] (models with ego_motion)
  // Diagnostic: replaces the model's own hazard-cell map in its hazard token, one
  // value in [0,1] per infrastructure token (row-major over the token grid), e.g. the dataset's
  // hazard-cell targets (seal-eval --oracle-hazard-map). Only for models with hazard_token; the
  // map still counts only when the infrastructure view is present.
  const std::vector<float>* hazard_map = nullptr;
};

struct PlanTiming {
  double preprocess_ms = 0.0;   // input checks, tokenisation, image normalisation
  double inference_ms = 0.0;    // encoders, GMSAA, fusion, constrained decoding
  double postprocess_ms = 0.0;  // tokens -> waypoints, headings, validation
};

struct Plan {
  Trajectory waypoints{};
  int predicted_label = 0;              // argmax softmax(a / tau) of GMSAA (-1 for TorchScript)
  std::array<double, 3> label_probs{};  // softmax(a / tau)
  int used_label = 0;                   // the d GMSAA was conditioned on
  LabelSource used_label_source = LabelSource::kOracle;  // kPredicted when the label was unknown
  bool infra_used = false;  // false: planned with the learned "missing" embedding
  // The hazard-cell map the hazard token read (ModelConfig::hazard_token; empty otherwise): the
  // sigmoid of the model's own cell head, or PlanInput::hazard_map when given; zeros where the
  // infrastructure view is missing. Row-major over the token grid.
  std::vector<float> hazard_map;
  PlanTiming timing;
};

// Per-frame outcome: a plan, or the reason there is none (bad input, non-finite output).
struct PlanResult {
  std::optional<Plan> plan;
  std::string error;
  [[nodiscard]] bool ok() const { return plan.has_value(); }
};

// Static facts about the loaded model.
struct PlannerInfo {
  std::string preset;  // "torchscript" for TorchScript modules
  std::string device;  // "cpu" | "cuda"
  bool torchscript = false;
  std::int64_t parameters = 0;
  int view_height = 0;
  int view_width = 0;
  int tokens_per_view = 0;      // 0 for TorchScript
  int token_dim = 0;            // 0 for TorchScript
  int text_max_tokens = 0;      // description length in tokens, [CLS] included (0 for TorchScript)
  bool hazard_token = false;    // ModelConfig::hazard_token (false for TorchScript)
  bool hazard_context = false;  // ModelConfig::hazard_context (false for TorchScript)
  Ablations ablations;
};

class Planner {
 public:
  // Loads the model; throws CheckpointError (unreadable / corrupt / mismatched file) or
  // ConfigError (e.g. device cuda requested without CUDA).
  explicit Planner(const PlannerOptions& options);
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // Runs `warmup_iterations` plans on synthetic input (allocator and kernel warm-up).
  void warm_up();

  // Plans one frame (batch 1). Never throws for bad input: returns the error instead.
  [[nodiscard]] PlanResult plan(const PlanInput& input);

  // Frozen-encoder tokens of one view (the RSU's feature sharing). Throws
  // std::invalid_argument on a wrong image size, std::logic_error for TorchScript models.
  [[nodiscard]] VisualTokens encode_view(const ImageView& view,
                                         TokenDType dtype = TokenDType::kFloat16);

  [[nodiscard]] const PlannerInfo& info() const;
  [[nodiscard]] int view_height() const { return info().view_height; }
  [[nodiscard]] int view_width() const { return info().view_width; }

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seal::model
