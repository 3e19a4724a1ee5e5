// Test helpers for tests that drive real processes (e2e, multihost): start a command with its
// output captured in a file, wait for it, read files back.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

extern char** environ;

namespace seal::test {

// Starts `args` (argv[0] looked up in PATH when it has no '/') with stdout and stderr written
// to `out`; returns the pid, or -1 when it cannot be started.
inline pid_t start(const std::vector<std::string>& args, const std::filesystem::path& out) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Exit code of `pid`; 128 + signal when it was killed.
inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Runs a command to completion; returns its exit code (-1: not started), output in `output`.
inline int run(const std::vector<std::string>& args, std::string* output = nullptr) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("seal-test-" + std::to_string(getpid()) + ".out");
  const pid_t pid = start(args, out);
  if (pid < 0) return -1;
  const int rc = wait_exit(pid);
  if (output) *output = slurp(out);
  std::filesystem::remove(out);
  return rc;
}

}  // namespace seal::test
