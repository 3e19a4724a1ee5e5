#include "seal/agents/replan.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "recorder.hpp"
#include "seal/agents/closed_loop_planner.hpp"
#include "seal/agents/plan_fallback.hpp"
#include "seal/bag/reader.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/time.hpp"
#include "seal/metrics/compare.hpp"
#include "seal/model/config.hpp"

namespace seal::agents {
namespace fs = std::filesystem;

namespace {

using Key = std::tuple<std::string, std::uint32_t, std::int64_t>;  // topic, frame, capture

Key key_of(const ChosenSample& c) { return {c.topic, c.frame_index, c.capture_ns}; }

fs::path vehicle_bag_folder(const fs::path& p) {
  if (fs::exists(p / "bag-vehicle" / "metadata.yaml") || fs::is_directory(p / "bag-vehicle"))
    return p / "bag-vehicle";
  return p;
}

std::string required_attachment(const seal::bag::Reader& r, const std::string& name,
                                const std::string& why) {
  auto a = r.attachment(name);
  if (!a) {
    throw ReplanError(r.folder().string() + ": no attachment " + name + " (" + why +
                      "); seal-replan needs the vehicle's bag (RUN/bag-vehicle) of a run recorded "
                      "with record.enabled");
  }
  return *a;
}

std::vector<TickDecision> read_decisions(const seal::bag::Reader& r) {
  std::istringstream in(
      required_attachment(r, "ticks.jsonl", "what each tick chose from what it received"));
  std::vector<TickDecision> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    try {
      out.push_back(parse_decision(line));
    } catch (const std::exception& e) {
      throw ReplanError(r.folder().string() + ": attachment ticks.jsonl line " + std::to_string(n) +
                        ": " + e.what());
    }
  }
  return out;
}

// The samples the decisions chose, deserialized from the bag (damaged copies skipped: the inbox
// never chose one).
struct ChosenSamples {
  std::map<Key, ReceivedFrame> frames;
  std::map<Key, ReceivedTokens> tokens;
  std::map<Key, ReceivedDescriptor> descriptors;
  std::map<Key, idl::CooperativePerception> cpms;
  std::size_t undecodable = 0;
};

template <class PubSubType, class T>
void take(const seal::bag::Message& m, const std::set<Key>& wanted, std::map<Key, Received<T>>& out,
          std::size_t& undecodable) {
  static PubSubType type;
  Received<T> r;
  if (!deserialize_sample(type, m.data, &r.sample)) {
    ++undecodable;
    return;
  }
  r.capture_ns = idl::to_ns(r.sample.header().stamp());
  const Key k{m.topic, r.sample.frame_index(), r.capture_ns};
  if (wanted.count(k) == 0 || out.count(k) != 0 || !idl::intact(r.sample)) return;
  r.receive_wall_ns = m.reception_ns.value_or(m.publication_ns);
  r.serialized_bytes = T::getCdrSerializedSize(r.sample);
  out.emplace(k, std::move(r));
}

// Object lists have no frame-index accessor in common with frames: their own taker.
void take_cpm(const seal::bag::Message& m, const std::set<Key>& wanted, ChosenSamples& out) {
  static idl::CooperativePerceptionPubSubType type;
  idl::CooperativePerception c;
  if (!deserialize_sample(type, m.data, &c)) {
    ++out.undecodable;
    return;
  }
  const Key k{m.topic, c.frame_index(), idl::to_ns(c.header().stamp())};
  if (wanted.count(k) != 0 && out.cpms.count(k) == 0 && idl::intact(c))
    out.cpms.emplace(k, std::move(c));
}

ChosenSamples load_chosen(const seal::bag::Reader& r, const std::vector<TickDecision>& decisions) {
  std::set<Key> wanted;
  for (const auto& d : decisions) {
    if (d.sample) wanted.insert(key_of(*d.sample));
    if (d.descriptor) wanted.insert(key_of(*d.descriptor));
    if (d.cpm) wanted.insert(key_of(*d.cpm));
  }
  std::set<std::string> names;
  for (const auto& [id, t] : r.topics()) names.insert(t.name);
  std::vector<std::string> topics;
  for (std::string_view t : {idl::topics::kInfraCamera, idl::topics::kInfraTokens,
                             idl::topics::kInfraDescriptor, idl::topics::kInfraPerception})
    if (names.count(ros_topic_name(t))) topics.push_back(ros_topic_name(t));
  ChosenSamples out;
  if (topics.empty()) return out;
  auto cursor = r.messages(topics);
  for (seal::bag::Message m; cursor.next(m);) {
    if (!m.reception_ns) continue;  // only what the vehicle received
    if (m.topic == ros_topic_name(idl::topics::kInfraCamera))
      take<idl::CameraFramePubSubType>(m, wanted, out.frames, out.undecodable);
    else if (m.topic == ros_topic_name(idl::topics::kInfraTokens))
      take<idl::VisualTokensPubSubType>(m, wanted, out.tokens, out.undecodable);
    else if (m.topic == ros_topic_name(idl::topics::kInfraDescriptor))
      take<idl::SceneDescriptorPubSubType>(m, wanted, out.descriptors, out.undecodable);
    else
      take_cpm(m, wanted, out);
  }
  return out;
}

// The plans the vehicle published, by tick, and its RUNNING stamp (t0 of its timeline).
struct RecordedPlans {
  std::map<std::size_t, idl::PlannedTrajectory> plans;
  std::int64_t t0_wall_ns = 0;
};

RecordedPlans load_plans(const seal::bag::Reader& r) {
  RecordedPlans out;
  std::set<std::string> names;
  for (const auto& [id, t] : r.topics()) names.insert(t.name);
  const std::string traj = ros_topic_name(idl::topics::kTrajectory);
  const std::string control = ros_topic_name(idl::topics::kRunControl);
  std::vector<std::string> topics;
  for (const auto& t : {traj, control})
    if (names.count(t)) topics.push_back(t);
  if (topics.empty()) return out;
  static idl::PlannedTrajectoryPubSubType traj_type;
  static idl::RunControlPubSubType control_type;
  auto cursor = r.messages(topics);
  for (seal::bag::Message m; cursor.next(m);) {
    if (m.reception_ns) continue;  // received, not the vehicle's own
    if (m.topic == traj) {
      idl::PlannedTrajectory p;
      if (deserialize_sample(traj_type, m.data, &p)) out.plans[p.frame_index()] = std::move(p);
    } else {
      idl::RunControl c;
      if (deserialize_sample(control_type, m.data, &c) &&
          c.command() == static_cast<std::uint8_t>(idl::RunCommand::kRunning))
        out.t0_wall_ns = idl::to_ns(c.header().stamp());
    }
  }
  return out;
}

std::string status_name(std::uint8_t code) {
  return code == 0 ? "planned" : code == 1 ? "fallback_last_valid" : "fallback_stop";
}

seal::model::Trajectory trajectory_of(const idl::PlannedTrajectory& p) {
  seal::model::Trajectory t{};
  for (std::size_t i = 0; i < t.size() && i < p.x().size() && i < p.y().size(); ++i) {
    t[i].x = p.x()[i];
    t[i].y = p.y()[i];
    t[i].yaw = i < p.yaw().size() ? p.yaw()[i] : 0.0;
  }
  return t;
}

// Same status and bit-identical float waypoints; `max_diff` gets the largest distance [m].
bool same_plan(const idl::PlannedTrajectory& a, const idl::PlannedTrajectory& b, double& max_diff) {
  max_diff = 0;
  const std::size_t n = std::min(a.x().size(), b.x().size());
  for (std::size_t i = 0; i < n && i < a.y().size() && i < b.y().size(); ++i)
    max_diff =
        std::max(max_diff, std::hypot(double(a.x()[i]) - b.x()[i], double(a.y()[i]) - b.y()[i]));
  const auto bits = [](const std::vector<float>& u, const std::vector<float>& v) {
    return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(float)) == 0;
  };
  return a.status() == b.status() && bits(a.x(), b.x()) && bits(a.y(), b.y()) &&
         bits(a.yaw(), b.yaw());
}

// The InfraChoice a decision names, from the loaded samples; false when one is missing.
bool choice_of(const TickDecision& d, const ChosenSamples& s, InfraChoice& out) {
  bool complete = true;
  if (d.sample) {
    const Key k = key_of(*d.sample);
    if (const auto f = s.frames.find(k); f != s.frames.end())
      out.frame = f->second;
    else if (const auto t = s.tokens.find(k); t != s.tokens.end())
      out.tokens = t->second;
    else
      complete = false;
  }
  if (d.descriptor) {
    if (const auto it = s.descriptors.find(key_of(*d.descriptor)); it != s.descriptors.end())
      out.descriptor = it->second;
    else
      complete = false;
  }
  return complete;
}

// Re-plans and scores one tick; adds it to r.
void replan_tick(const TickDecision& d, const seal::scenarios::Sample& s, const InfraChoice& infra,
                 const InfraRule& rule, const Timeline& tl, const RecordedPlans& rec_plans,
                 TickPlanner& planner, ReplanResult& r) {
  TickRecord now;
  now.tick = d.tick;
  now.sample = &s;
  note_infra_choice(infra, rule, tl, d.tick_ns, !s.infra_frame_id.empty(), now);
  TickRecord before = now;  // the same choice, the recorded plan
  const seal::model::Trajectory traj = planner.plan(s, infra, now);
  // Both plans are scored as published (float waypoints), so identical plans score the same.
  const idl::PlannedTrajectory published = trajectory_message(traj, now.status, "");
  r.replanned_metrics->record(trajectory_of(published), now);
  ReplanTick t;
  t.tick = d.tick;
  t.sequence_id = s.sequence_id;
  t.status = now.status;
  t.infra_tick = now.infra_index;
  t.scored = !now.m.excluded_from_collision;
  for (int h = 0; h < 3; ++h) {
    t.l2_at[h] = now.m.l2_at[h];
    t.col_any[h] = now.m.col_any[h];
  }
  const auto it = rec_plans.plans.find(d.tick);
  if (it != rec_plans.plans.end()) {
    const idl::PlannedTrajectory& p = it->second;
    t.recorded = true;
    t.recorded_status = status_name(p.status());
    before.status = t.recorded_status;
    before.infra_used = p.used_infrastructure();
    r.recorded_metrics->record(trajectory_of(p), before);
    for (int h = 0; h < 3; ++h) {
      t.recorded_l2_at[h] = before.m.l2_at[h];
      t.recorded_col_any[h] = before.m.col_any[h];
    }
    t.identical = same_plan(published, p, t.max_diff_m);
    r.recorded_model = p.model_id();
    ++r.recorded;
    if (t.identical) ++r.identical;
  }
  r.ticks.push_back(t);
}

nlohmann::json overall(const TickMetrics& m) {
  const nlohmann::json j = m.summary.to_json();
  nlohmann::json o = j["overall"];
  o["statuses"] = m.statuses;
  return o;
}

}  // namespace

namespace {

// Closed loop: each recorded observation the vehicle planned (ticks.jsonl names it), streamed
// from the bag, with the RSU frame and object list it chose, through the ClosedLoopPlanner.
void replan_closed_loop(const ReplanOptions& options, const seal::bag::Reader& bag,
                        const ScenarioConfig& config, const std::vector<TickDecision>& decisions,
                        ReplanResult& r) {
  std::map<std::size_t, const TickDecision*> by_tick;
  for (const auto& d : decisions) by_tick[d.tick] = &d;
  const ChosenSamples chosen = load_chosen(bag, decisions);
  const RecordedPlans plans = load_plans(bag);
  ClosedLoopPlanner planner(config, options.model);
  r.model = planner.model_id();
  const std::string topic = ros_topic_name(idl::topics::kVehicleObservation);
  bool has_topic = false;
  for (const auto& [id, t] : bag.topics()) has_topic = has_topic || t.name == topic;
  if (!has_topic)
    throw ReplanError(r.bag.string() + ": no " + topic +
                      " messages (a closed-loop vehicle bag records the world's observations)");
  static idl::VehicleObservationPubSubType type;
  auto cursor = bag.messages({topic});
  std::set<std::size_t> done;
  for (seal::bag::Message m; cursor.next(m);) {
    idl::VehicleObservation obs;
    if (!deserialize_sample(type, m.data, &obs)) continue;  // its tick counts as missing below
    const auto it = by_tick.find(obs.tick());
    if (it == by_tick.end() || !done.insert(obs.tick()).second) continue;
    const TickDecision& d = *it->second;
    const idl::CameraFrame* frame = nullptr;
    const idl::CooperativePerception* cpm = nullptr;
    if (d.sample) {
      const auto f = chosen.frames.find(key_of(*d.sample));
      if (f != chosen.frames.end())
        frame = &f->second.sample;
      else
        ++r.samples_missing;
    }
    if (d.cpm) {
      const auto c = chosen.cpms.find(key_of(*d.cpm));
      if (c != chosen.cpms.end())
        cpm = &c->second;
      else
        ++r.samples_missing;
    }
    ClosedLoopRecord rec;
    const idl::PlannedTrajectory now =
        trajectory_message(planner.plan(obs, frame, cpm, rec), rec.status, "");
    ReplanTick t;
    t.tick = d.tick;
    t.sequence_id = "episode-" + std::to_string(obs.episode());
    t.status = rec.status;
    t.safety = rec.safety;
    if (const auto p = plans.plans.find(d.tick); p != plans.plans.end()) {
      t.recorded = true;
      t.recorded_status = status_name(p->second.status());
      t.identical = same_plan(now, p->second, t.max_diff_m);
      r.recorded_model = p->second.model_id();
      ++r.recorded;
      if (t.identical) ++r.identical;
    }
    ++r.statuses[t.status];
    r.ticks.push_back(t);
    if (options.progress) options.progress(r.ticks.size(), decisions.size());
  }
  r.observations_missing = decisions.size() - done.size();
}

ReplanResult replan_bag(const ReplanOptions& options) {
  ReplanResult r;
  r.bag = vehicle_bag_folder(options.bag);
  const seal::bag::Reader bag(r.bag);
  const ScenarioConfig config =
      options.scenario
          ? load_scenario(*options.scenario)
          : parse_scenario(required_attachment(bag, "scenario.yaml", "the run's scenario"),
                           (r.bag / "scenario.yaml").string());
  const std::vector<TickDecision> decisions = read_decisions(bag);
  if (config.closed_loop) {
    r.closed_loop = true;
    r.ticks_in_run = decisions.size();
    replan_closed_loop(options, bag, config, decisions, r);
    return r;
  }
  const std::vector<seal::scenarios::Sample> samples = select_samples(config);
  r.ticks_in_run = samples.size();
  for (const auto& d : decisions) {
    if (d.tick >= samples.size())
      throw ReplanError(r.bag.string() + ": ticks.jsonl names tick " + std::to_string(d.tick) +
                        " but the scenario has " + std::to_string(samples.size()) + " ticks");
  }
  const ChosenSamples chosen = load_chosen(bag, decisions);
  const RecordedPlans plans = load_plans(bag);
  TickPlanner planner(config, options.model);
  r.model = planner.model_id();
  r.recorded_metrics.emplace(config.vehicle.staleness_ms);
  r.replanned_metrics.emplace(config.vehicle.staleness_ms);
  const InfraRule rule = InfraRule::from(config);
  Timeline tl{plans.t0_wall_ns, config.rate_hz, config.time_scale};
  for (const auto& d : decisions) {
    InfraChoice infra;
    if (!choice_of(d, chosen, infra)) ++r.samples_missing;
    replan_tick(d, samples[d.tick], infra, rule, tl, plans, planner, r);
    if (options.progress) options.progress(r.ticks.size(), decisions.size());
  }
  return r;
}

}  // namespace

ReplanResult replan(const ReplanOptions& options) {
  try {
    return replan_bag(options);
  } catch (const seal::bag::BagError& e) {
    throw ReplanError(e.what());
  } catch (const seal::model::CheckpointError& e) {
    throw ReplanError(std::string("model: ") + e.what());
  }
}

std::string replan_json(const ReplanResult& r) {
  nlohmann::json j;
  j["bag"] = r.bag.string();
  j["recorded_model"] = r.recorded_model;
  j["model"] = r.model;
  j["ticks_in_run"] = r.ticks_in_run;
  j["ticks_replanned"] = r.ticks.size();
  j["ticks_with_recorded_plan"] = r.recorded;
  j["identical_plans"] = r.identical;
  j["samples_missing"] = r.samples_missing;
  j["closed_loop"] = r.closed_loop;
  if (r.closed_loop) j["observations_missing"] = r.observations_missing;
  if (r.closed_loop) {
    std::size_t safety = 0;
    for (const auto& t : r.ticks) safety += t.safety ? 1 : 0;
    j["replanned"] = {{"statuses", r.statuses}, {"safety_interventions", safety}};
  } else {
    j["recorded"] = overall(*r.recorded_metrics);
    j["replanned"] = overall(*r.replanned_metrics);
  }
  nlohmann::json ticks = nlohmann::json::array();
  for (const auto& t : r.ticks)
    ticks.push_back({{"tick", t.tick},
                     {"recorded_status", t.recorded ? nlohmann::json(t.recorded_status) : nullptr},
                     {"status", t.status},
                     {"infra_tick", t.infra_tick},
                     {"identical", t.identical},
                     {"max_diff_m", t.max_diff_m}});
  j["ticks"] = ticks;
  return j.dump(2) + "\n";
}

namespace {

// Paired difference new - recorded of one per-tick figure, with its 95 % bootstrap interval over
// worlds (the ticks of one sequence are correlated). Empty when no tick has both.
std::string paired_difference(const ReplanResult& r,
                              const std::function<std::optional<double>(const ReplanTick&)>& d) {
  std::map<std::string, std::vector<double>> by_world;
  for (const auto& t : r.ticks)
    if (t.recorded)
      if (const auto v = d(t)) by_world[t.sequence_id].push_back(*v);
  std::vector<std::vector<double>> clusters;
  for (auto& [w, v] : by_world) clusters.push_back(std::move(v));
  if (clusters.empty()) return "-";
  const auto b = seal::metrics::cluster_bootstrap(clusters, 2000, 0.95, 1);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%+.3f [%+.3f, %+.3f]", b.mean, b.lo, b.hi);
  return buf;
}

std::string figure(const nlohmann::json& o, const char* group, const char* h, double scale) {
  if (!o.contains(group) || !o[group].contains(h) || !o[group][h].is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", o[group][h].get<double>() * scale);
  return buf;
}

void row(std::ostringstream& os, const std::string& name, const std::string& a,
         const std::string& b, const std::string& diff) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "  %-26s %-14s %-14s %s\n", name.c_str(), a.c_str(), b.c_str(),
                diff.c_str());
  os << buf;
}

std::string statuses_text(const std::map<std::string, std::size_t>& m) {
  std::string out;
  for (const auto& [k, v] : m) out += (out.empty() ? "" : " ") + k + "=" + std::to_string(v);
  return out.empty() ? "-" : out;
}

// Closed loop: the plans against the recorded ones on the same observations.
std::string closed_loop_table(const ReplanResult& r) {
  std::ostringstream os;
  std::size_t safety = 0;
  for (const auto& t : r.ticks) safety += t.safety ? 1 : 0;
  os << "\n  largest waypoint distance re-planned - recorded, mean over ticks [m]: "
     << paired_difference(r, [](const ReplanTick& t) { return std::optional(t.max_diff_m); })
     << " (95 % CI over episodes)\n"
     << "  statuses of the new plans: " << statuses_text(r.statuses)
     << "; safety interventions: " << safety << "\n"
     << "  (closed loop: the new plans answer the recorded observations; how the world would have "
        "moved on under them is not known)\n";
  return os.str();
}

}  // namespace

std::string replan_table(const ReplanResult& r) {
  std::ostringstream os;
  double max_diff = 0;
  for (const auto& t : r.ticks) max_diff = std::max(max_diff, t.max_diff_m);
  std::set<std::string> worlds;
  for (const auto& t : r.ticks) worlds.insert(t.sequence_id);
  os << "seal-replan: " << r.bag.string() << "\n"
     << "  " << r.ticks.size() << " of the run's " << r.ticks_in_run
     << (r.closed_loop ? " planned ticks" : " ticks") << " re-planned with " << r.model
     << " (recorded with " << (r.recorded_model.empty() ? "?" : r.recorded_model) << "), "
     << worlds.size() << (r.closed_loop ? " closed-loop episodes\n" : " worlds\n")
     << "  plans identical to the recorded ones: " << r.identical << "/" << r.recorded
     << " (largest waypoint difference " << max_diff << " m)\n";
  if (r.samples_missing > 0)
    os << "  " << r.samples_missing
       << " ticks chose a sample the bag lacks (the recorder dropped it): planned without it\n";
  if (r.observations_missing > 0)
    os << "  " << r.observations_missing
       << " planned ticks have no readable observation in the bag: not re-planned\n";
  if (r.closed_loop) return os.str() + closed_loop_table(r);
  const nlohmann::json a = overall(*r.recorded_metrics), b = overall(*r.replanned_metrics);
  os << "\n";
  row(os, "", "recorded", "re-planned", "re-planned - recorded [95 % CI over worlds]");
  for (int h = 0; h < 3; ++h) {
    const char* key = h == 0 ? "2.5" : h == 1 ? "3.5" : "4.5";
    row(os, std::string("L2 at ") + key + " s [m]", figure(a, "l2_at", key, 1),
        figure(b, "l2_at", key, 1), paired_difference(r, [h](const ReplanTick& t) {
          return std::optional<double>(t.l2_at[h] - t.recorded_l2_at[h]);
        }));
  }
  row(os, "collision (any) at 4.5 s", figure(a, "col_any", "4.5", 1),
      figure(b, "col_any", "4.5", 1),
      paired_difference(r, [](const ReplanTick& t) -> std::optional<double> {
        if (!t.scored) return std::nullopt;
        return double(t.col_any[2]) - double(t.recorded_col_any[2]);
      }));
  row(os, "statuses", statuses_text(r.recorded_metrics->statuses),
      statuses_text(r.replanned_metrics->statuses), "");
  return os.str();
}

}  // namespace seal::agents
