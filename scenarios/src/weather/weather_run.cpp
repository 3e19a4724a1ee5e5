// seal-weather's engine (see weather_run.hpp).
#include "seal/scenarios/weather_run.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "seal/scenarios/spd.hpp"
#include "seal/scenarios/weather.hpp"
#include "seal/scenarios/weather_depth.hpp"

namespace seal::scenarios {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Depth beyond which the ground-plane estimate counts as sky / far background [m].
constexpr double kMaxEstimatedDepth = 1000.0;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// CPU time of the calling thread [s] (load-independent cost measurement).
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Hard link, else copy (different file system, no permission).
void link_or_copy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (ec) fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

void replicate(const fs::path& in, const fs::path& out) {
  fs::create_directories(out);
  for (const auto& e : fs::recursive_directory_iterator(in)) {
    const fs::path rel = fs::relative(e.path(), in);
    if (e.is_directory()) {
      fs::create_directories(out / rel);
    } else if (e.is_regular_file()) {
      link_or_copy(e.path(), out / rel);
    }
  }
}

struct Item {
  std::size_t index = 0;
  WeatherKind weather = WeatherKind::kFog;
  const WeatherPreset* preset = nullptr;
  std::string src_seq;
  std::string new_seq;
  std::string v_id;
  std::string i_id;  // empty: vehicle frame without an infrastructure partner
  std::string new_v;
  std::string new_i;
  double delta_x = 0.0;
  double delta_y = 0.0;
  bool contact = false;
};

struct ItemResult {
  std::vector<QualityRecord> records;
  bool written = false;
  bool dropped = false;
  std::string error;
  std::optional<ContactSample> contact;
};

cv::Vec3d rotate_up(const RigidTransform& t) {
  const auto& r = t.rotation;
  cv::Vec3d up(r[2], r[5], r[8]);  // R * (0, 0, 1)
  const double n = cv::norm(up);
  return n > 0.0 ? up * (1.0 / n) : cv::Vec3d(0.0, -1.0, 0.0);
}

WeatherView make_view(const fs::path& root, const SpdFrame& frame, std::optional<double>& ground_z,
                      double background_depth_m) {
  WeatherView v;
  const fs::path image_file = root / side_folder(frame.side) / frame.image_path;
  const auto header = probe_image(frame.image_bytes);
  if (!header) throw SpdError(image_file, "image", "not a JPEG/PNG or header truncated");
  if (const auto why = dimensions_problem(header->width, header->height); !why.empty())
    throw SpdError(image_file, "image", why);  // refused before decoding (image_io.hpp caps)
  v.bgr = cv::imdecode(frame.image_bytes, cv::IMREAD_COLOR);
  if (v.bgr.empty()) {
    throw SpdError(image_file, "image", "cannot decode");
  }
  const auto& k = frame.intrinsic.cam_K;
  if (!(k[0] > 0.0) || !(k[4] > 0.0)) {
    throw SpdError(root / side_folder(frame.side), "cam_K",
                   "frame " + frame.frame_id + " has no focal length");
  }
  v.intrinsics = {k[0], k[4], k[2], k[5]};
  if (const auto gz = ground_z_from_labels(frame)) ground_z = gz;
  const std::optional<GroundCamera> gc = ground_camera_from_spd(frame, ground_z);
  v.up_cam = gc ? gc->up_cam : rotate_up(frame.sensor_to_camera);
  v.camera_height_m = gc ? gc->height_m : 0.0;
  // Maps of another size than the image are refused (SpdError naming the file and both sizes).
  const SourceSize image_size{v.bgr.cols, v.bgr.rows};
  if (const auto depth = read_depth(root, frame.side, frame.frame_id, image_size)) {
    v.depth_m = depth_from_map(*depth);
  } else {
    if (!gc) {
      throw SpdError(root / side_folder(frame.side), "depth",
                     "frame " + frame.frame_id +
                         " has no depth map and no ground-plane geometry (no 3-D labels)");
    }
    v.depth_m = estimate_depth(*gc, v.bgr.size(), depth_boxes_from_spd(frame), kMaxEstimatedDepth);
    (void)fill_background_depth(v.depth_m, v.bgr, background_depth_m);
  }
  if (v.depth_m.size() != v.bgr.size()) {
    throw SpdError(root / "seal" / "depth", "size",
                   "frame " + frame.frame_id + " depth size differs from the image");
  }
  if (const auto sem = read_semantic(root, frame.side, frame.frame_id, image_size)) {
    v.semantic =
        cv::Mat(sem->height, sem->width, CV_8UC1, const_cast<std::uint8_t*>(sem->ids.data()))
            .clone();
  }
  return v;
}

std::vector<std::uint8_t> encode_like(const cv::Mat& bgr, const std::string& image_path,
                                      int quality) {
  std::vector<std::uint8_t> bytes;
  const bool png = fs::path(image_path).extension() == ".png";
  const bool ok = png ? cv::imencode(".png", bgr, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1})
                      : cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  if (!ok) throw std::runtime_error("image encoding failed");
  return bytes;
}

std::string weather_sentence(const FrameWeatherParams& p) {
  std::ostringstream s;
  if (p.kind == WeatherKind::kFog) {
    s << "Weather: fog, visibility about " << std::lround(p.fog.visibility_m) << " m. ";
  } else {
    s << "Weather: snow, visibility about " << std::lround(p.snow.snowfall_visibility_m) << " m. ";
  }
  return s.str();
}

void copy_map(const fs::path& root, const char* kind, Side side, const std::string& from,
              const std::string& to) {
  const fs::path src = root / "seal" / kind / side_short(side) / (from + ".png");
  if (!fs::exists(src)) return;
  link_or_copy(src, root / "seal" / kind / side_short(side) / (to + ".png"));
}

// Validates the options and replicates the input into the output folder (unless in place).
void prepare_output(const WeatherRunOptions& o) {
  if (o.presets.empty()) throw std::invalid_argument("no weather preset");
  if (o.max_attempts < 1) throw std::invalid_argument("max_attempts must be >= 1");
  if (o.jobs < 1) throw std::invalid_argument("jobs must be >= 1");
  if (!(o.threshold >= 0.0 && o.threshold <= 1.0))
    throw std::invalid_argument("threshold must be in [0, 1]");
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100)
    throw std::invalid_argument("jpeg_quality must be in [1, 100]");
  if (!(o.background_depth_m > 0.0)) throw std::invalid_argument("background_depth_m must be > 0");
  if (!fs::is_directory(o.in))
    throw std::invalid_argument(o.in.string() + ": input SPD folder does not exist");
  const bool in_place = fs::exists(o.out) && fs::equivalent(o.in, o.out);
  if (!in_place) {
    if (fs::exists(o.out) && !fs::is_empty(o.out)) {
      throw std::invalid_argument(
          o.out.string() +
          ": output folder exists and is not empty (use --out equal to --in to append in place)");
    }
    replicate(o.in, o.out);
  }
}

// The frames to generate: one item per (normal source sequence, preset, source frame), skipping
// copies that exist already; new sequence and frame ids are reserved in `writer`.
std::vector<Item> plan_items(const WeatherRunOptions& o, const fs::path& root, SpdWriter& writer,
                             std::map<std::string, SidecarSequence>& new_seqs,
                             long& skipped_existing) {
  std::vector<Item> items;
  const SpdReader reader(root);
  std::map<std::string, const SpdCoopInfo*> coop_by_vehicle;
  for (const SpdCoopInfo& c : reader.cooperative()) coop_by_vehicle[c.vehicle_frame] = &c;
  std::set<std::string> infra_ids;
  for (const SpdFrame& f : reader.index(Side::kInfrastructure)) infra_ids.insert(f.frame_id);
  std::map<std::string, std::vector<const SpdFrame*>> by_seq;
  for (const SpdFrame& f : reader.index(Side::kVehicle)) by_seq[f.sequence_id].push_back(&f);
  const auto& sidecar = reader.sidecar_sequences();
  for (const std::string& s : o.sequences) {
    if (by_seq.count(s) == 0) throw SpdError(root, "sequences", "no vehicle sequence '" + s + "'");
  }
  for (const auto& [seq, frames] : by_seq) {
    const auto sc = sidecar.find(seq);
    if (sc != sidecar.end() && sc->second.scenario_label != 0) continue;  // already long-tail
    if (!o.sequences.empty() &&
        std::find(o.sequences.begin(), o.sequences.end(), seq) == o.sequences.end()) {
      continue;
    }
    for (const WeatherPreset& preset : o.presets) {
      // Idempotent: a copy of this source with this weather and preset already exists.
      // (`source` names the binding: clang 14 cannot capture structured bindings.)
      const bool exists =
          std::any_of(sidecar.begin(), sidecar.end(), [&, &source = seq](const auto& kv) {
            return kv.second.source_sequence == source &&
                   kv.second.scenario_label == static_cast<int>(preset.kind) &&
                   kv.second.weather_preset == preset.name;
          });
      if (exists) {
        ++skipped_existing;
        continue;
      }
      SidecarSequence ns;
      ns.sequence_id = writer.next_sequence_id();
      ns.scenario_label = static_cast<int>(preset.kind);
      ns.source_sequence = seq;
      ns.weather_preset = preset.name;
      if (sc != sidecar.end()) {
        ns.layout = sc->second.layout;
        ns.intention = sc->second.intention;
      }
      new_seqs[ns.sequence_id] = ns;
      long n = 0;
      for (const SpdFrame* f : frames) {
        if (o.max_frames > 0 && n++ >= o.max_frames) break;
        Item it;
        it.index = items.size();
        it.weather = preset.kind;
        it.preset = &preset;
        it.src_seq = seq;
        it.new_seq = ns.sequence_id;
        it.v_id = f->frame_id;
        it.new_v = writer.next_frame_id(Side::kVehicle);
        if (auto c = coop_by_vehicle.find(f->frame_id);
            c != coop_by_vehicle.end() && infra_ids.count(c->second->infrastructure_frame) != 0) {
          it.i_id = c->second->infrastructure_frame;
          it.new_i = writer.next_frame_id(Side::kInfrastructure);
          it.delta_x = c->second->delta_x;
          it.delta_y = c->second->delta_y;
        }
        items.push_back(std::move(it));
      }
    }
  }
  return items;
}

// Contact-sheet rows: evenly spaced items of each weather.
void mark_contact_rows(const WeatherRunOptions& o, std::vector<Item>& items) {
  for (const WeatherPreset& p : o.presets) {
    std::vector<std::size_t> idx;
    for (const Item& it : items) {
      if (it.weather == p.kind) idx.push_back(it.index);
    }
    const int rows = std::min<int>(o.contact_rows, static_cast<int>(idx.size()));
    for (int r = 0; r < rows; ++r) {
      items[idx[static_cast<std::size_t>(r) * idx.size() / static_cast<std::size_t>(rows)]]
          .contact = true;
    }
  }
}

// Wall and thread-CPU seconds of one item: transform + scoring (work) and read / write (io).
struct ItemTimes {
  double work = 0.0;
  double io = 0.0;
  double work_cpu = 0.0;
  double io_cpu = 0.0;
};

// The state the workers share; each worker takes the next item until none is left.
struct WeatherRun {
  WeatherRun(const WeatherRunOptions& options, fs::path out_root, Clock::time_point start,
             QualityOptions quality)
      : o(options),
        root(std::move(out_root)),
        t_start(start),
        qopt(std::move(quality)),
        writer(root, SpdWriter::Mode::kAppend) {}

  void worker() {
    const SpdReader reader(root);
    QualityScorer scorer(qopt);
    std::map<std::string, std::optional<double>> ground_z;  // per source sequence and side
    for (;;) {
      if (o.stop != nullptr && o.stop->load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= items.size()) return;
      const Item& it = items[i];
      ItemResult& out = results[i];
      ItemTimes t;
      try {
        process(reader, scorer, ground_z, it, out, t);
      } catch (const SpdError& e) {
        out.error = e.what();
      } catch (const cv::Exception& e) {
        out.error = std::string("OpenCV: ") + e.what();
      } catch (const std::invalid_argument& e) {
        out.error = e.what();
      } catch (const std::runtime_error& e) {
        out.error = e.what();
      }
      std::lock_guard lock(mu);
      res.work_seconds += t.work;
      res.io_seconds += t.io;
      res.work_cpu_seconds += t.work_cpu;
      res.io_cpu_seconds += t.io_cpu;
      ++done;
      if (o.on_progress) o.on_progress({done, res.frames_total, seconds(t_start, Clock::now())});
    }
  }

  // Reads the item's views, generates and scores up to max_attempts versions, writes the chosen
  // one (or drops it) and adds it to the set statistics.
  void process(const SpdReader& reader, QualityScorer& scorer,
               std::map<std::string, std::optional<double>>& ground_z, const Item& it,
               ItemResult& out, ItemTimes& t) {
    const Clock::time_point t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    SpdFrame vf = reader.read_frame(Side::kVehicle, it.v_id, true);
    std::optional<SpdFrame> inf;
    if (!it.i_id.empty()) inf = reader.read_frame(Side::kInfrastructure, it.i_id, true);
    std::vector<WeatherView> views;
    views.push_back(make_view(root, vf, ground_z[it.src_seq + "/v"], o.background_depth_m));
    if (inf)
      views.push_back(make_view(root, *inf, ground_z[it.src_seq + "/i"], o.background_depth_m));
    std::vector<cv::Mat> originals;
    for (const WeatherView& v : views) originals.push_back(v.bgr);
    const Clock::time_point t1 = Clock::now();
    const double c1 = thread_cpu_seconds();
    t.io += seconds(t0, t1);
    t.io_cpu += c1 - c0;

    cv::Mat fa;
    cv::Mat fb;
    const auto [best, best_params] = best_attempt(scorer, it, views, originals, out, fa, fb);
    QualityRecord& final_rec = out.records.back();
    const Clock::time_point t2 = Clock::now();
    const double c2 = thread_cpu_seconds();
    t.work += seconds(t1, t2);
    t.work_cpu += c2 - c1;
    if (it.contact) {
      out.contact = ContactSample{scorer.dual_view(originals), scorer.dual_view(best), final_rec};
    }
    if (final_rec.selected) {
      write_item(reader, it, vf, inf, best, best_params, final_rec, out);
    } else {
      out.dropped = true;
    }
    const Clock::time_point t3 = Clock::now();
    t.io += seconds(t2, t3);
    t.io_cpu += thread_cpu_seconds() - c2;
    add_to_sets(it, out, final_rec, fa, fb);
  }

  // Attempts until one reaches the threshold; the last one is kept when none does.
  std::pair<std::vector<cv::Mat>, FrameWeatherParams> best_attempt(
      QualityScorer& scorer, const Item& it, const std::vector<WeatherView>& views,
      const std::vector<cv::Mat>& originals, ItemResult& out, cv::Mat& fa, cv::Mat& fb) const {
    std::vector<cv::Mat> best;
    FrameWeatherParams best_params;
    for (int attempt = 0; attempt < o.max_attempts; ++attempt) {
      const std::uint64_t seed =
          derive_seed(o.seed, std::string(weather_kind_name(it.weather)) + "/" + it.v_id + "/" +
                                  std::to_string(attempt));
      std::vector<cv::Mat> outs = apply_weather_to_frame(*it.preset, views, seed);
      QualityRecord rec;
      rec.weather = it.weather;
      rec.preset = it.preset->name;
      rec.source_sequence = it.src_seq;
      rec.source_frame = it.v_id;
      rec.seed = seed;
      rec.attempt = attempt;
      rec.quality = scorer.score(it.weather, originals, outs, &fa, &fb);
      rec.selected = rec.quality.composite >= o.threshold;
      const bool last = attempt + 1 == o.max_attempts;
      if (rec.selected || last) {
        best = std::move(outs);
        best_params = sample_frame_params(*it.preset, seed);
      }
      out.records.push_back(rec);
      if (rec.selected) break;
    }
    return {std::move(best), best_params};
  }

  // Writes the chosen version as new frames (both sides), maps, descriptions and sidecar.
  void write_item(const SpdReader& reader, const Item& it, const SpdFrame& vf,
                  const std::optional<SpdFrame>& inf, const std::vector<cv::Mat>& best,
                  const FrameWeatherParams& best_params, QualityRecord& final_rec,
                  ItemResult& out) {
    final_rec.sequence = it.new_seq;
    final_rec.vehicle_frame = it.new_v;
    final_rec.infra_frame = it.new_i;
    if (out.contact) out.contact->record = final_rec;
    const std::string sentence = o.describe_weather ? weather_sentence(best_params) : "";
    SpdFrame nv = vf;
    nv.frame_id = it.new_v;
    nv.sequence_id = it.new_seq;
    nv.image_path =
        fs::path(vf.image_path).extension() == ".png" ? "image/" + it.new_v + ".png" : "";
    nv.image_bytes = encode_like(best[0], vf.image_path, o.jpeg_quality);
    writer.add_frame(nv);
    copy_map(root, "depth", Side::kVehicle, it.v_id, it.new_v);
    copy_map(root, "semantic", Side::kVehicle, it.v_id, it.new_v);
    if (inf) {
      SpdFrame ni = *inf;
      ni.frame_id = it.new_i;
      ni.sequence_id = it.new_seq;
      ni.image_path =
          fs::path(inf->image_path).extension() == ".png" ? "image/" + it.new_i + ".png" : "";
      ni.image_bytes = encode_like(best[1], inf->image_path, o.jpeg_quality);
      writer.add_frame(ni);
      writer.add_cooperative({it.new_v, it.new_i, it.new_seq, it.new_seq, it.delta_x, it.delta_y});
      copy_map(root, "depth", Side::kInfrastructure, it.i_id, it.new_i);
      copy_map(root, "semantic", Side::kInfrastructure, it.i_id, it.new_i);
      if (auto d = reader.read_infra_description(it.i_id)) {
        writer.add_infra_description(it.new_i, sentence + *d);
      }
    }
    if (auto sc = reader.read_sidecar_frame(it.v_id)) {
      sc->vehicle_frame_id = it.new_v;
      sc->infra_frame_id = inf ? it.new_i : "";
      sc->description = sentence + sc->description;
      if (!sc->infra_description.empty()) sc->infra_description = sentence + sc->infra_description;
      writer.add_sidecar_frame(*sc);
    }
    out.written = true;
  }

  void add_to_sets(const Item& it, const ItemResult& out, const QualityRecord& final_rec,
                   const cv::Mat& fa, const cv::Mat& fb) {
    std::lock_guard lock(mu);
    if (out.written) {
      WeatherSetStats& set = sets[it.weather];
      set.original.add(fa);
      set.transformed.add(fb);
      const FrameQuality& fq = final_rec.quality;
      if (!fq.fid_original_mean.empty()) {
        set.fid_original.push_back(cv::Mat(fq.fid_original_mean, true).reshape(1, 1));
        set.fid_transformed.push_back(cv::Mat(fq.fid_transformed_mean, true).reshape(1, 1));
      }
      ++seq_frames[it.new_seq];
    } else {
      ++sets[it.weather].dropped;
    }
  }

  void run_workers() {
    std::vector<std::thread> threads;
    for (int j = 0; j < o.jobs; ++j) threads.emplace_back([this] { worker(); });
    for (auto& th : threads) th.join();
    res.stopped = o.stop != nullptr && o.stop->load() && done < res.frames_total;
  }

  // Registers the new sequences that got frames and writes the indexes.
  void finish_dataset(const std::map<std::string, SidecarSequence>& new_seqs) {
    for (const auto& [id, seq] : new_seqs) {
      if (seq_frames.count(id) == 0) continue;
      writer.set_sequence(seq);
      res.new_sequences[id] =
          std::string(seq.scenario_label == 1 ? "snow" : "fog") + " of " + seq.source_sequence;
    }
    writer.finish();
  }

  // Totals, quality.csv, summary.json and the contact sheet.
  void write_reports() {
    std::vector<ContactSample> contacts;
    for (ItemResult& r : results) {
      res.attempts += static_cast<long>(r.records.size());
      res.frames_written += r.written;
      res.frames_dropped += r.dropped;
      if (!r.error.empty()) {
        ++res.frames_failed;
        res.errors.push_back(r.error);
      }
      for (QualityRecord& q : r.records) res.records.push_back(q);
      if (r.contact) contacts.push_back(std::move(*r.contact));
    }
    std::stable_sort(
        contacts.begin(), contacts.end(), [](const ContactSample& a, const ContactSample& b) {
          return static_cast<int>(a.record.weather) < static_cast<int>(b.record.weather);
        });
    const fs::path report = o.report_dir.empty() ? root / "seal" / "weather_report" : o.report_dir;
    res.csv = report / "quality.csv";
    res.summary = report / "summary.json";
    res.contact_sheet = report / "contact_sheet.png";
    write_quality_csv(res.csv, res.records);
    write_quality_summary(res.summary, res.records, sets, o.threshold, o.score_width, o.networks);
    if (!contacts.empty()) {
      write_contact_sheet(res.contact_sheet, contacts);
    } else {
      res.contact_sheet.clear();
    }
    res.wall_seconds = seconds(t_start, Clock::now());
  }

  const WeatherRunOptions& o;
  const fs::path root;
  const Clock::time_point t_start;
  QualityOptions qopt;
  SpdWriter writer;
  std::vector<Item> items;
  std::vector<ItemResult> results;
  std::map<WeatherKind, WeatherSetStats> sets;
  std::map<std::string, long> seq_frames;
  std::mutex mu;
  std::atomic<std::size_t> next{0};
  long done = 0;
  WeatherRunResult res;
};

}  // namespace

std::vector<WeatherPreset> resolve_weather_presets(const std::string& weathers,
                                                   const std::string& presets) {
  std::vector<WeatherKind> kinds;
  for (const std::string& w : split(weathers, ',')) {
    const WeatherKind k = parse_weather_kind(w);
    if (std::find(kinds.begin(), kinds.end(), k) != kinds.end()) {
      throw std::invalid_argument("weather '" + w + "' given twice");
    }
    kinds.push_back(k);
  }
  if (kinds.empty())
    throw std::invalid_argument("no weather given (expected snow, fog or snow,fog)");
  std::map<WeatherKind, WeatherPreset> chosen;
  for (const std::string& p : split(presets, ',')) {
    WeatherPreset preset = find_weather_preset(p);
    if (std::find(kinds.begin(), kinds.end(), preset.kind) == kinds.end()) {
      throw std::invalid_argument("preset '" + p + "' is a " + weather_kind_name(preset.kind) +
                                  " preset but that weather is not requested");
    }
    if (chosen.count(preset.kind) != 0) {
      throw std::invalid_argument(std::string("two presets for ") + weather_kind_name(preset.kind));
    }
    chosen.emplace(preset.kind, std::move(preset));
  }
  std::vector<WeatherPreset> out;
  for (WeatherKind k : kinds) {
    auto it = chosen.find(k);
    out.push_back(it != chosen.end()
                      ? it->second
                      : find_weather_preset(k == WeatherKind::kSnow ? "snow-heavy" : "fog-dense"));
  }
  return out;
}

WeatherRunResult run_weather_generation(const WeatherRunOptions& o) {
  const Clock::time_point t_start = Clock::now();
  prepare_output(o);
  // Quality models load first so that a missing model file fails before any output is written.
  QualityOptions qopt;
  qopt.score_width = o.score_width;
  qopt.networks = o.networks;
  (void)QualityScorer(qopt);
  WeatherRun run(o, o.out, t_start, qopt);

  std::map<std::string, SidecarSequence> new_seqs;
  long skipped_existing = 0;
  run.items = plan_items(o, run.root, run.writer, new_seqs, skipped_existing);
  mark_contact_rows(o, run.items);
  run.res.frames_total = static_cast<long>(run.items.size());
  run.res.sequences_already_done = skipped_existing;
  run.results.resize(run.items.size());
  run.run_workers();
  run.finish_dataset(new_seqs);
  run.write_reports();
  return std::move(run.res);
}

}  // namespace seal::scenarios
