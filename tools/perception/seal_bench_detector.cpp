// seal-bench-detector: the RSU detector's latency (docs/perception.md). Google Benchmark runs
// each case as single forwards (one iteration per repetition), so its _median row is the p50
// of one frame; the tool also prints p50 / p90 over those frames itself.
//   build/bin/seal-bench-detector [--model DIR] [--threads N] [--benchmark_repetitions=30]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "seal/perception/detector.hpp"

namespace sp = seal::perception;

namespace {

// A deterministic 8-bit RGB frame (gradients and stripes; the content does not change the cost).
std::vector<std::uint8_t> pattern(int height, int width) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(height) * width * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
      p[0] = static_cast<std::uint8_t>(x * 255 / width);
      p[1] = static_cast<std::uint8_t>(y * 255 / height);
      p[2] = static_cast<std::uint8_t>(((x / 16 + y / 16) % 2) * 200);
    }
  }
  return rgb;
}

std::map<std::string, std::vector<double>> g_ms;  // per case, one entry per timed frame

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

// One forward of a 640x384 input (a 640x360 frame letterboxed), as the RSU runs it.
void forward_case(benchmark::State& state, const sp::Detector* detector) {
  const std::vector<std::uint8_t> input = pattern(384, 640);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(detector->forward(input, 384, 640));
    g_ms["forward 640x384"].push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
}

// A 640x360 frame end to end: letterbox, forward, decode.
void detect_case(benchmark::State& state, const sp::Detector* detector) {
  const std::vector<std::uint8_t> frame = pattern(360, 640);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(detector->detect(frame, 360, 640));
    g_ms["detect 640x360"].push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
}

}  // namespace

int main(int argc, char** argv) {
  // 30 single-frame repetitions unless --benchmark_repetitions says otherwise.
  std::vector<char*> args(argv, argv + argc);
  std::string repetitions = "--benchmark_repetitions=30";
  if (std::none_of(args.begin(), args.end(), [](const char* a) {
        return std::strncmp(a, "--benchmark_repetitions", 23) == 0;
      })) {
    args.insert(args.begin() + 1, repetitions.data());
  }
  argc = static_cast<int>(args.size());
  argv = args.data();
  benchmark::Initialize(&argc, argv);
  std::string model = SEAL_DETECTOR_DIR;
  int threads = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--model") == 0 && i + 1 < argc) {
      model = argv[++i];
    } else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "seal-bench-detector: unknown option %s (--model DIR, --threads N, "
                   "--benchmark_*)\n",
                   argv[i]);
      return 2;
    }
  }
  sp::set_threads(threads);
  try {
    const sp::Detector detector(sp::ModelFiles::installed(model));
    const std::vector<std::uint8_t> warm = pattern(384, 640);
    for (int i = 0; i < 3; ++i) (void)detector.forward(warm, 384, 640);  // allocator, kernels
    for (auto* b :
         {benchmark::RegisterBenchmark("detector/forward_640x384", forward_case, &detector),
          benchmark::RegisterBenchmark("detector/detect_640x360", detect_case, &detector)}) {
      b->Unit(benchmark::kMillisecond)->Iterations(1)->ReportAggregatesOnly(true);
    }
    benchmark::RunSpecifiedBenchmarks();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seal-bench-detector: %s\n", e.what());
    return 1;
  }
  for (const auto& [name, ms] : g_ms) {
    std::printf("%s, %d torch thread(s): p50 %.1f ms, p90 %.1f ms over %zu frames\n", name.c_str(),
                threads, percentile(ms, 0.5), percentile(ms, 0.9), ms.size());
  }
  benchmark::Shutdown();
  return 0;
}
