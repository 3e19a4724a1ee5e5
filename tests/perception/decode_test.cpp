// Plain-C++ parts of the detector: float16 and base64 decoding, letterboxing and turning
// heatmap peaks into boxes in frame pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "seal/perception/detector.hpp"
#include "tfjs_model.hpp"

namespace sp = seal::perception;

namespace {

TEST(HalfToFloat, NormalSubnormalAndSpecialValues) {
  EXPECT_EQ(sp::tfjs::half_to_float(0x3c00), 1.0f);
  EXPECT_EQ(sp::tfjs::half_to_float(0xc000), -2.0f);
  EXPECT_EQ(sp::tfjs::half_to_float(0x3555), 0.333251953125f);
  EXPECT_EQ(sp::tfjs::half_to_float(0x7bff), 65504.0f);               // largest normal
  EXPECT_EQ(sp::tfjs::half_to_float(0x0001), std::ldexp(1.0f, -24));  // smallest subnormal
  EXPECT_EQ(sp::tfjs::half_to_float(0x03ff), 1023.0f * std::ldexp(1.0f, -24));
  EXPECT_EQ(sp::tfjs::half_to_float(0x0400), std::ldexp(1.0f, -14));  // smallest normal
  EXPECT_TRUE(std::signbit(sp::tfjs::half_to_float(0x8000)));
  EXPECT_EQ(sp::tfjs::half_to_float(0x7c00), std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(sp::tfjs::half_to_float(0x7e00)));
}

TEST(Base64, DecodesAttributeStrings) {
  EXPECT_EQ(sp::tfjs::base64_decode("U0FNRQ=="), "SAME");
  EXPECT_EQ(sp::tfjs::base64_decode("Qmlhc0FkZA=="), "BiasAdd");
  EXPECT_EQ(sp::tfjs::base64_decode("TkhXQw=="), "NHWC");
  EXPECT_THROW((void)sp::tfjs::base64_decode("U0F*"), std::invalid_argument);
}

TEST(Letterbox, PadsToMultiplesOf32Evenly) {
  const auto box = sp::letterbox_for(640, 360);
  EXPECT_EQ(box.input_width, 640);
  EXPECT_EQ(box.input_height, 384);
  EXPECT_EQ(box.pad_left, 0);
  EXPECT_EQ(box.pad_top, 12);
  const auto odd = sp::letterbox_for(33, 64);
  EXPECT_EQ(odd.input_width, 64);
  EXPECT_EQ(odd.pad_left, 15);  // 31 columns: 15 left, 16 right
  EXPECT_THROW((void)sp::letterbox_for(0, 10), std::invalid_argument);
}

TEST(Letterbox, PastesTheFrameAtItsOffset) {
  const auto box = sp::letterbox_for(2, 1);  // into 32x32 at (15, 15)
  const std::vector<std::uint8_t> frame = {1, 2, 3, 4, 5, 6};
  const auto input = sp::letterbox_image(frame, box);
  ASSERT_EQ(input.size(), 32u * 32u * 3u);
  const std::size_t at = (15u * 32u + 15u) * 3u;
  EXPECT_EQ(input[at], 1);
  EXPECT_EQ(input[at + 5], 6);
  EXPECT_EQ(input[at - 1], 0);
  EXPECT_EQ(input[at + 6], 0);
  EXPECT_THROW((void)sp::letterbox_image(std::vector<std::uint8_t>(5), box), std::invalid_argument);
}

// Empty maps for an input of 4h x 4w.
sp::DetectorMaps maps(int h, int w) {
  sp::DetectorMaps m;
  m.height = h;
  m.width = w;
  m.heatmap.assign(static_cast<std::size_t>(80 * h * w), 0.0f);
  m.wh.assign(static_cast<std::size_t>(4 * h * w), 0.0f);
  return m;
}

void set(sp::DetectorMaps& m, int c, int y, int x, float v) {
  m.heatmap[static_cast<std::size_t>((c * m.height + y) * m.width + x)] = v;
}

void set_wh(sp::DetectorMaps& m, int y, int x, float l, float t, float r, float b) {
  const float d[4] = {l, t, r, b};
  for (int s = 0; s < 4; ++s)
    m.wh[static_cast<std::size_t>((s * m.height + y) * m.width + x)] = d[s];
}

TEST(Decode, PeaksBecomeBoxesInFramePixels) {
  auto m = maps(96, 160);    // a 640x384 input
  set(m, 2, 50, 100, 0.9f);  // a car centred at input (400, 200)
  set_wh(m, 50, 100, 10, 20, 30, 40);
  const auto box = sp::letterbox_for(640, 360);
  const auto d = sp::decode(m, box, {0.3f, 100});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].class_id, 2);
  EXPECT_EQ(d[0].name, "car");
  EXPECT_FLOAT_EQ(d[0].score, 0.9f);
  EXPECT_FLOAT_EQ(d[0].x0, 390.0f);
  EXPECT_FLOAT_EQ(d[0].y0, 200.0f - 20.0f - 12.0f);  // the 12 rows of padding come off
  EXPECT_FLOAT_EQ(d[0].x1, 430.0f);
  EXPECT_FLOAT_EQ(d[0].y1, 200.0f + 40.0f - 12.0f);
}

TEST(Decode, SuppressesNonPeaksAndLowScores) {
  auto m = maps(8, 8);
  set(m, 0, 3, 3, 0.8f);
  set(m, 0, 3, 4, 0.7f);  // next to a higher one: not a peak
  set(m, 0, 6, 6, 0.2f);  // below the threshold
  set(m, 1, 3, 4, 0.5f);  // another class is its own plane
  const auto d = sp::decode(m, sp::letterbox_for(32, 32), {0.3f, 100});
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].class_id, 0);
  EXPECT_EQ(d[1].class_id, 1);
  EXPECT_EQ(sp::decode(m, sp::letterbox_for(32, 32), {0.1f, 100}).size(), 3u);
}

TEST(Decode, KeepsTheBestTopKAndClipsToTheFrame) {
  auto m = maps(8, 8);
  set(m, 5, 0, 0, 0.4f);
  set(m, 7, 4, 4, 0.6f);
  set(m, 3, 7, 7, 0.5f);
  set_wh(m, 0, 0, 50, 50, 8, 8);
  const auto all = sp::decode(m, sp::letterbox_for(32, 32), {0.3f, 100});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[2].name, "bus");
  EXPECT_FLOAT_EQ(all[2].x0, 0.0f);  // 0 - 50 clipped
  EXPECT_FLOAT_EQ(all[2].y1, 8.0f);
  const auto two = sp::decode(m, sp::letterbox_for(32, 32), {0.3f, 2});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].name, "truck");
  EXPECT_EQ(two[1].class_id, 3);
}

TEST(Decode, RejectsMapsOfTheWrongSize) {
  auto m = maps(8, 8);
  m.wh.pop_back();
  EXPECT_THROW((void)sp::decode(m, sp::letterbox_for(32, 32)), std::invalid_argument);
}

TEST(CocoNames, ModelClassOrder) {
  EXPECT_EQ(sp::coco_name(0), "person");
  EXPECT_EQ(sp::coco_name(1), "bicycle");
  EXPECT_EQ(sp::coco_name(3), "motorcycle");
  EXPECT_EQ(sp::coco_name(79), "toothbrush");
  EXPECT_THROW((void)sp::coco_name(80), std::out_of_range);
}

}  // namespace
