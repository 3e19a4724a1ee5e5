// Weather presets: field tables (names, valid ranges) of FogParams / SnowParams for validate()
// and set_param(), and the YAML loader: schemas/weather-preset.schema.json checks types, ranges
// and field names; this file checks what the schema cannot say (lo <= hi, the cross-field
// rules of validate()); common::load_yaml_file refuses a key given twice.
#include "seal/scenarios/weather_preset.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "seal_embedded/weather_preset_schema.hpp"

#ifndef SEAL_WEATHER_PRESET_DIR
#error "SEAL_WEATHER_PRESET_DIR must be defined by the build (scenarios/CMakeLists.txt)"
#endif

namespace seal::scenarios {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Valid interval of a numeric field; open ends exclude the bound.
struct Bounds {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;
  [[nodiscard]] bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? v <= lo : v < lo) return false;
    if (hi_open ? v >= hi : v > hi) return false;
    return true;
  }
  [[nodiscard]] std::string text() const {
    std::ostringstream s;
    s << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    return s.str();
  }
};
constexpr Bounds kPositive{0.0, kInf, true, true};
constexpr Bounds kNonNegative{0.0, kInf, false, true};
constexpr Bounds kUnit{0.0, 1.0, false, false};
constexpr Bounds kUnitOpenHi{0.0, 1.0, false, true};
constexpr Bounds kUnitOpen{0.0, 1.0, true, true};
constexpr Bounds kUnitOpenLo{0.0, 1.0, true, false};
constexpr Bounds kAtLeastOne{1.0, kInf, false, true};
constexpr Bounds kColour{0.0, 4.0, false, false};

template <class P>
struct ScalarField {
  const char* name;
  double P::*member;
  Bounds bounds;
};
template <class P>
struct ColourField {
  const char* name;
  std::array<double, 3> P::*member;
};
template <class P>
struct FieldTable {
  std::vector<ScalarField<P>> scalars;
  std::vector<ColourField<P>> colours;
};

const FieldTable<FogParams>& fog_table() {
  static const FieldTable<FogParams> t{
      {{"visibility_m", &FogParams::visibility_m, kPositive},
       {"density_noise", &FogParams::density_noise, kUnitOpenHi},
       {"density_noise_cells", &FogParams::density_noise_cells, kAtLeastOne},
       {"brightening", &FogParams::brightening, kUnit},
       {"saturation_scale", &FogParams::saturation_scale, kUnit},
       {"contrast_scale", &FogParams::contrast_scale, kUnitOpenLo},
       {"halo_threshold", &FogParams::halo_threshold, kUnitOpen},
       {"halo_strength", &FogParams::halo_strength, kNonNegative},
       {"halo_radius_frac", &FogParams::halo_radius_frac, kPositive},
       {"volumetric_strength", &FogParams::volumetric_strength, kNonNegative},
       {"volumetric_radius_frac", &FogParams::volumetric_radius_frac, kPositive},
       {"structure_min_transmission", &FogParams::structure_min_transmission, kUnitOpenHi}},
      {{"airlight_rgb", &FogParams::airlight_rgb}, {"tint_rgb", &FogParams::tint_rgb}}};
  return t;
}

const FieldTable<SnowParams>& snow_table() {
  using S = SnowParams;
  static const FieldTable<SnowParams> t{
      {{"flake_count_per_mpx", &S::flake_count_per_mpx, kNonNegative},
       {"flake_diameter_min_m", &S::flake_diameter_min_m, kPositive},
       {"flake_diameter_max_m", &S::flake_diameter_max_m, kPositive},
       {"flake_near_m", &S::flake_near_m, kPositive},
       {"flake_far_m", &S::flake_far_m, kPositive},
       {"fall_speed_mps", &S::fall_speed_mps, kNonNegative},
       {"exposure_s", &S::exposure_s, kNonNegative},
       {"wind_angle_deg", &S::wind_angle_deg, Bounds{-80.0, 80.0, true, true}},
       {"flake_opacity", &S::flake_opacity, kUnit},
       {"defocus_px_at_1m", &S::defocus_px_at_1m, kNonNegative},
       {"accumulation", &S::accumulation, kUnit},
       {"horizontal_cos", &S::horizontal_cos, kUnitOpen},
       {"vertical_coverage", &S::vertical_coverage, kUnit},
       {"road_coverage", &S::road_coverage, kUnit},
       {"marking_coverage", &S::marking_coverage, kUnit},
       {"coverage_patchiness", &S::coverage_patchiness, kUnit},
       {"coverage_patch_m", &S::coverage_patch_m, kPositive},
       {"coverage_noise_cells", &S::coverage_noise_cells, kAtLeastOne},
       {"cap_thickness_m", &S::cap_thickness_m, kNonNegative},
       {"tyre_track_lanes", &S::tyre_track_lanes, Bounds{0.0, 16.0, false, false}},
       {"tyre_track_lane_width_m", &S::tyre_track_lane_width_m, kPositive},
       {"tyre_track_gauge_m", &S::tyre_track_gauge_m, kPositive},
       {"tyre_track_width_m", &S::tyre_track_width_m, kPositive},
       {"tyre_track_offset_m", &S::tyre_track_offset_m, Bounds{-kInf, kInf, true, true}},
       {"tyre_track_clearing", &S::tyre_track_clearing, kUnit},
       {"albedo", &S::albedo, kUnitOpenLo},
       {"shadow_threshold", &S::shadow_threshold, kUnitOpen},
       {"brightness_gain", &S::brightness_gain, kPositive},
       {"contrast_scale", &S::contrast_scale, Bounds{0.0, 2.0, true, false}},
       {"snowfall_visibility_m", &S::snowfall_visibility_m, kPositive},
       {"flurry_strength", &S::flurry_strength, kUnitOpenHi},
       {"flurry_cells", &S::flurry_cells, kAtLeastOne},
       {"lens_snow_width_frac", &S::lens_snow_width_frac, Bounds{0.0, 0.5, false, true}},
       {"lens_snow_opacity", &S::lens_snow_opacity, kUnit},
       {"lens_snow_cells", &S::lens_snow_cells, kAtLeastOne},
       {"glare_threshold", &S::glare_threshold, kUnitOpen},
       {"glare_strength", &S::glare_strength, kNonNegative},
       {"glare_radius_frac", &S::glare_radius_frac, kPositive},
       {"glare_streak_frac", &S::glare_streak_frac, kNonNegative}},
      {{"flake_rgb", &S::flake_rgb},
       {"snow_rgb", &S::snow_rgb},
       {"shadow_tint_rgb", &S::shadow_tint_rgb},
       {"snowfall_airlight_rgb", &S::snowfall_airlight_rgb}}};
  return t;
}

template <class P>
void validate_fields(const P& params, const FieldTable<P>& table, const char* what) {
  for (const auto& f : table.scalars) {
    const double v = params.*(f.member);
    if (!f.bounds.contains(v)) {
      throw std::invalid_argument(std::string(what) + "." + f.name + " = " + std::to_string(v) +
                                  " is outside " + f.bounds.text());
    }
  }
  for (const auto& f : table.colours) {
    for (double v : params.*(f.member)) {
      if (!kColour.contains(v)) {
        throw std::invalid_argument(std::string(what) + "." + f.name + " component " +
                                    std::to_string(v) + " is outside " + kColour.text());
      }
    }
  }
}

template <class P>
void set_field(P& params, const FieldTable<P>& table, const std::string& field, double value) {
  for (const auto& f : table.scalars) {
    if (field == f.name) {
      if (!f.bounds.contains(value)) {
        throw std::invalid_argument(field + " = " + std::to_string(value) + " is outside " +
                                    f.bounds.text());
      }
      params.*(f.member) = value;
      return;
    }
  }
  throw std::invalid_argument("unknown numeric parameter '" + field + "'");
}

template <class P>
void read_params(const std::string& file, const YAML::Node& params, const FieldTable<P>& table,
                 P& out, std::vector<RangedField>& ranged) {
  std::map<std::string, const ScalarField<P>*> scalars;
  std::map<std::string, const ColourField<P>*> colours;
  for (const auto& f : table.scalars) scalars[f.name] = &f;
  for (const auto& f : table.colours) colours[f.name] = &f;
  for (const auto& kv : params) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& value = kv.second;
    const std::string field = "params." + key;
    if (auto it = scalars.find(key); it != scalars.end()) {
      if (value.IsSequence()) {
        const double lo = value[0].as<double>();
        const double hi = value[1].as<double>();
        if (lo > hi) common::fail_at(value, file, field, "lo > hi in the range [lo, hi]");
        out.*(it->second->member) = lo;
        ranged.push_back({key, lo, hi});
      } else {
        out.*(it->second->member) = value.as<double>();
      }
    } else if (auto ct = colours.find(key); ct != colours.end()) {
      std::array<double, 3> rgb{};
      for (std::size_t i = 0; i < 3; ++i) rgb[i] = value[i].as<double>();
      out.*(ct->second->member) = rgb;
    }
  }
}

// The schema of a kind's params: its definition, with the definitions it refers to.
common::Schema params_schema(const common::Schema& preset, const char* definition) {
  nlohmann::json sub = preset.json()["definitions"][definition];
  sub["definitions"] = preset.json()["definitions"];
  return common::Schema(sub.dump());
}

// Cross-field constraints, checked at both ends of every range (validate() of the kind).
template <class P>
void check_cross_field(const std::string& file, const YAML::Node& params, const P& lo,
                       const std::vector<RangedField>& ranged) {
  try {
    P hi = lo;
    for (const auto& r : ranged) set_param(hi, r.field, r.hi);
    validate(lo);
    validate(hi);
  } catch (const std::invalid_argument& e) {
    common::fail_at(params, file, "params", e.what());
  }
}

}  // namespace

void validate(const FogParams& params) { validate_fields(params, fog_table(), "fog"); }

void validate(const SnowParams& params) {
  validate_fields(params, snow_table(), "snow");
  if (params.flake_diameter_max_m < params.flake_diameter_min_m) {
    throw std::invalid_argument("snow.flake_diameter_max_m < snow.flake_diameter_min_m");
  }
  if (params.flake_far_m <= params.flake_near_m) {
    throw std::invalid_argument("snow.flake_far_m must exceed snow.flake_near_m");
  }
  if (params.tyre_track_lanes != std::round(params.tyre_track_lanes)) {
    throw std::invalid_argument("snow.tyre_track_lanes must be an integer");
  }
}

void set_param(FogParams& params, const std::string& field, double value) {
  set_field(params, fog_table(), field, value);
}
void set_param(SnowParams& params, const std::string& field, double value) {
  set_field(params, snow_table(), field, value);
}

std::vector<std::string> weather_param_names(WeatherKind kind) {
  std::vector<std::string> names;
  auto add = [&](const auto& table) {
    for (const auto& f : table.scalars) names.emplace_back(f.name);
    for (const auto& f : table.colours) names.emplace_back(f.name);
  };
  if (kind == WeatherKind::kFog) {
    add(fog_table());
  } else {
    add(snow_table());
  }
  return names;
}

const common::Schema& weather_preset_schema() {
  static const common::Schema schema(seal::embedded::weather_preset_schema);
  return schema;
}

const common::Schema& weather_params_schema(WeatherKind kind) {
  static const common::Schema fog = params_schema(weather_preset_schema(), "fog_params");
  static const common::Schema snow = params_schema(weather_preset_schema(), "snow_params");
  return kind == WeatherKind::kFog ? fog : snow;
}

namespace {

// A preset from its parsed tree; `path` names it in errors and gives the default name.
WeatherPreset read_weather_preset(const YAML::Node& root, const std::filesystem::path& path) {
  const std::string file = path.string();
  weather_preset_schema().validate(root, file);
  WeatherPreset preset;
  preset.source = path;
  preset.name = root["name"] ? root["name"].Scalar() : path.stem().string();
  preset.kind = root["weather"].Scalar() == "fog" ? WeatherKind::kFog : WeatherKind::kSnow;
  const YAML::Node params = root["params"];
  try {
    weather_params_schema(preset.kind).validate(params, file);
  } catch (const common::LocatedError& e) {
    throw common::LocatedError(e.file(), e.line(), e.column(),
                               common::join_field("params", e.field()), e.message());
  }
  if (preset.kind == WeatherKind::kFog) {
    read_params(file, params, fog_table(), preset.fog, preset.ranged);
    check_cross_field(file, params, preset.fog, preset.ranged);
  } else {
    read_params(file, params, snow_table(), preset.snow, preset.ranged);
    check_cross_field(file, params, preset.snow, preset.ranged);
  }
  return preset;
}

}  // namespace

WeatherPreset load_weather_preset(const std::filesystem::path& path) {
  return read_weather_preset(common::load_yaml_file(path), path);
}

WeatherPreset parse_weather_preset(const std::string& yaml_text,
                                   const std::filesystem::path& path) {
  return read_weather_preset(common::parse_yaml(yaml_text, path.string()), path);
}

std::filesystem::path weather_preset_dir() {
  if (const char* env = std::getenv("SEAL_WEATHER_PRESETS"); env != nullptr && *env != '\0') {
    return env;
  }
  return SEAL_WEATHER_PRESET_DIR;
}

WeatherPreset find_weather_preset(const std::string& name_or_path) {
  std::filesystem::path path(name_or_path);
  const bool is_path = name_or_path.find('/') != std::string::npos || path.extension() == ".yaml";
  if (!is_path) path = weather_preset_dir() / (name_or_path + ".yaml");
  if (!std::filesystem::exists(path)) {
    throw common::LocatedError(path.string(), 0, 0, "", "no such preset file");
  }
  return load_weather_preset(path);
}

}  // namespace seal::scenarios
