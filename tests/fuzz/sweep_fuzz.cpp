// Sweep YAML (seal-sweep): parse_sweep with every point validated, as the CLI does. The file is
// named inside sweeps/ so that a relative `scenario:` finds the shipped scenarios.
#include "fuzz_util.hpp"
#include "seal/sweep/sweep_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  seal::sweep::LoadOptions options;
  options.base_dir = SEAL_SOURCE_DIR;
  seal::fuzz::expect_only<seal::sweep::SweepError>([&] {
    (void)seal::sweep::parse_sweep(seal::fuzz::text_of(data, size),
                                   SEAL_SOURCE_DIR "/sweeps/fuzz.yaml", options);
  });
  return 0;
}
