// seal::common child processes: exit codes, logs, capture, stop, and start failures.
#include "seal/common/process.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <thread>

#include "seal/common/files.hpp"

namespace {

namespace fs = std::filesystem;
using namespace seal::common;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("seal-process-test-" + name);
}

TEST(ProcessTest, RunCaptureReturnsExitCodeAndOutput) {
  std::string out;
  EXPECT_EQ(run_capture({"sh", "-c", "echo out; echo err >&2; exit 3"}, &out), 3);
  EXPECT_EQ(out, "out\nerr\n");
  EXPECT_EQ(run_capture({"true"}), 0);
}

TEST(ProcessTest, StartFailureIsAnErrorNotAnExitCode) {
  EXPECT_EQ(run_capture({"/nonexistent/seal-no-such-tool"}), -1);
  try {
    spawn({"/nonexistent/seal-no-such-tool", "--x"});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/seal-no-such-tool"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos);
  }
  SpawnOptions o;
  o.log = "/nonexistent-dir/log.txt";
  EXPECT_THROW(spawn({"true"}, o), std::runtime_error);
}

TEST(ProcessTest, LogIsAppendedUnlessTruncated) {
  const fs::path log = temp("log.txt");
  fs::remove(log);
  SpawnOptions o;
  o.log = log;
  EXPECT_EQ(wait_exit(spawn({"sh", "-c", "echo one"}, o)), 0);
  EXPECT_EQ(wait_exit(spawn({"sh", "-c", "echo two"}, o)), 0);
  EXPECT_EQ(read_file(log), "one\ntwo\n");
  o.truncate_log = true;
  EXPECT_EQ(wait_exit(spawn({"sh", "-c", "echo three"}, o)), 0);
  EXPECT_EQ(read_file(log), "three\n");
  fs::remove(log);
}

TEST(ProcessTest, SignalsGiveOneHundredTwentyEightPlusSignal) {
  const pid_t pid = spawn({"sleep", "30"});
  EXPECT_FALSE(poll_exit(pid).has_value());
  EXPECT_EQ(stop_child(pid, std::chrono::seconds(5)), 128 + SIGTERM);
  // A child that ignores SIGTERM is killed after the grace; its group goes with it (so its own
  // `sleep` does not outlive the test holding ctest's output pipe).
  SpawnOptions group;
  group.own_group = true;
  const pid_t stubborn = spawn({"sh", "-c", "trap '' TERM; sleep 30"}, group);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(stop_child(stubborn, std::chrono::milliseconds(300), SIGTERM, true), 128 + SIGKILL);
}

TEST(ProcessTest, RunToCompletionStopsOnTheFlag) {
  std::atomic<bool> stop{false};
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(run_to_completion({"sleep", "30"}, temp("stop.log"), stop), 130);
  t.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  std::atomic<bool> never{false};
  EXPECT_EQ(run_to_completion({"sh", "-c", "exit 4"}, temp("stop.log"), never), 4);
  fs::remove(temp("stop.log"));
}

TEST(FilesTest, AtomicWriteReplacesAndReadFileReportsMissing) {
  const fs::path p = temp("atomic.txt");
  write_file_atomic(p, "a");
  write_file_atomic(p, "bc");
  EXPECT_EQ(read_file(p), "bc");
  fs::remove(p);
  EXPECT_THROW((void)read_file(p), std::runtime_error);
  EXPECT_THROW(write_file_atomic("/nonexistent-dir/x.txt", "a"), std::runtime_error);
}

// create_folder's error for `dir`: its message (empty when it did not throw).
std::string create_folder_error(const fs::path& dir) {
  try {
    create_folder(dir, "the run folder");
  } catch (const FolderError& e) {
    return e.what();
  }
  return "";
}

TEST(FilesTest, FoldersThatCannotBeCreatedAreReportedWithPathAndReason) {
  const fs::path file = temp("a-file");
  write_file_atomic(file, "x");
  // Under a regular file.
  const std::string under = create_folder_error(file / "run" / "x");
  EXPECT_NE(under.find("cannot create the run folder " + (file / "run" / "x").string()),
            std::string::npos)
      << under;
  EXPECT_NE(under.find("Not a directory"), std::string::npos) << under;
  EXPECT_NE(under.find(file.string() + " exists and is not a folder"), std::string::npos) << under;
  ASSERT_TRUE(folder_problem(file / "run").has_value());
  EXPECT_EQ(*folder_problem(file / "run"), file.string() + " exists and is not a folder");
  // The path is a regular file itself.
  EXPECT_NE(create_folder_error(file).find("exists and is not a folder"), std::string::npos);
  // A name longer than the file system allows (255 bytes).
  const fs::path long_name = temp(std::string(256, 'n'));
  const std::string too_long = create_folder_error(long_name);
  EXPECT_NE(too_long.find("File name too long"), std::string::npos) << too_long;
  ASSERT_TRUE(folder_problem(long_name).has_value());
  EXPECT_NE(folder_problem(long_name)->find("is 274 characters"), std::string::npos)
      << *folder_problem(long_name);
  // Under /proc (no folders can be made there, whoever runs this).
  EXPECT_NE(
      create_folder_error("/proc/seal-no-such-folder/run").find("/proc/seal-no-such-folder/run"),
      std::string::npos);
  // A folder that exists, or can be made, is fine.
  const fs::path ok = temp("folder") / "a" / "b";
  EXPECT_FALSE(folder_problem(ok).has_value());
  EXPECT_EQ(create_folder_error(ok), "");
  EXPECT_EQ(create_folder_error(ok), "");
  EXPECT_TRUE(fs::is_directory(ok));
  fs::remove_all(temp("folder"));
  fs::remove(file);
}

}  // namespace
