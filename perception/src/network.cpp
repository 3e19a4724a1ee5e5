// Compiles the CenterNet's TFJS graph to LibTorch steps and runs them. Layout: TF tensors are
// NHWC, ours NCHW; axes are mapped once at compile time (NHWC axis 0,1,2,3 -> NCHW 0,2,3,1).
#include "network.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>
#include <unordered_set>

namespace seal::perception {
namespace {

using Kind = Network::Kind;
using Step = Network::Step;
using Operand = Network::Operand;

const char* const kOutputs[] = {"tower_0/keypoints", "tower_0/wh"};

// A node input's producer name: "x:0" and "x" are output 0 of x; "^x" is a control edge.
std::string producer(const std::string& input) {
  const std::size_t colon = input.find(':');
  return colon == std::string::npos ? input : input.substr(0, colon);
}

class Compiler {
 public:
  explicit Compiler(const tfjs::Graph& graph) : graph_(graph) {
    for (std::size_t i = 0; i < graph.nodes.size(); ++i) index_[graph.nodes[i].name] = i;
  }

  [[noreturn]] void fail(const tfjs::Node& node, const std::string& what) const {
    throw ModelError(graph_.file.string() + ": node '" + node.name + "' (" + node.op +
                     "): " + what);
  }

  const tfjs::Node& node(const std::string& name) const {
    const auto it = index_.find(name);
    if (it == index_.end()) {
      throw ModelError(graph_.file.string() + ": no node '" + name + "' (needed by the " +
                       "detector's outputs)");
    }
    return graph_.nodes[it->second];
  }

  // A rank-4 NHWC axis (negative counts from the end) as its NCHW axis.
  std::int64_t nchw_axis(const tfjs::Node& reader, std::int64_t nhwc_axis) const {
    static constexpr std::int64_t kMap[] = {0, 2, 3, 1};
    if (nhwc_axis < -4 || nhwc_axis > 3) fail(reader, "axis " + std::to_string(nhwc_axis));
    return kMap[nhwc_axis < 0 ? nhwc_axis + 4 : nhwc_axis];
  }

  // The needed nodes, every producer before its readers (depth-first from the outputs).
  std::vector<const tfjs::Node*> order() const {
    std::vector<const tfjs::Node*> sorted;
    std::unordered_set<std::string> done, active;
    std::function<void(const std::string&)> visit = [&](const std::string& name) {
      if (done.count(name)) return;
      const tfjs::Node& n = node(name);
      if (!active.insert(name).second) fail(n, "the graph has a cycle through this node");
      for (const auto& in : n.inputs) {
        if (!in.empty() && in[0] != '^') visit(producer(in));
      }
      active.erase(name);
      done.insert(name);
      sorted.push_back(&n);
    };
    for (const char* out : kOutputs) visit(out);
    return sorted;
  }

  // A Const node's value as a float tensor in TF layout.
  torch::Tensor constant(const tfjs::Node& reader, const std::string& name) const {
    const tfjs::Node& c = node(producer(name));
    if (c.op != "Const") fail(reader, "input '" + name + "' must be a constant");
    const auto it = graph_.weights.find(c.name);
    if (it == graph_.weights.end()) fail(c, "no weight in the manifest for this constant");
    const tfjs::Tensor& t = it->second;
    if (t.is_int) {
      return torch::tensor(std::vector<std::int64_t>(t.ints.begin(), t.ints.end()), torch::kInt64)
          .reshape(t.shape);
    }
    return torch::tensor(t.floats, torch::kFloat32).reshape(t.shape);
  }

  std::vector<std::int64_t> constant_ints(const tfjs::Node& reader, const std::string& name) const {
    const torch::Tensor t = constant(reader, name).to(torch::kInt64).flatten();
    return {t.data_ptr<std::int64_t>(), t.data_ptr<std::int64_t>() + t.numel()};
  }

  // An operand: a slot written earlier, or a constant laid out to broadcast against NCHW.
  Operand operand(const tfjs::Node& reader, const std::string& name) const {
    const std::string from = producer(name);
    if (name.find(':') != std::string::npos && name.substr(name.find(':')) != ":0") {
      fail(reader, "reads output " + name + ", only output 0 is supported");
    }
    if (const auto it = slot_.find(from); it != slot_.end())
      return Operand{it->second, {}, false, 0};
    Operand op;
    torch::Tensor c = constant(reader, name);
    if (c.numel() == 1) {
      op.scalar = true;
      op.value = c.item<double>();
    } else if (c.dim() == 1) {
      c = c.view({1, -1, 1, 1});  // a per-channel vector (NHWC's last axis)
    } else if (c.dim() == 4) {
      c = c.permute({0, 3, 1, 2}).contiguous();
    } else {
      fail(reader, "constant '" + name + "' of rank " + std::to_string(c.dim()) +
                       " cannot broadcast against an image");
    }
    op.constant = c;
    return op;
  }

  int new_slot(const tfjs::Node& n) {
    slot_[n.name] = slots_;
    return slots_++;
  }

  void conv(const tfjs::Node& n, bool depthwise, Step& s) const;
  void add_step(const tfjs::Node& n, std::vector<Step>& steps);

  int slots_ = 0;
  std::unordered_map<std::string, int> slot_;

 private:
  const tfjs::Graph& graph_;
  std::unordered_map<std::string, std::size_t> index_;
};

// Conv2D, DepthwiseConv2dNative and their fused forms (BiasAdd, then Relu or Relu6).
void Compiler::conv(const tfjs::Node& n, bool depthwise, Step& s) const {
  if (tfjs::attr_string(graph_, n, "data_format", "NHWC") != "NHWC") fail(n, "only NHWC");
  const std::string padding = tfjs::attr_string(graph_, n, "padding", "");
  if (padding != "SAME" && padding != "VALID") fail(n, "padding '" + padding + "' unsupported");
  s.same = padding == "SAME";
  const auto strides = tfjs::attr_ints(graph_, n, "strides");
  const auto dilations = tfjs::attr_ints(graph_, n, "dilations");
  if (strides.size() == 4) s.stride[0] = strides[1], s.stride[1] = strides[2];
  if (dilations.size() == 4) s.dilation[0] = dilations[1], s.dilation[1] = dilations[2];
  if (n.inputs.size() < 2) fail(n, "needs an input and a filter");
  const torch::Tensor filter = constant(n, n.inputs[1]);
  if (filter.dim() != 4) fail(n, "filter must be 4-D (HWIO)");
  if (depthwise) {  // [kh, kw, C, multiplier] -> [C * multiplier, 1, kh, kw]
    s.groups = filter.size(2);
    s.weight = filter.permute({2, 3, 0, 1}).reshape({-1, 1, filter.size(0), filter.size(1)});
  } else {  // [kh, kw, in, out] -> [out, in, kh, kw]
    s.weight = filter.permute({3, 2, 0, 1});
  }
  s.weight = s.weight.contiguous(torch::MemoryFormat::ChannelsLast);
  const auto fused = tfjs::attr_strings(graph_, n, "fused_ops");
  for (std::size_t i = 0; i < fused.size(); ++i) {
    const std::string& f = fused[i];
    if (i == 0 && f == "BiasAdd") {
      if (n.inputs.size() != 3) fail(n, "BiasAdd needs exactly one bias input");
      s.bias = constant(n, n.inputs[2]).contiguous();
    } else if (i == 1 && f == "Relu") {
      s.activation = Network::Activation::kRelu;
    } else if (i == 1 && f == "Relu6") {
      s.activation = Network::Activation::kRelu6;
    } else {
      fail(n, "fused op '" + f + "' unsupported (BiasAdd, then Relu or Relu6, is)");
    }
  }
  if (fused.empty() && n.inputs.size() != 2) fail(n, "extra inputs without fused ops");
  s.in.push_back(operand(n, n.inputs[0]));
}

void Compiler::add_step(const tfjs::Node& n, std::vector<Step>& steps) {
  Step s;
  const std::string& op = n.op;
  if (op == "_FusedConv2D" || op == "Conv2D") {
    s.kind = Kind::kConv;
    conv(n, false, s);
  } else if (op == "FusedDepthwiseConv2dNative" || op == "DepthwiseConv2dNative") {
    s.kind = Kind::kConv;
    conv(n, true, s);
  } else if (op == "Mul" || op == "Add") {
    s.kind = op == "Mul" ? Kind::kMul : Kind::kAdd;
    if (n.inputs.size() != 2) fail(n, "needs two inputs");
    s.in = {operand(n, n.inputs[0]), operand(n, n.inputs[1])};
    if (s.in[0].slot < 0 && s.in[1].slot < 0) fail(n, "two constants (fold them)");
  } else if (op == "Relu" || op == "Relu6" || op == "Sigmoid" || op == "Identity") {
    s.kind = op == "Relu"      ? Kind::kRelu
             : op == "Relu6"   ? Kind::kRelu6
             : op == "Sigmoid" ? Kind::kSigmoid
                               : Kind::kIdentity;
    if (n.inputs.empty()) fail(n, "needs an input");
    s.in = {operand(n, n.inputs[0])};
  } else if (op == "Mean") {
    s.kind = Kind::kMean;
    if (n.inputs.size() != 2) fail(n, "needs an input and reduction indices");
    if (!tfjs::attr_bool(graph_, n, "keep_dims", false)) fail(n, "only keep_dims=true");
    for (auto axis : constant_ints(n, n.inputs[1])) s.dims.push_back(nchw_axis(n, axis));
    s.in = {operand(n, n.inputs[0])};
  } else if (op == "ConcatV2") {
    s.kind = Kind::kConcat;
    if (n.inputs.size() < 2) fail(n, "needs inputs and an axis");
    s.dims = {nchw_axis(n, constant_ints(n, n.inputs.back()).at(0))};
    for (std::size_t i = 0; i + 1 < n.inputs.size(); ++i) s.in.push_back(operand(n, n.inputs[i]));
  } else if (op == "ResizeBilinear") {
    // The stored size was folded for a 512x512 input; the graph doubles the map, so do that.
    s.kind = Kind::kResize;
    if (tfjs::attr_bool(graph_, n, "align_corners", false) ||
        tfjs::attr_bool(graph_, n, "half_pixel_centers", false)) {
      fail(n, "only the legacy rule (align_corners and half_pixel_centers false)");
    }
    if (n.inputs.empty()) fail(n, "needs an input");
    s.in = {operand(n, n.inputs[0])};
  } else {
    fail(n, "op '" + op + "' is not implemented by the detector's interpreter");
  }
  s.out = new_slot(n);
  steps.push_back(std::move(s));
}

// For each slot, the last step that reads it frees it (outputs are kept).
void plan_release(std::vector<Step>& steps, const std::vector<int>& keep) {
  std::unordered_map<int, std::size_t> last;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    for (const auto& in : steps[i].in) {
      if (in.slot >= 0) last[in.slot] = i;
    }
  }
  for (const auto& [slot, step] : last) {
    if (std::find(keep.begin(), keep.end(), slot) == keep.end())
      steps[step].release.push_back(slot);
  }
}

}  // namespace

Network::Network(const tfjs::Graph& graph) {
  Compiler c(graph);
  for (const tfjs::Node* n : c.order()) {
    if (n->op == "Const") continue;
    if (n->op == "Placeholder") {
      if (input_slot_ >= 0) c.fail(*n, "a second input");
      input_slot_ = c.new_slot(*n);
      continue;
    }
    c.add_step(*n, steps_);
  }
  if (input_slot_ < 0) throw ModelError(graph.file.string() + ": the outputs read no input");
  slots_ = c.slots_;
  heatmap_slot_ = c.slot_.at(kOutputs[0]);
  wh_slot_ = c.slot_.at(kOutputs[1]);
  plan_release(steps_, {heatmap_slot_, wh_slot_});
}

namespace {

// TF "SAME" padding along one axis: total = max((ceil(in / stride) - 1) * stride +
// (k - 1) * dilation + 1 - in, 0), the smaller half before, the odd pixel after.
std::pair<std::int64_t, std::int64_t> same_padding(std::int64_t in, std::int64_t k,
                                                   std::int64_t stride, std::int64_t dilation) {
  const std::int64_t out = (in + stride - 1) / stride;
  const std::int64_t total =
      std::max<std::int64_t>((out - 1) * stride + (k - 1) * dilation + 1 - in, 0);
  return {total / 2, total - total / 2};
}

torch::Tensor run_conv(const Step& s, torch::Tensor x) {
  std::int64_t pad[2] = {0, 0};
  if (s.same) {
    const auto [top, bottom] =
        same_padding(x.size(2), s.weight.size(2), s.stride[0], s.dilation[0]);
    const auto [left, right] =
        same_padding(x.size(3), s.weight.size(3), s.stride[1], s.dilation[1]);
    if (top == bottom && left == right) {
      pad[0] = top;
      pad[1] = left;
    } else {  // asymmetric: pad explicitly, as torch's padding is symmetric
      // (constant_pad_nd returns NCHW; convolutions are fast only on channels-last)
      x = torch::constant_pad_nd(x, {left, right, top, bottom}, 0.0)
              .contiguous(torch::MemoryFormat::ChannelsLast);
    }
  }
  torch::Tensor y = at::conv2d(x, s.weight, s.bias, s.stride, pad, s.dilation, s.groups);
  if (s.activation == Network::Activation::kRelu) y.relu_();
  if (s.activation == Network::Activation::kRelu6) y.clamp_(0.0, 6.0);
  return y;
}

// TF's legacy bilinear rule (source = dest * in / out; lower floor(source), upper
// min(in - 1, ceil(source)), weight source - lower) at out = 2 * in along `dim` of an NHWC
// tensor: dest 2i is source i, dest 2i + 1 is x[i] + (x[min(i + 1, in - 1)] - x[i]) * 0.5.
torch::Tensor double_axis(const torch::Tensor& v, std::int64_t dim) {
  const std::int64_t n = v.size(dim);
  const torch::Tensor next = torch::cat({v.narrow(dim, 1, n - 1), v.narrow(dim, n - 1, 1)}, dim);
  const torch::Tensor odd = v + (next - v) * 0.5;
  std::vector<std::int64_t> shape = v.sizes().vec();
  shape[static_cast<std::size_t>(dim)] *= 2;
  return torch::stack({v, odd}, dim + 1).view(shape);
}

// Columns first, then rows (the order TFJS's kernel interpolates in), on the NHWC view of a
// channels-last tensor; the result is channels-last again.
torch::Tensor resize_2x(const torch::Tensor& x) {
  const torch::Tensor nhwc = x.permute({0, 2, 3, 1}).contiguous();
  return double_axis(double_axis(nhwc, 2), 1).permute({0, 3, 1, 2});
}

const torch::Tensor& value(const std::vector<torch::Tensor>& slots, const Operand& op) {
  return op.slot >= 0 ? slots[op.slot] : op.constant;
}

torch::Tensor run_binary(const Step& s, const std::vector<torch::Tensor>& slots) {
  const Operand& a = s.in[0];
  const Operand& b = s.in[1];
  const bool mul = s.kind == Kind::kMul;
  if (a.scalar || b.scalar) {
    const torch::Tensor& x = a.scalar ? value(slots, b) : value(slots, a);
    const double v = a.scalar ? a.value : b.value;
    return mul ? x.mul(v) : x.add(v);
  }
  return mul ? value(slots, a).mul(value(slots, b)) : value(slots, a).add(value(slots, b));
}

torch::Tensor run_step(const Step& s, const std::vector<torch::Tensor>& slots) {
  switch (s.kind) {
    case Kind::kConv: return run_conv(s, value(slots, s.in[0]));
    case Kind::kMul:
    case Kind::kAdd: return run_binary(s, slots);
    case Kind::kRelu: return value(slots, s.in[0]).relu();
    case Kind::kRelu6: return value(slots, s.in[0]).clamp(0.0, 6.0);
    case Kind::kSigmoid: return value(slots, s.in[0]).sigmoid();
    case Kind::kMean: return value(slots, s.in[0]).mean(s.dims, /*keepdim=*/true);
    case Kind::kConcat: {
      std::vector<torch::Tensor> parts;
      for (const auto& in : s.in) parts.push_back(value(slots, in));
      return torch::cat(parts, s.dims[0]);
    }
    case Kind::kResize: return resize_2x(value(slots, s.in[0]));
    case Kind::kIdentity: return value(slots, s.in[0]);
  }
  return {};
}

}  // namespace

Network::Outputs Network::run(const torch::Tensor& input) const {
  c10::InferenceMode guard;
  std::vector<torch::Tensor> slots(static_cast<std::size_t>(slots_));
  slots[input_slot_] = input;
  for (const Step& s : steps_) {
    slots[s.out] = run_step(s, slots);
    for (int r : s.release) slots[r] = torch::Tensor();
  }
  return {slots[heatmap_slot_], slots[wh_slot_]};
}

}  // namespace seal::perception
