// SPD folders -> model samples (see spd_dataset.hpp).
#include "spd_dataset.hpp"

#include <atomic>
#include <cstdio>
#include <thread>

#include "seal/scenarios/image_io.hpp"
#include "seal/scenarios/spd.hpp"

namespace seal::model::tools {

Trajectory to_trajectory(const seal::scenarios::Sample& s) {
  Trajectory t{};
  for (int k = 0; k < kNumWaypoints; ++k) t[k] = {s.future[k].x, s.future[k].y, s.future[k].yaw};
  return t;
}

LoadedSet load_spd(const std::vector<std::string>& roots, int view_height, int view_width, int threads,
                   std::size_t max_samples, bool progress) {
  std::vector<seal::scenarios::Sample> all;
  for (const auto& root : roots) {
    auto s = seal::scenarios::load_samples(root);
    all.insert(all.end(), std::make_move_iterator(s.begin()), std::make_move_iterator(s.end()));
  }
  if (max_samples > 0 && all.size() > max_samples) {
    std::vector<seal::scenarios::Sample> kept;
    const double stride = static_cast<double>(all.size()) / static_cast<double>(max_samples);
    for (std::size_t i = 0; i < max_samples; ++i) kept.push_back(std::move(all[static_cast<std::size_t>(i * stride)]));
    all = std::move(kept);
  }
  std::vector<TrainSample> out(all.size());
  std::vector<char> ok(all.size(), 0);
  std::atomic<std::size_t> next{0}, done{0};
  auto work = [&] {
    for (std::size_t i = next++; i < all.size(); i = next++) {
      const auto& s = all[i];
      auto& t = out[i];
      auto v = seal::scenarios::decode_rgb_file(s.vehicle_image, view_width, view_height);
      if (!v.ok()) continue;
      t.vehicle = {view_height, view_width, std::move(v.image.data)};
      if (!s.infra_image.empty()) {
        auto in = seal::scenarios::decode_rgb_file(s.infra_image, view_width, view_height);
        if (!in.ok()) continue;
        t.infra = {view_height, view_width, std::move(in.image.data)};
      }
      t.sequence_id = s.sequence_id;
      t.frame_index = static_cast<std::uint32_t>(i);
      t.description = s.description;
      t.scenario_label = s.scenario_label;
      t.ego_speed = s.ego_speed;
      t.ego_accel = s.ego_accel;
      t.ego_yaw_rate = s.ego_yaw_rate;
      t.future = to_trajectory(s);
      ok[i] = 1;
      const auto d = ++done;
      if (progress && (d % 500 == 0 || d == all.size()))
        std::fprintf(stderr, "\rdecoded %zu/%zu frames", d, all.size());
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, threads); ++k) pool.emplace_back(work);
  for (auto& th : pool) th.join();
  if (progress && !all.empty()) std::fprintf(stderr, "\n");
  LoadedSet r;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!ok[i]) {
      ++r.decode_errors;
      continue;
    }
    r.samples.push_back(std::move(out[i]));
    r.meta.push_back(std::move(all[i]));
  }
  return r;
}

}  // namespace seal::model::tools
