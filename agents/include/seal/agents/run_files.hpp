// What every run records besides its results: the configuration's digest and the project
// version (files are written with seal::common::write_file_atomic).
#pragma once

#include <string>

namespace seal::agents {

// SHA-256 of a string, lowercase hex.
[[nodiscard]] std::string sha256_hex(const std::string& text);

// The project version for results.json ("seal").
[[nodiscard]] std::string seal_version();

}  // namespace seal::agents
