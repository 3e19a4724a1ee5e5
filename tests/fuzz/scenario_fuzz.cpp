// Scenario YAML (seal-launch, seal-rsu, seal-vehicle): parse_scenario as seal-launch --dry-run
// reads a file; relative paths resolve against the source tree (shipped profiles, models).
#include "fuzz_util.hpp"
#include "seal/agents/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  seal::fuzz::expect_only<seal::agents::ScenarioError>([&] {
    const auto config = seal::agents::parse_scenario(seal::fuzz::text_of(data, size), "fuzz.yaml",
                                                     {}, SEAL_SOURCE_DIR);
    // The run folder's resolved.yaml must read back (seal-rsu and seal-vehicle load it).
    (void)seal::agents::parse_scenario(config.resolved_yaml, "resolved.yaml", {}, SEAL_SOURCE_DIR);
  });
  return 0;
}
