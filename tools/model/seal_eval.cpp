// seal-eval: offline evaluation of a SEAL model on SPD folders. Runs the Planner (the same code
// path as the vehicle agent) on every sample, scores it with seal::metrics (L2 l2_at / l2_avg,
// collision col_at / col_any at 2.5 / 3.5 / 4.5 s), evaluates the constant-velocity baseline on
// the same frames, prints the paper-style tables and writes the results JSON (docs/design.md)
// (baseline under baselines.constant_velocity) plus a per-frame CSV. Written atomically, also
// on SIGINT / SIGTERM with the frames evaluated so far. For a model with a hazard token it also
// scores the RSU hazard map the token read (the model's own head, --oracle-hazard-map or
// --hazard-maps) as a frame detector of the hidden hazard: ROC AUC of the map's largest cell
// against "the expert yields within 5 s to a road user only the RSU camera sees now" (sidecar
// future_yield_hidden == 2), over the frames whose sidecar says either way. Frames whose image
// (or semantic map) cannot be read or decoded are dropped before planning and counted by reason
// in the JSON (dropped_frames) and on stderr, with the first few file names.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hazard_maps.hpp"
#include "seal/common/cli.hpp"
#include "seal/common/files.hpp"
#include "seal/metrics/compare.hpp"
#include "seal/metrics/planning.hpp"
#include "seal/metrics/summary.hpp"
#include "seal/model/planner.hpp"
#include "seal/model/text_tokenizer.hpp"
#include "spd_dataset.hpp"

namespace {

namespace fs = std::filesystem;
namespace sm = seal::model;
namespace mt = seal::metrics;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

// The folder of an output file, created before any frame is evaluated: a path that cannot be
// written fails at once, not after the evaluation.
void create_output_folder(const std::string& path, const char* option) {
  if (path.empty()) return;
  if (const auto parent = fs::path(path).parent_path(); !parent.empty())
    seal::common::create_folder(parent, std::string("the folder of ") + option);
}

// Writes atomically (also on SIGINT / SIGTERM) into a folder create_output_folder made.
void write_atomic(const std::string& path, const std::string& text) {
  seal::common::write_file_atomic(path, text);
}

std::vector<mt::Pose2> poses(const sm::Trajectory& t) {
  std::vector<mt::Pose2> p;
  for (const auto& w : t) p.push_back({w.x, w.y, w.yaw});
  return p;
}

double get(const nlohmann::json& j, const char* a, const char* h) {
  return j.contains(a) && j[a].contains(h) ? j[a][h].get<double>() : std::nan("");
}

using seal::model::tools::map_key;
using seal::model::tools::read_hazard_maps;

void print_tables(const std::string& name, const nlohmann::json& overall,
                  const nlohmann::json& by_weather) {
  auto row = [](const std::string& label, const nlohmann::json& b) {
    const double a25 = get(b, "l2_avg", "2.5"), a35 = get(b, "l2_avg", "3.5"),
                 a45 = get(b, "l2_avg", "4.5");
    std::printf(
        "| %-22s | %6lld | %.4f / %.4f / %.4f | %.4f | %.4f / %.4f / %.4f | %.4f / %.4f / %.4f | "
        "%.2f / %.2f / %.2f |\n",
        label.c_str(), static_cast<long long>(b.value("frames", 0)), a25, a35, a45,
        (a25 + a35 + a45) / 3.0, get(b, "l2_at", "2.5"), get(b, "l2_at", "3.5"),
        get(b, "l2_at", "4.5"), 100 * get(b, "col_any", "2.5"), 100 * get(b, "col_any", "3.5"),
        100 * get(b, "col_any", "4.5"), 100 * get(b, "col_at", "2.5"),
        100 * get(b, "col_at", "3.5"), 100 * get(b, "col_at", "4.5"));
  };
  std::printf("\n%s\n", name.c_str());
  std::printf(
      "| %-22s | %6s | l2_avg 2.5/3.5/4.5 s [m] | avg    | l2_at 2.5/3.5/4.5 s [m]  | col_any "
      "2.5/3.5/4.5 [%%] | col_at [%%]         |\n",
      "split", "frames");
  std::printf("|---|---|---|---|---|---|---|\n");
  row("overall", overall);
  for (const char* w : {"normal", "snow", "fog"})
    if (by_weather.contains(w)) row(w, by_weather[w]);
}

namespace tools = seal::model::tools;

// The command line.
struct Options {
  std::string checkpoint, json_path, csv_path, device = "cpu", label_source = "oracle",
                                               infra = "image";
  std::vector<std::string> data;
  int threads = 1;
  std::size_t max_samples = 0;
  bool quiet = false;
  bool oracle_map = false;
  std::string maps_in, maps_out;
  int world_folds = 0, fold = -1;
  std::string split;  // FILE:NAME of an official split file (seal::scenarios::read_split)
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--checkpoint", o.checkpoint,
                 "Model file: seal-train checkpoint or TorchScript module")
      ->required();
  app.add_option("--data", o.data,
                 "SPD folder(s) to evaluate on (all sequences: normal, snow, fog)")
      ->required();
  app.add_option("--json", o.json_path,
                 "Write the results JSON (docs/design.md, results format) here");
  app.add_option("--csv", o.csv_path,
                 "Write one row per frame here (default: next to --json as frames.csv)");
  app.add_option("--device", o.device, "auto, cpu or cuda")
      ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  app.add_option("--threads", o.threads, "LibTorch threads (and image decoding workers)")
      ->check(CLI::Range(1, 256));
  app.add_option("--label-source", o.label_source,
                 "Scenario label fed to GMSAA: oracle (dataset label), descriptor (the RSU "
                 "descriptor's label; "
                 "offline it equals the dataset label), predicted (GMSAA's own argmax)")
      ->check(CLI::IsMember({"oracle", "descriptor", "predicted"}));
  app.add_option(
         "--infra", o.infra,
         "How the infrastructure view reaches the planner: image, tokens-fp16, tokens-int8 (the "
         "RSU's "
         "VisualTokens), or none (every frame planned as if the infrastructure frame were lost)")
      ->check(CLI::IsMember({"image", "tokens-fp16", "tokens-int8", "none"}));
  app.add_flag("--oracle-hazard-map", o.oracle_map,
               "Diagnostic: the model's hazard token reads the dataset's hazard-cell targets "
               "(where the RSU camera "
               "shows whom the expert yields to that only the RSU sees) instead of its own cell "
               "head; needs a model "
               "with hazard_token and --infra image");
  app.add_option("--hazard-maps", o.maps_in,
                 "Diagnostic: the model's hazard token reads these maps (CSV as written by "
                 "--hazard-maps-out, "
                 "e.g. another model's RSU hazard head) instead of its own cell head; every frame "
                 "must be in it; "
                 "needs a model with hazard_token and --infra image; not with --oracle-hazard-map")
      ->check(CLI::ExistingFile);
  app.add_option("--hazard-maps-out", o.maps_out,
                 "Write the hazard-cell map each frame's hazard token read "
                 "(sequence,frame,m0..m{T-1}; zeros where "
                 "the RSU view is missing); needs a model with hazard_token");
  app.add_option("--max-samples", o.max_samples,
                 "Evaluate at most this many samples (evenly spaced; 0 = all)");
  auto* folds_opt =
      app.add_option(
             "--world-folds", o.world_folds,
             "Cross-fitting: deal the folders' worlds into this many folds (as seal-train's "
             "data.world_folds) and evaluate only the frames of --fold")
          ->check(CLI::Range(2, 1000));
  auto* fold_opt = app.add_option("--fold", o.fold,
                                  "With --world-folds: the fold to evaluate (0-based; the worlds a "
                                  "seal-train run with data.leave_out_fold = this never saw)")
                       ->check(CLI::NonNegativeNumber);
  folds_opt->needs(fold_opt);
  fold_opt->needs(folds_opt);
  app.add_option("--split", o.split,
                 "Evaluate only the sequences of one split of an official split file, FILE:NAME "
                 "(e.g. cooperative-split-data-spd.json:val; its batch_split lists, docs/world.md)")
      ->check([](const std::string& v) {
        try {
          (void)seal::scenarios::parse_split_spec(v);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
  app.add_flag("--quiet", o.quiet, "No progress output");
}

// The combinations of the hazard-map options and the model that cannot run; prints why.
bool hazard_options_ok(const Options& o, const sm::PlannerInfo& info) {
  if ((!o.maps_in.empty() || !o.maps_out.empty()) && !info.hazard_token) {
    std::cerr << "seal-eval: --hazard-maps / --hazard-maps-out: " << o.checkpoint
              << " has no hazard token (hazard_token)\n";
    return false;
  }
  if (!o.maps_in.empty() && (o.oracle_map || o.infra != "image")) {
    std::cerr << "seal-eval: --hazard-maps needs --infra image and cannot be combined with "
                 "--oracle-hazard-map\n";
    return false;
  }
  if (o.oracle_map && !info.hazard_token) {
    std::cerr << "seal-eval: --oracle-hazard-map: " << o.checkpoint
              << " has no hazard token (hazard_token)\n";
    return false;
  }
  if (o.oracle_map && o.infra != "image") {
    std::cerr << "seal-eval: --oracle-hazard-map needs --infra image (the map counts where the "
                 "view is present)\n";
    return false;
  }
  return true;
}

// Each frame's row of --hazard-maps, looked up once before planning; false (and why printed)
// when a frame has none.
bool lookup_maps(const Options& o, const std::map<std::string, std::vector<float>>& given,
                 const tools::LoadedSet& set, std::vector<const std::vector<float>*>& frame_maps) {
  std::size_t missing = 0;
  std::string first;
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    const auto it = given.find(map_key(set.samples[i].sequence_id, set.meta[i].vehicle_frame_id));
    frame_maps.push_back(it == given.end() ? nullptr : &it->second);
    if (it == given.end() && missing++ == 0)
      first = "sequence " + set.samples[i].sequence_id + ", frame " + set.meta[i].vehicle_frame_id;
  }
  if (missing == 0) return true;
  std::cerr << "seal-eval: --hazard-maps " << o.maps_in << " has no row for " << first << " ("
            << missing << " of " << set.samples.size() << " frames missing)\n";
  return false;
}

// What the evaluation collects frame by frame.
struct Results {
  mt::Summary model_summary, cv_summary;
  std::ostringstream csv, maps_csv;
  std::size_t failures = 0, label_correct = 0, evaluated = 0, cut = 0;
  // Frames dropped before planning (an image or map failed; tools::LoadedSet), by reason.
  std::size_t dropped = 0;
  std::map<std::string, std::size_t> dropped_by_reason;
  std::vector<std::string> dropped_examples;
  // The hazard map the token read, as a frame detector (see the file comment).
  std::vector<double> map_scores;
  std::vector<bool> map_marked;
};

// Plans frame `i` and scores it with the constant-velocity baseline beside it.
void evaluate_frame(const Options& o, sm::Planner& planner, const tools::LoadedSet& set,
                    std::size_t i, const std::vector<const std::vector<float>*>& frame_maps,
                    const std::vector<float>& no_hazard, sm::LabelSource source, Results& res) {
  const auto& info = planner.info();
  const auto& s = set.samples[i];
  const auto& meta = set.meta[i];
  sm::PlanInput in;
  in.vehicle = {s.vehicle.rgb.data(), s.vehicle.height, s.vehicle.width};
  sm::VisualTokens tokens;
  if (!s.infra.empty() && o.infra == "image")
    in.infra_image = sm::ImageView{s.infra.rgb.data(), s.infra.height, s.infra.width};
  if (!s.infra.empty() && (o.infra == "tokens-fp16" || o.infra == "tokens-int8")) {
    tokens = planner.encode_view(
        {s.infra.rgb.data(), s.infra.height, s.infra.width},
        o.infra == "tokens-int8" ? sm::TokenDType::kInt8 : sm::TokenDType::kFloat16);
    in.infra_tokens = &tokens;
  }
  if (o.oracle_map)
    in.hazard_map = s.infra_hazard_cells.empty() ? &no_hazard : &s.infra_hazard_cells;
  if (!frame_maps.empty()) in.hazard_map = frame_maps[i];
  in.description = s.description;
  if (info.text_max_tokens > 0 && sm::TextTokenizer::split(s.description).size() + 1 >
                                      static_cast<std::size_t>(info.text_max_tokens))
    ++res.cut;
  in.scenario_label = source == sm::LabelSource::kPredicted ? -1 : s.scenario_label;
  in.label_source = source;
  in.ego_speed = s.ego_speed;
  in.ego_accel = s.ego_accel;
  in.ego_yaw_rate = s.ego_yaw_rate;
  const auto r = planner.plan(in);
  // Signed error of the 4.5 s waypoint in the ego frame (CSV): dx > 0 plans further ahead than
  // the expert drove (brakes less), dy > 0 further left.
  constexpr std::size_t k45 = 8;
  static_assert(k45 < sm::kNumWaypoints, "4.5 s waypoint");
  const auto truth = poses(s.future);
  const auto weather = static_cast<mt::Weather>(std::clamp(s.scenario_label, 0, 2));
  mt::PlanRecord cv_rec;
  cv_rec.sequence_id = s.sequence_id;
  cv_rec.frame_index = static_cast<std::uint32_t>(i);
  cv_rec.weather = weather;
  cv_rec.metrics =
      mt::evaluate_frame(poses(sm::constant_velocity(s.ego_speed)), truth, meta.future_obstacles);
  if (!r.ok()) {
    ++res.failures;
    if (res.failures <= 5)
      std::fprintf(stderr, "seal-eval: frame %s: %s\n", meta.vehicle_frame_id.c_str(),
                   r.error.c_str());
    return;
  }
  res.cv_summary.add(cv_rec);  // the baseline is scored on exactly the frames the model planned
  ++res.evaluated;
  if (r.plan->predicted_label == s.scenario_label) ++res.label_correct;
  mt::PlanRecord rec = cv_rec;
  rec.metrics = mt::evaluate_frame(poses(r.plan->waypoints), truth, meta.future_obstacles);
  mt::Latency lat;
  lat.preprocess_ms = r.plan->timing.preprocess_ms;
  lat.inference_ms = r.plan->timing.inference_ms;
  lat.postprocess_ms = r.plan->timing.postprocess_ms;
  lat.total_ms = lat.preprocess_ms + lat.inference_ms + lat.postprocess_ms;
  rec.latency = lat;
  res.model_summary.add(rec);
  if (info.hazard_token && s.rsu_hazard >= 0) {
    res.map_scores.push_back(
        r.plan->hazard_map.empty()
            ? 0.0
            : *std::max_element(r.plan->hazard_map.begin(), r.plan->hazard_map.end()));
    res.map_marked.push_back(s.rsu_hazard == 1);
  }
  if (!o.maps_out.empty()) {
    res.maps_csv << s.sequence_id << "," << meta.vehicle_frame_id;
    for (const float v : r.plan->hazard_map) res.maps_csv << "," << v;
    res.maps_csv << "\n";
  }
  res.csv << s.sequence_id << "," << meta.vehicle_frame_id << "," << mt::weather_name(weather)
          << "," << r.plan->infra_used << "," << r.plan->used_label << ","
          << r.plan->predicted_label << "," << rec.metrics.l2_avg[2] << ","
          << cv_rec.metrics.l2_avg[2] << "," << rec.metrics.l2_at[0] << "," << rec.metrics.l2_at[1]
          << "," << rec.metrics.l2_at[2] << "," << rec.metrics.col_any[2] << ","
          << cv_rec.metrics.col_any[2] << "," << rec.metrics.excluded_from_collision << ","
          << lat.inference_ms << "," << r.plan->waypoints[k45].x - s.future[k45].x << ","
          << r.plan->waypoints[k45].y - s.future[k45].y << "\n";
}

// The results JSON (docs/design.md, results format) of what was evaluated.
nlohmann::json results_json(const Options& o, const sm::PlannerInfo& info, const Results& res) {
  nlohmann::json out;
  out["scenario"] = "seal-eval";
  out["versions"] = {{"seal", "0.1.0"}, {"libtorch", sm::libtorch_version()}};
  out["model"] = {{"checkpoint", o.checkpoint},
                  {"preset", info.preset},
                  {"device", info.device},
                  {"label_source", o.label_source},
                  {"infra", o.infra},
                  {"oracle_hazard_map", o.oracle_map},
                  {"parameters", info.parameters},
                  {"plan_failures", res.failures},
                  {"text_max_tokens", info.text_max_tokens},
                  {"hazard_token", info.hazard_token},
                  {"hazard_context", info.hazard_context},
                  {"descriptions_cut", res.cut},
                  {"predicted_label_accuracy",
                   res.evaluated ? static_cast<double>(res.label_correct) / res.evaluated : 0.0}};
  auto m = res.model_summary.to_json();
  if (info.hazard_token) {
    const auto marked =
        static_cast<std::size_t>(std::count(res.map_marked.begin(), res.map_marked.end(), true));
    const bool both = marked > 0 && marked < res.map_marked.size();
    out["hazard_map"] = {
        {"source", o.oracle_map ? "oracle" : (!o.maps_in.empty() ? "given" : "head")},
        {"frames", res.map_marked.size()},
        {"marked", marked},
        {"frame_auc",
         both ? nlohmann::json(mt::roc_auc(res.map_scores, res.map_marked)) : nlohmann::json()}};
  }
  if (o.world_folds > 0)
    out["data"] = {{"folders", o.data}, {"world_folds", o.world_folds}, {"fold", o.fold}};
  out["dropped_frames"] = {{"total", res.dropped},
                           {"by_reason", res.dropped_by_reason},
                           {"examples", res.dropped_examples}};
  out["overall"] = m["overall"];
  if (m.contains("by_weather")) out["by_weather"] = m["by_weather"];
  out["baselines"]["constant_velocity"] = res.cv_summary.to_json();
  return out;
}

// Writes the JSON, the per-frame CSV and the maps CSV (each atomically) and prints the tables.
void finish(const Options& o, const sm::PlannerInfo& info, const Results& res) {
  const auto out = results_json(o, info, res);
  if (!o.json_path.empty()) write_atomic(o.json_path, out.dump(2) + "\n");
  if (!o.csv_path.empty()) write_atomic(o.csv_path, res.csv.str());
  if (!o.maps_out.empty()) write_atomic(o.maps_out, res.maps_csv.str());
  print_tables(
      "SEAL (" + info.preset + ", label source " + o.label_source + ", infra " + o.infra + ")",
      out["overall"], out.value("by_weather", nlohmann::json::object()));
  const auto cvj = out["baselines"]["constant_velocity"];
  print_tables("constant velocity (same frames)", cvj["overall"],
               cvj.value("by_weather", nlohmann::json::object()));
  if (out.contains("hazard_map")) {
    const auto& h = out["hazard_map"];
    std::printf("\nRSU hazard map the token read (%s): ", h["source"].get<std::string>().c_str());
    if (h["frame_auc"].is_null())
      std::printf("no frame AUC (%zu frames with a sidecar target, %zu marked: needs both kinds)\n",
                  h["frames"].get<std::size_t>(), h["marked"].get<std::size_t>());
    else
      std::printf("frame AUC %.3f over %zu frames, %zu marked (future_yield_hidden == 2)\n",
                  h["frame_auc"].get<double>(), h["frames"].get<std::size_t>(),
                  h["marked"].get<std::size_t>());
  }
  if (res.failures)
    std::printf("\n%zu frames had no plan (errors counted, not scored by either table)\n",
                res.failures);
  if (res.dropped) {
    std::string reasons;
    for (const auto& [reason, n] : res.dropped_by_reason)
      reasons += (reasons.empty() ? "" : ", ") + std::to_string(n) + " " + reason;
    std::printf("\n%zu frames dropped before planning (%s; not scored by either table)\n",
                res.dropped, reasons.c_str());
  }
  if (res.cut)
    std::printf(
        "\n%zu of %zu descriptions were longer than the model reads (%d tokens with [CLS]) and "
        "were cut\n",
        res.cut, res.evaluated + res.failures, info.text_max_tokens);
}

// Loads the model and the frames, plans every frame (until SIGINT / SIGTERM), writes the results.
int evaluate(const Options& o) {
  create_output_folder(o.json_path, "--json");
  create_output_folder(o.csv_path, "--csv");
  create_output_folder(o.maps_out, "--hazard-maps-out");
  sm::Planner planner(
      {.model_path = o.checkpoint, .device = sm::parse_device(o.device), .threads = o.threads});
  planner.warm_up();
  const auto& info = planner.info();
  if (!hazard_options_ok(o, info)) return 2;
  std::map<std::string, std::vector<float>> given_maps;
  if (!o.maps_in.empty())
    given_maps = read_hazard_maps(o.maps_in, static_cast<std::size_t>(info.tokens_per_view));
  Results res;
  res.maps_csv.precision(9);  // float round trip: --hazard-maps of this file gives the same plans
  if (!o.maps_out.empty()) {
    res.maps_csv << "sequence,frame";
    for (int c = 0; c < info.tokens_per_view; ++c) res.maps_csv << ",m" << c;
    res.maps_csv << "\n";
  }
  tools::SemanticGrid grid;
  if (o.oracle_map) grid = tools::token_grid(sm::preset(info.preset));
  if (o.world_folds > 0 && o.fold >= o.world_folds) {
    std::cerr << "seal-eval: --fold " << o.fold << " must be below --world-folds " << o.world_folds
              << "\n";
    return 2;
  }
  seal::scenarios::ReaderOptions reader;
  if (!o.split.empty()) {
    const auto spec = seal::scenarios::parse_split_spec(o.split);
    reader.sequences = seal::scenarios::read_split(spec.file, spec.name);
    if (reader.sequences.empty()) {
      std::cerr << "seal-eval: --split " << o.split << " lists no sequences\n";
      return 2;
    }
  }
  auto set = tools::load_spd(o.data, info.view_height, info.view_width, o.threads, o.max_samples,
                             !o.quiet, grid, reader);
  res.dropped = set.decode_errors;
  res.dropped_by_reason = set.dropped_by_reason;
  res.dropped_examples = set.dropped_examples;
  if (o.world_folds > 0) {
    const auto folds_of = tools::world_folds(o.data, set, o.world_folds);
    tools::select_fold(set, folds_of, o.fold, true);
    if (!o.quiet)
      std::fprintf(stderr, "world fold %d of %d: %zu frames\n", o.fold, o.world_folds,
                   set.samples.size());
  }
  const std::vector<float> no_hazard(static_cast<std::size_t>(info.tokens_per_view), 0.0f);
  if (set.samples.empty()) {
    std::cerr << "seal-eval: no samples in the given folders";
    if (res.dropped) std::cerr << " (" << res.dropped << " frames dropped, see the warning above)";
    std::cerr << "\n";
    return 1;
  }
  std::vector<const std::vector<float>*> frame_maps;
  if (!given_maps.empty() && !lookup_maps(o, given_maps, set, frame_maps)) return 2;
  const auto source = sm::parse_label_source(o.label_source);
  res.csv << "sequence,frame,weather,infra_used,used_label,predicted_label,model_l2_avg_4.5,cv_l2_"
             "avg_4.5,model_l2_at_2.5,"
             "model_l2_at_3.5,model_l2_at_4.5,model_col_any_4.5,cv_col_any_4.5,excluded_from_"
             "collision,inference_ms,"
             "model_dx_4.5,model_dy_4.5\n";
  for (std::size_t i = 0; i < set.samples.size() && !g_stop; ++i) {
    evaluate_frame(o, planner, set, i, frame_maps, no_hazard, source, res);
    if (!o.quiet && (i + 1) % 200 == 0)
      std::fprintf(stderr, "\rplanned %zu/%zu", i + 1, set.samples.size());
  }
  if (!o.quiet) std::fprintf(stderr, "\n");
  if (g_stop)
    std::fprintf(stderr, "seal-eval: interrupted; writing the %zu frames evaluated so far\n",
                 res.evaluated);
  finish(o, info, res);
  return g_stop ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "seal-eval: L2 and collision rate of a SEAL model (and the constant-velocity baseline) on "
      "SPD folders."};
  Options o;
  add_options(app, o);
  if (const auto rc = seal::common::parse_cli(app, argc, argv, "seal-eval")) return *rc;
  if (o.csv_path.empty() && !o.json_path.empty())
    o.csv_path = (fs::path(o.json_path).parent_path() / "frames.csv").string();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return seal::common::run_reporting<sm::ConfigError>("seal-eval", [&] { return evaluate(o); });
}
