// seal-replan: re-plans a recorded replay run from its vehicle bag, without DDS, with the run's
// checkpoint (the plans come out bit-identical) or another one (its metrics on the identical
// network trace). See seal/agents/replan.hpp and docs/bag.md.
//
// Exit codes: 0 done, 2 bad command line, bag, scenario or model, 1 any other error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <string>

#include "seal/agents/replan.hpp"
#include "seal/common/cli.hpp"
#include "seal/common/files.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "seal-replan: re-plan a recorded run from its vehicle bag (RUN/bag-vehicle, recorded with "
      "record.enabled: true). Each tick gets exactly the infrastructure samples the vehicle "
      "chose from what came through the link (the bag's ticks.jsonl) and its own camera frame "
      "from the dataset, and is planned with the run's checkpoint or --model. Prints the recorded "
      "and the new plans' L2 and collision figures with the paired difference (95 % bootstrap "
      "interval over worlds) and how many plans are bit-identical to the recorded ones."};
  std::string bag, model, scenario, out;
  bool json = false, quiet = false;
  app.add_option("bag", bag, "a vehicle bag folder, or a run folder holding bag-vehicle/")
      ->required();
  app.add_option("--model", model, "checkpoint to re-plan with (default: the run's)");
  app.add_option(
      "--scenario", scenario,
      "scenario file to use instead of the bag's scenario.yaml (e.g. the dataset moved)");
  app.add_option("-o,--out", out, "write the comparison (per tick too) as JSON to this file");
  app.add_flag("--json", json, "print the comparison as JSON instead of the table");
  app.add_flag("-q,--quiet", quiet, "no progress on stderr");
  if (const auto rc = seal::common::parse_cli(app, argc, argv, "seal-replan")) return *rc;
  return seal::common::run_reporting<seal::agents::ReplanError>("seal-replan", [&] {
    seal::agents::ReplanOptions o;
    o.bag = bag;
    if (!model.empty()) o.model = model;
    if (!scenario.empty()) o.scenario = scenario;
    if (!quiet) {
      o.progress = [](std::size_t done, std::size_t total) {
        if (done % 10 == 0 || done == total)
          std::fprintf(stderr, "seal-replan: %zu/%zu ticks\n", done, total);
      };
    }
    const seal::agents::ReplanResult r = seal::agents::replan(o);
    const std::string text = seal::agents::replan_json(r);
    if (!out.empty()) seal::common::write_file_atomic(out, text);
    std::fputs(json ? text.c_str() : seal::agents::replan_table(r).c_str(), stdout);
    return 0;
  });
}
