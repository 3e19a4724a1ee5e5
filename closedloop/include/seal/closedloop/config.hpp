// Closed-loop evaluation files (schemas/closed-loop.schema.json): which worlds, the episode
// length, the clock, the cameras and the arms. Errors are seal::common::LocatedError
// ("file:line:col: field: message").
#pragma once

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace seal::closedloop {

// The model with and without the RSU view, each also with the safety layer (safety.hpp) on
// what its side perceives (vehicle-only-safety: the vehicle camera's road users;
// objects-safety: the model without the RSU view, the safety layer on those and the RSU's
// object list; cooperative-safety: the model with the RSU view and the safety layer on both),
// and the references.
enum class Arm {
  kPlanner,
  kVehicleOnly,
  kVehicleOnlySafety,
  kObjectsSafety,
  kCooperativeSafety,
  kConstantVelocity,
  kExpert
};
[[nodiscard]] const char* arm_name(Arm a);  // "planner", "vehicle-only", ...

struct ClosedLoopConfig {
  std::string file;  // where it was read from ("" when built in code)
  std::string name;
  std::string clock = "lockstep";
  int episodes = 1;
  std::uint64_t world_seed = 0;
  double hidden_hazards = 0.7;
  bool hidden_only = false;
  bool hazard_present = false;  // re-draw until the hidden hazard vehicle is in the world
  bool hazard_reacts = true;    // false: it does not yield to the ego (world.hpp)
  bool jaywalkers = false;      // every world gets the jaywalker (WorldConfig::jaywalker)
  double duration_s = 20.0, warmup_s = 2.5;
  int plan_hz = 2;
  int camera_width = 640, camera_height = 360;
  std::uint64_t camera_seed = 1;
  std::string weather = "clear";  // or a shipped weather preset's name
  // The objects-safety and cooperative-safety arms' RSU object lists through an emulated link
  // (RsuObjectLink; the RSU image the cooperative-safety model reads is not delayed);
  // seal-launch runs have the shim and vehicle.staleness_ms instead.
  double objects_delay_ms = 0, objects_loss = 0, objects_staleness_ms = 500;
  double plan_timeout_s = 30.0;  // seal-launch runs: wall wait for the vehicle's plan
  std::string model = "models/seal-base.pt";
  int threads = 1;
  std::vector<Arm> arms;  // as listed; the expert is added last when not listed (the reference)
  int bootstrap = 2000;
  std::string out_dir = "runs/closed-loop";
};

// Reads a file; `overrides` are `key.path=value` (seal::common::apply_overrides) applied before
// validation, so a bad value given with --set is reported against "--set".
[[nodiscard]] ClosedLoopConfig load_closed_loop_config(
    const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
// A scenario's closed_loop block (seal-launch runs): validated against the same schema, errors
// at "closed_loop.<field>"; arms, model, threads and out_dir are the scenario's and rejected.
// `from_set`: the dotted fields --set gave (as seal::common::apply_overrides returns them).
[[nodiscard]] ClosedLoopConfig scenario_closed_loop(const YAML::Node& block,
                                                    const std::string& file,
                                                    const std::string& scenario_name,
                                                    const std::set<std::string>& from_set);
[[nodiscard]] ClosedLoopConfig parse_closed_loop_config(
    const std::string& yaml_text, const std::string& file,
    const std::vector<std::string>& overrides = {});

}  // namespace seal::closedloop
