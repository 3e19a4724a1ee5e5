// Shared by the libFuzzer targets: the input as text and the "only the documented error" rule.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace seal::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `parse`; the parser's documented error type is the expected outcome of a bad input. Any
// other exception escapes LLVMFuzzerTestOneInput, so libFuzzer reports it as a crash: a user
// would see an error without file, line and field (or the program would die).
template <class Error, class Parse>
void expect_only(Parse&& parse) {
  try {
    parse();
  } catch (const Error&) {
    // the input was rejected with a located, readable error
  }
}

}  // namespace seal::fuzz
