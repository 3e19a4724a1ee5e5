// SPD folders -> model samples (see spd_dataset.hpp).
#include "spd_dataset.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include "seal/scenarios/image_io.hpp"
#include "seal/scenarios/source_world.hpp"
#include "seal/scenarios/spd.hpp"

namespace seal::model::tools {

Trajectory to_trajectory(const seal::scenarios::Sample& s) {
  Trajectory t{};
  for (int k = 0; k < kNumWaypoints; ++k) t[k] = {s.future[k].x, s.future[k].y, s.future[k].yaw};
  return t;
}

SemanticGrid token_grid(const ModelConfig& config) {
  const int stride = 1 << static_cast<int>(config.encoder_channels.size());
  SemanticGrid g{config.view_height / stride, config.view_width / stride};
  if (g.rows * g.cols != config.tokens_per_view())
    throw ConfigError("token grid " + std::to_string(g.rows) + "x" + std::to_string(g.cols) +
                      " does not give the " + std::to_string(config.tokens_per_view()) +
                      " tokens per view of preset " + config.preset);
  return g;
}

int semantic_group(std::uint8_t id) {
  using C = seal::scenarios::SemanticClass;
  switch (static_cast<C>(id)) {
    case C::kSky: return 0;
    case C::kRoad: return 1;
    case C::kLaneMarking: return 2;
    case C::kSidewalk:
    case C::kKerb: return 3;
    case C::kBuilding:
    case C::kVegetation: return 4;
    case C::kPole:
    case C::kTrafficLight: return 5;
    case C::kCar:
    case C::kVan: return 6;
    case C::kTruck:
    case C::kBus: return 7;
    case C::kCyclist:
    case C::kPedestrian: return 8;
    default: return -1;
  }
}

std::vector<float> semantic_token_targets(const std::vector<std::uint8_t>& ids, int width,
                                          int height, SemanticGrid grid) {
  if (grid.rows < 1 || grid.cols < 1 || width < grid.cols || height < grid.rows)
    throw std::invalid_argument("semantic map " + std::to_string(width) + "x" +
                                std::to_string(height) + " is smaller than the token grid " +
                                std::to_string(grid.cols) + "x" + std::to_string(grid.rows));
  if (ids.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("semantic map has " + std::to_string(ids.size()) +
                                " ids, expected " + std::to_string(width) + "x" +
                                std::to_string(height));
  constexpr double kSaturation = 0.02;  // a group covering 2 % of a cell counts fully
  std::vector<float> out(static_cast<std::size_t>(grid.rows * grid.cols * kSemanticGroups), 0.0f);
  for (int r = 0; r < grid.rows; ++r) {
    const int y0 = r * height / grid.rows, y1 = (r + 1) * height / grid.rows;
    for (int c = 0; c < grid.cols; ++c) {
      const int x0 = c * width / grid.cols, x1 = (c + 1) * width / grid.cols;
      std::array<int, kSemanticGroups> count{};
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const int g =
              semantic_group(ids[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                 static_cast<std::size_t>(x)]);
          if (g >= 0) ++count[static_cast<std::size_t>(g)];
        }
      const double cell = static_cast<double>((y1 - y0) * (x1 - x0));
      float* dst = out.data() + static_cast<std::size_t>((r * grid.cols + c) * kSemanticGroups);
      for (int g = 0; g < kSemanticGroups; ++g)
        dst[g] = static_cast<float>(
            std::min(1.0, count[static_cast<std::size_t>(g)] / cell / kSaturation));
    }
  }
  return out;
}

std::vector<float> hazard_cell_targets(const std::vector<seal::scenarios::Sample::ImageBox>& boxes,
                                       SemanticGrid grid) {
  if (grid.rows < 1 || grid.cols < 1)
    throw std::invalid_argument("hazard-cell grid " + std::to_string(grid.cols) + "x" +
                                std::to_string(grid.rows) + " is empty");
  for (const auto& b : boxes)
    if (!(b.x0 >= 0 && b.y0 >= 0 && b.x1 <= 1 && b.y1 <= 1 && b.x0 <= b.x1 && b.y0 <= b.y1))
      throw std::invalid_argument("hazard box (" + std::to_string(b.x0) + ", " +
                                  std::to_string(b.y0) + ") - (" + std::to_string(b.x1) + ", " +
                                  std::to_string(b.y1) +
                                  ") is not inside the image as fractions [0,1]");
  constexpr double kSaturation = 0.02;  // as semantic_token_targets
  std::vector<float> out(static_cast<std::size_t>(grid.rows * grid.cols), 0.0f);
  const double cw = 1.0 / grid.cols, ch = 1.0 / grid.rows;
  for (int r = 0; r < grid.rows; ++r)
    for (int col = 0; col < grid.cols; ++col) {
      const double x0 = col * cw, x1 = (col + 1) * cw, y0 = r * ch, y1 = (r + 1) * ch;
      double area = 0.0;
      for (const auto& b : boxes)
        area += std::max(0.0, std::min(x1, b.x1) - std::max(x0, b.x0)) *
                std::max(0.0, std::min(y1, b.y1) - std::max(y0, b.y0));
      out[static_cast<std::size_t>(r * grid.cols + col)] =
          static_cast<float>(std::min(1.0, area / (cw * ch) / kSaturation));
    }
  return out;
}

namespace {

// What the reader left out of a root, one line per frame (at most 5 of each kind).
void print_reader_problems(const std::string& root, const seal::scenarios::LoadReport& rep,
                           double pair_tolerance_ms) {
  for (std::size_t i = 0; i < rep.backwards.size() && i < 5; ++i)
    std::fprintf(stderr, "%s: %s: dropped, its sequence split there\n", root.c_str(),
                 seal::scenarios::describe(rep.backwards[i]).c_str());
  for (std::size_t i = 0; i < rep.contradicted_pairs.size() && i < 5; ++i)
    std::fprintf(stderr, "%s: %s: not used\n", root.c_str(),
                 seal::scenarios::describe(rep.contradicted_pairs[i], pair_tolerance_ms).c_str());
  if (rep.backwards.size() > 5 || rep.contradicted_pairs.size() > 5)
    std::fprintf(stderr,
                 "%s: %zu frames dropped (timestamps going backwards), %zu pairs not used in all\n",
                 root.c_str(), rep.backwards.size(), rep.contradicted_pairs.size());
}

}  // namespace

namespace {

namespace sc = seal::scenarios;

// Why a frame was dropped: the key it is counted under (LoadedSet::dropped_by_reason) and the
// message naming the file.
struct Drop {
  std::string reason, message;
};

// Both views of `s` decoded to the model's input size into `t`, each refused when its header
// differs from the size the calibration gives; the views' source sizes in `vehicle_size` /
// `infra_size`. The first failure, if any.
std::optional<Drop> decode_views(const sc::Sample& s, int view_width, int view_height,
                                 TrainSample& t, sc::SourceSize& vehicle_size,
                                 sc::SourceSize& infra_size) {
  auto v = sc::decode_rgb_file(s.vehicle_image, view_width, view_height,
                               {s.vehicle_image_width, s.vehicle_image_height});
  if (!v.ok()) return Drop{sc::failure_name(v.failure), v.error};
  vehicle_size = {v.source_width, v.source_height};
  t.vehicle = {view_height, view_width, std::move(v.image.data)};
  if (s.infra_image.empty()) return std::nullopt;
  auto in = sc::decode_rgb_file(s.infra_image, view_width, view_height,
                                {s.infra_image_width, s.infra_image_height});
  if (!in.ok()) return Drop{sc::failure_name(in.failure), in.error};
  infra_size = {in.source_width, in.source_height};
  t.infra = {view_height, view_width, std::move(in.image.data)};
  return std::nullopt;
}

// The sample's fields other than the images.
void copy_fields(const sc::Sample& s, std::size_t i, TrainSample& t) {
  t.sequence_id = s.sequence_id;
  t.frame_index = static_cast<std::uint32_t>(i);
  t.description = s.description;
  t.scenario_label = s.scenario_label;
  t.ego_speed = s.ego_speed;
  t.ego_accel = s.ego_accel;
  t.ego_yaw_rate = s.ego_yaw_rate;
  t.future = to_trajectory(s);
  t.rsu_hazard = s.future_yield_hidden < 0 ? -1 : (s.future_yield_hidden == 2 ? 1 : 0);
}

// The hazard-cell and semantic targets of a decoded frame (maps of their image's size); the
// failure (a broken map or box drops the frame like a broken image), if any.
std::optional<Drop> add_targets(const std::filesystem::path& root, const sc::Sample& s,
                                SemanticGrid semantic, sc::SourceSize vehicle_size,
                                sc::SourceSize infra_size, TrainSample& t) {
  try {
    if (s.infra_hazard_known && !t.infra.empty())
      t.infra_hazard_cells = hazard_cell_targets(s.infra_hazard_boxes, semantic);
  } catch (const std::exception& e) {
    return Drop{"hazard_boxes", root.string() + " frame " + s.vehicle_frame_id + ": " + e.what()};
  }
  try {
    if (auto m = sc::read_semantic(root, sc::Side::kVehicle, s.vehicle_frame_id, vehicle_size))
      t.vehicle_semantic = semantic_token_targets(m->ids, m->width, m->height, semantic);
    if (!s.infra_frame_id.empty())
      if (auto m = sc::read_semantic(root, sc::Side::kInfrastructure, s.infra_frame_id, infra_size))
        t.infra_semantic = semantic_token_targets(m->ids, m->width, m->height, semantic);
  } catch (const std::exception& e) {
    return Drop{"semantic_map", e.what()};
  }
  return std::nullopt;
}

// The dropped frames by reason and the first few messages, on stderr.
void print_drops(const LoadedSet& r, std::size_t frames) {
  if (r.decode_errors == 0) return;
  std::string reasons;
  for (const auto& [reason, n] : r.dropped_by_reason)
    reasons += (reasons.empty() ? "" : ", ") + std::to_string(n) + " " + reason;
  std::fprintf(stderr, "warning: %zu of %zu frames dropped (%s); the first:\n", r.decode_errors,
               frames, reasons.c_str());
  for (const auto& m : r.dropped_examples) std::fprintf(stderr, "  %s\n", m.c_str());
}

}  // namespace

LoadedSet load_spd(const std::vector<std::string>& roots, int view_height, int view_width,
                   int threads, std::size_t max_samples, bool progress, SemanticGrid semantic,
                   const seal::scenarios::ReaderOptions& reader) {
  std::vector<seal::scenarios::Sample> all;
  std::vector<std::size_t> root_of;  // index into roots, per sample
  for (std::size_t r = 0; r < roots.size(); ++r) {
    seal::scenarios::LoadReport rep;
    auto s = seal::scenarios::load_samples(roots[r], reader, &rep);
    print_reader_problems(roots[r], rep, reader.pair_tolerance_ms);
    all.insert(all.end(), std::make_move_iterator(s.begin()), std::make_move_iterator(s.end()));
    root_of.resize(all.size(), r);
  }
  if (max_samples > 0 && all.size() > max_samples) {
    std::vector<seal::scenarios::Sample> kept;
    std::vector<std::size_t> kept_root;
    const double stride = static_cast<double>(all.size()) / static_cast<double>(max_samples);
    for (std::size_t i = 0; i < max_samples; ++i) {
      const auto k = static_cast<std::size_t>(static_cast<double>(i) * stride);
      kept.push_back(std::move(all[k]));
      kept_root.push_back(root_of[k]);
    }
    all = std::move(kept);
    root_of = std::move(kept_root);
  }
  const bool with_semantic = semantic.rows > 0 && semantic.cols > 0;
  std::vector<TrainSample> out(all.size());
  std::vector<std::optional<Drop>> drops(all.size());  // per frame; each written by one worker
  std::atomic<std::size_t> next{0}, done{0};
  auto work = [&] {
    for (std::size_t i = next++; i < all.size(); i = next++) {
      sc::SourceSize vehicle_size, infra_size;
      drops[i] = decode_views(all[i], view_width, view_height, out[i], vehicle_size, infra_size);
      if (drops[i]) continue;
      copy_fields(all[i], i, out[i]);
      if (with_semantic)
        drops[i] =
            add_targets(roots[root_of[i]], all[i], semantic, vehicle_size, infra_size, out[i]);
      if (drops[i]) continue;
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
    if (drops[i]) {
      ++r.decode_errors;
      ++r.dropped_by_reason[drops[i]->reason];
      if (r.dropped_examples.size() < kDroppedExamples)
        r.dropped_examples.push_back(drops[i]->message);
      continue;
    }
    r.samples.push_back(std::move(out[i]));
    r.meta.push_back(std::move(all[i]));
  }
  print_drops(r, all.size());
  return r;
}

std::vector<std::string> sample_worlds(const std::vector<std::string>& roots,
                                       const LoadedSet& set) {
  std::map<std::string, std::string> world;  // sequence -> source world
  for (const auto& root : roots) {
    const seal::scenarios::SpdReader reader(root);
    for (const auto& entry : reader.sidecar_sequences())
      world.emplace(entry.first,
                    seal::scenarios::source_world(reader.sidecar_sequences(), entry.first));
  }
  std::vector<std::string> out;
  out.reserve(set.samples.size());
  for (const auto& s : set.samples) {
    const auto it = world.find(s.sequence_id);
    out.push_back(it == world.end() ? s.sequence_id : it->second);
  }
  return out;
}

std::vector<int> world_folds(const std::vector<std::string>& roots, const LoadedSet& set,
                             int folds) {
  if (folds < 2) throw ConfigError("world folds must be >= 2, got " + std::to_string(folds));
  const auto worlds_of = sample_worlds(roots, set);
  std::map<std::string, int> fold_of;
  for (const auto& w : worlds_of) fold_of.emplace(w, 0);
  int k = 0;
  for (auto& [w, f] : fold_of) f = k++ % folds;  // sorted order, dealt round-robin
  std::vector<int> out;
  out.reserve(worlds_of.size());
  for (const auto& w : worlds_of) out.push_back(fold_of.at(w));
  return out;
}

void select_fold(LoadedSet& set, const std::vector<int>& folds_of, int fold, bool keep) {
  if (folds_of.size() != set.samples.size())
    throw std::invalid_argument("select_fold: one fold per sample expected");
  LoadedSet kept;
  kept.decode_errors = set.decode_errors;
  kept.dropped_by_reason = set.dropped_by_reason;
  kept.dropped_examples = set.dropped_examples;
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    if ((folds_of[i] == fold) != keep) continue;
    kept.samples.push_back(std::move(set.samples[i]));
    kept.meta.push_back(std::move(set.meta[i]));
  }
  set = std::move(kept);
}

}  // namespace seal::model::tools
