// Closed-loop evaluation YAML (experiments/closed-loop/*.yaml, seal-closed-loop).
#include "fuzz_util.hpp"
#include "seal/closedloop/config.hpp"
#include "seal/common/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  seal::fuzz::expect_only<seal::common::LocatedError>([&] {
    (void)seal::closedloop::parse_closed_loop_config(seal::fuzz::text_of(data, size), "fuzz.yaml");
  });
  return 0;
}
