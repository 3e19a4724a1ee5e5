// Link-profile YAML (channel/profiles/*.yaml, scenario link blocks): parse_profile, then
// validate() on what it accepted (the shim validates again when it builds a link).
#include "fuzz_util.hpp"
#include "seal/channel/link_profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  seal::fuzz::expect_only<seal::channel::ProfileError>([&] {
    const auto profile = seal::channel::parse_profile(seal::fuzz::text_of(data, size), "fuzz.yaml");
    seal::channel::validate(profile, "fuzz.yaml");
  });
  return 0;
}
