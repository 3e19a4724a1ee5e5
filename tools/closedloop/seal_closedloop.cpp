// seal-closedloop: a closed-loop evaluation in process (lockstep, no DDS): every arm of an
// evaluation file drives the same generated worlds; per-episode metrics go to episodes.csv as
// they are measured, the aggregates with bootstrap intervals to results.json
// (docs/closed-loop.md). Ctrl-C stops after the current episode and writes partial results.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "seal/closedloop/config.hpp"
#include "seal/closedloop/evaluation.hpp"
#include "seal/closedloop/model_planner.hpp"
#include "seal/closedloop/planners.hpp"
#include "seal/closedloop/replay.hpp"
#include "seal/closedloop/safety.hpp"
#include "seal/closedloop/worlds.hpp"
#include "seal/common/cli.hpp"
#include "seal/common/files.hpp"
#include "seal/model/planner.hpp"

namespace {
using namespace seal::closedloop;
namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct Args {
  std::string config;
  std::vector<std::string> set;
  std::string out;
  int episodes = 0;
  bool ticks = false;
  bool quiet = false;
  int replay = 0;  // --replay: episodes recorded for replay.html
};

// Wall time and the loop's shares, per arm.
struct ArmTiming {
  double wall_ms = 0, render_ms = 0, plan_ms = 0, step_ms = 0, model_ms = 0, driven_s = 0;
};

class Evaluation {
 public:
  Evaluation(ClosedLoopConfig c, const Args& a) : c_(std::move(c)), a_(a) {
    if (a_.episodes > 0) c_.episodes = a_.episodes;
    if (!a_.out.empty()) c_.out_dir = a_.out;
    eo_ = episode_options(c_);
    eo_.record_ticks = a_.ticks;
    wo_ = world_set_options(c_);
    for (Arm arm : c_.arms) {
      if (model_arm(arm)) needs_model_ = true;
    }
  }

  // Loads the model (bad file: an error before anything runs) and opens the output files.
  void prepare() {
    if (needs_model_) {
      if (!fs::exists(c_.model))
        throw seal::common::LocatedError(c_.file, 0, 0, "model", "no such model file: " + c_.model);
      model_ = std::make_unique<seal::model::Planner>(seal::model::PlannerOptions{
          .model_path = c_.model, .device = seal::model::Device::kCpu, .threads = c_.threads});
    }
    seal::common::create_folder(c_.out_dir, "the results folder (out_dir / --out)");
    episodes_csv_.open(fs::path(c_.out_dir) / "episodes.csv");
    episodes_csv_ << episode_csv_header();
    if (a_.ticks) {
      ticks_csv_.open(fs::path(c_.out_dir) / "ticks.csv");
      ticks_csv_ << tick_csv_header();
    }
  }

  int run() {
    prepare();
    const auto t0 = std::chrono::steady_clock::now();
    int done = 0;
    for (int i = 0; i < c_.episodes && !g_stop; ++i) {
      play(i);
      done = i + 1;
      progress(done, t0);
    }
    write_results(done);
    print_table();
    write_replay();
    return g_stop ? 130 : 0;
  }

 private:
  static bool model_arm(Arm arm) {
    return arm == Arm::kPlanner || arm == Arm::kVehicleOnly || arm == Arm::kVehicleOnlySafety ||
           arm == Arm::kObjectsSafety || arm == Arm::kCooperativeSafety;
  }

  Planner planner_for(Arm arm, int episode, ModelPlannerStats* stats, SafetyStats* safety) {
    const RsuObjectLink link{
        .delay = c_.objects_delay_ms / 1000,
        .loss = c_.objects_loss,
        .staleness = c_.objects_staleness_ms / 1000,
        .seed = c_.world_seed * 1000003ull + static_cast<std::uint64_t>(episode)};
    switch (arm) {
      case Arm::kPlanner: return model_planner(*model_, {.use_rsu = true}, stats);
      case Arm::kVehicleOnly: return model_planner(*model_, {.use_rsu = false}, stats);
      case Arm::kVehicleOnlySafety:
        return with_safety(model_planner(*model_, {.use_rsu = false}, stats),
                           {.vehicle = true, .rsu = false}, {}, safety);
      case Arm::kObjectsSafety:
        return with_safety(model_planner(*model_, {.use_rsu = false}, stats),
                           {.vehicle = true, .rsu = true}, {}, safety, link);
      case Arm::kCooperativeSafety:
        return with_safety(model_planner(*model_, {.use_rsu = true}, stats),
                           {.vehicle = true, .rsu = true}, {}, safety, link);
      case Arm::kConstantVelocity: return constant_velocity_planner();
      case Arm::kExpert: return expert_planner();
    }
    return expert_planner();
  }

  // Every arm on world i; the expert first (the reference of route progress).
  void play(int i) {
    const EpisodeWorld ew = episode_world(wo_, i);
    const seal::scenarios::World world(ew.config, ew.world_seed);
    std::map<Arm, EpisodeResult> results;
    std::map<Arm, OpenLoopFigures> open_loop;
    std::vector<Arm> order{Arm::kExpert};
    for (Arm arm : c_.arms)
      if (arm != Arm::kExpert) order.push_back(arm);
    EpisodeOptions eo = eo_;  // --replay: the first episodes also keep their scene
    if (i < a_.replay) eo.record_scene = eo.record_ticks = true;
    for (Arm arm : order) {
      ModelPlannerStats stats;
      Planner p = planner_for(arm, i, &stats, &safety_[arm]);
      if (model_arm(arm)) p = with_open_loop(std::move(p), &open_loop[arm]);
      const auto t = std::chrono::steady_clock::now();
      results[arm] = run_episode(world, p, eo);
      ArmTiming& tm = timing_[arm];
      tm.wall_ms +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
      tm.render_ms += results[arm].render_ms;
      tm.plan_ms += results[arm].plan_ms;
      tm.step_ms += results[arm].step_ms;
      tm.model_ms += stats.model_ms;
      tm.driven_s += results[arm].driven_time;
      finish_open_loop(open_loop[arm]);
    }
    Replayed* kept =
        i < a_.replay ? &replays_.emplace_back(Replayed{i, world.map(), {}, {}}) : nullptr;
    for (Arm arm : c_.arms) {
      const EpisodeMetrics m = episode_metrics(i, arm_name(arm), ew.config, results[arm],
                                               results[Arm::kExpert], open_loop[arm]);
      metrics_[arm].push_back(m);
      episodes_csv_ << episode_csv_row(m);
      if (a_.ticks) ticks_csv_ << tick_csv_rows(i, arm_name(arm), results[arm]);
      if (kept) kept->metrics[arm] = m;
    }
    if (kept) kept->results = std::move(results);
    episodes_csv_.flush();
    if (a_.ticks) ticks_csv_.flush();
  }

  // --replay: the kept episodes as <out_dir>/replay.html (after Ctrl-C, those done).
  void write_replay() const {
    if (a_.replay == 0) return;
    std::vector<ReplayEpisode> episodes;
    for (const Replayed& r : replays_) {
      ReplayEpisode& e = episodes.emplace_back(ReplayEpisode{
          .episode = r.episode, .map = &r.map, .arms = {}, .expert = &r.results.at(Arm::kExpert)});
      for (Arm arm : c_.arms)
        e.arms.push_back({arm_name(arm), &r.results.at(arm), &r.metrics.at(arm)});
    }
    const fs::path file = fs::path(c_.out_dir) / "replay.html";
    seal::common::write_file_atomic(file, replay_html(c_.name + " (closed-loop replay)", episodes));
    std::printf("replay: %s (%zu episodes)\n", file.c_str(), episodes.size());
  }

  void progress(int done, std::chrono::steady_clock::time_point t0) const {
    if (a_.quiet) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string line;
    for (Arm arm : c_.arms) {
      int hits = 0;
      for (const auto& m : metrics_.at(arm)) hits += m.collided;
      line += std::string("  ") + arm_name(arm) + " " + std::to_string(hits);
    }
    std::fprintf(stderr, "[%d/%d] %.0f s, eta %.0f s; collisions:%s\n", done, c_.episodes, s,
                 s / done * (c_.episodes - done), line.c_str());
  }

  nlohmann::json timing_json() const {
    nlohmann::json t = nlohmann::json::object();
    for (const auto& [arm, tm] : timing_) {
      t[arm_name(arm)] = {{"wall_s", tm.wall_ms / 1000},
                          {"driven_s", tm.driven_s},
                          {"real_time_factor", tm.driven_s / std::max(tm.wall_ms / 1000, 1e-9)},
                          {"render_share", tm.render_ms / std::max(tm.wall_ms, 1e-9)},
                          {"plan_share", tm.plan_ms / std::max(tm.wall_ms, 1e-9)},
                          {"model_share", tm.model_ms / std::max(tm.wall_ms, 1e-9)},
                          {"controller_world_share", tm.step_ms / std::max(tm.wall_ms, 1e-9)}};
    }
    return t;
  }

  void write_results(int done) {
    nlohmann::json arms = nlohmann::json::array(), diffs = nlohmann::json::array(),
                   episodes = nlohmann::json::array();
    if (done > 0) {
      for (Arm arm : c_.arms) {
        summaries_.emplace_back(arm, summarise(metrics_[arm], c_.bootstrap, c_.world_seed));
        arms.push_back(to_json(summaries_.back().second));
        if (safety_.count(arm) && safety_[arm].checks > 0)
          arms.back()["safety"] = {{"checks", safety_[arm].checks},
                                   {"interventions", safety_[arm].interventions},
                                   {"rsu_interventions", safety_[arm].rsu_interventions},
                                   {"rsu_lists_lost", safety_[arm].rsu_lists_lost},
                                   {"rsu_ticks_without_list", safety_[arm].rsu_ticks_without_list}};
        for (const auto& m : metrics_[arm]) episodes.push_back(to_json(m));
      }
      for (const auto& [a, b] :
           std::vector<std::pair<Arm, Arm>>{{Arm::kVehicleOnly, Arm::kPlanner},
                                            {Arm::kVehicleOnlySafety, Arm::kObjectsSafety},
                                            {Arm::kVehicleOnly, Arm::kObjectsSafety},
                                            {Arm::kVehicleOnlySafety, Arm::kCooperativeSafety},
                                            {Arm::kPlanner, Arm::kCooperativeSafety},
                                            {Arm::kConstantVelocity, Arm::kPlanner},
                                            {Arm::kExpert, Arm::kPlanner}}) {
        if (metrics_.count(a) && metrics_.count(b))
          diffs.push_back(
              to_json(paired_difference(metrics_[a], metrics_[b], c_.bootstrap, c_.world_seed)));
      }
    }
    nlohmann::json block = run_json(c_, done);
    block["config"] = c_.file;
    block["model"] = needs_model_ ? c_.model : "";
    block["arms"] = arms;
    block["differences"] = diffs;
    block["timing"] = timing_json();
    block["episodes"] = episodes;
    const nlohmann::json j = {{"closed_loop", block}};
    seal::common::write_file_atomic(fs::path(c_.out_dir) / "results.json", j.dump(2) + "\n");
  }

  void print_table() const {
    std::printf("%-20s %8s %22s %22s %22s %16s\n", "arm", "episodes", "collision rate [95% CI]",
                "score [95% CI]", "progress/expert", "real time");
    for (const auto& [arm, s] : summaries_) {
      const ArmTiming& tm = timing_.at(arm);
      std::printf(
          "%-20s %8d  %5.3f [%5.3f, %5.3f]  %5.3f [%5.3f, %5.3f]  %5.3f [%5.3f, %5.3f] %14.1fx\n",
          s.arm.c_str(), s.episodes, s.collision_rate.mean, s.collision_rate.lo,
          s.collision_rate.hi, s.score.mean, s.score.lo, s.score.hi, s.progress_ratio.mean,
          s.progress_ratio.lo, s.progress_ratio.hi,
          tm.driven_s / std::max(tm.wall_ms / 1000, 1e-9));
    }
    std::printf("results: %s\n", (fs::path(c_.out_dir) / "results.json").c_str());
  }

  ClosedLoopConfig c_;
  const Args& a_;
  EpisodeOptions eo_;
  WorldSetOptions wo_;
  bool needs_model_ = false;
  std::unique_ptr<seal::model::Planner> model_;
  std::ofstream episodes_csv_, ticks_csv_;
  std::map<Arm, std::vector<EpisodeMetrics>> metrics_;
  std::map<Arm, ArmTiming> timing_;
  std::vector<std::pair<Arm, ArmSummary>> summaries_;
  std::map<Arm, SafetyStats> safety_;
  // --replay: the first episodes' map, results (with their scene) and metrics.
  struct Replayed {
    int episode = 0;
    seal::scenarios::WorldMap map;
    std::map<Arm, EpisodeResult> results;
    std::map<Arm, EpisodeMetrics> metrics;
  };
  std::vector<Replayed> replays_;
};

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{
      "seal-closedloop: a closed-loop evaluation (lockstep, in process): every arm of CONFIG "
      "drives the same generated worlds; writes episodes.csv, results.json (and ticks.csv) to "
      "the evaluation's out_dir"};
  app.add_option("config", a.config,
                 "closed-loop evaluation file (schemas/closed-loop.schema.json)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", a.set, "override a field: key=value (repeatable)");
  app.add_option("--out", a.out, "results folder (overrides out_dir)");
  app.add_option("--episodes", a.episodes, "number of episodes (overrides episodes)")
      ->check(CLI::Range(1, 100000));
  app.add_flag("--ticks", a.ticks, "also write ticks.csv (one row per world step)");
  app.add_flag("--quiet", a.quiet, "no progress lines on stderr");
  app.add_option("--replay", a.replay,
                 "also write replay.html: a self-contained bird's-eye replay of the first N "
                 "episodes (every arm, the expert's ego as a ghost, who each camera saw, the "
                 "plans); those episodes keep every world step in memory (default 0: none)")
      ->check(CLI::Range(0, 100000));
  if (const auto rc = seal::common::parse_cli(app, argc, argv, "seal-closedloop")) return *rc;
  return seal::common::run_reporting<seal::model::CheckpointError>("seal-closedloop", [&] {
    Evaluation ev(load_closed_loop_config(a.config, a.set), a);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    return ev.run();
  });
}
