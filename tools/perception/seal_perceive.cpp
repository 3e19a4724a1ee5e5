// seal-perceive: runs the RSU's COCO detector over the camera frames of an SPD folder and scores
// it against the camera labels: recall and precision by weather, box height, distance and
// occlusion, with 95 % Wilson intervals; with --tracks also its ground tracks against the LiDAR
// labels; with --hazard-worlds N, generated hidden-hazard worlds instead of a folder
// (docs/perception.md).
//   build/bin/seal-perceive DATA [--side infrastructure|vehicle] [--out DIR] [--draw N] [--tracks]
//   build/bin/seal-perceive --hazard-worlds N [--seed S] [--out DIR]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hazard_lead.hpp"
#include "seal/common/cli.hpp"
#include "seal/common/files.hpp"
#include "seal/perception/detector.hpp"
#include "seal/perception/evaluation.hpp"
#include "seal/perception/objects.hpp"
#include "seal/perception/tracking.hpp"
#include "seal/scenarios/image_io.hpp"
#include "seal/scenarios/spd.hpp"

namespace fs = std::filesystem;
namespace sp = seal::perception;
namespace ss = seal::scenarios;
using nlohmann::json;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct Cli {
  std::string data;
  std::string side = "infrastructure";
  std::string model = SEAL_DETECTOR_DIR;
  std::string out;
  float score = 0.3f;
  double iou = 0.5;
  double min_height = 32.0;
  int draw = 0;
  int max_frames = 0;
  int threads = 1;
  bool tracks = false;
  int hazard_worlds = 0;
  std::uint64_t seed = 1;
};

// Weather of each sequence of the side read ("normal" / "snow" / "fog" from the sidecar's
// scenario label; "unknown" without a sidecar, e.g. real DAIR-V2X).
std::map<std::string, std::string> weather_by_sequence(const ss::SpdReader& reader, ss::Side side) {
  std::map<std::string, std::string> vehicle_weather;
  for (const auto& [id, s] : reader.sidecar_sequences())
    vehicle_weather[id] = s.scenario_label == 1 ? "snow" : s.scenario_label == 2 ? "fog" : "normal";
  if (side == ss::Side::kVehicle) return vehicle_weather;
  std::map<std::string, std::string> out;
  for (const auto& c : reader.cooperative()) {
    const auto it = vehicle_weather.find(c.vehicle_sequence);
    if (it != vehicle_weather.end()) out.emplace(c.infrastructure_sequence, it->second);
  }
  return out;
}

// Tracking per sequence (time order) and its score against the LiDAR labels.
struct Tracking {
  sp::Tracker tracker;
  sp::TrackScore score;
  std::string sequence;
  std::vector<sp::Track> last;  // confirmed tracks of the last frame (objects.jsonl)
};

struct Tally {
  sp::RecallTable table;
  std::optional<Tracking> tracking;
  long long frames = 0, labels = 0, detections = 0;
  std::vector<double> ms;  // detector time per frame
};

// The labels' groups: "<kind> <weather>" for boxes taller than min_height, and the same split by
// height, distance, occlusion and truncation ("vehicle normal h:32-64", "... d:0-30",
// "... occ:0", "... truncated").
void tally_labels(const ss::SpdFrame& f, const std::vector<sp::LabelledBox>& boxes,
                  const sp::FrameMatch& m, const std::string& weather, double min_height,
                  Tally& t) {
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto& b = boxes[i];
    if (b.kind == sp::RoadUserKind::kOther || b.y1 <= b.y0) continue;
    const bool found = m.label_match[i] >= 0;
    const std::string base = std::string(sp::kind_name(b.kind)) + " " + weather;
    const auto& l = f.camera_labels[i];
    t.table.add_label(base + " h:" + sp::height_bin(b.y1 - b.y0), found);
    if (b.y1 - b.y0 <= min_height) continue;
    t.table.add_label(base, found);
    t.table.add_label(base + " d:" + sp::distance_bin(std::hypot(l.x, l.y)), found);
    t.table.add_label(base + " occ:" + std::to_string(l.occluded_state), found);
    t.table.add_label(base + (l.truncated_state ? " truncated" : " whole"), found);
    ++t.labels;
  }
}

std::vector<sp::LabelledBox> labelled_boxes(const ss::SpdFrame& f) {
  std::vector<sp::LabelledBox> boxes;
  for (const auto& l : f.camera_labels) {
    sp::LabelledBox b;
    b.kind = l.box_2d_missing ? sp::RoadUserKind::kOther : sp::kind_of_label(l.type);
    b.x0 = static_cast<float>(l.xmin), b.y0 = static_cast<float>(l.ymin);
    b.x1 = static_cast<float>(l.xmax), b.y1 = static_cast<float>(l.ymax);
    boxes.push_back(b);
  }
  return boxes;
}

json detections_json(const std::vector<sp::Detection>& dets, const sp::FrameMatch& m,
                     const ss::SpdFrame& f) {
  json a = json::array();
  for (std::size_t d = 0; d < dets.size(); ++d) {
    const auto& x = dets[d];
    const int l = m.detection_match[d];
    a.push_back({{"class", std::string(x.name)},
                 {"score", x.score},
                 {"box", {x.x0, x.y0, x.x1, x.y1}},
                 {"label", l >= 0 ? json(f.camera_labels[static_cast<std::size_t>(l)].track_id)
                                  : json(nullptr)}});
  }
  return a;
}

// The frame with its labels (green: found, yellow: missed) and detections (red: false, blue:
// matched), as a PNG.
void draw_frame(const ss::RgbImage& img, const std::vector<sp::LabelledBox>& boxes,
                const std::vector<sp::Detection>& dets, const sp::FrameMatch& m,
                const fs::path& file) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto& b = boxes[i];
    if (b.kind == sp::RoadUserKind::kOther || b.y1 <= b.y0) continue;
    const cv::Scalar c = m.label_match[i] >= 0 ? cv::Scalar(60, 200, 60) : cv::Scalar(0, 220, 255);
    cv::rectangle(bgr, cv::Point2f(b.x0, b.y0), cv::Point2f(b.x1, b.y1), c, 1);
  }
  for (std::size_t d = 0; d < dets.size(); ++d) {
    const auto& x = dets[d];
    const cv::Scalar c =
        m.detection_match[d] >= 0 ? cv::Scalar(255, 120, 0) : cv::Scalar(0, 0, 230);
    cv::rectangle(bgr, cv::Point2f(x.x0, x.y0), cv::Point2f(x.x1, x.y1), c, 1);
    char text[64];
    std::snprintf(text, sizeof text, "%.*s %.2f", static_cast<int>(x.name.size()), x.name.data(),
                  x.score);
    cv::putText(bgr, text, cv::Point2f(x.x0, std::max(10.0f, x.y0 - 3)), cv::FONT_HERSHEY_SIMPLEX,
                0.35, c, 1, cv::LINE_AA);
  }
  if (!cv::imwrite(file.string(), bgr)) throw std::runtime_error("cannot write " + file.string());
}

json tracking_json(const sp::TrackScore& s);

json proportions_json(const std::map<std::string, sp::Proportion>& m) {
  json o = json::object();
  for (const auto& [k, p] : m) o[k] = sp::tools::proportion_json(p);
  return o;
}

json summary_json(const Cli& c, const Tally& t, bool complete) {
  std::vector<double> ms = t.ms;
  std::sort(ms.begin(), ms.end());
  const double p50 = ms.empty() ? 0.0 : ms[ms.size() / 2];
  return {{"data", c.data},
          {"side", c.side},
          {"score_threshold", c.score},
          {"iou_threshold", c.iou},
          {"min_height_px", c.min_height},
          {"complete", complete},
          {"frames", t.frames},
          {"labels_over_min_height", t.labels},
          {"detections", t.detections},
          {"detector_ms_p50", p50},
          {"recall", proportions_json(t.table.recall())},
          {"precision", proportions_json(t.table.precision())},
          {"tracking", t.tracking ? tracking_json(t.tracking->score) : json(nullptr)}};
}

void print_summary(const Cli& c, const Tally& t) {
  std::printf(
      "%lld frames, %lld road users taller than %.0f px, %lld detections at score >= %.2f\n",
      t.frames, t.labels, c.min_height, t.detections, c.score);
  std::printf("| group | found / labelled | recall [95 %% CI] |\n|---|---|---|\n");
  for (const auto& [k, p] : t.table.recall())
    std::printf("| %s | %lld / %lld | %.3f [%.3f, %.3f] |\n", k.c_str(), p.hits, p.total, p.value(),
                p.low(), p.high());
  std::printf("\n| detections | matched / all | precision [95 %% CI] |\n|---|---|---|\n");
  for (const auto& [k, p] : t.table.precision())
    std::printf("| %s | %lld / %lld | %.3f [%.3f, %.3f] |\n", k.c_str(), p.hits, p.total, p.value(),
                p.low(), p.high());
}

// The frame's camera on the ground plane z = 0 of its world frame (synthetic SPD worlds):
// camera -> world = sensor_to_world * inverse(sensor_to_camera).
sp::GroundCamera ground_camera(const ss::SpdFrame& f) {
  const ss::RigidTransform cam_to_world = f.sensor_to_world.compose(f.sensor_to_camera.inverse());
  sp::GroundCamera g;
  g.K = f.intrinsic.cam_K;
  g.R = cam_to_world.rotation;
  g.t = cam_to_world.translation;
  return g;
}

// The frame's LiDAR labels on the ground, scored when the camera labels show the road user taller
// than min_height.
std::vector<sp::TruthObject> truth_objects(const ss::SpdFrame& f, double min_height) {
  std::map<std::string, double> heights;
  for (const auto& l : f.camera_labels)
    if (!l.box_2d_missing) heights[l.track_id] = l.ymax - l.ymin;
  std::vector<sp::TruthObject> out;
  for (const auto& l : f.lidar_labels) {
    sp::TruthObject o;
    o.id = l.track_id;
    o.kind = sp::kind_of_label(l.type);
    if (o.kind == sp::RoadUserKind::kOther) continue;
    const auto w = f.sensor_to_world.apply({l.x, l.y, l.z});
    o.x = w[0], o.y = w[1];
    o.range_m = std::hypot(l.x, l.y);
    const auto h = heights.find(l.track_id);
    o.scored = h != heights.end() && h->second > min_height;
    out.push_back(std::move(o));
  }
  return out;
}

// One frame through the tracker (a new sequence starts a new one) and the track score.
void track_frame(const ss::SpdFrame& f, const std::vector<sp::Detection>& dets, double min_height,
                 Tracking& tr) {
  if (f.sequence_id != tr.sequence) {
    tr.tracker = sp::Tracker();
    tr.score.start_sequence();
    tr.sequence = f.sequence_id;
  }
  const double t_s = static_cast<double>(f.image_timestamp_us) * 1e-6;
  const auto& tracks =
      tr.tracker.update(t_s, sp::measurements(sp::suppress_duplicates(dets), ground_camera(f)));
  tr.score.add_frame(t_s, tracks, truth_objects(f, min_height));
  tr.last.clear();
  for (const auto& k : tracks)
    if (k.confirmed) tr.last.push_back(k);
}

json tracks_json(const std::vector<sp::Track>& tracks) {
  json a = json::array();
  for (const auto& k : tracks)
    a.push_back({{"id", k.id},
                 {"kind", sp::kind_name(sp::kind_of_track_class(k.class_id))},
                 {"x", k.x},
                 {"y", k.y},
                 {"vx", k.vx},
                 {"vy", k.vy},
                 {"heading", k.heading},
                 {"hits", k.hits}});
  return a;
}

json tracking_json(const sp::TrackScore& s) {
  json bins = json::object();
  for (const auto& [bin, e] : s.position_errors())
    bins[bin] = {
        {"n", e.size()}, {"median_m", sp::quantile(e, 0.5)}, {"p90_m", sp::quantile(e, 0.9)}};
  const auto& r = s.recall();
  return {{"position_error_by_range_m", bins},
          {"speed_error_mps",
           {{"n", s.speed_errors().size()},
            {"median", sp::quantile(s.speed_errors(), 0.5)},
            {"p90", sp::quantile(s.speed_errors(), 0.9)}}},
          {"recall", sp::tools::proportion_json(r)},
          {"confirmed_tracks", s.confirmed_tracks()},
          {"false_tracks", s.false_tracks()}};
}

void print_tracking(const sp::TrackScore& s) {
  const auto& r = s.recall();
  std::printf(
      "\ntracks: %lld road users taller than the minimum have a confirmed track of %lld "
      "(%.3f [%.3f, %.3f]); %lld of %lld confirmed track-frames match no road user\n",
      r.hits, r.total, r.value(), r.low(), r.high(), s.false_tracks(), s.confirmed_tracks());
  std::printf("| range [m] | track-frames | position error median / p90 [m] |\n|---|---|---|\n");
  for (const auto& [bin, e] : s.position_errors())
    std::printf("| %s | %zu | %.2f / %.2f |\n", bin.c_str(), e.size(), sp::quantile(e, 0.5),
                sp::quantile(e, 0.9));
  std::printf("speed error (tracks with >= 5 measurements): median %.2f m/s, p90 %.2f m/s (%zu)\n",
              sp::quantile(s.speed_errors(), 0.5), sp::quantile(s.speed_errors(), 0.9),
              s.speed_errors().size());
}

// Detects, matches and tallies one frame; returns its JSON line.
json perceive_frame(const Cli& c, const sp::Detector& det, const ss::SpdReader& reader,
                    ss::Side side, const ss::SpdFrame& entry, const std::string& weather,
                    Tally& t) {
  const ss::SpdFrame f = reader.read_frame(side, entry.frame_id, true);
  const ss::DecodeResult img = ss::decode_rgb_full(f.image_bytes);
  if (!img.ok())
    throw std::runtime_error(std::string(ss::side_folder(side)) + "/" + f.image_path + ": " +
                             img.error);
  const auto t0 = std::chrono::steady_clock::now();
  const auto dets = det.detect(img.image.data, img.image.height, img.image.width, {c.score, 100});
  t.ms.push_back(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  const auto boxes = labelled_boxes(f);
  const auto m = sp::match_frame(dets, boxes, c.iou);
  tally_labels(f, boxes, m, weather, c.min_height, t);
  for (std::size_t d = 0; d < dets.size(); ++d) {
    const auto k = sp::kind_of_coco(dets[d].class_id);
    if (k == sp::RoadUserKind::kOther) continue;
    t.table.add_detection(std::string(sp::kind_name(k)) + " " + weather, m.detection_match[d] >= 0);
    ++t.detections;
  }
  ++t.frames;
  if (!c.out.empty() && t.frames <= c.draw)
    draw_frame(img.image, boxes, dets, m, fs::path(c.out) / "frames" / (f.frame_id + ".png"));
  json line{{"frame_id", f.frame_id},
            {"sequence_id", f.sequence_id},
            {"weather", weather},
            {"detections", detections_json(dets, m, f)}};
  if (t.tracking) {
    track_frame(f, dets, c.min_height, *t.tracking);
    line["tracks"] = tracks_json(t.tracking->last);
  }
  return line;
}

// --hazard-worlds: generated hidden-hazard worlds instead of an SPD folder.
int run_hazard_worlds(const Cli& c) {
  if (!c.data.empty()) throw std::invalid_argument("--hazard-worlds takes no SPD folder");
  if (c.tracks || c.draw > 0)
    throw std::invalid_argument("--hazard-worlds tracks by itself; no --tracks or --draw");
  if (!c.out.empty()) seal::common::create_folder(c.out, "the --out folder");
  sp::set_threads(c.threads);
  const sp::Detector det(sp::ModelFiles::installed(c.model));
  sp::tools::HazardLeadOptions o;
  o.worlds = c.hazard_worlds;
  o.seed = c.seed;
  const json s = sp::tools::hazard_lead(det, o, &g_stop);
  if (!c.out.empty())
    seal::common::write_file_atomic(fs::path(c.out) / "hazard_lead.json", s.dump(2) + "\n");
  sp::tools::print_hazard_lead(s);
  return s["complete"].get<bool>() ? 0 : 130;
}

int run(const Cli& c) {
  if (c.hazard_worlds > 0) return run_hazard_worlds(c);
  if (c.data.empty()) throw std::invalid_argument("an SPD folder (or --hazard-worlds N) is needed");
  const ss::Side side = c.side == "vehicle" ? ss::Side::kVehicle : ss::Side::kInfrastructure;
  if (c.draw > 0 && c.out.empty()) throw std::invalid_argument("--draw needs --out");
  const ss::SpdReader reader(c.data);
  const auto weather = weather_by_sequence(reader, side);
  sp::set_threads(c.threads);
  const sp::Detector det(sp::ModelFiles::installed(c.model));
  std::ofstream jsonl;
  if (!c.out.empty()) {
    seal::common::create_folder(fs::path(c.out) / "frames", "the --out folder");
    jsonl.open(fs::path(c.out) / "objects.jsonl");
    if (!jsonl)
      throw std::runtime_error("cannot write " + (fs::path(c.out) / "objects.jsonl").string());
  }
  const auto& index = reader.index(side);
  const std::size_t n =
      c.max_frames > 0 ? std::min<std::size_t>(index.size(), c.max_frames) : index.size();
  if (n == 0) throw std::invalid_argument(c.data + ": no " + c.side + " frames");
  Tally t;
  if (c.tracks) t.tracking.emplace();
  for (std::size_t i = 0; i < n && !g_stop; ++i) {
    const auto w = weather.find(index[i].sequence_id);
    const json line = perceive_frame(c, det, reader, side, index[i],
                                     w == weather.end() ? "unknown" : w->second, t);
    if (jsonl) jsonl << line.dump() << '\n' << std::flush;
    if ((i + 1) % 25 == 0 || i + 1 == n) std::fprintf(stderr, "%zu / %zu frames\n", i + 1, n);
  }
  const bool complete = t.frames == static_cast<long long>(n);
  if (!c.out.empty())
    seal::common::write_file_atomic(fs::path(c.out) / "summary.json",
                                    summary_json(c, t, complete).dump(2) + "\n");
  print_summary(c, t);
  if (t.tracking) print_tracking(t.tracking->score);
  if (!complete) std::fprintf(stderr, "seal-perceive: interrupted after %lld frames\n", t.frames);
  return complete ? 0 : 130;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "seal-perceive: runs the RSU's COCO detector (models/detector, from make deps) over the "
      "camera frames of an SPD folder and scores it against the camera labels: recall of road "
      "users taller than --min-height by weather, box height, distance and occlusion, precision "
      "by kind, each with a 95 % Wilson interval. --tracks adds ground tracks scored against the "
      "LiDAR labels; --hazard-worlds N runs generated hidden-hazard worlds instead of a folder."};
  Cli c;
  app.add_option("data", c.data, "SPD folder (seal-gen, seal-weather or real DAIR-V2X)");
  app.add_option("--side", c.side, "Which camera: infrastructure (the RSU) or vehicle")
      ->check(CLI::IsMember({"infrastructure", "vehicle"}));
  app.add_option("--model", c.model, "Detector folder (centernet.json, centernet.bin)");
  app.add_option("--out", c.out,
                 "Output folder: objects.jsonl (per frame detections and their labels), "
                 "summary.json, frames/ (with --draw)");
  app.add_option("--score", c.score, "Detection score threshold")->check(CLI::Range(0.0, 1.0));
  app.add_option("--iou", c.iou, "IoU a detection needs with its label")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--min-height", c.min_height,
                 "Labels at most this tall [px] count only in the height table")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--draw", c.draw, "Draw the first N frames with labels and detections")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-frames", c.max_frames, "At most this many frames (0: all)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--threads", c.threads, "LibTorch threads")->check(CLI::Range(1, 64));
  app.add_flag("--tracks", c.tracks,
               "Also track: detections onto the ground through each frame's calibration, tracked "
               "per sequence (constant-velocity Kalman filter), scored against the LiDAR labels "
               "(position error by range, speed error, track recall, false tracks)");
  app.add_option("--hazard-worlds", c.hazard_worlds,
                 "Instead of a folder: N generated hidden-hazard worlds (detailed road users, "
                 "640x360), the expert driving; reports how long before the expert yields to the "
                 "vehicle its camera cannot see a confirmed RSU track holds it (hazard_lead.json)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", c.seed, "World seed of --hazard-worlds");
  if (const auto code = seal::common::parse_cli(app, argc, argv, "seal-perceive")) return *code;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return seal::common::run_reporting<ss::SpdError>("seal-perceive", [&] { return run(c); });
}
