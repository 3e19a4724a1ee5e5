// Dataset generation (generator.hpp).
#include "seal/scenarios/generator.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <thread>

#include "seal/scenarios/description.hpp"
#include "seal/scenarios/renderer.hpp"
#include "seal/scenarios/scene_facts.hpp"
#include "seal/scenarios/spd.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::scenarios {
using namespace seal::geometry;  // the world's poses, boxes and angles

namespace {

constexpr int kWarmupSteps = 25;         // 2.5 s of history before the first frame
constexpr int kFutureSteps = 50;         // 5 s after the last frame
constexpr double kVehicleRange = 100.0;  // [m] vehicle LiDAR label range
constexpr double kInfraRange = 120.0;    // [m] infrastructure label range
constexpr std::int64_t kBaseTimestampUs = 1626155123000000;

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

SizeStats size_stats(std::vector<double> v) {
  SizeStats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.count = v.size();
  s.min = v.front();
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  auto q = [&](double p) {
    return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, p * (v.size() - 1)))];
  };
  s.p5 = q(0.05);
  s.p50 = q(0.5);
  s.p95 = q(0.95);
  return s;
}

// KITTI-style observation angle of an object with yaw (sensor frame) at camera point pc.
double alpha_of(const RigidTransform& sensor_to_camera, double yaw,
                const std::array<double, 3>& pc) {
  const auto& r = sensor_to_camera.rotation;
  const double hx = r[0] * std::cos(yaw) + r[1] * std::sin(yaw);
  const double hz = r[6] * std::cos(yaw) + r[7] * std::sin(yaw);
  const double ry = std::atan2(-hz, hx);
  return wrap_angle(ry - std::atan2(pc[0], pc[2]));
}

SpdLabel make_label(const AgentState& a, const RigidTransform& local_to_sensor,
                    const RigidTransform& sensor_to_camera, double sensor_yaw_local,
                    const AgentVisibility* vis, int W, int H) {
  SpdLabel l;
  l.type = dair_type_name(a.cls);
  l.track_id = std::to_string(a.id);
  const double off = a.id == 0 ? seal::geometry::kEgoCentreOffset : 0.0;
  const std::array<double, 3> centre_local{a.x + off * std::cos(a.yaw), a.y + off * std::sin(a.yaw),
                                           a.height / 2};
  const auto p = local_to_sensor.apply(centre_local);
  l.x = p[0];
  l.y = p[1];
  l.z = p[2];
  l.h = a.height;
  l.w = a.width;
  l.l = a.length;
  l.rotation = wrap_angle(a.yaw - sensor_yaw_local);
  l.alpha = alpha_of(sensor_to_camera, l.rotation, sensor_to_camera.apply(p));
  if (vis && vis->pixels > 0) {
    l.xmin = vis->xmin;
    l.ymin = vis->ymin;
    l.xmax = vis->xmax;
    l.ymax = vis->ymax;
    const double frac =
        vis->projected_pixels > 0 ? std::min(1.0, vis->pixels / vis->projected_pixels) : 1.0;
    l.occluded_state = frac > 0.9 ? 0 : frac > 0.5 ? 1 : 2;
    l.truncated_state = vis->truncated ? 1 : 0;
  } else if (vis && vis->projected_pixels > 0) {
    l.occluded_state = 2;  // in the field of view but hidden
  }
  (void)W;
  (void)H;
  return l;
}

struct SequenceResult {
  GenStats stats;
  std::vector<double> vsize, isize;
};

struct Recorded {
  std::vector<WorldSnapshot> steps;
  WorldMap map;
  WorldConfig cfg;
};

// Simulates one sequence; returns nothing when the expert collides (caller re-draws).
std::optional<Recorded> simulate(std::uint64_t seed, int frames, const GenOptions& opt,
                                 int hazard_twin = 0) {
  std::mt19937_64 rng(seed);
  WorldConfig cfg = random_world_config(rng, opt.hidden_hazard_rate);
  cfg.hazard_twin = hazard_twin;
  World world(cfg, splitmix(seed ^ 0xABCDEFull));
  Recorded rec;
  const int total = kWarmupSteps + frames + kFutureSteps;
  rec.steps.reserve(static_cast<std::size_t>(total));
  for (int k = 0; k < total; ++k) {
    rec.steps.push_back(world.snapshot());
    if (k > 0 && world.ego_in_collision()) return std::nullopt;
    world.step();
  }
  rec.map = world.map();
  rec.cfg = world.config();
  return rec;
}

// GenOptions::decisive_hazards: the ego moves identically in both twins over the recorded
// frames (it has not reacted to the hazard yet when any frame is taken) and the first frame's
// future at 4.5 s differs by more than kDecisiveGap.
constexpr double kDecisiveGap = 1.0;  // [m]
constexpr int kMaxAttempts = 2000;
bool decisive_pair(const Recorded& a, const Recorded& b, int frames) {
  for (int k = kWarmupSteps - 20; k < kWarmupSteps + frames; ++k) {  // incl. the 2 s history
    const AgentState& ea = a.steps[static_cast<std::size_t>(k)].agents[0];
    const AgentState& eb = b.steps[static_cast<std::size_t>(k)].agents[0];
    if (std::hypot(ea.x - eb.x, ea.y - eb.y) > 1e-3 || std::abs(ea.v - eb.v) > 1e-3) return false;
  }
  const AgentState& ea = a.steps[static_cast<std::size_t>(kWarmupSteps + 45)].agents[0];
  const AgentState& eb = b.steps[static_cast<std::size_t>(kWarmupSteps + 45)].agents[0];
  return std::hypot(ea.x - eb.x, ea.y - eb.y) > kDecisiveGap;
}

bool relevant_agent(const AgentState& a, const AgentState& ego) {
  if (!a.active || a.parked || a.id == 0) return false;
  return std::hypot(a.x - ego.x, a.y - ego.y) <= kRelevantRange;
}

// Draws the world of sequence `seq`, re-drawn after an expert collision. `world_seq` is set to
// the sequence whose seeds draw this one's world, description wording and image noise (itself,
// or for a hazard twin its original, so the two differ only by the hazard).
Recorded draw_world(const GenOptions& opt, int seq, SequenceResult& res, int& world_seq) {
  const int M = opt.frames_per_sequence;
  auto world_seed = [&](int s, int attempt) {
    return splitmix(opt.seed * 1000003ull + static_cast<std::uint64_t>(s) * 7919ull +
                    attempt * 104729ull);
  };
  std::optional<Recorded> rec;
  if (opt.hazard_twins) {
    // Pairs (2j, 2j+1) draw 2j's world (first attempt where the original and, for a
    // hidden-hazard world, its twin both run without an expert collision); 2j+1 is the twin,
    // or when 2j has no hidden hazard a world of its own. decisive_hazards: a hidden-hazard pair
    // that fails decisive_pair is re-drawn among hidden-hazard worlds only.
    const int base = seq - seq % 2;
    bool paired = false, need_hazard = false;
    for (int attempt = 0;; ++attempt) {
      if (attempt == kMaxAttempts)
        throw std::runtime_error("sequence " + std::to_string(base) + ": no usable world in " +
                                 std::to_string(kMaxAttempts) + " draws");
      auto orig = simulate(world_seed(base, attempt), M, opt, 1);
      if (orig && need_hazard && !orig->cfg.hidden_hazard) continue;
      if (orig && orig->cfg.hidden_hazard) {
        auto twin = simulate(world_seed(base, attempt), M, opt, 2);
        if (twin && opt.decisive_hazards && !decisive_pair(*orig, *twin, M)) {
          if (seq == base) ++res.stats.indecisive_pairs;
          need_hazard = true;  // re-draw among hidden-hazard worlds: the share of pairs stays
          continue;
        }
        if (twin) {
          paired = true;
          if (seq != base)
            rec = std::move(twin);
          else
            rec = std::move(orig);
          break;
        }
      } else if (orig) {
        if (seq == base) rec = std::move(orig);
        break;
      }
      if (seq == base) ++res.stats.rejected_sequences;
    }
    if (paired) {
      world_seq = base;
      if (seq != base) res.stats.hazard_twin_pairs = 1;
    }
  }
  for (int attempt = 0; !rec; ++attempt) {
    rec = simulate(world_seed(seq, attempt), M, opt);
    if (!rec) ++res.stats.rejected_sequences;
  }
  return std::move(*rec);
}

// One frame: the world at the vehicle and (interpolated) infrastructure times, both views
// rendered, and their SPD frames.
struct FrameViews {
  int k = 0;                          // world step of the vehicle frame
  const WorldSnapshot* vs = nullptr;  // at the vehicle frame's time
  WorldSnapshot is;                   // at the infrastructure frame's time
  RenderResult vr, ir;
  SpdFrame vf, inf;
  RigidTransform local_to_lidar;  // local frame -> vehicle LiDAR
};

// Writes one sequence frame by frame; every frame makes its random draws (timing jitter, then
// description wording) from the sequence's stream in frame order.
struct SequenceRun {
  SequenceRun(const GenOptions& options, int sequence, const Renderer& r, SpdWriter* w,
              SequenceResult& result)
      : opt(options),
        seq(sequence),
        renderer(r),
        writer(w),
        res(result),
        M(opt.frames_per_sequence),
        world_seq(seq),
        rec(draw_world(opt, seq, res, world_seq)),
        map(rec.map),
        rng(splitmix(opt.seed ^ (static_cast<std::uint64_t>(world_seq) << 20))),
        seq_id(format_sequence_id(seq)),
        base_us(kBaseTimestampUs + static_cast<std::int64_t>(seq) * 1000000000ll),
        infra_offset_us(std::uniform_int_distribution<int>(-45000, 45000)(rng)),
        icam(infra_camera(map, opt.width, opt.height)),
        // Infrastructure virtual LiDAR: on the ground under the camera, x along the camera heading.
        vlidar_local(RigidTransform::from_yaw(map.infra_yaw, map.infra_position[0],
                                              map.infra_position[1], 0.0)),
        local_to_vlidar(vlidar_local.inverse()),
        vlidar_to_camera(icam.local_to_camera.compose(vlidar_local)),
        vlidar_to_world(map.local_to_world.compose(vlidar_local)) {
    res.stats.sequences = 1;
    switch (map.layout) {
      case Layout::kFourWay: ++res.stats.layout_4way; break;
      case Layout::kTJunction: ++res.stats.layout_t; break;
      case Layout::kStraight: ++res.stats.layout_straight; break;
    }
  }

  void frame(int i) {
    FrameViews f = render_views(i);
    add_labels(f);
    SidecarFrame sc = motion(f);
    visibility(f, sc);
    behaviour(f, sc);
    ++res.stats.frames;
    write(f, sc);
  }

  FrameViews render_views(int i) {
    FrameViews out;
    const int k = out.k = kWarmupSteps + i;
    const WorldSnapshot& vs = *(out.vs = &rec.steps[static_cast<std::size_t>(k)]);
    const std::int64_t vt = base_us + static_cast<std::int64_t>(i) * 100000;
    const std::int64_t jitter = std::uniform_int_distribution<int>(-5000, 5000)(rng);
    const std::int64_t it = vt + infra_offset_us + jitter;
    const double w_rel = static_cast<double>(it - vt) / 100000.0;  // in steps, |w| < 0.5
    const int k0 = w_rel >= 0 ? k : k - 1;
    out.is =
        interpolate(rec.steps[static_cast<std::size_t>(k0)],
                    rec.steps[static_cast<std::size_t>(k0 + 1)], w_rel >= 0 ? w_rel : 1.0 + w_rel);
    const AgentState& ego = vs.agents[0];
    const PinholeCamera vcam = vehicle_camera(ego.x, ego.y, ego.yaw, opt.width, opt.height);
    const std::uint64_t fseed =
        splitmix(opt.seed + static_cast<std::uint64_t>(world_seq) * 100000ull + i);
    out.vr = renderer.render(map, vs, vcam, 0, opt.maps, fseed);
    out.ir = renderer.render(map, out.is, icam, -1, opt.maps, fseed ^ 0x5555ull);
    SpdFrame& vf = out.vf;
    SpdFrame& inf = out.inf;
    vf.side = Side::kVehicle;
    inf.side = Side::kInfrastructure;
    vf.frame_id = format_frame_id(static_cast<long>(seq) * M + i);
    inf.frame_id = format_frame_id(static_cast<long>(seq) * M + i);
    vf.sequence_id = inf.sequence_id = seq_id;
    vf.image_timestamp_us = vf.pointcloud_timestamp_us = vt;
    inf.image_timestamp_us = inf.pointcloud_timestamp_us = it;
    vf.intersection_loc = inf.intersection_loc = map.intersection_loc;
    vf.image_bytes = encode_jpeg(out.vr.rgb, opt.jpeg_quality);
    inf.image_bytes = encode_jpeg(out.ir.rgb, opt.jpeg_quality);
    res.vsize.push_back(static_cast<double>(vf.image_bytes.size()));
    res.isize.push_back(static_cast<double>(inf.image_bytes.size()));
    vf.intrinsic = vcam.intrinsic();
    inf.intrinsic = icam.intrinsic();
    // Vehicle calibration: LiDAR = novatel frame at the rear axle, kLidarHeight above ground.
    const RigidTransform lidar_local =
        RigidTransform::from_yaw(ego.yaw, ego.x, ego.y, kLidarHeight);
    out.local_to_lidar = lidar_local.inverse();
    vf.sensor_to_camera = vcam.local_to_camera.compose(lidar_local);
    vf.lidar_to_novatel = RigidTransform{};
    vf.sensor_to_world = map.local_to_world.compose(lidar_local);
    inf.sensor_to_camera = vlidar_to_camera;
    inf.sensor_to_world = vlidar_to_world;
    return out;
  }

  // Labels of both sides: within the vehicle LiDAR / infrastructure range; camera labels when
  // visible in the image.
  void add_labels(FrameViews& f) const {
    const WorldSnapshot& vs = *f.vs;
    const WorldSnapshot& is = f.is;
    const AgentState& ego = vs.agents[0];
    const RenderResult& vr = f.vr;
    const RenderResult& ir = f.ir;
    const RigidTransform& local_to_lidar = f.local_to_lidar;
    SpdFrame& vf = f.vf;
    SpdFrame& inf = f.inf;
    for (std::size_t a = 1; a < vs.agents.size(); ++a) {
      const AgentState& ag = vs.agents[a];
      if (!ag.active) continue;
      if (std::hypot(ag.x - ego.x, ag.y - ego.y) > kVehicleRange) continue;
      SpdLabel l = make_label(ag, local_to_lidar, vf.sensor_to_camera, ego.yaw, &vr.visibility[a],
                              opt.width, opt.height);
      if (vr.visibility[a].visible(opt.width, opt.height)) vf.camera_labels.push_back(l);
      vf.lidar_labels.push_back(std::move(l));
    }
    for (std::size_t a = 0; a < is.agents.size(); ++a) {
      const AgentState& ag = is.agents[a];
      if (!ag.active) continue;
      if (std::hypot(ag.x - map.infra_position[0], ag.y - map.infra_position[1]) > kInfraRange)
        continue;
      SpdLabel l = make_label(ag, local_to_vlidar, vlidar_to_camera, map.infra_yaw,
                              &ir.visibility[a], opt.width, opt.height);
      if (ir.visibility[a].visible(opt.width, opt.height)) inf.camera_labels.push_back(l);
      inf.lidar_labels.push_back(std::move(l));
    }
  }

  // Sidecar: ego state, history, future, future obstacles.
  SidecarFrame motion(const FrameViews& f) const {
    const int k = f.k;
    const AgentState& ego = f.vs->agents[0];
    SidecarFrame sc;
    sc.vehicle_frame_id = f.vf.frame_id;
    sc.infra_frame_id = f.inf.frame_id;
    sc.intention = intention_name(rec.cfg.intention);
    sc.ego_speed = ego.v;
    sc.ego_accel = ego.a;
    sc.ego_yaw_rate = ego.yaw_rate;
    const Pose2 ego_now{ego.x, ego.y, ego.yaw};
    for (int h = 4; h >= 1; --h) {
      const AgentState& e = rec.steps[static_cast<std::size_t>(k - 5 * h)].agents[0];
      sc.history.push_back(relative_pose(ego_now, {e.x, e.y, e.yaw}));
    }
    std::array<Pose2, seal::geometry::kNumWaypoints> fut{};
    std::array<std::vector<TrackedBox>, seal::geometry::kNumWaypoints> fob;
    for (std::size_t j = 0; j < fut.size(); ++j) {
      const WorldSnapshot& fs =
          rec.steps[static_cast<std::size_t>(k + 5 * (static_cast<int>(j) + 1))];
      const AgentState& e = fs.agents[0];
      fut[j] = relative_pose(ego_now, {e.x, e.y, e.yaw});
      for (std::size_t a = 1; a < fs.agents.size(); ++a) {
        const AgentState& ag = fs.agents[a];
        if (!ag.active) continue;
        const bool in_v = std::hypot(ag.x - e.x, ag.y - e.y) <= kVehicleRange;
        const bool in_i =
            std::hypot(ag.x - map.infra_position[0], ag.y - map.infra_position[1]) <= kInfraRange;
        if (!in_v && !in_i) continue;
        const Pose2 p = relative_pose(ego_now, {ag.x, ag.y, ag.yaw});
        fob[j].push_back(
            {Box2{p.x, p.y, ag.length, ag.width, p.yaw, ag.cls}, std::to_string(ag.id)});
      }
    }
    sc.future = fut;
    sc.future_obstacles = fob;
    return sc;
  }

  // Visibility statistics, infra-only agents and the two descriptions.
  void visibility(const FrameViews& f, SidecarFrame& sc) {
    const WorldSnapshot& vs = *f.vs;
    const WorldSnapshot& is = f.is;
    const AgentState& ego = vs.agents[0];
    const RenderResult& vr = f.vr;
    const RenderResult& ir = f.ir;
    int infra_only = 0;
    SceneFacts vfacts = scene_facts(rec.map, rec.cfg, vs), ifacts = vfacts;
    for (std::size_t a = 1; a < vs.agents.size(); ++a) {
      const AgentState& ag = vs.agents[a];
      const bool sv = vr.visibility[a].visible(opt.width, opt.height);
      const bool si = a < ir.visibility.size() && ir.visibility[a].visible(opt.width, opt.height);
      if (sv && ag.active) add_vehicle_seen(vfacts, ag, ego, map);
      if (si && ag.active) ifacts.agents.push_back(seen_agent(is.agents[a], ego, map));
      if (!relevant_agent(ag, ego)) continue;
      ++res.stats.relevant_agents;
      res.stats.seen_vehicle += sv;
      res.stats.seen_infra += si;
      res.stats.seen_infra_only += si && !sv;
      res.stats.seen_vehicle_only += sv && !si;
      infra_only += si && !sv;
    }
    sc.infra_only_agents = infra_only;
    res.stats.frames_with_infra_only += infra_only > 0;
    sc.description = describe_vehicle_view(vfacts, rng);
    sc.infra_description = describe_infra_view(ifacts, rng);
  }

  // Behaviour statistics and whom the expert yields to over the future.
  void behaviour(const FrameViews& f, SidecarFrame& sc) {
    const int k = f.k;
    const WorldSnapshot& vs = *f.vs;
    const AgentState& ego = vs.agents[0];
    const RenderResult& vr = f.vr;
    const RenderResult& ir = f.ir;
    const auto& fut = *sc.future;
    double vmin = ego.v;
    for (std::size_t j = 0; j < fut.size(); ++j)
      vmin = std::min(vmin, rec.steps[static_cast<std::size_t>(k + 5 * (j + 1))].agents[0].v);
    const double disp = std::hypot(fut.back().x, fut.back().y);
    if (disp < 2.0 || vmin < 0.5)
      ++res.stats.behaviour_stop;
    else if (vmin < 0.7 * std::max(ego.v, 1.0))
      ++res.stats.behaviour_slow;
    else
      ++res.stats.behaviour_go;
    const double cv_x = ego.v * 3.0;  // constant velocity along the heading, 3.0 s
    const double err = std::hypot(fut[5].x - cv_x, fut[5].y);
    res.stats.cv_l2_at_3s_mean += err;
    res.stats.cv_l2_over_2m += err > 2.0;
    res.stats.yield_frames += vs.ego_yielding && vs.ego_yield_reason != "leader";
    // Whom the expert yields to over the future, and whether either camera sees them now.
    std::vector<int> yielded;
    for (int j = 1; j <= 5 * static_cast<int>(fut.size()); ++j) {
      const WorldSnapshot& fs = rec.steps[static_cast<std::size_t>(k + j)];
      if (fs.ego_yielding && fs.ego_yield_to > 0 && fs.ego_yield_reason != "signal" &&
          std::find(yielded.begin(), yielded.end(), fs.ego_yield_to) == yielded.end())
        yielded.push_back(fs.ego_yield_to);
    }
    bool hidden = false, hidden_infra = false;
    for (const int id : yielded) {
      for (std::size_t a = 1; a < vs.agents.size(); ++a) {
        if (vs.agents[a].id != id) continue;
        const bool sv = vs.agents[a].active && vr.visibility[a].visible(opt.width, opt.height);
        const bool si = vs.agents[a].active && a < ir.visibility.size() &&
                        ir.visibility[a].visible(opt.width, opt.height);
        if (!sv) hidden = true;
        if (!sv && si) {
          hidden_infra = true;
          sc.future_yield_hidden_ids.push_back(std::to_string(id));  // = its camera-label track_id
        }
      }
    }
    res.stats.future_yield_hidden += hidden;
    res.stats.future_yield_hidden_infra_seen += hidden_infra;
    sc.future_yield_hidden = hidden_infra ? 2 : (hidden ? 1 : 0);
    sc.future_yield_hidden_ids_known = true;
    switch (rec.cfg.intention) {
      case Intention::kLeft: ++res.stats.intention_left; break;
      case Intention::kStraight: ++res.stats.intention_straight; break;
      case Intention::kRight: ++res.stats.intention_right; break;
    }
  }

  void write(const FrameViews& f, const SidecarFrame& sc) {
    if (!writer) return;
    const SpdFrame& vf = f.vf;
    const SpdFrame& inf = f.inf;
    writer->add_frame(vf);
    writer->add_frame(inf);
    writer->add_cooperative({vf.frame_id, inf.frame_id, seq_id, seq_id, 0.0, 0.0});
    writer->add_sidecar_frame(sc);
    writer->add_infra_description(inf.frame_id, sc.infra_description);
    if (opt.maps) {
      writer->write_depth(Side::kVehicle, vf.frame_id, f.vr.depth);
      writer->write_depth(Side::kInfrastructure, inf.frame_id, f.ir.depth);
      writer->write_semantic(Side::kVehicle, vf.frame_id, f.vr.semantic);
      writer->write_semantic(Side::kInfrastructure, inf.frame_id, f.ir.semantic);
    }
  }

  void finish() {
    if (writer) {
      SidecarSequence s;
      s.sequence_id = seq_id;
      s.scenario_label = 0;
      s.source_sequence = format_sequence_id(world_seq);  // a hazard twin: its original
      s.layout = layout_name(map.layout);
      s.intention = intention_name(rec.cfg.intention);
      writer->set_sequence(s);
    }
  }

  const GenOptions& opt;
  int seq;
  const Renderer& renderer;
  SpdWriter* writer;
  SequenceResult& res;
  int M;          // frames per sequence
  int world_seq;  // see draw_world
  Recorded rec;
  const WorldMap& map;
  std::mt19937_64 rng;
  std::string seq_id;
  std::int64_t base_us;          // vehicle timestamp of the first frame
  std::int64_t infra_offset_us;  // infrastructure clock offset of the sequence
  PinholeCamera icam;
  RigidTransform vlidar_local;  // infrastructure virtual LiDAR -> local frame
  RigidTransform local_to_vlidar;
  RigidTransform vlidar_to_camera;
  RigidTransform vlidar_to_world;
};

void run_sequence(const GenOptions& opt, int seq, const Renderer& renderer, SpdWriter* writer,
                  SequenceResult& res, const std::function<void()>& frame_done) {
  SequenceRun run(opt, seq, renderer, writer, res);
  for (int i = 0; i < opt.frames_per_sequence; ++i) {
    run.frame(i);
    frame_done();
  }
  run.finish();
}

void accumulate(GenStats& t, const GenStats& s) {
  t.sequences += s.sequences;
  t.frames += s.frames;
  t.rejected_sequences += s.rejected_sequences;
  t.relevant_agents += s.relevant_agents;
  t.seen_vehicle += s.seen_vehicle;
  t.seen_infra += s.seen_infra;
  t.seen_infra_only += s.seen_infra_only;
  t.seen_vehicle_only += s.seen_vehicle_only;
  t.frames_with_infra_only += s.frames_with_infra_only;
  t.behaviour_stop += s.behaviour_stop;
  t.behaviour_slow += s.behaviour_slow;
  t.behaviour_go += s.behaviour_go;
  t.intention_left += s.intention_left;
  t.intention_straight += s.intention_straight;
  t.intention_right += s.intention_right;
  t.layout_4way += s.layout_4way;
  t.layout_t += s.layout_t;
  t.layout_straight += s.layout_straight;
  t.cv_l2_at_3s_mean += s.cv_l2_at_3s_mean;
  t.cv_l2_over_2m += s.cv_l2_over_2m;
  t.yield_frames += s.yield_frames;
  t.future_yield_hidden += s.future_yield_hidden;
  t.future_yield_hidden_infra_seen += s.future_yield_hidden_infra_seen;
  t.hazard_twin_pairs += s.hazard_twin_pairs;
  t.indecisive_pairs += s.indecisive_pairs;
}

}  // namespace

GenStats generate_dataset(const GenOptions& opt, const std::function<void(int, int)>& progress) {
  if (opt.sequences <= 0 || opt.frames_per_sequence <= 0)
    throw std::invalid_argument("sequences and frames must be > 0");
  if (opt.width < 64 || opt.height < 36)
    throw std::invalid_argument("resolution too small (min 64x36)");
  if (opt.decisive_hazards && !opt.hazard_twins)
    throw std::invalid_argument("decisive_hazards needs hazard_twins (it compares the two twins)");
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<SpdWriter> writer;
  if (opt.write) writer = std::make_unique<SpdWriter>(opt.out, SpdWriter::Mode::kCreate);
  const Renderer renderer(opt.width, opt.height, splitmix(opt.seed ^ 0x1234ull), opt.road_users);
  std::vector<SequenceResult> results(static_cast<std::size_t>(opt.sequences));
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  const int total = opt.sequences * opt.frames_per_sequence;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(1, opt.threads)));
  auto worker = [&](int wi) {
    try {
      for (int seq = next++; seq < opt.sequences; seq = next++) {
        run_sequence(opt, seq, renderer, writer.get(), results[static_cast<std::size_t>(seq)], [&] {
          const int d = ++done;
          if (progress) {
            std::lock_guard lock(progress_mutex);
            progress(d, total);
          }
        });
      }
    } catch (...) {
      errors[static_cast<std::size_t>(wi)] = std::current_exception();  // rethrown below
      next = opt.sequences;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, opt.threads); ++t) threads.emplace_back(worker, t);
  worker(0);
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  if (writer) writer->finish();
  GenStats total_stats;
  std::vector<double> vs, is;
  for (const auto& r : results) {
    accumulate(total_stats, r.stats);
    vs.insert(vs.end(), r.vsize.begin(), r.vsize.end());
    is.insert(is.end(), r.isize.begin(), r.isize.end());
  }
  if (total_stats.frames > 0) total_stats.cv_l2_at_3s_mean /= total_stats.frames;
  total_stats.vehicle_jpeg = size_stats(vs);
  total_stats.infra_jpeg = size_stats(is);
  total_stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return total_stats;
}

std::string format_stats(const GenStats& s) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  const double f = std::max(1, s.frames);
  os << "sequences " << s.sequences << ", frames " << s.frames
     << " (dual-view), re-drawn after expert collision " << s.rejected_sequences << "\n";
  os << "time " << s.seconds << " s, " << s.frames / std::max(s.seconds, 1e-9)
     << " dual-view frames/s\n";
  auto sz = [&](const char* name, const SizeStats& z) {
    os << name << " JPEG [KiB]: min " << z.min / 1024 << " p5 " << z.p5 / 1024 << " median "
       << z.p50 / 1024 << " p95 " << z.p95 / 1024 << " max " << z.max / 1024 << "\n";
  };
  sz("vehicle", s.vehicle_jpeg);
  sz("infrastructure", s.infra_jpeg);
  const double ra = std::max<std::size_t>(1, s.relevant_agents);
  os << "relevant agents (moving, <= 60 m of ego) per frame " << s.relevant_agents / f
     << "; seen by vehicle " << 100.0 * s.seen_vehicle / ra << " %, by infrastructure "
     << 100.0 * s.seen_infra / ra << " %, infrastructure only " << 100.0 * s.seen_infra_only / ra
     << " %, vehicle only " << 100.0 * s.seen_vehicle_only / ra << " %\n";
  os << "frames with >= 1 infrastructure-only relevant agent: "
     << 100.0 * s.frames_with_infra_only / f << " %\n";
  os << "ego behaviour over 5 s: stop " << 100.0 * s.behaviour_stop / f << " %, slow "
     << 100.0 * s.behaviour_slow / f << " %, go " << 100.0 * s.behaviour_go / f
     << " %; expert yielding now " << 100.0 * s.yield_frames / f << " %\n";
  os << "future yields to a road user the vehicle camera does not see now: "
     << 100.0 * s.future_yield_hidden / f
     << " % of frames; the RSU camera sees it: " << 100.0 * s.future_yield_hidden_infra_seen / f
     << " %\n";
  if (s.hazard_twin_pairs > 0)
    os << "hazard twin pairs (same world, hidden hazard inverted): " << s.hazard_twin_pairs << " ("
       << 2 * s.hazard_twin_pairs << " of " << s.sequences << " sequences)\n";
  if (s.indecisive_pairs > 0)
    os << "twin pairs re-drawn because the hazard did not decide the ego's future: "
       << s.indecisive_pairs << "\n";
  os << "intention: left " << 100.0 * s.intention_left / f << " %, straight "
     << 100.0 * s.intention_straight / f << " %, right " << 100.0 * s.intention_right / f
     << " %; layouts (sequences): 4way " << s.layout_4way << ", T " << s.layout_t << ", straight "
     << s.layout_straight << "\n";
  os << "constant-velocity extrapolation error at 3.0 s: mean " << s.cv_l2_at_3s_mean
     << " m, > 2 m in " << 100.0 * s.cv_l2_over_2m / f << " % of frames\n";
  return os.str();
}

}  // namespace seal::scenarios
