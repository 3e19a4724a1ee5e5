// Letterboxing and decoding the CenterNet's maps into boxes. Plain C++.
#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

#include "seal/perception/detector.hpp"

namespace seal::perception {

Letterbox letterbox_for(int frame_width, int frame_height) {
  if (frame_width <= 0 || frame_height <= 0) {
    throw std::invalid_argument("frame " + std::to_string(frame_width) + "x" +
                                std::to_string(frame_height) + ": sides must be positive");
  }
  Letterbox box;
  box.frame_width = frame_width;
  box.frame_height = frame_height;
  box.input_width = (frame_width + 31) / 32 * 32;
  box.input_height = (frame_height + 31) / 32 * 32;
  box.pad_left = (box.input_width - frame_width) / 2;
  box.pad_top = (box.input_height - frame_height) / 2;
  return box;
}

std::vector<std::uint8_t> letterbox_image(std::span<const std::uint8_t> rgb, const Letterbox& box) {
  const auto row = static_cast<std::size_t>(box.frame_width) * 3;
  if (rgb.size() != row * static_cast<std::size_t>(box.frame_height)) {
    throw std::invalid_argument("frame " + std::to_string(box.frame_width) + "x" +
                                std::to_string(box.frame_height) + "x3: got " +
                                std::to_string(rgb.size()) + " bytes");
  }
  const auto input_row = static_cast<std::size_t>(box.input_width) * 3;
  std::vector<std::uint8_t> input(input_row * static_cast<std::size_t>(box.input_height), 0);
  for (int y = 0; y < box.frame_height; ++y) {
    std::memcpy(input.data() + (static_cast<std::size_t>(y + box.pad_top)) * input_row +
                    static_cast<std::size_t>(box.pad_left) * 3,
                rgb.data() + static_cast<std::size_t>(y) * row, row);
  }
  return input;
}

namespace {

// True when heatmap value `v` at (y, x) of plane `p` is the maximum of its in-bounds 3x3
// neighbourhood (the graph's 3x3 SAME max-pool followed by equality).
bool is_peak(const float* p, int h, int w, int y, int x, float v) {
  for (int dy = -1; dy <= 1; ++dy) {
    const int yy = y + dy;
    if (yy < 0 || yy >= h) continue;
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = x + dx;
      if (xx >= 0 && xx < w && p[yy * w + xx] > v) return false;
    }
  }
  return true;
}

}  // namespace

std::vector<Detection> decode(const DetectorMaps& maps, const Letterbox& box,
                              const DecodeOptions& options) {
  const int h = maps.height;
  const int w = maps.width;
  const auto plane = static_cast<std::size_t>(h) * static_cast<std::size_t>(w);
  if (maps.heatmap.size() != plane * DetectorMaps::kClasses || maps.wh.size() != plane * 4) {
    throw std::invalid_argument("detector maps: sizes do not match " + std::to_string(w) + "x" +
                                std::to_string(h));
  }
  struct Peak {
    float score;
    int cls, y, x;
  };
  std::vector<Peak> peaks;
  for (int c = 0; c < DetectorMaps::kClasses; ++c) {
    const float* p = maps.heatmap.data() + static_cast<std::size_t>(c) * plane;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float v = p[y * w + x];
        if (v >= options.score_threshold && is_peak(p, h, w, y, x, v))
          peaks.push_back({v, c, y, x});
      }
    }
  }
  const auto keep =
      std::min<std::size_t>(peaks.size(), static_cast<std::size_t>(std::max(options.top_k, 0)));
  std::partial_sort(peaks.begin(), peaks.begin() + static_cast<std::ptrdiff_t>(keep), peaks.end(),
                    [](const Peak& a, const Peak& b) { return a.score > b.score; });
  std::vector<Detection> out;
  for (std::size_t i = 0; i < keep; ++i) {
    const Peak& k = peaks[i];
    const std::size_t cell =
        static_cast<std::size_t>(k.y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(k.x);
    const auto d = [&](int side) { return maps.wh[static_cast<std::size_t>(side) * plane + cell]; };
    const float cx = static_cast<float>(DetectorMaps::kStride * k.x - box.pad_left);
    const float cy = static_cast<float>(DetectorMaps::kStride * k.y - box.pad_top);
    const auto fw = static_cast<float>(box.frame_width);
    const auto fh = static_cast<float>(box.frame_height);
    out.push_back({k.cls, coco_name(k.cls), k.score, std::clamp(cx - d(0), 0.0f, fw),
                   std::clamp(cy - d(1), 0.0f, fh), std::clamp(cx + d(2), 0.0f, fw),
                   std::clamp(cy + d(3), 0.0f, fh)});
  }
  return out;
}

std::string_view coco_name(int class_id) {
  static constexpr std::array<std::string_view, DetectorMaps::kClasses> kNames = {
      "person",        "bicycle",      "car",
      "motorcycle",    "airplane",     "bus",
      "train",         "truck",        "boat",
      "traffic light", "fire hydrant", "stop sign",
      "parking meter", "bench",        "bird",
      "cat",           "dog",          "horse",
      "sheep",         "cow",          "elephant",
      "bear",          "zebra",        "giraffe",
      "backpack",      "umbrella",     "handbag",
      "tie",           "suitcase",     "frisbee",
      "skis",          "snowboard",    "sports ball",
      "kite",          "baseball bat", "baseball glove",
      "skateboard",    "surfboard",    "tennis racket",
      "bottle",        "wine glass",   "cup",
      "fork",          "knife",        "spoon",
      "bowl",          "banana",       "apple",
      "sandwich",      "orange",       "broccoli",
      "carrot",        "hot dog",      "pizza",
      "donut",         "cake",         "chair",
      "couch",         "potted plant", "bed",
      "dining table",  "toilet",       "tv",
      "laptop",        "mouse",        "remote",
      "keyboard",      "cell phone",   "microwave",
      "oven",          "toaster",      "sink",
      "refrigerator",  "book",         "clock",
      "vase",          "scissors",     "teddy bear",
      "hair drier",    "toothbrush"};
  if (class_id < 0 || class_id >= DetectorMaps::kClasses) {
    throw std::out_of_range("COCO class " + std::to_string(class_id) + " (0..79)");
  }
  return kNames[static_cast<std::size_t>(class_id)];
}

}  // namespace seal::perception
