// What the two cameras see of the road users in closed loop: each agent's visibility in the
// vehicle camera (rendered from the ego, the ego itself not drawn) and in the RSU camera, by the
// rule seal-gen's camera labels use: an agent is visible to a camera when it lies within that
// side's label range (vehicle 100 m from the ego, RSU 120 m from the pole) and at least
// max(12, W * H / 10000) of its pixels show in the rendered image (AgentVisibility::visible),
// i.e. not hidden behind parked vehicles, buildings or other road users.
// Cameras::capture / see are const and thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "seal/scenarios/renderer.hpp"
#include "seal/scenarios/weather_preset.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::closedloop {

inline constexpr double kVehicleLabelRange = 100.0;  // [m] from the ego (seal-gen)
inline constexpr double kRsuLabelRange = 120.0;      // [m] from the RSU pole (seal-gen)

// Visibility of every agent of a world at one instant, indexed like World::agents() (entry 0,
// the ego, is false for the vehicle camera).
struct Sightings {
  std::vector<bool> vehicle;
  std::vector<bool> rsu;
};

// Both camera images of one instant and what they show.
struct Capture {
  seal::scenarios::RgbImage vehicle, rsu;
  Sightings seen;
};

class Cameras {
 public:
  // Both cameras render at width x height (the visibility threshold scales with the image);
  // seed: the renderer's texture and noise fields; weather: "clear" or a weather preset name
  // (find_weather_preset) applied to both images of every capture, frame_seed drawing its
  // parameters. Throws seal::scenarios::WeatherConfigError for an unknown preset.
  Cameras(int width, int height, std::uint64_t seed, const std::string& weather = "clear");
  // frame_seed: the per-frame noise offsets (Renderer::render).
  [[nodiscard]] Capture capture(const seal::scenarios::World& world,
                                std::uint64_t frame_seed) const;
  [[nodiscard]] Sightings see(const seal::scenarios::World& world) const {
    return capture(world, 0).seen;
  }
  [[nodiscard]] int width() const { return renderer_.width(); }
  [[nodiscard]] int height() const { return renderer_.height(); }

 private:
  seal::scenarios::Renderer renderer_;
  std::optional<seal::scenarios::WeatherPreset> weather_;
};

}  // namespace seal::closedloop
