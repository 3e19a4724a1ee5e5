// Weather presets: YAML files naming a weather kind and every FogParams / SnowParams field.
//
//   name: fog-dense            # optional, defaults to the file stem
//   weather: fog               # fog | snow
//   params:                    # EVERY field of the kind's parameter struct, no others
//     visibility_m: [30, 50]   # a number, or [lo, hi]: drawn uniformly once per frame
//     airlight_rgb: [0.80, 0.82, 0.85]   # colour fields: exactly 3 numbers, never ranged
//     ...
//
// The format is declared in schemas/weather-preset.schema.json. Errors: WeatherConfigError at
// the offending node (missing / unknown field, wrong type, out of the field's range, lo > hi, a
// cross-field rule of validate()). Presets shipped with the project live in
// scenarios/presets/weather/<name>.yaml; find_weather_preset() resolves a bare name there.
// Thread-safe (no shared state).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "seal/common/config.hpp"
#include "seal/scenarios/fog.hpp"
#include "seal/scenarios/snow.hpp"
#include "seal/scenarios/weather_view.hpp"

namespace seal::scenarios {

// Bad preset file: "file:line:col: field: message" (seal::common::LocatedError).
using WeatherConfigError = seal::common::LocatedError;

// A field drawn per frame: params.<field> = lo + u * (hi - lo), u ~ U[0, 1).
struct RangedField {
  std::string field;
  double lo = 0.0;
  double hi = 0.0;
};

struct WeatherPreset {
  std::string name;
  WeatherKind kind = WeatherKind::kFog;
  FogParams fog;                    // kind == kFog: fixed values (ranged fields hold lo)
  SnowParams snow;                  // kind == kSnow
  std::vector<RangedField> ranged;  // in file order
  std::filesystem::path source;     // file it was read from (empty when built in code)
};

// The preset schema (schemas/weather-preset.schema.json) and the schema of one kind's params.
[[nodiscard]] const seal::common::Schema& weather_preset_schema();
[[nodiscard]] const seal::common::Schema& weather_params_schema(WeatherKind kind);

// Parses a preset file (see file comment); throws WeatherConfigError.
[[nodiscard]] WeatherPreset load_weather_preset(const std::filesystem::path& file);
// Same, from YAML text; `file` names it in errors and its stem is the default name.
[[nodiscard]] WeatherPreset parse_weather_preset(const std::string& yaml_text,
                                                 const std::filesystem::path& file);

// Directory of the project's presets: $SEAL_WEATHER_PRESETS when set, else the source tree's
// scenarios/presets/weather (compiled in).
[[nodiscard]] std::filesystem::path weather_preset_dir();

// `name_or_path` is a file path when it contains '/' or ends in .yaml, else a preset name in
// weather_preset_dir(). Throws WeatherConfigError (line 0) when the file does not exist.
[[nodiscard]] WeatherPreset find_weather_preset(const std::string& name_or_path);

// Names of the numeric / colour fields of a kind, in the documented order.
[[nodiscard]] std::vector<std::string> weather_param_names(WeatherKind kind);

// Sets a numeric field by name (for ranged draws and tests); throws std::invalid_argument for an
// unknown name or a value out of the field's range.
void set_param(FogParams& params, const std::string& field, double value);
void set_param(SnowParams& params, const std::string& field, double value);

}  // namespace seal::scenarios
