// seal-bag: inspects ROS 2 bags (rosbag2 sqlite3 storage) that SEAL-V2X records.
//
//   seal-bag info BAG [--json]               topics, counts, times, rates, sizes and latency
//   seal-bag report BAG [BAG] -o OUT.html    an HTML run report from a run's bags alone
//
// Exit codes: 0 ok, 2 bad command line, a bag that cannot be read (missing, corrupt, or
// metadata.yaml disagreeing with the db; the message names the file) or a report path that
// cannot be written (the message names it), 1 any other error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "report.hpp"
#include "seal/bag/info.hpp"
#include "seal/bag/reader.hpp"
#include "seal/common/cli.hpp"

namespace {

// seal-bag report: resolve the arguments to bags, open them all (a bad one fails before any
// work), compute the figures and write the page.
int run_report(const std::vector<std::string>& args, const std::string& out) {
  namespace report = seal::bag::report;
  report::check_output(out);
  std::vector<std::unique_ptr<seal::bag::Reader>> readers;
  std::vector<const seal::bag::Reader*> bags;
  for (const auto& path : report::resolve_bags(args)) {
    readers.push_back(std::make_unique<seal::bag::Reader>(path));
    bags.push_back(readers.back().get());
  }
  const report::Report figures = report::compute(bags);
  report::write_report(out, report::render_html(figures));
  std::printf("seal-bag: wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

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

  std::vector<std::string> report_bags;
  std::string out;
  CLI::App* report = app.add_subcommand(
      "report",
      "write one self-contained HTML page (inline SVG charts, no external files) about a run, "
      "from its bags alone: per bag the `info` summary, per topic messages per second and "
      "reception latency over time; with an RSU and a vehicle bag, per /seal/infra/* topic the "
      "frames sent, received and lost (by frame_index) and the latency vehicle reception - RSU "
      "publication; from /seal/vehicle/planned_trajectory the plan status counts, total_ms, "
      "infrastructure use and age per tick (details: docs/bag.md, section \"seal-bag report\")");
  report
      ->add_option("bags", report_bags,
                   "one or two bag folders (typically RUN/bag-rsu and RUN/bag-vehicle), or a run "
                   "folder RUN holding bag-rsu/ and/or bag-vehicle/")
      ->required();
  report->add_option("-o,--output", out, "the HTML file to write (replaced if it exists)")
      ->required();
  if (const auto rc = seal::common::parse_cli(app, argc, argv, "seal-bag")) return *rc;
  return seal::common::run_reporting<seal::bag::BagError>("seal-bag", [&] {
    if (*report) return run_report(report_bags, out);
    const seal::bag::Reader reader(bag);
    const seal::bag::BagInfo summary = seal::bag::info(reader);
    const std::string text = json ? seal::bag::info_json(summary) : seal::bag::format_info(summary);
    std::fputs(text.c_str(), stdout);
    return 0;
  });
}
