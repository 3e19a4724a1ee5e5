// Camera sightings in closed loop: both images come back at the requested size, the ego is not
// in its own view, the parked truck on the ego's kerb is in the vehicle camera's view, and in
// hidden-hazard worlds the RSU sees moving road users the vehicle camera does not.
#include "seal/closedloop/sightings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "seal/closedloop/worlds.hpp"
#include "seal/common/config.hpp"

namespace seal::closedloop {
namespace {
using seal::scenarios::World;

TEST(Sightings, RsuSeesRoadUsersTheVehicleCameraDoesNotInHiddenHazardWorlds) {
  const Cameras cams(320, 180, 1);
  WorldSetOptions set;
  set.data_seed = 17;
  set.hidden_hazard_rate = 1.0;
  set.hidden_hazard_only = true;
  int rsu_only_worlds = 0, truck_seen = 0;
  const int worlds = 10;
  for (int i = 0; i < worlds; ++i) {
    const EpisodeWorld ew = episode_world(set, i);
    World w(ew.config, ew.world_seed);
    for (int k = 0; k < 25; ++k) w.step();  // seal-gen's first frame
    const Capture cap = cams.capture(w, 7);
    ASSERT_EQ(cap.vehicle.width, 320);
    ASSERT_EQ(cap.rsu.height, 180);
    ASSERT_EQ(cap.vehicle.data.size(), 320u * 180u * 3u);
    ASSERT_EQ(cap.seen.vehicle.size(), w.agents().size());
    EXPECT_FALSE(cap.seen.vehicle[0]);
    bool rsu_only = false, truck = false;
    for (std::size_t a = 1; a < w.agents().size(); ++a) {
      const auto& ag = w.agents()[a];
      rsu_only = rsu_only || (!ag.parked && ag.active && cap.seen.rsu[a] && !cap.seen.vehicle[a]);
      truck = truck || (ag.parked && cap.seen.vehicle[a]);
    }
    rsu_only_worlds += rsu_only;
    truck_seen += truck;
  }
  std::printf(
      "hidden-hazard worlds: %d; with a moving road user only the RSU sees: %d; parked vehicle in "
      "the "
      "vehicle camera: %d\n",
      worlds, rsu_only_worlds, truck_seen);
  EXPECT_GE(rsu_only_worlds, worlds / 2);
  EXPECT_EQ(truck_seen, worlds);
}

// closed_loop.weather: the preset is applied to both images of a capture (snow whitens, dense
// fog flattens the RSU view's contrast); what the cameras see (the visibility rule) does not
// change; an unknown preset is refused.
TEST(Sightings, WeatherChangesTheImagesNotTheSightings) {
  WorldSetOptions set;
  set.data_seed = 17;
  set.hidden_hazard_rate = 1.0;
  set.hidden_hazard_only = true;
  const EpisodeWorld ew = episode_world(set, 0);
  World w(ew.config, ew.world_seed);
  for (int k = 0; k < 25; ++k) w.step();
  const Capture clear = Cameras(320, 180, 1).capture(w, 7);
  const Capture snow = Cameras(320, 180, 1, "snow-heavy").capture(w, 7);
  const Capture fog = Cameras(320, 180, 1, "fog-dense").capture(w, 7);
  auto stats = [](const seal::scenarios::RgbImage& im) {
    double sum = 0, sq = 0;
    for (const auto v : im.data) sum += v, sq += static_cast<double>(v) * v;
    const double n = static_cast<double>(im.data.size()), mean = sum / n;
    return std::pair<double, double>{mean, std::sqrt(sq / n - mean * mean)};
  };
  const auto [clear_mean, clear_sd] = stats(clear.rsu);
  const auto [snow_mean, snow_sd] = stats(snow.rsu);
  const auto [fog_mean, fog_sd] = stats(fog.rsu);
  std::printf("RSU image mean / sd: clear %.1f / %.1f, snow %.1f / %.1f, fog %.1f / %.1f\n",
              clear_mean, clear_sd, snow_mean, snow_sd, fog_mean, fog_sd);
  EXPECT_GT(snow_mean, clear_mean + 10);
  EXPECT_LT(fog_sd, clear_sd * 0.7);
  EXPECT_NE(snow.vehicle.data, clear.vehicle.data);
  EXPECT_EQ(snow.seen.vehicle, clear.seen.vehicle);
  EXPECT_EQ(fog.seen.rsu, clear.seen.rsu);
  // The same frame seed draws the same weather.
  EXPECT_EQ(Cameras(320, 180, 1, "snow-heavy").capture(w, 7).rsu.data, snow.rsu.data);
  EXPECT_THROW(Cameras(320, 180, 1, "rain"), seal::common::LocatedError);
}

}  // namespace
}  // namespace seal::closedloop
