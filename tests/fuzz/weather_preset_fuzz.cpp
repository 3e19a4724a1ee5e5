// Weather-preset YAML (scenarios/presets/weather/*.yaml, seal-weather --preset FILE).
#include "fuzz_util.hpp"
#include "seal/scenarios/weather_preset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  seal::fuzz::expect_only<seal::scenarios::WeatherConfigError>([&] {
    (void)seal::scenarios::parse_weather_preset(seal::fuzz::text_of(data, size), "fuzz.yaml");
  });
  return 0;
}
