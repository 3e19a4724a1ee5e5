// Whole-file reads, atomic writes and output folders.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace seal::common {

// The file's bytes. Throws std::runtime_error naming the file when it cannot be read.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

// Writes `content` to `path` atomically: a temporary file in the same folder, then rename, so a
// reader (or a run interrupted by Ctrl-C) sees the old or the new file, never half of one.
// Throws std::runtime_error when the folder is not writable.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// An output folder that cannot be created: a bad command-line or config value (the tools report
// it as bad input, exit 2), never a crash.
class FolderError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Why `dir` cannot be created, checked without creating anything: a name longer than the file
// system allows, a part of the path that exists and is not a folder, or a nearest existing
// folder this process may not write. nullopt when nothing is known to be in the way.
[[nodiscard]] std::optional<std::string> folder_problem(const std::filesystem::path& dir);

// Creates `dir` and its missing parents (nothing when it is a folder already). Throws
// FolderError "cannot create <role> <dir>: <reason>" when it cannot, the reason naming the part
// of the path in the way when one is.
void create_folder(const std::filesystem::path& dir, const std::string& role);

}  // namespace seal::common
