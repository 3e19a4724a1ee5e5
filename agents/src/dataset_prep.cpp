#include "seal/agents/dataset_prep.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "seal/common/files.hpp"
#include "seal/common/process.hpp"

namespace seal::agents {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> dataset_commands(const DatasetConfig& d, const fs::path& out,
                                                       const std::vector<Weather>& weathers,
                                                       const fs::path& bin_dir) {
  std::vector<std::vector<std::string>> cmds;
  cmds.push_back({(bin_dir / "seal-gen").string(), "--out", out.string(), "--sequences",
                  std::to_string(d.sequences), "--frames-per-sequence",
                  std::to_string(d.frames_per_sequence), "--seed", std::to_string(d.seed),
                  "--resolution", std::to_string(d.width) + "x" + std::to_string(d.height)});
  if (d.hidden_hazards > 0) {
    std::ostringstream hh;
    hh << d.hidden_hazards;
    cmds.back().insert(cmds.back().end(), {"--hidden-hazards", hh.str()});
  }
  const auto has = [&](Weather w) {
    return std::find(weathers.begin(), weathers.end(), w) != weathers.end();
  };
  std::string w;
  if (has(Weather::kSnow)) w = "snow";
  if (has(Weather::kFog)) w += std::string(w.empty() ? "" : ",") + "fog";
  if (!w.empty())
    cmds.push_back({(bin_dir / "seal-weather").string(), "--in", out.string(), "--out",
                    out.string(), "--weather", w, "--seed", std::to_string(d.seed)});
  return cmds;
}

bool dataset_present(const fs::path& root) {
  return fs::exists(root / "cooperative" / "data_info.json");
}

namespace {

// An exclusive flock on <path>.lock, held for the object's lifetime; the file is removed on
// release. A waiter that locked a file its holder had already removed tries again on the new one.
class PathLock {
 public:
  explicit PathLock(const fs::path& path) : file_(path.string() + ".lock") {}
  PathLock(const PathLock&) = delete;
  PathLock& operator=(const PathLock&) = delete;
  ~PathLock() {
    if (fd_ < 0) return;
    ::unlink(file_.c_str());
    ::close(fd_);
  }

  // Polls so that `stop` interrupts the wait; false when stopped or the file cannot be opened.
  bool acquire(const std::atomic<bool>& stop, const std::string& tool) {
    bool said = false;
    while (!stop) {
      const int fd = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd < 0) return false;
      while (::flock(fd, LOCK_EX | LOCK_NB) != 0 && !stop) {
        if (!said)
          std::fprintf(stderr, "%s: waiting for another process preparing %s\n", tool.c_str(),
                       file_.c_str());
        said = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      struct stat held {
      }, current{};
      if (!stop && ::fstat(fd, &held) == 0 && ::stat(file_.c_str(), &current) == 0 &&
          held.st_ino == current.st_ino && held.st_dev == current.st_dev) {
        fd_ = fd;
        return true;
      }
      ::close(fd);
    }
    return false;
  }

 private:
  std::string file_;
  int fd_ = -1;
};

std::string join(const std::vector<std::string>& args) {
  std::string line;
  for (const auto& a : args) line += (line.empty() ? "" : " ") + a;
  return line;
}

// Runs the generation commands into `tmp`; 0, or the exit code to return (3 or 130).
int generate(const DatasetConfig& d, const fs::path& tmp, const std::vector<Weather>& weathers,
             const DatasetPrep& prep, const std::atomic<bool>& stop) {
  for (const auto& cmd : dataset_commands(d, tmp, weathers, prep.bin_dir)) {
    std::fprintf(stderr, "%s: %s\n", prep.tool.c_str(), join(cmd).c_str());
    int rc = 127;  // a program that cannot be started fails like a shell's "command not found"
    try {
      rc = seal::common::run_to_completion(cmd, prep.log, stop);
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "%s: %s\n", prep.tool.c_str(), e.what());
    }
    if (rc != 0) {
      std::fprintf(stderr, "%s: dataset generation failed (exit %d), see %s\n", prep.tool.c_str(),
                   rc, prep.log.c_str());
      return rc == 130 ? 130 : 3;
    }
  }
  return 0;
}

// 0 when `path` may receive a generated dataset; 3 (said on stderr) when it holds something else.
int check_target(const fs::path& path, const std::string& tool) {
  if (fs::exists(path) && !fs::is_empty(path)) {
    std::fprintf(
        stderr,
        "%s: %s exists but holds no SPD dataset; remove it or point dataset.path elsewhere\n",
        tool.c_str(), path.c_str());
    return 3;
  }
  return 0;
}

}  // namespace

int ensure_dataset(const DatasetConfig& d, const std::vector<Weather>& weathers,
                   const DatasetPrep& prep, const std::atomic<bool>& stop) {
  if (dataset_present(d.path)) return 0;
  if (!d.generate) {
    std::fprintf(stderr, "%s: dataset %s not found and dataset.generate is false\n",
                 prep.tool.c_str(), d.path.c_str());
    return 3;
  }
  if (const int rc = check_target(d.path, prep.tool); rc != 0) return rc;
  try {
    seal::common::create_folder(d.path.parent_path(), "the dataset's parent folder");
  } catch (const seal::common::FolderError& e) {
    std::fprintf(stderr, "%s: %s\n", prep.tool.c_str(), e.what());
    return 3;
  }
  PathLock lock(d.path);
  if (!lock.acquire(stop, prep.tool)) {
    if (stop) return 130;
    std::fprintf(stderr, "%s: cannot lock %s.lock\n", prep.tool.c_str(), d.path.c_str());
    return 3;
  }
  if (dataset_present(d.path)) return 0;  // made by whoever held the lock before
  if (const int rc = check_target(d.path, prep.tool); rc != 0) return rc;
  const fs::path tmp = d.path.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(tmp);
  if (const int rc = generate(d, tmp, weathers, prep, stop); rc != 0) {
    fs::remove_all(tmp);
    return rc;
  }
  std::error_code ec;
  fs::rename(tmp, d.path, ec);
  if (ec) {
    fs::remove_all(tmp);
    std::fprintf(stderr, "%s: cannot move %s to %s: %s\n", prep.tool.c_str(), tmp.c_str(),
                 d.path.c_str(), ec.message().c_str());
    return 3;
  }
  return 0;
}

}  // namespace seal::agents
