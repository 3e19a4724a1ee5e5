// Conversions between builtin_interfaces Time and nanosecond counts.
#pragma once

#include <cstdint>

#include "seal/idl/topics.hpp"

namespace seal::idl {

// Nanoseconds since the clock's epoch -> Time (sec may be negative for negative input).
[[nodiscard]] Time to_time(std::int64_t ns);
// Time -> nanoseconds since the clock's epoch.
[[nodiscard]] std::int64_t to_ns(const Time& t);

}  // namespace seal::idl
