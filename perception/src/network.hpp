// The TFJS graph compiled to a flat list of LibTorch steps over numbered value slots: NCHW
// shapes in channels-last memory (LibTorch 1.13's CPU depthwise convolution is 10-100x faster
// there than on NCHW memory). Compilation resolves names, converts weights (HWIO -> OIHW) and
// plans when each intermediate can be freed, so a forward pass touches no maps and no strings.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "tfjs_model.hpp"

namespace seal::perception {

class Network {
 public:
  // Compiles the nodes that `tower_0/keypoints` and `tower_0/wh` depend on; throws ModelError
  // on an op, attribute or layout this interpreter does not implement.
  explicit Network(const tfjs::Graph& graph);

  struct Outputs {
    torch::Tensor heatmap;  // [1, 80, H/4, W/4]
    torch::Tensor wh;       // [1, 4, H/4, W/4]
  };
  // `input`: [1, 3, H, W] float RGB 0..255, channels-last, H and W multiples of 32.
  [[nodiscard]] Outputs run(const torch::Tensor& input) const;

  enum class Kind {
    kConv,
    kMul,
    kAdd,
    kRelu,
    kRelu6,
    kSigmoid,
    kMean,
    kConcat,
    kResize,
    kIdentity
  };
  enum class Activation { kNone, kRelu, kRelu6 };

  // An input of a step: a slot another step writes, or a constant.
  struct Operand {
    int slot = -1;           // -1: constant
    torch::Tensor constant;  // NCHW-broadcastable
    bool scalar = false;     // a one-element constant, applied as `value`
    double value = 0.0;
  };

  struct Step {
    Kind kind = Kind::kIdentity;
    std::vector<Operand> in;
    int out = -1;
    std::vector<int> release;  // slots whose last reader is this step
    // Convolutions.
    torch::Tensor weight, bias;  // OIHW, [O]
    std::int64_t groups = 1;
    std::int64_t stride[2] = {1, 1};
    std::int64_t dilation[2] = {1, 1};
    bool same = false;  // TF "SAME": odd padding pixel bottom / right; else "VALID"
    Activation activation = Activation::kNone;
    // Mean (dims) and ConcatV2 (dims[0]), NCHW.
    std::vector<std::int64_t> dims;
  };

 private:
  std::vector<Step> steps_;
  int slots_ = 0;
  int input_slot_ = -1;
  int heatmap_slot_ = -1;
  int wh_slot_ = -1;
};

}  // namespace seal::perception
