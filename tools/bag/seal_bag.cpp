// seal-bag: inspects ROS 2 bags (rosbag2 sqlite3 storage) that SEAL-V2X records.
//
//   seal-bag info BAG [--json]   topics, counts, times, rates, sizes and reception latency
//
// Exit codes: 0 ok, 2 bad command line or a bag that cannot be read (missing, corrupt, or
// metadata.yaml disagreeing with the db; the message names the file), 1 any other error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "seal/bag/info.hpp"
#include "seal/bag/reader.hpp"
#include "seal/common/cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "seal-bag: inspect ROS 2 bags in the rosbag2 sqlite3 format (a folder with metadata.yaml "
      "and <name>_0.db3), as seal::bag writes them and as `ros2 bag record` does."};
  app.require_subcommand(1);
  std::string bag;
  bool json = false;
  CLI::App* info = app.add_subcommand(
      "info",
      "check BAG (metadata.yaml against the db) and print, like `ros2 bag info`, its files, "
      "size, duration, start and end, and per topic: type, message count, first and last time "
      "(seconds after the start), mean rate (Hz), total and mean bytes, and the reception "
      "latency (reception - publication time, ms) of SEAL-recorded messages");
  info->add_option("bag", bag, "bag folder (holding metadata.yaml)")->required();
  info->add_flag("--json", json, "print the summary as JSON instead of a table");
  if (const auto rc = seal::common::parse_cli(app, argc, argv, "seal-bag")) return *rc;
  return seal::common::run_reporting<seal::bag::BagError>("seal-bag", [&] {
    const seal::bag::Reader reader(bag);
    const seal::bag::BagInfo summary = seal::bag::info(reader);
    const std::string text = json ? seal::bag::info_json(summary) : seal::bag::format_info(summary);
    std::fputs(text.c_str(), stdout);
    return 0;
  });
}
