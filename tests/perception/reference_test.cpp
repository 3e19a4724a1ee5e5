// The LibTorch CenterNet against TensorFlow.js itself (tests/perception/tfjs/reference.js, pure
// JS CPU backend) on the same input: a rendered RSU frame (tests/perception/data/rsu-frame.jpg,
// 640x360), letterboxed to 640x384 as the detector runs it, and a 512x512 crop at the size the
// graph's stored resize sizes were folded for. Both installed by `make deps`; no network here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "seal/common/files.hpp"
#include "seal/common/process.hpp"
#include "seal/perception/detector.hpp"

namespace fs = std::filesystem;
using seal::perception::Detector;
using seal::perception::DetectorMaps;

namespace {

fs::path source_dir() {
  const char* dir = std::getenv("SEAL_SOURCE_DIR");
  return dir != nullptr ? fs::path(dir) : fs::path(".");
}

// The test frame as RGB bytes.
std::vector<std::uint8_t> read_frame(int& height, int& width) {
  const fs::path file = source_dir() / "tests/perception/data/rsu-frame.jpg";
  cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw std::runtime_error("cannot read " + file.string());
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  height = rgb.rows;
  width = rgb.cols;
  return {rgb.data, rgb.data + rgb.total() * 3};
}

std::vector<float> read_floats(const fs::path& path) {
  const std::string bytes = seal::common::read_file(path);
  std::vector<float> out(bytes.size() / sizeof(float));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
  return out;
}

struct Reference {
  std::vector<float> heatmap;  // [h][w][80] (NHWC)
  std::vector<float> wh;       // [h][w][4]
};

// Runs reference.js on `input` (float RGB, height x width x 3) in a scratch folder.
Reference run_tfjs(const std::vector<float>& input, int height, int width) {
  const fs::path dir =
      fs::temp_directory_path() / ("seal-perception-ref-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::string bytes(input.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), input.data(), bytes.size());
  seal::common::write_file_atomic(dir / "input.f32", bytes);
  std::string log;
  const int rc = seal::common::run_capture(
      {"node", (source_dir() / "tests/perception/tfjs/reference.js").string(),
       (source_dir() / "models/detector").string(), (dir / "input.f32").string(),
       std::to_string(height), std::to_string(width), (dir / "out").string()},
      &log);
  if (rc != 0) throw std::runtime_error("reference.js failed (" + std::to_string(rc) + "): " + log);
  Reference ref{read_floats(dir / "out.keypoints.f32"), read_floats(dir / "out.wh.f32")};
  fs::remove_all(dir);
  return ref;
}

struct Difference {
  double max_abs = 0.0;
  double max_value = 0.0;  // largest |reference| value, to show the maps are not empty
};

// Max |ours - reference| over a channel-major map and its NHWC reference.
Difference compare(const std::vector<float>& ours, const std::vector<float>& nhwc, int channels,
                   int h, int w) {
  Difference d;
  EXPECT_EQ(ours.size(), nhwc.size());
  if (ours.size() != nhwc.size()) return d;
  for (int c = 0; c < channels; ++c) {
    for (int i = 0; i < h * w; ++i) {
      const float r = nhwc[static_cast<std::size_t>(i) * channels + c];
      const float o = ours[static_cast<std::size_t>(c) * h * w + i];
      d.max_abs = std::max(d.max_abs, static_cast<double>(std::fabs(o - r)));
      d.max_value = std::max(d.max_value, static_cast<double>(std::fabs(r)));
    }
  }
  return d;
}

class ReferenceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = source_dir() / "models/detector";
    if (!fs::exists(dir / "centernet.bin") ||
        !fs::exists(source_dir() / "tests/perception/tfjs/node_modules/@tensorflow/tfjs")) {
      FAIL() << "detector or TensorFlow.js not installed: run make deps";
    }
    detector_ = new Detector(seal::perception::ModelFiles::installed(dir));
  }
  static void TearDownTestSuite() {
    delete detector_;
    detector_ = nullptr;
  }

  // Ours and TFJS on the same float input; heatmap within 1e-3, wh reported.
  static void check(const std::vector<float>& input, int height, int width) {
    ASSERT_NE(detector_, nullptr);
    const DetectorMaps ours = detector_->forward(input, height, width);
    const Reference ref = run_tfjs(input, height, width);
    ASSERT_EQ(ours.height, height / 4);
    ASSERT_EQ(ours.width, width / 4);
    const Difference heat = compare(ours.heatmap, ref.heatmap, 80, ours.height, ours.width);
    const Difference wh = compare(ours.wh, ref.wh, 4, ours.height, ours.width);
    std::printf(
        "%dx%d: heatmap max abs diff %.3g (max value %.3f), wh max abs diff %.3g px "
        "(max value %.1f px)\n",
        width, height, heat.max_abs, heat.max_value, wh.max_abs, wh.max_value);
    EXPECT_GT(heat.max_value, 0.3) << "the frame should hold confident detections";
    EXPECT_LE(heat.max_abs, 1e-3);
    EXPECT_LE(wh.max_abs, 0.05);  // pixels; wh is 16x a conv output
  }

  static Detector* detector_;
};

Detector* ReferenceTest::detector_ = nullptr;

std::vector<float> to_floats(const std::vector<std::uint8_t>& rgb) {
  return {rgb.begin(), rgb.end()};
}

TEST_F(ReferenceTest, LetterboxedFrameMatchesTfjs) {
  int h = 0, w = 0;
  const auto frame = read_frame(h, w);
  ASSERT_EQ(w, 640);
  ASSERT_EQ(h, 360);
  const auto box = seal::perception::letterbox_for(w, h);
  EXPECT_EQ(box.pad_top, 12);
  check(to_floats(seal::perception::letterbox_image(frame, box)), box.input_height,
        box.input_width);
}

// The size the converter folded the resize sizes for: TFJS runs the graph unmodified.
TEST_F(ReferenceTest, NativeSizeMatchesTfjs) {
  int h = 0, w = 0;
  const auto frame = read_frame(h, w);
  std::vector<float> input(512 * 512 * 3, 0.0f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < 512; ++x) {
      for (int c = 0; c < 3; ++c) {
        input[(static_cast<std::size_t>(y + 76) * 512 + x) * 3 + c] =
            frame[(static_cast<std::size_t>(y) * w + x + 64) * 3 + c];
      }
    }
  }
  check(input, 512, 512);
}

}  // namespace
