// seal-gen: generates synthetic cooperative V2X-Seq-SPD datasets, validates SPD folders (also
// real DAIR-V2X ones), prints occlusion/behaviour statistics and benchmarks generation speed.
// jpeglib.h uses FILE and size_t without declaring them: <cstdio> must come first.
// clang-format off
#include <cstdio>
#include <jpeglib.h>
// clang-format on

#include <CLI/CLI.hpp>
#include <chrono>
#include <csetjmp>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "seal/common/cli.hpp"
#include "seal/scenarios/generator.hpp"
#include "seal/scenarios/image_io.hpp"
#include "seal/scenarios/renderer.hpp"
#include "seal/scenarios/spd.hpp"
#include "seal/scenarios/world.hpp"

namespace {

// Baseline for the decode figure: bare libjpeg-turbo at 1/8 DCT scaling into an RGB buffer (what
// decode_rgb asks OpenCV for at 1080p -> model size), no OpenCV, no resize. Returns false on error.
bool libjpeg_decode_eighth(const std::vector<std::uint8_t>& bytes, std::vector<std::uint8_t>& out) {
  struct ErrorMgr {
    jpeg_error_mgr pub;
    std::jmp_buf jump;
  };
  jpeg_decompress_struct c{};
  ErrorMgr err{};
  c.err = jpeg_std_error(&err.pub);
  err.pub.error_exit = [](j_common_ptr info) {
    std::longjmp(reinterpret_cast<ErrorMgr*>(info->err)->jump, 1);
  };
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&c);
    return false;
  }
  jpeg_create_decompress(&c);
  jpeg_mem_src(&c, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&c, TRUE);
  c.scale_num = 1;
  c.scale_denom = 8;
  c.out_color_space = JCS_RGB;
  jpeg_start_decompress(&c);
  out.resize(static_cast<std::size_t>(c.output_width) * c.output_height * 3);
  while (c.output_scanline < c.output_height) {
    JSAMPROW row = out.data() + static_cast<std::size_t>(c.output_scanline) * c.output_width * 3;
    jpeg_read_scanlines(&c, &row, 1);
  }
  jpeg_finish_decompress(&c);
  jpeg_destroy_decompress(&c);
  return true;
}

bool parse_resolution(const std::string& s, int& w, int& h) {
  const auto x = s.find('x');
  if (x == std::string::npos) return false;
  try {
    std::size_t p1 = 0, p2 = 0;
    w = std::stoi(s.substr(0, x), &p1);
    h = std::stoi(s.substr(x + 1), &p2);
    return p1 == x && p2 == s.size() - x - 1 && w >= 64 && h >= 36 && w <= 7680 && h <= 4320;
  } catch (const std::logic_error&) {
    return false;
  }
}

void progress_bar(int done, int total, std::chrono::steady_clock::time_point t0) {
  static double last = -1.0;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (done != total && el - last < 0.25) return;
  last = el;
  const double fps = done / std::max(el, 1e-6);
  const int width = 30, fill = total > 0 ? done * width / total : width;
  std::fprintf(stderr, "\r[%.*s%*s] %3d%% %d/%d frames %.1f fps ETA %.0f s ", fill,
               "##############################", width - fill, "",
               total > 0 ? done * 100 / total : 100, done, total, fps,
               fps > 0 ? (total - done) / fps : 0.0);
  if (done == total) std::fprintf(stderr, "\n");
}

// Vehicle view | infrastructure view | bird's-eye plot of the ground-truth future and obstacles.
int write_preview(const std::string& dir, const std::string& frame_id, const std::string& png) {
  seal::scenarios::ReaderOptions ro;
  const auto samples = seal::scenarios::load_samples(dir, ro);
  const seal::scenarios::Sample* s = nullptr;
  for (const auto& x : samples)
    if (frame_id.empty() ? (x.infra_only_agents > 0 && !s) : x.vehicle_frame_id == frame_id) s = &x;
  if (!s && !samples.empty()) s = &samples.front();
  if (!s) {
    std::cerr << "seal-gen: no sample in " << dir << "\n";
    return 1;
  }
  const int h = 360, w = 640;
  auto view = [&](const std::filesystem::path& p) {
    auto r = seal::scenarios::decode_rgb_file(p, w, h);
    cv::Mat m(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
    if (r.ok()) cv::cvtColor(cv::Mat(h, w, CV_8UC3, r.image.data.data()), m, cv::COLOR_RGB2BGR);
    return m;
  };
  cv::Mat v = view(s->vehicle_image), i = view(s->infra_image);
  cv::Mat bev(h, h, CV_8UC3, cv::Scalar(245, 245, 245));
  const double scale = h / 80.0;  // 80 m across; ego at bottom centre + 20 m
  auto px = [&](double x, double y) {
    return cv::Point2f(static_cast<float>(h / 2 - y * scale),
                       static_cast<float>(h - 20 * scale - x * scale));
  };
  for (int g = -40; g <= 60; g += 10)
    cv::line(bev, px(g, -40), px(g, 40), cv::Scalar(225, 225, 225));
  for (int g = -40; g <= 40; g += 10)
    cv::line(bev, px(-20, g), px(60, g), cv::Scalar(225, 225, 225));
  auto draw_box = [&](const seal::geometry::Box2& b, const cv::Scalar& c, int thick) {
    const double cs = std::cos(b.yaw), sn = std::sin(b.yaw);
    std::vector<cv::Point> pts;
    for (auto [u, q] : {std::pair{0.5, 0.5}, {0.5, -0.5}, {-0.5, -0.5}, {-0.5, 0.5}}) {
      const double x = b.x + u * b.length * cs - q * b.width * sn,
                   y = b.y + u * b.length * sn + q * b.width * cs;
      pts.push_back(px(x, y));
    }
    cv::polylines(bev, pts, true, c, thick, cv::LINE_AA);
  };
  for (std::size_t k = 0; k < s->future_obstacles.size(); k += 3)
    for (const auto& b : s->future_obstacles[k]) draw_box(b, cv::Scalar(200, 170, 150), 1);
  for (const auto& b : s->obstacles_now)
    draw_box(b,
             b.cls == seal::geometry::ObstacleClass::kPedestrian ? cv::Scalar(0, 120, 255)
                                                                 : cv::Scalar(160, 60, 20),
             2);
  draw_box(seal::geometry::ego_box({0, 0, 0}), cv::Scalar(0, 160, 0), 2);
  cv::Point2f prev = px(0, 0);
  for (const auto& p : s->future) {
    cv::line(bev, prev, px(p.x, p.y), cv::Scalar(0, 0, 220), 2, cv::LINE_AA);
    cv::circle(bev, px(p.x, p.y), 3, cv::Scalar(0, 0, 220), -1, cv::LINE_AA);
    prev = px(p.x, p.y);
  }
  cv::putText(bev, "BEV 80 m, GT future (red), now (blue/orange), future obstacles (grey)", {4, 14},
              cv::FONT_HERSHEY_SIMPLEX, 0.33, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  cv::putText(v, "vehicle " + s->vehicle_frame_id, {6, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(255, 255, 255), 2);
  cv::putText(i,
              "infrastructure " + s->infra_frame_id +
                  " (infra-only agents: " + std::to_string(s->infra_only_agents) + ")",
              {6, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 2);
  cv::Mat row;
  cv::hconcat(std::vector<cv::Mat>{v, i, bev}, row);
  if (!cv::imwrite(png, row)) {
    std::cerr << "seal-gen: cannot write " << png << "\n";
    return 1;
  }
  std::cout << "preview of frame " << s->vehicle_frame_id << " -> " << png << "\n"
            << s->description << "\n"
            << s->infra_description << "\n";
  return 0;
}

// The command line.
struct Cli {
  std::string out, check_dir, resolution = "1920x1080";
  int sequences = 10, frames = 50, threads = 2, quality = 90, bench_frames = 40;
  std::uint64_t seed = 1;
  bool no_maps = false, stats = false, bench = false;
  double hidden_hazards = 0.0;
  bool hazard_twins = false;
  bool decisive = false;
  std::string road_users = "boxes";
  std::string preview_dir, preview_frame, preview_png = "preview.png";
};

void add_options(CLI::App& app, Cli& c) {
  app.add_option("--out", c.out, "Output SPD folder (created; must not exist or be empty)");
  app.add_option("--sequences", c.sequences, "Number of sequences (each a new random world)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--frames-per-sequence", c.frames,
                 "Recorded 10 Hz frames per sequence; every frame gets a 5 s future")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", c.seed, "Random seed; same seed and options give byte-identical output");
  app.add_option("--resolution", c.resolution,
                 "Image size WxH for both cameras (intrinsics scale with it)");
  app.add_option("--quality", c.quality, "JPEG quality of the images")->check(CLI::Range(1, 100));
  app.add_option("--threads", c.threads, "Worker threads (sequences generated in parallel)")
      ->check(CLI::Range(1, 64));
  app.add_option("--hidden-hazards", c.hidden_hazards,
                 "Share of four-way worlds with a hidden hazard: a vehicle from the ego's right, "
                 "behind a parked "
                 "truck, that the expert must yield to and only the RSU camera (aimed up that arm) "
                 "sees; 0 keeps "
                 "every world as without this option")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag(
      "--hazard-twins", c.hazard_twins,
      "Training data: each hidden-hazard world is followed by its twin, the same world (and "
      "vehicle "
      "view) with the hazard's presence inverted, so that only the RSU image tells the two apart; "
      "needs --hidden-hazards > 0");
  app.add_flag("--decisive-hazards", c.decisive,
               "With --hazard-twins: keep only twin pairs in which the hazard decides the ego's "
               "future after the "
               "recorded frames (the ego moves identically in both twins over the frames and their "
               "history, and "
               "the first frame's 4.5 s waypoint differs by > 1 m); other pairs are re-drawn");
  app.add_option("--road-users", c.road_users,
                 "How road users are drawn: boxes (a few coloured boxes each; what the shipped "
                 "planner was trained on) or detailed (body shape, glasshouse and windows, wheels, "
                 "lights; what a COCO detector recognises, docs/world.md)")
      ->check(CLI::IsMember({"boxes", "detailed"}));
  app.add_flag("--no-maps", c.no_maps, "Do not write seal/depth and seal/semantic PNGs (faster)");
  app.add_flag("--stats", c.stats,
               "Print occlusion, behaviour and JPEG-size statistics after generating");
  app.add_option("--check", c.check_dir,
                 "Validate an SPD folder (synthetic or real DAIR-V2X) and exit: files, "
                 "calibrations, labels, image "
                 "sizes, cooperative pairs their timestamps contradict and timestamps that go "
                 "backwards (each error "
                 "names the frames); exit status 1 when there are errors");
  app.add_flag("--bench", c.bench,
               "Benchmark dual-view generation incl. JPEG encoding (no disk output) and exit");
  app.add_option("--bench-frames", c.bench_frames, "Frames rendered by --bench")
      ->check(CLI::Range(1, 100000));
  app.add_option("--preview", c.preview_dir,
                 "Write a PNG (vehicle view | infrastructure view | bird's-eye plot) of one "
                 "sample of an SPD folder and exit");
  app.add_option("--preview-frame", c.preview_frame,
                 "Vehicle frame id for --preview (default: first frame with an "
                 "infrastructure-only agent)");
  app.add_option("--preview-out", c.preview_png, "Output PNG of --preview");
}

// --check: validates an SPD folder.
int run_check(const std::string& check_dir) {
  const auto rep = seal::scenarios::check_dataset(check_dir);
  std::cout << "vehicle frames " << rep.vehicle_frames << ", infrastructure frames "
            << rep.infra_frames << ", cooperative pairs " << rep.coop_pairs << ", sidecar frames "
            << rep.sidecar_frames << ", samples " << rep.samples << ", unmatched vehicle frames "
            << rep.unmatched << "\n";
  for (const auto& e : rep.errors) std::cout << "ERROR " << e << "\n";
  std::cout << (rep.errors.empty() ? "OK"
                                   : "FAILED: " + std::to_string(rep.errors.size()) + " errors")
            << "\n";
  return rep.errors.empty() ? 0 : 1;
}

// --bench: generation speed with and without maps, then the decode path of training / seal-eval
// / the vehicle agent (two views to 160x96) against bare libjpeg-turbo.
int run_bench(seal::scenarios::GenOptions opt, const Cli& c) {
  const int w = opt.width, h = opt.height;
  opt.write = false;
  opt.frames_per_sequence = std::min(c.bench_frames, 20);
  opt.sequences = (c.bench_frames + opt.frames_per_sequence - 1) / opt.frames_per_sequence;
  for (bool maps : {false, true}) {
    opt.maps = maps;
    const std::clock_t c0 = std::clock();
    const auto s = seal::scenarios::generate_dataset(opt);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf(
        "bench %dx%d, %d threads, maps %s: %d dual-view frames in %.2f s wall = %.2f frames/s; "
        "CPU %.1f ms per dual-view frame (JPEG q%d, vehicle %.0f-%.0f KiB, infrastructure "
        "%.0f-%.0f KiB)\n",
        w, h, c.threads, maps ? "on " : "off", s.frames, s.seconds, s.frames / s.seconds,
        1000.0 * cpu / s.frames, c.quality, s.vehicle_jpeg.min / 1024, s.vehicle_jpeg.max / 1024,
        s.infra_jpeg.min / 1024, s.infra_jpeg.max / 1024);
  }
  // Decode path of training / seal-eval / the vehicle agent: two views to 160x96.
  std::mt19937_64 rng(c.seed);
  seal::scenarios::World world(seal::scenarios::random_world_config(rng), c.seed);
  const seal::scenarios::Renderer renderer(w, h, c.seed);
  const auto snap = world.snapshot();
  const auto& ego = snap.agents[0];
  const auto vj = seal::scenarios::encode_jpeg(
      renderer
          .render(world.map(), snap, seal::scenarios::vehicle_camera(ego.x, ego.y, ego.yaw, w, h),
                  0, false, 1)
          .rgb,
      c.quality);
  const auto ij = seal::scenarios::encode_jpeg(
      renderer
          .render(world.map(), snap, seal::scenarios::infra_camera(world.map(), w, h), -1, false, 2)
          .rgb,
      c.quality);
  const int reps = 50;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  std::size_t bytes = 0;
  for (int r = 0; r < reps; ++r) {
    const auto a = seal::scenarios::decode_rgb(vj, 160, 96);
    const auto b = seal::scenarios::decode_rgb(ij, 160, 96);
    if (!a.ok() || !b.ok()) throw std::runtime_error("bench decode failed: " + a.error + b.error);
    bytes += a.image.data.size() + b.image.data.size();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf(
      "decode two %dx%d JPEGs (%.0f + %.0f KiB) to 160x96 RGB: %.2f ms wall, %.2f ms CPU per pair "
      "(1 thread, %d reps, %zu bytes out)\n",
      w, h, vj.size() / 1024.0, ij.size() / 1024.0, 1000.0 * wall / reps, 1000.0 * cpu / reps, reps,
      bytes);
  // Same images through bare libjpeg-turbo at 1/8 scale: the entropy-decoding floor.
  std::vector<std::uint8_t> buf;
  const std::clock_t c1 = std::clock();
  for (int r = 0; r < reps; ++r) {
    if (!libjpeg_decode_eighth(vj, buf) || !libjpeg_decode_eighth(ij, buf))
      throw std::runtime_error("bench: libjpeg baseline decode failed");
  }
  const double cpu_base = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
  std::printf(
      "baseline, bare libjpeg-turbo %d at 1/8 scale (no OpenCV, no resize): %.2f ms CPU per pair; "
      "decode_rgb / baseline = %.3f\n",
      LIBJPEG_TURBO_VERSION_NUMBER, 1000.0 * cpu_base / reps, cpu / cpu_base);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "seal-gen: synthetic cooperative driving data in DAIR-V2X V2X-Seq-SPD layout (vehicle + "
      "infrastructure "
      "views, labels, calibrations, sidecar with descriptions, 5 s futures, depth and semantic "
      "maps)."};
  Cli c;
  add_options(app, c);
  if (const auto rc = seal::common::parse_cli(app, argc, argv, "seal-gen")) return *rc;
  int w = 0, h = 0;
  if (!parse_resolution(c.resolution, w, h)) {
    std::cerr << "seal-gen: error: --resolution must be WxH (64x36 .. 7680x4320), got '"
              << c.resolution << "'\n";
    return 2;
  }
  try {
    if (!c.preview_dir.empty()) return write_preview(c.preview_dir, c.preview_frame, c.preview_png);
    if (!c.check_dir.empty()) return run_check(c.check_dir);
    seal::scenarios::GenOptions opt;
    opt.width = w;
    opt.height = h;
    opt.jpeg_quality = c.quality;
    opt.threads = c.threads;
    opt.seed = c.seed;
    opt.maps = !c.no_maps;
    opt.hidden_hazard_rate = c.hidden_hazards;
    if (c.hazard_twins && c.hidden_hazards <= 0) {
      std::cerr << "seal-gen: error: --hazard-twins needs --hidden-hazards > 0 (there are no "
                   "hazards to invert)\n";
      return 2;
    }
    opt.hazard_twins = c.hazard_twins;
    if (c.decisive && !c.hazard_twins) {
      std::cerr << "seal-gen: error: --decisive-hazards needs --hazard-twins (it compares the two "
                   "twins)\n";
      return 2;
    }
    opt.decisive_hazards = c.decisive;
    opt.road_users = c.road_users == "detailed" ? seal::scenarios::RoadUserStyle::kDetailed
                                                : seal::scenarios::RoadUserStyle::kBoxes;
    if (c.bench) return run_bench(opt, c);
    if (c.out.empty()) {
      std::cerr << "seal-gen: error: --out is required (or use --check / --bench)\n";
      return 2;
    }
    opt.out = c.out;
    opt.sequences = c.sequences;
    opt.frames_per_sequence = c.frames;
    const auto t0 = std::chrono::steady_clock::now();
    const auto s =
        seal::scenarios::generate_dataset(opt, [&](int d, int t) { progress_bar(d, t, t0); });
    std::cout << "wrote " << s.frames << " dual-view frames in " << s.sequences << " sequences to "
              << c.out << " (" << s.seconds << " s)\n";
    if (c.stats) std::cout << seal::scenarios::format_stats(s);
    return 0;
  } catch (const seal::scenarios::SpdError& e) {
    std::cerr << "seal-gen: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "seal-gen: error: " << e.what() << "\n";
    return 1;
  }
}
