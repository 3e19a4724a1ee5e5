// Weather presets: the shipped files validate and load, ranges are drawn per frame, errors name
// file / line / column / field.
#include "seal/scenarios/weather_preset.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <utility>

#include "seal/scenarios/weather.hpp"

namespace seal::scenarios {
namespace {

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

// A copy of a shipped preset with one line replaced (or removed when `with` is empty).
std::string edited(const std::string& preset, const std::string& field, const std::string& with) {
  std::ifstream in(weather_preset_dir() / (preset + ".yaml"));
  std::stringstream out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("  " + field + ":", 0) == 0) {
      if (!with.empty()) out << with << "\n";
    } else {
      out << line << "\n";
    }
  }
  return out.str();
}

TEST(WeatherPreset, ShippedPresetsLoad) {
  for (const char* name : {"fog-dense", "fog-moderate", "snow-heavy", "snow-light"}) {
    const WeatherPreset p = find_weather_preset(name);
    EXPECT_EQ(p.name, name);
    EXPECT_EQ(p.kind,
              std::string(name).rfind("fog", 0) == 0 ? WeatherKind::kFog : WeatherKind::kSnow);
  }
  const WeatherPreset dense = find_weather_preset("fog-dense");
  ASSERT_FALSE(dense.ranged.empty());
  EXPECT_EQ(dense.ranged[0].field, "visibility_m");
  EXPECT_DOUBLE_EQ(dense.ranged[0].lo, 30.0);
  EXPECT_DOUBLE_EQ(dense.ranged[0].hi, 50.0);
}

TEST(WeatherPreset, RangedFieldsAreDrawnPerFrameWithinTheirRange) {
  const WeatherPreset p = find_weather_preset("snow-heavy");
  double lo = 1e9;
  double hi = -1e9;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const FrameWeatherParams f = sample_frame_params(p, seed);
    ASSERT_EQ(f.kind, WeatherKind::kSnow);
    EXPECT_GE(f.snow.snowfall_visibility_m, 150.0);
    EXPECT_LT(f.snow.snowfall_visibility_m, 300.0);
    lo = std::min(lo, f.snow.snowfall_visibility_m);
    hi = std::max(hi, f.snow.snowfall_visibility_m);
    EXPECT_EQ(f.snow.albedo, 0.9);  // fixed field untouched
  }
  EXPECT_GT(hi - lo, 50.0);  // actually varies across frames
  const FrameWeatherParams a = sample_frame_params(p, 7);
  const FrameWeatherParams b = sample_frame_params(p, 7);
  EXPECT_EQ(a.snow.flake_count_per_mpx, b.snow.flake_count_per_mpx);
}

void expect_error(const std::string& text, int line, int column, const std::string& field,
                  const std::string& what) {
  const auto path = write_file("bad.yaml", text);
  try {
    (void)load_weather_preset(path);
    FAIL() << "expected WeatherConfigError for " << what;
  } catch (const WeatherConfigError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string() + ":" + std::to_string(line) + ":"),
              std::string::npos);
  }
}

TEST(WeatherPreset, ErrorsNameFileLineColumnAndField) {
  // fog-dense.yaml: "params:" is on line 8, "visibility_m" on line 9 (value at column 17).
  expect_error(edited("fog-dense", "visibility_m", "  visibility_m: -4"), 9, 17,
               "params.visibility_m", "value -4 out of range (0, inf)");
  expect_error(edited("fog-dense", "visibility_m", "  visibility_m: [50, 30]"), 9, 17,
               "params.visibility_m", "lo > hi");
  expect_error(edited("fog-dense", "visibility_m", "  visibility_m: fog"), 9, 17,
               "params.visibility_m", "expected one of: a number; [lo, hi]");
  expect_error(edited("fog-dense", "visibility_m", "  visibility_m: 40\n  visiblity: 3"), 10, 3,
               "params.visiblity", "unknown field (expected one of: airlight_rgb,");
  expect_error(edited("fog-dense", "visibility_m", "  visibility_m: 40\n  visibility_m: 41"), 10, 3,
               "params.visibility_m", "duplicate key (first given on line 9)");
  expect_error(edited("fog-dense", "airlight_rgb", "  airlight_rgb: [0.5, 0.5]"), 12, 17,
               "params.airlight_rgb", "expected at least 3 items, got 2");
  expect_error(edited("fog-dense", "airlight_rgb", "  airlight_rgb: [0.5, 0.5, 9]"), 12, 28,
               "params.airlight_rgb[2]", "value 9 out of range [0, 4]");
  expect_error(edited("fog-dense", "tint_rgb", ""), 9, 3, "params.tint_rgb",
               "missing required field");
  expect_error("weather: rain\nparams: {}\n", 1, 10, "weather",
               "unknown value 'rain' (expected one of: fog, snow)");
  expect_error("weather: fog\n", 1, 1, "params", "missing required field");
  // snow-heavy.yaml: "params:" on line 9, its first field on line 10.
  expect_error(edited("snow-heavy", "flake_far_m", "  flake_far_m: 0.1"), 10, 3, "params",
               "flake_far_m must exceed");
}

TEST(WeatherPreset, EveryShippedPresetValidatesAgainstTheSchema) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(weather_preset_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    const std::string file = entry.path().string();
    const YAML::Node doc = seal::common::load_yaml_file(entry.path());
    EXPECT_TRUE(weather_preset_schema().violations(doc, file).empty()) << file;
    const WeatherKind kind =
        doc["weather"].Scalar() == "fog" ? WeatherKind::kFog : WeatherKind::kSnow;
    for (const auto& v : weather_params_schema(kind).violations(doc["params"], file))
      ADD_FAILURE() << v.what();
    EXPECT_NO_THROW((void)load_weather_preset(entry.path())) << file;
  }
  EXPECT_GE(n, 4);
}

TEST(WeatherPreset, SchemaDeclaresEveryParameterOfEachKind) {
  const auto& defs = weather_preset_schema().json()["definitions"];
  for (const auto& [kind, def] :
       {std::pair{WeatherKind::kFog, "fog_params"}, std::pair{WeatherKind::kSnow, "snow_params"}}) {
    std::vector<std::string> declared;
    for (const auto& f : defs[def]["properties"].items()) declared.push_back(f.key());
    std::vector<std::string> names = weather_param_names(kind);
    std::sort(declared.begin(), declared.end());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(declared, names) << def;
    EXPECT_EQ(defs[def]["required"].size(), names.size()) << def;
  }
}

TEST(WeatherPreset, UnknownPresetNameIsAnError) {
  EXPECT_THROW((void)find_weather_preset("hail-storm"), WeatherConfigError);
}

TEST(WeatherPreset, ADeviceIsNoPresetFile) {
  try {
    (void)load_weather_preset("/dev/zero");  // read forever before the check
    FAIL();
  } catch (const WeatherConfigError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST(WeatherPreset, ParamNamesCoverEveryYamlField) {
  EXPECT_EQ(weather_param_names(WeatherKind::kFog).size(), 14u);
  EXPECT_EQ(weather_param_names(WeatherKind::kSnow).size(), 43u);
  FogParams f;
  EXPECT_THROW(set_param(f, "visibility_m", 0.0), std::invalid_argument);
  EXPECT_THROW(set_param(f, "no_such_field", 1.0), std::invalid_argument);
  set_param(f, "visibility_m", 33.0);
  EXPECT_EQ(f.visibility_m, 33.0);
}

TEST(WeatherPreset, TextParsesAsTheFileDoes) {
  const std::string text = edited("snow-light", "no-such-field", "");  // the file, unchanged
  const WeatherPreset p = parse_weather_preset(text, "/elsewhere/my-snow.yaml");
  const WeatherPreset f = find_weather_preset("snow-light");
  EXPECT_EQ(p.name, f.name);  // the file's own name: field wins over the stem
  EXPECT_EQ(p.kind, f.kind);
  EXPECT_EQ(p.ranged.size(), f.ranged.size());
  EXPECT_EQ(p.snow.flake_far_m, f.snow.flake_far_m);
  try {
    (void)parse_weather_preset("weather: fog\nparams: 3\n", "text.yaml");
    FAIL();
  } catch (const WeatherConfigError& e) {
    EXPECT_EQ(e.file(), "text.yaml");
  }
}

}  // namespace
}  // namespace seal::scenarios
