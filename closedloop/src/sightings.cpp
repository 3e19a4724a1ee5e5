// Camera visibility of road users in closed loop (sightings.hpp).
#include "seal/closedloop/sightings.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "seal/scenarios/weather.hpp"
#include "seal/scenarios/weather_depth.hpp"

namespace seal::closedloop {
using seal::scenarios::World;

Cameras::Cameras(int width, int height, std::uint64_t seed, const std::string& weather)
    : renderer_(width, height, seed) {
  if (weather != "clear") weather_ = seal::scenarios::find_weather_preset(weather);
}

namespace {

// One rendered view (rendered with maps) as the weather transforms take it; its semantic mask
// refers to r's buffer, so r must outlive the view.
seal::scenarios::WeatherView weather_view(seal::scenarios::RenderResult& r,
                                          const seal::scenarios::PinholeCamera& cam,
                                          double camera_z) {
  seal::scenarios::WeatherView v;
  const cv::Mat rgb(r.rgb.height, r.rgb.width, CV_8UC3, r.rgb.data.data());
  cv::cvtColor(rgb, v.bgr, cv::COLOR_RGB2BGR);
  const cv::Mat cm(r.depth.height, r.depth.width, CV_16UC1, r.depth.cm.data());
  v.depth_m = seal::scenarios::depth_from_centimetres(cm);
  v.semantic = cv::Mat(r.semantic.height, r.semantic.width, CV_8UC1, r.semantic.ids.data());
  v.intrinsics = {cam.fx, cam.fy, cam.cx, cam.cy};
  const auto& R = cam.local_to_camera.rotation;  // local -> camera; world up is local +z
  v.up_cam = cv::Vec3d(R[2], R[5], R[8]);
  v.camera_height_m = camera_z;
  return v;
}

// The weather image back into the render's RGB buffer.
void store_rgb(const cv::Mat& bgr, seal::scenarios::RgbImage& out) {
  cv::Mat rgb(out.height, out.width, CV_8UC3, out.data.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
}

}  // namespace

Capture Cameras::capture(const World& world, std::uint64_t frame_seed) const {
  const seal::scenarios::WorldSnapshot snap = world.snapshot();
  const seal::scenarios::WorldMap& map = world.map();
  const auto& ego = snap.agents[0];
  const int w = renderer_.width(), h = renderer_.height();
  const auto vcam = seal::scenarios::vehicle_camera(ego.x, ego.y, ego.yaw, w, h);
  const auto icam = seal::scenarios::infra_camera(map, w, h);
  const bool maps = weather_.has_value();
  auto vr = renderer_.render(map, snap, vcam, 0, maps, frame_seed);
  auto ir = renderer_.render(map, snap, icam, -1, maps, frame_seed ^ 0x5555ull);
  if (weather_) {
    const std::vector<seal::scenarios::WeatherView> views{
        weather_view(vr, vcam, seal::scenarios::kVehicleCamZ),
        weather_view(ir, icam, map.infra_position[2])};
    const auto out = seal::scenarios::apply_weather_to_frame(*weather_, views, frame_seed);
    store_rgb(out[0], vr.rgb);
    store_rgb(out[1], ir.rgb);
  }
  Capture cap;
  Sightings& out = cap.seen;
  out.vehicle.assign(snap.agents.size(), false);
  out.rsu.assign(snap.agents.size(), false);
  for (std::size_t i = 1; i < snap.agents.size(); ++i) {
    const auto& a = snap.agents[i];
    if (!a.active) continue;
    out.vehicle[i] = std::hypot(a.x - ego.x, a.y - ego.y) <= kVehicleLabelRange &&
                     vr.visibility[i].visible(w, h);
    out.rsu[i] =
        std::hypot(a.x - map.infra_position[0], a.y - map.infra_position[1]) <= kRsuLabelRange &&
        ir.visibility[i].visible(w, h);
  }
  cap.vehicle = std::move(vr.rgb);
  cap.rsu = std::move(ir.rgb);
  return cap;
}

}  // namespace seal::closedloop
