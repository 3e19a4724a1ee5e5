// Semantic pre-training targets from seal/semantic maps (tools/model/spd_dataset.hpp): the
// class -> group table, cell fractions on a hand-built map, uneven cell boundaries, bad maps,
// and the targets load_spd attaches to real seal-gen frames.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "seal/scenarios/spd.hpp"
#include "spd_dataset.hpp"

namespace seal::model::tools {
namespace {

namespace fs = std::filesystem;

float at(const std::vector<float>& t, int cell, int group) {
  return t[static_cast<std::size_t>(cell * kSemanticGroups + group)];
}

TEST(SemanticTargets, ClassGroups) {
  EXPECT_EQ(semantic_group(0), 0);    // sky
  EXPECT_EQ(semantic_group(1), 1);    // road
  EXPECT_EQ(semantic_group(2), 2);    // lane marking
  EXPECT_EQ(semantic_group(4), 3);    // kerb with sidewalk
  EXPECT_EQ(semantic_group(8), 4);    // vegetation with buildings
  EXPECT_EQ(semantic_group(7), 5);    // traffic light with poles
  EXPECT_EQ(semantic_group(13), 6);   // van with cars
  EXPECT_EQ(semantic_group(12), 7);   // bus with trucks
  EXPECT_EQ(semantic_group(15), 8);   // pedestrian with cyclists
  EXPECT_EQ(semantic_group(9), -1);   // unused id
  EXPECT_EQ(semantic_group(255), -1); // unknown
}

TEST(SemanticTargets, CellFractionsSaturateAtTwoPercent) {
  // 200 x 100 map, grid 1 x 2: two 100 x 100 cells (10000 px) of road. Left: 100 pedestrian
  // pixels (1 % -> 0.5); right: 50 car pixels (0.5 % -> 0.25) and 300 unknown (ignored).
  const int w = 200, h = 100;
  std::vector<std::uint8_t> ids(static_cast<std::size_t>(w * h), 1);
  for (int i = 0; i < 100; ++i) ids[static_cast<std::size_t>((i / 10) * w + i % 10)] = 15;
  for (int i = 0; i < 50; ++i) ids[static_cast<std::size_t>(50 * w + 150 + i)] = 10;
  for (int i = 0; i < 300; ++i) ids[static_cast<std::size_t>(90 * w + 100 + i % 100 + (i / 100) * w)] = 255;
  const auto t = semantic_token_targets(ids, w, h, {1, 2});
  ASSERT_EQ(t.size(), static_cast<std::size_t>(2 * kSemanticGroups));
  EXPECT_FLOAT_EQ(at(t, 0, 1), 1.0f);   // 99 % road
  EXPECT_FLOAT_EQ(at(t, 0, 8), 0.5f);
  EXPECT_FLOAT_EQ(at(t, 0, 6), 0.0f);
  EXPECT_FLOAT_EQ(at(t, 1, 6), 0.25f);
  EXPECT_FLOAT_EQ(at(t, 1, 8), 0.0f);
  EXPECT_FLOAT_EQ(at(t, 1, 0), 0.0f);
}

TEST(SemanticTargets, UnevenCellsAndBadMaps) {
  // Width 7 into 2 columns: cells are x in [0,3) and [3,7). One sky pixel at x = 3 belongs to
  // the right cell (1 of 4 px = 25 % -> 1), none to the left one.
  std::vector<std::uint8_t> ids(7, 1);
  ids[3] = 0;
  const auto t = semantic_token_targets(ids, 7, 1, {1, 2});
  EXPECT_FLOAT_EQ(at(t, 0, 0), 0.0f);
  EXPECT_FLOAT_EQ(at(t, 1, 0), 1.0f);
  EXPECT_THROW((void)semantic_token_targets(ids, 7, 1, {2, 2}), std::invalid_argument);  // too few rows
  EXPECT_THROW((void)semantic_token_targets(ids, 6, 1, {1, 2}), std::invalid_argument);  // size mismatch
  EXPECT_THROW((void)semantic_token_targets(ids, 7, 1, {0, 0}), std::invalid_argument);
}

TEST(SemanticTargets, TokenGridOfThePresets) {
  const auto g = token_grid(preset("base"));
  EXPECT_EQ(g.rows, 4);
  EXPECT_EQ(g.cols, 7);
  const auto t = token_grid(preset("tiny"));
  EXPECT_EQ(t.rows * t.cols, preset("tiny").tokens_per_view());
}

TEST(SemanticTargets, LoadSpdAttachesTargetsOfBothViews) {
  const char* bin = std::getenv("SEAL_BIN_DIR");
  ASSERT_NE(bin, nullptr);
  const auto dir = fs::temp_directory_path() / ("seal_dataset_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string cmd = std::string(bin) + "/seal-gen --out " + dir.string() +
                          " --sequences 1 --frames-per-sequence 3 --seed 5 --resolution 320x180 --threads 1 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto cfg = preset("base");
  const auto set = load_spd({dir.string()}, cfg.view_height, cfg.view_width, 1, 0, false, token_grid(cfg));
  ASSERT_EQ(set.samples.size(), 3u);
  const auto per_view = static_cast<std::size_t>(cfg.tokens_per_view() * kSemanticGroups);
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    const auto& s = set.samples[i];
    ASSERT_EQ(s.vehicle_semantic.size(), per_view);
    ASSERT_EQ(s.infra_semantic.size(), per_view);
    // Recompute from the stored map: the loader attaches exactly these values.
    const auto m = seal::scenarios::read_semantic(dir, seal::scenarios::Side::kVehicle, set.meta[i].vehicle_frame_id);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(s.vehicle_semantic, semantic_token_targets(m->ids, m->width, m->height, token_grid(cfg)));
    // Every street scene has road in the bottom row of the vehicle view.
    double road = 0;
    for (int c = 0; c < 7; ++c) road += at(s.vehicle_semantic, 3 * 7 + c, 1);
    EXPECT_GT(road, 3.0);
    // The hazard-head target comes from the sidecar's future_yield_hidden (2 -> 1, else 0).
    const auto side = seal::scenarios::SpdReader(dir).read_sidecar_frame(set.meta[i].vehicle_frame_id);
    ASSERT_TRUE(side.has_value());
    ASSERT_GE(side->future_yield_hidden, 0);
    EXPECT_EQ(set.meta[i].future_yield_hidden, side->future_yield_hidden);
    EXPECT_EQ(s.rsu_hazard, side->future_yield_hidden == 2 ? 1 : 0);
  }
  const auto plain = load_spd({dir.string()}, cfg.view_height, cfg.view_width, 1, 0, false);
  EXPECT_TRUE(plain.samples[0].vehicle_semantic.empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace seal::model::tools
