// A point's results.json as seal-sweep reads it back when it resumes or reports (runner.cpp:
// parsed with exceptions off, then flattened into points.csv / points.json columns).
#include <nlohmann/json.hpp>

#include "fuzz_util.hpp"
#include "seal/sweep/results.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  seal::sweep::PointRecord row;
  row.metrics = seal::sweep::flatten_results(j);
  const double offered = seal::sweep::offered_bytes_per_tick(j);
  if (offered == offered) row.metrics["channel.offered_bytes_per_tick"] = offered;
  const double received = seal::sweep::received_bytes_per_tick(row.metrics);
  if (received == received) row.metrics["received_bytes_per_tick"] = received;
  (void)seal::sweep::to_csv({}, {row});
  (void)seal::sweep::to_json("fuzz", {}, {row}).dump();
  return 0;
}
