// Hidden road users in the RSU's tracks before the expert must yield (hazard_lead.hpp).
#include "hazard_lead.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <vector>

#include "seal/perception/evaluation.hpp"
#include "seal/perception/objects.hpp"
#include "seal/perception/tracking.hpp"
#include "seal/scenarios/renderer.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::perception::tools {
namespace {

namespace ss = seal::scenarios;
using nlohmann::json;

// The RSU camera as a GroundCamera in the world's local frame (ground z = 0).
GroundCamera ground_camera(const ss::PinholeCamera& cam) {
  const ss::RigidTransform cam_to_local = cam.local_to_camera.inverse();
  GroundCamera g;
  g.K = {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1};
  g.R = cam_to_local.rotation;
  g.t = cam_to_local.translation;
  return g;
}

struct WorldLead {
  int hazard_id = -1;                // the world's hidden hazard vehicle, -1 none
  double yield_t = NAN;              // [s] when the expert starts yielding to it, NaN never
  std::optional<double> first_held;  // [s] first time a confirmed track held it
  bool rsu_sees_at_yield = false;    // the RSU camera shows it then
};

// Vehicles that a confirmed track lies within gate_m of, first time each.
void note_held(const ss::WorldSnapshot& snap, const std::vector<Track>& tracks, double t,
               double gate_m, std::map<int, double>& first_held) {
  for (const auto& a : snap.agents) {
    if (a.id == 0 || !a.active || a.cls == seal::geometry::ObstacleClass::kPedestrian) continue;
    if (first_held.count(a.id)) continue;
    for (const auto& k : tracks)
      if (k.confirmed && std::hypot(k.x - a.x, k.y - a.y) <= gate_m) {
        first_held[a.id] = t;
        break;
      }
  }
}

// Steps the world with the expert until it first yields to its hidden hazard vehicle
// (World::hidden_hazard_id); every step's RSU frame goes through detector and tracker.
WorldLead run_world(const Detector& detector, const ss::Renderer& renderer,
                    const ss::WorldConfig& cfg, std::uint64_t seed, const HazardLeadOptions& o) {
  ss::World world(cfg, seed);
  WorldLead w;
  w.hazard_id = world.hidden_hazard_id();
  if (w.hazard_id < 0) return w;
  const auto cam = ss::infra_camera(world.map(), o.width, o.height);
  const GroundCamera ground = ground_camera(cam);
  Tracker tracker;
  std::map<int, double> first_held;
  for (int step = 0; world.time() <= o.max_time_s; ++step, world.step()) {
    const auto snap = world.snapshot();
    const double t = world.time();
    const auto view = renderer.render(world.map(), snap, cam, -1, false, 1000 + step);
    const auto dets = detector.detect(view.rgb.data, view.rgb.height, view.rgb.width);
    note_held(snap, tracker.update(t, measurements(suppress_duplicates(dets), ground)), t, o.gate_m,
              first_held);
    if (!snap.ego_yielding || snap.ego_yield_to != w.hazard_id) continue;
    w.yield_t = t;
    if (const auto f = first_held.find(w.hazard_id); f != first_held.end())
      w.first_held = f->second;
    for (std::size_t i = 0; i < snap.agents.size(); ++i)
      if (snap.agents[i].id == w.hazard_id)
        w.rsu_sees_at_yield = view.visibility[i].visible(o.width, o.height);
    break;
  }
  return w;
}

}  // namespace

json hazard_lead(const Detector& detector, const HazardLeadOptions& o,
                 const std::atomic<bool>* stop) {
  const ss::Renderer renderer(o.width, o.height, o.seed, ss::RoadUserStyle::kDetailed);
  json worlds = json::array();
  Proportion lead_ok;
  std::vector<double> leads;
  int drawn = 0, with_hazard = 0, hazards = 0;
  for (std::uint64_t k = 0; with_hazard < o.worlds && !(stop && *stop); ++k) {
    std::mt19937_64 rng(o.seed * 1000003ull + k);
    const ss::WorldConfig cfg = ss::random_world_config(rng, 1.0);
    ++drawn;
    if (!cfg.hidden_hazard) continue;
    ++with_hazard;
    const WorldLead w = run_world(detector, renderer, cfg, o.seed * 1000003ull + k, o);
    json j{{"world", k}, {"hazard_id", w.hazard_id}};
    if (w.hazard_id >= 0) ++hazards;
    if (w.hazard_id >= 0 && !std::isnan(w.yield_t)) {
      const bool ok = w.first_held && w.yield_t - *w.first_held >= o.required_lead_s;
      ++lead_ok.total;
      if (ok) ++lead_ok.hits;
      if (w.first_held) leads.push_back(w.yield_t - *w.first_held);
      j["yield_s"] = w.yield_t;
      j["first_held_s"] = w.first_held ? json(*w.first_held) : json(nullptr);
      j["lead_s"] = w.first_held ? json(w.yield_t - *w.first_held) : json(nullptr);
      j["rsu_sees_at_yield"] = w.rsu_sees_at_yield;
    }
    worlds.push_back(std::move(j));
    std::fprintf(stderr, "%d / %d hidden-hazard worlds\n", with_hazard, o.worlds);
  }
  return {{"worlds_drawn", drawn},
          {"hidden_hazard_worlds", with_hazard},
          {"hazard_present", hazards},
          {"expert_yields", lead_ok.total},
          {"required_lead_s", o.required_lead_s},
          {"lead_ok", proportion_json(lead_ok)},
          {"lead_s_median", quantile(leads, 0.5)},
          {"lead_s_p10", quantile(leads, 0.1)},
          {"complete", with_hazard == o.worlds},
          {"worlds", worlds}};
}

json proportion_json(const Proportion& p) {
  return {
      {"hits", p.hits}, {"total", p.total}, {"value", p.value()}, {"ci95", {p.low(), p.high()}}};
}

void print_hazard_lead(const json& s) {
  const auto& ok = s["lead_ok"];
  std::printf(
      "%d hidden-hazard worlds (of %d drawn): the hazard vehicle is there in %d, the expert yields "
      "to it in %d\n",
      s["hidden_hazard_worlds"].get<int>(), s["worlds_drawn"].get<int>(),
      s["hazard_present"].get<int>(), s["expert_yields"].get<int>());
  if (s["expert_yields"].get<int>() == 0) return;
  std::printf(
      "held by a confirmed RSU track >= %.1f s before the yield: %lld / %lld = %.3f [%.3f, "
      "%.3f]; lead median %.2f s, p10 %.2f s\n",
      s["required_lead_s"].get<double>(), ok["hits"].get<long long>(), ok["total"].get<long long>(),
      ok["value"].get<double>(), ok["ci95"][0].get<double>(), ok["ci95"][1].get<double>(),
      s["lead_s_median"].get<double>(), s["lead_s_p10"].get<double>());
}

}  // namespace seal::perception::tools
