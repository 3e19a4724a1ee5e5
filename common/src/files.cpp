#include "seal/common/files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace seal::common {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write: " + std::strerror(errno));
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(tmp.string() + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error(path.string() + ": cannot replace: " + ec.message());
  }
}

namespace {

// The first part of `dir` (from the root down) that exists and is not a folder.
std::optional<std::filesystem::path> non_folder_in(const std::filesystem::path& dir) {
  std::filesystem::path part;
  for (const auto& name : dir) {
    part /= name;
    std::error_code ec;
    const auto st = std::filesystem::status(part, ec);
    if (ec || !std::filesystem::exists(st)) return std::nullopt;
    if (!std::filesystem::is_directory(st)) return part;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> folder_problem(const std::filesystem::path& dir) {
  const std::filesystem::path abs = std::filesystem::absolute(dir).lexically_normal();
  for (const auto& name : abs) {
    const long max = ::pathconf("/", _PC_NAME_MAX);
    if (max > 0 && name.string().size() > static_cast<std::size_t>(max)) {
      return "the name '" + name.string() + "' is " + std::to_string(name.string().size()) +
             " characters, above the file system's limit of " + std::to_string(max);
    }
  }
  if (const auto file = non_folder_in(abs)) return file->string() + " exists and is not a folder";
  std::filesystem::path existing = abs;
  std::error_code ec;
  while (!existing.empty() && !std::filesystem::exists(existing, ec)) {
    if (existing == existing.parent_path()) break;
    existing = existing.parent_path();
  }
  if (existing != abs && ::access(existing.c_str(), W_OK | X_OK) != 0) {
    return existing.string() + ": cannot create a folder in it: " + std::strerror(errno);
  }
  return std::nullopt;
}

void create_folder(const std::filesystem::path& dir, const std::string& role) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!ec && std::filesystem::is_directory(dir)) return;
  std::string reason = ec ? ec.message() : std::string("not a folder");
  if (const auto file = non_folder_in(std::filesystem::absolute(dir)))
    reason += " (" + file->string() + " exists and is not a folder)";
  else if (const auto problem = folder_problem(dir))
    reason += " (" + *problem + ")";
  throw FolderError("cannot create " + role + " " + dir.string() + ": " + reason);
}

}  // namespace seal::common
