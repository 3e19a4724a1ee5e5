// Closed-loop metrics, score and bootstrap intervals (evaluation.hpp).
#include "seal/closedloop/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "seal/closedloop/planners.hpp"
#include "seal/metrics/compare.hpp"

namespace seal::closedloop {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string seen_by(const EpisodeResult& r) {
  if (!r.collided) return "";
  if (r.seen_by_vehicle && r.seen_by_rsu) return "both";
  if (r.seen_by_vehicle) return "vehicle";
  if (r.seen_by_rsu) return "rsu";
  return "neither";
}

double l2_at(const Plan& a, const Plan& b, double t) {
  const auto i = static_cast<std::size_t>(std::lround(t / a.dt)) - 1;
  const auto j = static_cast<std::size_t>(std::lround(t / b.dt)) - 1;
  if (i >= a.waypoints.size() || j >= b.waypoints.size()) return kNaN;
  return std::hypot(a.waypoints[i].x - b.waypoints[j].x, a.waypoints[i].y - b.waypoints[j].y);
}

template <typename F>
std::vector<double> column(const std::vector<EpisodeMetrics>& e, F f) {
  std::vector<double> v;
  v.reserve(e.size());
  for (const auto& m : e) v.push_back(static_cast<double>(f(m)));
  return v;
}

Interval mean_interval(const std::vector<double>& v, int resamples, std::uint64_t seed) {
  return bootstrap_ratio(v, std::vector<double>(v.size(), 1.0), resamples, seed);
}

std::string num(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

nlohmann::json jnum(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;  // JSON has no inf / NaN
}

nlohmann::json interval_json(const Interval& i) {
  return {{"mean", jnum(i.mean)}, {"lo", jnum(i.lo)}, {"hi", jnum(i.hi)}};
}

}  // namespace

double closed_loop_score(const EpisodeMetrics& m) {
  if (m.collided || m.red_lights > 0 || m.progress_ratio < kScoreMinProgress) return 0.0;
  const double progress = std::min(1.0, m.progress_ratio);
  const double ttc = m.min_ttc >= kScoreMinTtc ? 1.0 : 0.0;
  const double comfort = m.comfortable ? 1.0 : 0.0;
  return (5.0 * progress + 5.0 * ttc + 2.0 * comfort) / 12.0;
}

EpisodeMetrics episode_metrics(int episode, const std::string& arm,
                               const seal::scenarios::WorldConfig& world, const EpisodeResult& r,
                               const EpisodeResult& expert, const OpenLoopFigures& open_loop) {
  EpisodeMetrics m;
  m.episode = episode;
  m.arm = arm;
  m.layout = seal::scenarios::layout_name(world.layout);
  m.intention = seal::scenarios::intention_name(world.intention);
  m.hidden_hazard = world.hidden_hazard;
  m.collided = r.collided;
  m.collision_time = r.collided ? r.driven_time : -1;
  m.other_class = r.other_class;
  m.other_parked = r.other_parked;
  m.other_hazard = r.other_hazard;
  m.seen_by = seen_by(r);
  m.route_done = r.route_done;
  m.completion_time = r.completion_time;
  m.progress = r.progress;
  m.expert_progress = expert.progress;
  m.progress_ratio = expert.progress < 1.0 ? 1.0 : r.progress / expert.progress;
  m.distance = r.distance;
  m.red_lights = r.red_lights;
  m.min_ttc = r.min_ttc;
  m.hard_brakes = r.hard_brakes;
  m.max_decel = r.max_decel;
  m.max_accel = r.max_accel;
  m.max_abs_jerk = r.max_abs_jerk;
  m.max_lateral_accel = r.max_lateral_accel;
  m.comfortable = r.max_accel <= kComfortMaxAccel && r.max_decel <= kComfortMaxDecel &&
                  r.max_lateral_accel <= kComfortMaxLateral && r.max_abs_jerk <= kComfortMaxJerk;
  m.plans = r.plans;
  m.invalid_plans = r.invalid_plans;
  m.open_loop = open_loop;
  m.score = closed_loop_score(m);
  return m;
}

Planner with_open_loop(Planner planner, OpenLoopFigures* figures) {
  Planner expert = expert_planner();
  return [planner = std::move(planner), expert = std::move(expert),
          figures](const PlannerInput& in) -> std::optional<Plan> {
    std::optional<Plan> p = planner(in);
    if (p && !p->waypoints.empty()) {
      const std::optional<Plan> e = expert(in);
      const double a = l2_at(*p, *e, 1.0), b = l2_at(*p, *e, 2.0), c = l2_at(*p, *e, 3.0);
      if (std::isfinite(a) && std::isfinite(b) && std::isfinite(c)) {
        ++figures->ticks;
        figures->l2_1s += a;
        figures->l2_2s += b;
        figures->l2_3s += c;
      }
    }
    return p;
  };
}

void finish_open_loop(OpenLoopFigures& f) {
  if (f.ticks == 0) {
    f.l2_1s = f.l2_2s = f.l2_3s = kNaN;
    return;
  }
  f.l2_1s /= f.ticks;
  f.l2_2s /= f.ticks;
  f.l2_3s /= f.ticks;
}

Interval bootstrap_ratio(const std::vector<double>& num, const std::vector<double>& den,
                         int resamples, std::uint64_t seed) {
  if (num.empty() || num.size() != den.size() || resamples < 1)
    throw std::invalid_argument("bootstrap_ratio: needs equal non-empty inputs and resamples >= 1");
  auto ratio = [](double n, double d) { return d > 0 ? n / d : kNaN; };
  double sn = 0, sd = 0;
  for (std::size_t i = 0; i < num.size(); ++i) {
    sn += num[i];
    sd += den[i];
  }
  Interval out;
  out.mean = ratio(sn, sd);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, num.size() - 1);
  std::vector<double> draws;
  draws.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    double n = 0, d = 0;
    for (std::size_t k = 0; k < num.size(); ++k) {
      const std::size_t i = pick(rng);
      n += num[i];
      d += den[i];
    }
    const double v = ratio(n, d);
    if (std::isfinite(v)) draws.push_back(v);
  }
  if (draws.empty()) return {out.mean, kNaN, kNaN};
  out.lo = seal::metrics::quantile(draws, 0.025);
  out.hi = seal::metrics::quantile(draws, 0.975);
  return out;
}

ArmSummary summarise(const std::vector<EpisodeMetrics>& e, int resamples, std::uint64_t seed) {
  if (e.empty()) throw std::invalid_argument("summarise: no episodes");
  ArmSummary s;
  s.arm = e.front().arm;
  s.episodes = static_cast<int>(e.size());
  const auto collided = column(e, [](const auto& m) { return m.collided; });
  s.collision_rate = mean_interval(collided, resamples, seed);
  s.collisions_per_km = bootstrap_ratio(
      collided, column(e, [](const auto& m) { return m.distance / 1000.0; }), resamples, seed);
  s.score = mean_interval(column(e, [](const auto& m) { return m.score; }), resamples, seed);
  s.progress_ratio = mean_interval(
      column(e, [](const auto& m) { return std::min(m.progress_ratio, 2.0); }), resamples, seed);
  s.completion_rate =
      mean_interval(column(e, [](const auto& m) { return m.route_done; }), resamples, seed);
  s.red_light_rate =
      mean_interval(column(e, [](const auto& m) { return m.red_lights > 0; }), resamples, seed);
  s.hard_brakes =
      mean_interval(column(e, [](const auto& m) { return m.hard_brakes; }), resamples, seed);
  s.ttc_below_bound = mean_interval(
      column(e, [](const auto& m) { return m.min_ttc < kScoreMinTtc; }), resamples, seed);
  s.comfortable =
      mean_interval(column(e, [](const auto& m) { return m.comfortable; }), resamples, seed);
  s.invalid_plans =
      bootstrap_ratio(column(e, [](const auto& m) { return m.invalid_plans; }),
                      column(e, [](const auto& m) { return m.plans; }), resamples, seed);
  std::vector<double> l2, ticks;
  for (const auto& m : e) {
    if (m.open_loop.ticks == 0 || !std::isfinite(m.open_loop.l2_3s)) continue;
    l2.push_back(m.open_loop.l2_3s * m.open_loop.ticks);
    ticks.push_back(m.open_loop.ticks);
  }
  s.l2_3s = l2.empty() ? Interval{kNaN, kNaN, kNaN} : bootstrap_ratio(l2, ticks, resamples, seed);
  for (const auto& m : e) {
    if (!m.collided) continue;
    ++s.collisions_by_class[m.other_class];
    ++s.collisions_seen_by[m.seen_by];
    s.hazard_collisions += m.other_hazard;
  }
  return s;
}

PairedDifference paired_difference(const std::vector<EpisodeMetrics>& a,
                                   const std::vector<EpisodeMetrics>& b, int resamples,
                                   std::uint64_t seed) {
  if (a.empty() || a.size() != b.size())
    throw std::invalid_argument("paired_difference: needs the same non-empty episodes");
  PairedDifference d;
  d.a = a.front().arm;
  d.b = b.front().arm;
  d.episodes = static_cast<int>(a.size());
  std::vector<double> dc, ds, dp;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].episode != b[i].episode)
      throw std::invalid_argument("paired_difference: episode lists differ");
    dc.push_back(static_cast<double>(b[i].collided) - static_cast<double>(a[i].collided));
    ds.push_back(b[i].score - a[i].score);
    dp.push_back(std::min(b[i].progress_ratio, 2.0) - std::min(a[i].progress_ratio, 2.0));
  }
  d.collision_rate = mean_interval(dc, resamples, seed);
  d.score = mean_interval(ds, resamples, seed);
  d.progress_ratio = mean_interval(dp, resamples, seed);
  return d;
}

nlohmann::json run_json(const ClosedLoopConfig& c, int done) {
  return {{"name", c.name},
          {"clock", c.clock},
          {"complete", done == c.episodes},
          {"episodes_planned", c.episodes},
          {"episodes_done", done},
          {"world_seed", c.world_seed},
          {"hidden_hazards", c.hidden_hazards},
          {"hidden_only", c.hidden_only},
          {"hazard_present", c.hazard_present},
          {"hazard_reacts", c.hazard_reacts},
          {"jaywalkers", c.jaywalkers},
          {"duration_s", c.duration_s},
          {"plan_hz", c.plan_hz},
          {"camera", std::to_string(c.camera_width) + "x" + std::to_string(c.camera_height)},
          {"weather", c.weather},
          {"objects_link",
           {{"delay_ms", c.objects_delay_ms},
            {"loss", c.objects_loss},
            {"staleness_ms", c.objects_staleness_ms}}},
          {"score_formula",
           "[no collision] * [no red light] * [progress_ratio >= 0.2] * (5 min(1, progress_ratio) "
           "+ 5 [min TTC >= 0.95 s] + 2 [comfortable]) / 12"}};
}

nlohmann::json to_json(const EpisodeMetrics& m) {
  return {{"episode", m.episode},
          {"arm", m.arm},
          {"layout", m.layout},
          {"intention", m.intention},
          {"hidden_hazard", m.hidden_hazard},
          {"collided", m.collided},
          {"collision_time_s", jnum(m.collision_time)},
          {"other_class", m.other_class},
          {"other_parked", m.other_parked},
          {"other_hazard", m.other_hazard},
          {"seen_by", m.seen_by},
          {"route_done", m.route_done},
          {"completion_time_s", jnum(m.completion_time)},
          {"progress_m", m.progress},
          {"expert_progress_m", m.expert_progress},
          {"progress_ratio", m.progress_ratio},
          {"distance_m", m.distance},
          {"red_lights", m.red_lights},
          {"min_ttc_s", jnum(m.min_ttc)},
          {"hard_brakes", m.hard_brakes},
          {"max_decel", m.max_decel},
          {"max_accel", m.max_accel},
          {"max_abs_jerk", m.max_abs_jerk},
          {"max_lateral_accel", m.max_lateral_accel},
          {"comfortable", m.comfortable},
          {"plans", m.plans},
          {"invalid_plans", m.invalid_plans},
          {"open_loop",
           {{"ticks", m.open_loop.ticks},
            {"l2_1s", jnum(m.open_loop.l2_1s)},
            {"l2_2s", jnum(m.open_loop.l2_2s)},
            {"l2_3s", jnum(m.open_loop.l2_3s)}}},
          {"score", m.score}};
}

nlohmann::json to_json(const ArmSummary& s) {
  return {{"arm", s.arm},
          {"episodes", s.episodes},
          {"collision_rate", interval_json(s.collision_rate)},
          {"collisions_per_km", interval_json(s.collisions_per_km)},
          {"score", interval_json(s.score)},
          {"progress_ratio", interval_json(s.progress_ratio)},
          {"completion_rate", interval_json(s.completion_rate)},
          {"red_light_rate", interval_json(s.red_light_rate)},
          {"hard_brakes_per_episode", interval_json(s.hard_brakes)},
          {"ttc_below_bound_rate", interval_json(s.ttc_below_bound)},
          {"comfortable_rate", interval_json(s.comfortable)},
          {"invalid_plan_share", interval_json(s.invalid_plans)},
          {"open_loop_l2_3s", interval_json(s.l2_3s)},
          {"collisions_by_class", s.collisions_by_class},
          {"collisions_seen_by", s.collisions_seen_by},
          {"hazard_collisions", s.hazard_collisions}};
}

nlohmann::json to_json(const PairedDifference& d) {
  return {{"a", d.a},
          {"b", d.b},
          {"episodes", d.episodes},
          {"collision_rate", interval_json(d.collision_rate)},
          {"score", interval_json(d.score)},
          {"progress_ratio", interval_json(d.progress_ratio)}};
}

std::string episode_csv_header() {
  return "episode,arm,layout,intention,hidden_hazard,collided,collision_time_s,other_class,"
         "other_parked,seen_by,route_done,completion_time_s,progress_m,expert_progress_m,"
         "progress_ratio,distance_m,red_lights,min_ttc_s,hard_brakes,max_decel,max_accel,"
         "max_abs_jerk,max_lateral_accel,comfortable,plans,invalid_plans,ol_ticks,ol_l2_1s,"
         "ol_l2_2s,ol_l2_3s,score,other_hazard\n";
}

std::string episode_csv_row(const EpisodeMetrics& m) {
  std::string s =
      std::to_string(m.episode) + ',' + m.arm + ',' + m.layout + ',' + m.intention + ',' +
      (m.hidden_hazard ? "1" : "0") + ',' + (m.collided ? "1" : "0") + ',' + num(m.collision_time) +
      ',' + m.other_class + ',' + (m.other_parked ? "1" : "0") + ',' + m.seen_by + ',' +
      (m.route_done ? "1" : "0") + ',' + num(m.completion_time) + ',' + num(m.progress) + ',' +
      num(m.expert_progress) + ',' + num(m.progress_ratio) + ',' + num(m.distance) + ',' +
      std::to_string(m.red_lights) + ',' + num(m.min_ttc) + ',' + std::to_string(m.hard_brakes) +
      ',' + num(m.max_decel) + ',' + num(m.max_accel) + ',' + num(m.max_abs_jerk) + ',' +
      num(m.max_lateral_accel) + ',' + (m.comfortable ? "1" : "0") + ',' + std::to_string(m.plans) +
      ',' + std::to_string(m.invalid_plans) + ',' + std::to_string(m.open_loop.ticks) + ',' +
      num(m.open_loop.l2_1s) + ',' + num(m.open_loop.l2_2s) + ',' + num(m.open_loop.l2_3s) + ',' +
      num(m.score) + ',' + (m.other_hazard ? "1" : "0");
  return s + '\n';
}

std::string tick_csv_header() {
  return "episode,arm,t_s,x,y,yaw,v,a,yaw_rate,planned,plan_valid,ttc_s,route_progress_m,"
         "red_light\n";
}

std::string tick_csv_rows(int episode, const std::string& arm, const EpisodeResult& r) {
  std::string out;
  const std::string prefix = std::to_string(episode) + ',' + arm + ',';
  for (const TickRecord& t : r.ticks) {
    out += prefix + num(t.t) + ',' + num(t.ego.pose.x) + ',' + num(t.ego.pose.y) + ',' +
           num(t.ego.pose.yaw) + ',' + num(t.ego.v) + ',' + num(t.ego.a) + ',' +
           num(t.ego.yaw_rate) + ',' + (t.planned ? "1" : "0") + ',' + (t.plan_valid ? "1" : "0") +
           ',' + num(t.ttc) + ',' + num(t.route_progress) + ',' + (t.red_light ? "1" : "0") + '\n';
  }
  return out;
}

}  // namespace seal::closedloop
