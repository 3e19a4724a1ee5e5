// Closed-loop evaluation files (config.hpp).
#include "seal/closedloop/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "seal/common/config.hpp"
#include "seal_embedded/closed_loop_schema.hpp"

namespace seal::closedloop {
namespace {

const seal::common::Schema& schema() {
  static const seal::common::Schema s(seal::embedded::closed_loop_schema);
  return s;
}

template <typename T>
void read(const YAML::Node& root, const char* key, T& out) {
  if (const YAML::Node n = root[key]) out = n.as<T>();
}

Arm parse_arm(const std::string& s) {
  for (Arm a : {Arm::kPlanner, Arm::kVehicleOnly, Arm::kVehicleOnlySafety, Arm::kObjectsSafety,
                Arm::kCooperativeSafety, Arm::kConstantVelocity})
    if (s == arm_name(a)) return a;
  return Arm::kExpert;  // the schema's enum admits nothing else
}

}  // namespace

const char* arm_name(Arm a) {
  switch (a) {
    case Arm::kPlanner: return "planner";
    case Arm::kVehicleOnly: return "vehicle-only";
    case Arm::kVehicleOnlySafety: return "vehicle-only-safety";
    case Arm::kObjectsSafety: return "objects-safety";
    case Arm::kCooperativeSafety: return "cooperative-safety";
    case Arm::kConstantVelocity: return "constant-velocity";
    case Arm::kExpert: return "expert";
  }
  return "?";
}

namespace {

// The fields of a validated document or block.
ClosedLoopConfig read_config(const YAML::Node& root, const std::string& file,
                             const std::set<std::string>& from_set, const std::string& prefix) {
  ClosedLoopConfig c;
  c.file = file;
  read(root, "name", c.name);
  read(root, "clock", c.clock);
  read(root, "episodes", c.episodes);
  read(root, "world_seed", c.world_seed);
  read(root, "hidden_hazards", c.hidden_hazards);
  read(root, "hidden_only", c.hidden_only);
  read(root, "hazard_present", c.hazard_present);
  read(root, "hazard_reacts", c.hazard_reacts);
  read(root, "jaywalkers", c.jaywalkers);
  read(root, "duration_s", c.duration_s);
  read(root, "warmup_s", c.warmup_s);
  read(root, "plan_hz", c.plan_hz);
  if (const YAML::Node n = root["camera"])
    std::sscanf(n.as<std::string>().c_str(), "%dx%d", &c.camera_width, &c.camera_height);
  read(root, "camera_seed", c.camera_seed);
  read(root, "weather", c.weather);
  read(root, "objects_delay_ms", c.objects_delay_ms);
  read(root, "objects_loss", c.objects_loss);
  read(root, "objects_staleness_ms", c.objects_staleness_ms);
  read(root, "plan_timeout_s", c.plan_timeout_s);
  read(root, "model", c.model);
  read(root, "threads", c.threads);
  read(root, "bootstrap", c.bootstrap);
  read(root, "out_dir", c.out_dir);
  if (const YAML::Node arms = root["arms"]) {
    for (const YAML::Node& a : arms) c.arms.push_back(parse_arm(a.as<std::string>()));
  } else {
    c.arms = {Arm::kPlanner, Arm::kVehicleOnly, Arm::kConstantVelocity};
  }
  if (std::find(c.arms.begin(), c.arms.end(), Arm::kExpert) == c.arms.end())
    c.arms.push_back(Arm::kExpert);
  if (c.camera_width > 7680 || c.camera_height > 4320)
    seal::common::fail_at(root["camera"], file, prefix + "camera", "at most 7680x4320", from_set);
  return c;
}

}  // namespace

ClosedLoopConfig parse_closed_loop_config(const std::string& yaml_text, const std::string& file,
                                          const std::vector<std::string>& overrides) {
  YAML::Node root = seal::common::parse_yaml(yaml_text, file);
  if (!root.IsMap()) seal::common::fail_at(root, file, "", "a closed-loop file is a mapping");
  const std::set<std::string> from_set = seal::common::apply_overrides(root, overrides);
  schema().validate(root, file, from_set);
  ClosedLoopConfig c = read_config(root, file, from_set, "");
  if (c.clock == "realtime")
    seal::common::fail_at(root["clock"], file, "clock",
                          "seal-closedloop runs in lockstep: the realtime clock needs the world, "
                          "the RSU and the vehicle as processes (a scenario's closed_loop block, "
                          "seal-launch)",
                          from_set);
  if (c.name.empty()) c.name = std::filesystem::path(file).stem().string();
  return c;
}

ClosedLoopConfig scenario_closed_loop(const YAML::Node& block, const std::string& file,
                                      const std::string& scenario_name,
                                      const std::set<std::string>& from_set) {
  const std::string prefix = "closed_loop.";
  std::set<std::string> block_set;  // the block's own fields that came from --set
  for (const std::string& f : from_set)
    if (f.rfind(prefix, 0) == 0) block_set.insert(f.substr(prefix.size()));
  for (const seal::common::LocatedError& e : schema().violations(block, file, block_set)) {
    throw seal::common::LocatedError(e.file(), e.line(), e.column(),
                                     seal::common::join_field("closed_loop", e.field()),
                                     e.message());
  }
  // Fields of an evaluation file that a scenario's block has elsewhere.
  const std::pair<std::vector<const char*>, const char*> refused[] = {
      {{"arms", "model", "threads", "out_dir"},
       "the vehicle process is the planner (vehicle.*) and the run folder holds the results"},
      {{"objects_delay_ms", "objects_loss", "objects_staleness_ms"},
       "the RSU's object lists go through the links (links.rsu_to_vehicle) and "
       "vehicle.staleness_ms"}};
  for (const auto& [keys, why] : refused) {
    for (const char* key : keys) {
      if (block[key])
        seal::common::fail_at(block[key], file, prefix + key,
                              std::string("not used by seal-launch: ") + why, from_set);
    }
  }
  ClosedLoopConfig c = read_config(block, file, from_set, prefix);
  c.arms.clear();
  if (c.name.empty()) c.name = scenario_name;
  return c;
}

ClosedLoopConfig load_closed_loop_config(const std::filesystem::path& file,
                                         const std::vector<std::string>& overrides) {
  return parse_closed_loop_config(seal::common::read_config_file(file), file.string(), overrides);
}

}  // namespace seal::closedloop
