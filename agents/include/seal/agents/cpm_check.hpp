// What a vehicle refuses to act on in an RSU object list (after its checksum matched): the
// checksum only proves the list is what the sender sealed, not that it makes sense. A list is
// dropped (and counted) when a field is not finite, an object is absurd in size, speed or place,
// its class is unknown, its measurement time lies outside [-10 s, +0.1 s] of the list's reference
// time, or it holds more than kMaxCpmObjects objects; at planning time a list measured more than
// kCpmFutureToleranceNs after the tick is from the future (clocks or sender wrong) and dropped
// too (docs/closed-loop.md, "Safety layer").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "seal/idl/topics.hpp"

namespace seal::agents {

inline constexpr std::size_t kMaxCpmObjects = 128;                  // ETSI CPM: at most 128 objects
inline constexpr std::int64_t kCpmFutureToleranceNs = 100'000'000;  // 100 ms

// "" when the list is usable, else the first problem ("object 3: length 1e+30 m, not in (0, 30]").
[[nodiscard]] std::string cpm_problem(const idl::CooperativePerception& m);

// The latest measurement time in the list [ns, scenario clock]: its reference time plus the
// largest object time offset (the reference time when it has no objects).
[[nodiscard]] std::int64_t cpm_latest_measurement_ns(const idl::CooperativePerception& m);

}  // namespace seal::agents
