// seal-launch: runs a scenario end to end. Validates the scenario file, generates its dataset
// on first use (seal-gen, seal-weather), starts seal-vehicle and seal-rsu as separate processes
// talking DDS through the channel shim, waits, stops them on completion, timeout or Ctrl-C
// (children never outlive it), collects runs/<scenario>-<timestamp>/ and prints the summary in
// the layout of the paper's tables.
//
// Multi-host runs (deploy/, docs/deploy.md): each agent's `host:` says where it runs —
// `local`, `netns:NAME` (started with `ip netns exec NAME ...`, e.g. the namespaces of
// deploy/netns/netns-up.sh) or `ssh:[USER@]HOST` (started with `ssh HOST ...`; the resolved
// config is copied there first and the agent's outputs copied back afterwards). With
// `discovery: {mode: server}` and `server.start: true` it also runs the Fast DDS discovery server
// (`fastdds discovery -i ID -l ADDR -p PORT`, i.e. fast-discovery-server) on `server.host` for the
// run's lifetime.
//
// Exit codes: 0 ok (also when the RSU never started the run but the vehicle planned every tick
// without it: a warning says so, results.json has launch.rsu_started false), 2 bad command line
// or scenario (a checkpoint, dataset path or run folder that cannot be used included), 3 dataset
// missing / generation failed, 4 an agent failed, 5 timeout, 7 the discovery server did not
// start, 130 interrupted.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "seal/agents/dataset_prep.hpp"
#include "seal/agents/deployment.hpp"
#include "seal/agents/run_files.hpp"
#include "seal/agents/scenario.hpp"
#include "seal/common/cli.hpp"
#include "seal/common/files.hpp"
#include "seal/common/process.hpp"

namespace fs = std::filesystem;
using seal::agents::ScenarioConfig;
using HostKind = seal::agents::HostSpec::Kind;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string join(const std::vector<std::string>& v, const char* sep = " ") {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

// Runs a command to completion (ssh/scp); returns its exit status, 127 when it cannot be
// started, 130 on Ctrl-C.
int run_blocking(const std::vector<std::string>& args, const fs::path& log) {
  std::fprintf(stderr, "seal-launch: %s\n", join(args).c_str());
  try {
    return seal::common::run_to_completion(args, log, g_stop);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "seal-launch: %s\n", e.what());
    return 127;
  }
}

// Starts `args` with its output appended to `log`; nullopt (said on stderr) when it cannot be
// started.
std::optional<pid_t> start_logged(const std::vector<std::string>& args, const fs::path& log,
                                  bool own_group = false) {
  seal::common::SpawnOptions o;
  o.log = log;
  o.own_group = own_group;
  try {
    return seal::common::spawn(args, o);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "seal-launch: %s\n", e.what());
    return std::nullopt;
  }
}

// Quotes one word for a POSIX shell (ssh runs the remote command through one).
std::string shell_quote(const std::string& word) {
  std::string out = "'";
  for (char ch : word) {
    if (ch == '\'')
      out += "'\\''";
    else
      out += ch;
  }
  return out + "'";
}

// The command line that runs `args` on `host`.
std::vector<std::string> on_host(const seal::agents::HostSpec& host,
                                 const std::vector<std::string>& args) {
  switch (host.kind) {
    case HostKind::kLocal: return args;
    case HostKind::kNetns: {
      std::vector<std::string> out = {"ip", "netns", "exec", host.name};
      out.insert(out.end(), args.begin(), args.end());
      return out;
    }
    case HostKind::kSsh: {
      std::string remote;
      for (const auto& a : args) remote += (remote.empty() ? "" : " ") + shell_quote(a);
      // -tt: the remote process gets SIGHUP when this ssh is killed (children never outlive us).
      return {"ssh", "-tt", "-o", "BatchMode=yes", host.name, remote};
    }
  }
  return args;
}

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

std::string fmt(const nlohmann::json& j, const char* key, const char* h, double scale = 1.0,
                int prec = 4) {
  if (!j.contains(key) || !j[key].contains(h)) return "-";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << j[key][h].get<double>() * scale;
  return os.str();
}

std::string triple(const nlohmann::json& j, const char* key, double scale = 1.0, int prec = 4) {
  return fmt(j, key, "2.5", scale, prec) + " / " + fmt(j, key, "3.5", scale, prec) + " / " +
         fmt(j, key, "4.5", scale, prec);
}

std::string num(const nlohmann::json& j, const char* key, int prec = 3, bool sci = false) {
  if (!j.contains(key)) return "-";
  std::ostringstream os;
  if (sci)
    os.setf(std::ios::scientific);
  else
    os.setf(std::ios::fixed);
  os.precision(prec);
  os << j[key].get<double>();
  return os.str();
}

void print_summary(const nlohmann::json& r, const fs::path& run_dir) {
  const auto& o = r["overall"];
  std::printf("\nSEAL-V2X run '%s' -> %s\n", r.value("scenario", "?").c_str(), run_dir.c_str());
  const auto& run = r["run"];
  std::printf("ticks planned %s/%s, label source %s, policy %s, RSU encoding %s\n\n",
              run.value("ticks_planned", nlohmann::json(0)).dump().c_str(),
              run.value("ticks_expected", nlohmann::json(0)).dump().c_str(),
              run.value("label_source", "?").c_str(), run.value("policy", "?").c_str(),
              run.value("rsu_encoding", "?").c_str());
  std::printf(
      "| method | L2 2.5/3.5/4.5 s [m] (l2_at) | L2 avg 2.5/3.5/4.5 s [m] | collision 2.5/3.5/4.5 "
      "s [%%] (col_any) | comm. cost bps_wire [bit/s] | latency p50 [ms] | FPS |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::string lat = "-";
  if (o.contains("latency_ms") && o["latency_ms"].contains("total")) {
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os.precision(2);
    os << o["latency_ms"]["total"]["p50"].get<double>();
    lat = os.str();
  }
  std::printf("| SEAL (this run) | %s | %s | %s | %s | %s | %s |\n", triple(o, "l2_at").c_str(),
              triple(o, "l2_avg").c_str(), triple(o, "col_any", 100.0, 2).c_str(),
              num(o, "bps_wire", 3, true).c_str(), lat.c_str(), num(o, "fps", 2).c_str());
  if (r.contains("baselines") && r["baselines"].contains("constant_velocity")) {
    const auto& b = r["baselines"]["constant_velocity"]["overall"];
    std::printf("| constant velocity | %s | %s | %s | - | - | - |\n", triple(b, "l2_at").c_str(),
                triple(b, "l2_avg").c_str(), triple(b, "col_any", 100.0, 2).c_str());
  }
  std::printf(
      "\n| weather | frames | L2 2.5/3.5/4.5 s [m] | collision [%%] | infra fresh | infra age p50 "
      "[ms] | bps_payload [bit/s] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const char* w : {"normal", "snow", "fog"}) {
    if (!r["by_weather"].contains(w)) continue;
    const auto& b = r["by_weather"][w];
    std::string age = "-";
    if (b.contains("infra_age_ms")) age = fmt(b, "infra_age_ms", "p50", 1.0, 1);
    std::printf("| %s | %s | %s | %s | %s | %s | %s |\n", w, b["frames"].dump().c_str(),
                triple(b, "l2_at").c_str(), triple(b, "col_any", 100.0, 2).c_str(),
                num(b, "infra_fresh_fraction", 3).c_str(), age.c_str(),
                w == std::string("normal") ? num(o, "bps_payload", 3, true).c_str() : "");
  }
  std::printf("\n");
}

// The closed-loop table of a run: the vehicle's arm and the expert reference, with intervals.
void print_closed_loop(const nlohmann::json& cl, const fs::path& run_dir) {
  std::printf("\nSEAL-V2X closed-loop run '%s' -> %s: %s/%s episodes%s\n",
              cl.value("name", "?").c_str(), run_dir.c_str(), cl["episodes_done"].dump().c_str(),
              cl["episodes_planned"].dump().c_str(),
              cl.value("complete", false) ? "" : " (incomplete)");
  std::printf(
      "| arm | episodes | collision rate [95%% CI] | score [95%% CI] | progress / expert |\n");
  std::printf("|---|---|---|---|---|\n");
  const auto iv = [](const nlohmann::json& i) {
    if (i["mean"].is_null()) return std::string("-");
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3f [%.3f, %.3f]", i["mean"].get<double>(),
                  i["lo"].get<double>(), i["hi"].get<double>());
    return std::string(buf);
  };
  for (const auto& a : cl["arms"]) {
    std::printf("| %s | %s | %s | %s | %s |\n", a.value("arm", "?").c_str(),
                a["episodes"].dump().c_str(), iv(a["collision_rate"]).c_str(),
                iv(a["score"]).c_str(), iv(a["progress_ratio"]).c_str());
  }
  std::printf("\n");
}

// The command line.
struct LaunchArgs {
  std::string scenario_file;
  std::vector<std::string> sets;
  bool dry_run = false;
  std::string runs_dir = "runs";
  std::string bin_dir;
  std::string out_dir;
  std::string remote_bin_dir;
  std::string discovery_server_bin = "fast-discovery-server";
};

// Parses argv; an exit code when the tool should stop (help: 0, bad command line: 2).
std::optional<int> parse_args(int argc, char** argv, LaunchArgs& a) {
  CLI::App app{
      "seal-launch: run a scenario end to end — dataset on first use, seal-vehicle and seal-rsu as "
      "separate processes over DDS through the channel shim (closed loop: seal-world too) — and "
      "collect results into runs/<scenario>-<timestamp>/ (results.json, frames.csv or "
      "episodes.csv, channel counters, logs, resolved.yaml)."};
  app.footer(
      "Exit codes: 0 ok (also when seal-rsu never started the run and the vehicle planned every "
      "tick without it: a warning says so, results.json has launch.rsu_started false); 2 bad "
      "command line or scenario, a checkpoint, dataset path or run folder that cannot be used "
      "included; 3 dataset missing or generation failed; 4 an agent failed; 5 timeout; 7 the "
      "discovery server did not start; 130 interrupted.");
  app.add_option("scenario", a.scenario_file, "scenario YAML (e.g. scenarios/default.yaml)")
      ->required();
  app.add_option("--set", a.sets,
                 "override a field: key.path=value in YAML syntax, e.g. --set "
                 "links.rsu_to_vehicle=dsrc-6mbps (repeatable)");
  app.add_flag("--dry-run", a.dry_run, "validate and print the plan; start nothing");
  app.add_option("--runs-dir", a.runs_dir, "parent folder of run folders")->capture_default_str();
  app.add_option("--out", a.out_dir,
                 "exact run folder to use instead of <runs-dir>/<scenario>-<timestamp>");
  app.add_option(
      "--bin-dir", a.bin_dir,
      "where seal-rsu, seal-vehicle, seal-gen, seal-weather are (default: next to seal-launch)");
  app.add_option(
      "--remote-bin-dir", a.remote_bin_dir,
      "where seal-rsu / seal-vehicle are on ssh hosts (default: the same path as --bin-dir)");
  app.add_option("--discovery-server-bin", a.discovery_server_bin,
                 "the Fast DDS discovery server binary that `fastdds discovery` runs (looked up in "
                 "PATH on the server's host)")
      ->capture_default_str();
  return seal::common::parse_cli(app, argc, argv, "seal-launch");
}

// What the launch runs: the scenario, where, and the command line of every process.
struct LaunchPlan {
  ScenarioConfig c;
  int domain = 0;
  fs::path run_dir;  // absolute: the agents may run in other namespaces or on other hosts
  fs::path bin;
  std::vector<std::string> vehicle_cmd;
  std::vector<std::string> rsu_cmd;
  std::vector<std::string> world_cmd;  // closed loop: seal-world, on the vehicle's host
  bool run_server = false;
  std::vector<std::string> server_cmd;  // when run_server
};

LaunchPlan make_plan(const LaunchArgs& a, ScenarioConfig c) {
  LaunchPlan p;
  p.bin = a.bin_dir.empty() ? seal::common::self_exe().parent_path() : fs::path(a.bin_dir);
  p.domain = c.domain_id >= 0 ? c.domain_id : 100 + static_cast<int>(getpid() % 100);
  p.run_dir = fs::absolute(a.out_dir.empty() ? fs::path(a.runs_dir) / (c.name + "-" + timestamp())
                                             : fs::path(a.out_dir))
                  .lexically_normal();
  const fs::path remote_bin = a.remote_bin_dir.empty() ? p.bin : fs::path(a.remote_bin_dir);
  auto agent_bin = [&](const seal::agents::HostSpec& h) {
    return h.kind == HostKind::kSsh ? remote_bin : p.bin;
  };
  std::vector<std::string> common = {"--config",  (p.run_dir / "resolved.yaml").string(),
                                     "--run-dir", p.run_dir.string(),
                                     "--domain",  std::to_string(p.domain)};
  // Both agents on this host without addresses: keep the traffic on loopback. Otherwise each
  // participant announces one unicast locator per interface and every datagram crosses the
  // shim once per locator (twice here: lo and eth0), doubling the link's load.
  const bool both_local = c.vehicle.placement.host.kind == HostKind::kLocal &&
                          c.rsu.placement.host.kind == HostKind::kLocal &&
                          c.vehicle.placement.address.empty() && c.rsu.placement.address.empty() &&
                          c.discovery.mode != seal::agents::DiscoverySetting::kServer;
  if (both_local) {
    common.push_back("--interface");
    common.push_back("127.0.0.1");
  }
  p.vehicle_cmd = {(agent_bin(c.vehicle.placement.host) / "seal-vehicle").string()};
  p.vehicle_cmd.insert(p.vehicle_cmd.end(), common.begin(), common.end());
  p.rsu_cmd = {(agent_bin(c.rsu.placement.host) / "seal-rsu").string()};
  p.rsu_cmd.insert(p.rsu_cmd.end(), common.begin(), common.end());
  if (c.closed_loop) {
    p.world_cmd = {(agent_bin(c.vehicle.placement.host) / "seal-world").string()};
    p.world_cmd.insert(p.world_cmd.end(), common.begin(), common.end());
    p.world_cmd = on_host(c.vehicle.placement.host, p.world_cmd);
  }
  p.vehicle_cmd = on_host(c.vehicle.placement.host, p.vehicle_cmd);
  p.rsu_cmd = on_host(c.rsu.placement.host, p.rsu_cmd);
  p.run_server =
      c.discovery.mode == seal::agents::DiscoverySetting::kServer && c.discovery.start_server;
  if (p.run_server) {
    // `fastdds discovery` forwards its arguments to fast-discovery-server through a Python
    // subprocess, which would survive a SIGTERM to the wrapper: start the server binary itself.
    p.server_cmd =
        on_host(c.discovery.server_host,
                {a.discovery_server_bin, "-i", std::to_string(c.discovery.server_id), "-l",
                 c.discovery.server_address, "-p", std::to_string(c.discovery.server_port)});
  }
  p.c = std::move(c);
  return p;
}

// Security files must exist where the agents run (checked here for this host's file system) and
// pass security_problems (dates, issuer, key, signatures); 0, or 2 after saying what is wrong.
int check_security(const ScenarioConfig& c) {
  if (!c.security.enabled) return 0;
  for (auto role : {seal::agents::Role::kVehicle, seal::agents::Role::kRsu}) {
    const auto& placement =
        role == seal::agents::Role::kRsu ? c.rsu.placement : c.vehicle.placement;
    if (placement.host.kind == HostKind::kSsh ||
        (role == seal::agents::Role::kRsu && !c.rsu.enabled))
      continue;
    const char* who = role == seal::agents::Role::kRsu ? "rsu" : "vehicle";
    const auto files =
        seal::agents::security_files_in(c.security.pki, seal::agents::agent_identity(c, role));
    try {
      (void)seal::agents::security_properties(files);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "seal-launch: %s: %s\n", who, e.what());
      return 2;
    }
    const auto problems = seal::agents::security_problems(files);
    for (const auto& problem : problems)
      std::fprintf(stderr, "seal-launch: %s: security: %s\n", who, problem.c_str());
    if (!problems.empty()) return 2;
  }
  return 0;
}

// Before anything starts (also with --dry-run): the checkpoint and dataset path are usable and
// the run folder can be created; 0, or 2 after saying what is wrong.
int check_inputs(const LaunchPlan& p) {
  try {
    seal::agents::check_run_inputs(p.c);
  } catch (const seal::agents::ScenarioError& e) {
    std::fprintf(stderr, "seal-launch: %s\n", e.what());
    return 2;
  }
  if (const auto problem = seal::common::folder_problem(p.run_dir)) {
    std::fprintf(stderr, "seal-launch: cannot create the run folder %s: %s\n", p.run_dir.c_str(),
                 problem->c_str());
    return 2;
  }
  return 0;
}

void print_dry_run(const LaunchPlan& p, const std::string& scenario_file) {
  const ScenarioConfig& c = p.c;
  const bool present = seal::agents::dataset_present(c.dataset.path);
  std::printf("scenario   %s (%s)\n", c.name.c_str(), scenario_file.c_str());
  std::printf("config     sha256 %s\n", seal::agents::sha256_hex(c.resolved_yaml).c_str());
  if (c.closed_loop) {
    std::printf(
        "closed loop %d episodes of %.1f s, world seed %llu, hidden hazards %.2f%s%s%s, %d Hz\n",
        c.closed_loop->episodes, c.closed_loop->duration_s,
        static_cast<unsigned long long>(c.closed_loop->world_seed), c.closed_loop->hidden_hazards,
        c.closed_loop->hidden_only ? " (only)" : "",
        c.closed_loop->hazard_present ? ", hazard vehicle always there" : "",
        c.closed_loop->hazard_reacts ? "" : ", hazard does not yield", c.closed_loop->plan_hz);
  } else {
    std::printf("dataset    %s (%s)\n", c.dataset.path.c_str(),
                present ? "present" : (c.dataset.generate ? "will be generated" : "MISSING"));
  }
  if (!c.closed_loop && !present && c.dataset.generate) {
    for (const auto& g :
         seal::agents::dataset_commands(c.dataset, c.dataset.path, c.dataset.weathers, p.bin)) {
      std::printf("  generate: %s\n", join(g).c_str());
    }
  }
  std::printf("run folder %s\n", p.run_dir.c_str());
  std::printf("domain     %d, transport %s\n", p.domain,
              seal::agents::transport_setting_name(c.transport));
  std::printf("discovery  %s", seal::agents::discovery_setting_name(c.discovery.mode));
  if (c.discovery.mode == seal::agents::DiscoverySetting::kServer) {
    std::printf(" (server id %d at %s:%d%s)", c.discovery.server_id,
                c.discovery.server_address.c_str(), c.discovery.server_port,
                p.run_server ? ", started by seal-launch" : ", already running");
  }
  std::printf("\n");
  if (!c.dds.profiles_file.empty() || !c.dds.profile.empty()) {
    std::printf("profiles   %s profile '%s'\n", c.dds.profiles_file.c_str(), c.dds.profile.c_str());
  }
  std::printf(
      "security   %s\n",
      c.security.enabled
          ? ("PKI-DH + Access-Permissions + AES-GCM-GMAC from " + c.security.pki.string()).c_str()
          : "off");
  std::printf("links      rsu_to_vehicle=%s vehicle_to_rsu=%s\n",
              c.rsu_to_vehicle.profile.name.c_str(), c.vehicle_to_rsu.profile.name.c_str());
  std::printf("ticks      %s at %.2f Hz (time scale %.2f), timeout %.0f s\n",
              c.frames > 0 ? std::to_string(c.frames).c_str() : "all samples", c.rate_hz,
              c.time_scale, c.timeout_s);
  if (p.run_server) std::printf("server     %s\n", join(p.server_cmd).c_str());
  if (c.closed_loop) std::printf("world      %s\n", join(p.world_cmd).c_str());
  std::printf("vehicle    %s\n", join(p.vehicle_cmd).c_str());
  if (c.rsu.enabled)
    std::printf("rsu        %s\n", join(p.rsu_cmd).c_str());
  else
    std::printf("rsu        disabled\n");
}

// Each ssh host gets the run folder (same absolute path) with the resolved config; 0 or 4.
int prepare_ssh_hosts(const LaunchPlan& p) {
  std::vector<std::string> done;
  for (const auto* placement : {&p.c.vehicle.placement, &p.c.rsu.placement}) {
    const auto& host = placement->host;
    if (host.kind != HostKind::kSsh || std::find(done.begin(), done.end(), host.name) != done.end())
      continue;
    done.push_back(host.name);
    const fs::path log = p.run_dir / "ssh.log";
    const fs::path resolved = p.run_dir / "resolved.yaml";
    const int rc1 = run_blocking(on_host(host, {"mkdir", "-p", p.run_dir.string()}), log);
    const int rc2 = rc1 != 0 ? rc1
                             : run_blocking({"scp", "-q", "-o", "BatchMode=yes", resolved.string(),
                                             host.name + ":" + resolved.string()},
                                            log);
    if (rc2 != 0) {
      std::fprintf(stderr, "seal-launch: cannot prepare %s on %s (exit %d), see %s\n",
                   p.run_dir.c_str(), host.name.c_str(), rc2, log.c_str());
      return 4;
    }
  }
  return 0;
}

// Copies the agents' outputs (and bags, with record.enabled) back from ssh hosts.
void fetch_ssh_outputs(const LaunchPlan& p) {
  std::vector<std::string> vehicle_files = {"results.json", "frames.csv", "channel-vehicle.json"};
  std::vector<std::string> rsu_files = {"channel-rsu.json", "rsu.json"};
  if (p.c.record.enabled) {
    vehicle_files.push_back("bag-vehicle");
    rsu_files.push_back("bag-rsu");
  }
  for (const auto& [placement, files] : {std::pair{&p.c.vehicle.placement, vehicle_files},
                                         std::pair{&p.c.rsu.placement, rsu_files}}) {
    if (placement->host.kind != HostKind::kSsh) continue;
    for (const auto& f : files) {
      (void)run_blocking(
          {"scp", "-q", "-r", "-o", "BatchMode=yes",
           placement->host.name + ":" + (p.run_dir / f).string(), (p.run_dir / f).string()},
          p.run_dir / "ssh.log");
    }
  }
}

// The Fast DDS discovery server of a run: started before the agents, stopped after them.
class DiscoveryServer {
 public:
  DiscoveryServer() = default;
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;
  ~DiscoveryServer() { stop(); }

  // Starts `cmd` and waits up to 10 s for "Server is running" in its log; 0, 7 (did not
  // start) or 130 (Ctrl-C).
  int start(const std::vector<std::string>& cmd, const fs::path& log) {
    std::fprintf(stderr, "seal-launch: %s\n", join(cmd).c_str());
    pid_ = start_logged(cmd, log, true).value_or(0);
    bool up = false;
    for (int i = 0; i < 100 && pid_ > 0 && !up && !g_stop; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      std::ifstream in(log);
      std::stringstream ss;
      ss << in.rdbuf();
      up = ss.str().find("Server is running") != std::string::npos;
      int st = 0;
      if (!up && waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = 0;
        break;
      }
    }
    if (up) return 0;
    stop();
    std::fprintf(stderr, "seal-launch: the discovery server did not start, see %s\n", log.c_str());
    return g_stop ? 130 : 7;
  }

  // SIGTERM to its process group, SIGKILL after 5 s.
  void stop() {
    if (pid_ <= 0) return;
    kill(-pid_, SIGTERM);
    kill(pid_, SIGTERM);
    int st = 0;
    for (int i = 0; i < 50 && waitpid(pid_, &st, WNOHANG) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (waitpid(pid_, &st, WNOHANG) == 0) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, &st, 0);
    }
    pid_ = 0;
  }

  // SIGKILL to its process group at once (a crash, for faults), reaped.
  void kill_now() {
    if (pid_ <= 0) return;
    kill(-pid_, SIGKILL);
    kill(pid_, SIGKILL);
    int st = 0;
    waitpid(pid_, &st, 0);
    pid_ = 0;
  }

  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = 0;
};

// The vehicle's t0 (wall ns) from its started.json in the run folder, once it has written it.
std::optional<std::int64_t> read_t0_ns(const fs::path& run_dir) {
  const fs::path f = run_dir / "started.json";
  if (!fs::exists(f)) return std::nullopt;
  const auto j = nlohmann::json::parse(seal::common::read_file(f), nullptr, false);
  if (j.is_discarded() || !j.contains("t0_wall_ns")) return std::nullopt;
  return j["t0_wall_ns"].get<std::int64_t>();
}

// Scenario seconds since t0 now.
double scenario_s_since(std::int64_t t0_ns, double time_scale) {
  const auto wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::system_clock::now().time_since_epoch())
                        .count();
  return static_cast<double>(wall - t0_ns) * time_scale / 1e9;
}

// faults: starts the RSU late and kills / restarts it on the vehicle's timeline (the vehicle's
// started.json gives t0), recording what it did (results.json: launch.faults). Scenario times
// become wall times through time_scale.
class RsuFaults {
 public:
  using Start = std::function<void(const std::string& log_name)>;
  RsuFaults(const LaunchPlan& p, Start start) : p_(p), start_(std::move(start)) {
    const auto delay = std::chrono::duration<double>(p.c.faults.rsu_start_delay_s);
    start_at_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(delay);
    deferred_ = p.c.faults.rsu_start_delay_s > 0;
  }

  // Whether the RSU starts with the vehicle (no start delay).
  [[nodiscard]] bool starts_now() const { return !deferred_; }

  // One look at the clock; `rsu` the live RSU's pid (0: none).
  void step(pid_t rsu) {
    const bool t0_known = read_t0();
    if (deferred_ && std::chrono::steady_clock::now() >= start_at_) {
      deferred_ = false;
      start_("rsu");
      // Scenario time of the start; null when the vehicle had not started yet.
      record_.push_back({{"kind", "rsu_start_delay"},
                         {"delay_s", p_.c.faults.rsu_start_delay_s},
                         {"started_at_s", t0_known ? nlohmann::json(scenario_s_now()) : nullptr}});
    }
    if (next_ >= p_.c.faults.rsu_restarts.size() || !t0_known) return;
    const auto& f = p_.c.faults.rsu_restarts[next_];
    const double now_s = scenario_s_now();
    if (killed_ == 0 && now_s >= f.at_s) {
      if (rsu <= 0) {
        record_.push_back(
            {{"kind", "rsu_restart"}, {"at_s", f.at_s}, {"skipped", "no RSU running"}});
        ++next_;
        return;
      }
      kill(rsu, SIGKILL);
      killed_ = rsu;
      killed_pids_.insert(rsu);
      current_ = {{"kind", "rsu_restart"},
                  {"at_s", f.at_s},
                  {"down_s", f.down_s},
                  {"pid", rsu},
                  {"killed_at_s", now_s}};
      std::fprintf(stderr, "seal-launch: fault: killed seal-rsu (pid %d) at %.3f s\n", rsu, now_s);
    } else if (killed_ != 0 && now_s >= f.at_s + f.down_s) {
      const std::string log = "rsu-restart-" + std::to_string(next_ + 1);
      start_(log);
      current_["restarted_at_s"] = now_s;
      current_["log"] = (p_.run_dir / (log + ".log")).string();
      record_.push_back(current_);
      std::fprintf(stderr, "seal-launch: fault: restarted seal-rsu at %.3f s (log %s.log)\n", now_s,
                   log.c_str());
      killed_ = 0;
      ++next_;
    }
  }

  // True when `pid` is an RSU this injector killed: its exit is the fault's, not the run's.
  bool claim_exit(pid_t pid, int code) {
    if (pid <= 0 || killed_pids_.count(pid) == 0) return false;
    if (current_.value("pid", 0) == pid) current_["killed_exit"] = code;
    for (auto& r : record_) {
      if (r.value("pid", 0) == pid) r["killed_exit"] = code;
    }
    return true;
  }

  // What was done; a restart still waiting when the run ended has restarted_at_s null, a start
  // delay longer than the run says so.
  [[nodiscard]] nlohmann::json record() const {
    nlohmann::json all = nlohmann::json::array();
    if (p_.c.faults.rsu_clock_offset_s != 0.0)
      all.push_back({{"kind", "rsu_clock_offset"}, {"offset_s", p_.c.faults.rsu_clock_offset_s}});
    all.insert(all.end(), record_.begin(), record_.end());
    if (killed_ != 0) {
      nlohmann::json pending = current_;
      pending["restarted_at_s"] = nullptr;
      all.push_back(pending);
    }
    if (deferred_) {
      all.push_back({{"kind", "rsu_start_delay"},
                     {"delay_s", p_.c.faults.rsu_start_delay_s},
                     {"started_at_s", nullptr},
                     {"skipped", "the run ended before the delay"}});
    }
    return all;
  }

 private:
  bool read_t0() {
    if (!t0_ns_) t0_ns_ = read_t0_ns(p_.run_dir);
    return t0_ns_.has_value();
  }

  [[nodiscard]] double scenario_s_now() const {
    return t0_ns_ ? scenario_s_since(*t0_ns_, p_.c.time_scale) : 0.0;
  }

  const LaunchPlan& p_;
  Start start_;
  std::chrono::steady_clock::time_point start_at_;
  bool deferred_ = false;
  std::optional<std::int64_t> t0_ns_;
  std::size_t next_ = 0;  // the next restart
  pid_t killed_ = 0;      // the RSU killed by the restart in progress
  std::set<pid_t> killed_pids_;
  nlohmann::json current_;
  nlohmann::json record_ = nlohmann::json::array();
};

// faults.discovery_server_restarts: kills seal-launch's discovery server (SIGKILL) and starts it
// again on the vehicle's timeline, recording what it did (results.json: launch.faults).
class ServerFaults {
 public:
  ServerFaults(const LaunchPlan& p, DiscoveryServer& server) : p_(p), server_(server) {}

  // One look at the clock.
  void step() {
    const auto& all = p_.c.faults.discovery_server_restarts;
    if (next_ >= all.size()) return;
    if (!t0_ns_) t0_ns_ = read_t0_ns(p_.run_dir);
    if (!t0_ns_) return;
    const auto& f = all[next_];
    const double now_s = scenario_s_since(*t0_ns_, p_.c.time_scale);
    if (!down_ && now_s >= f.at_s) {
      const pid_t pid = server_.pid();
      server_.kill_now();
      down_ = true;
      current_ = {{"kind", "discovery_server_restart"},
                  {"at_s", f.at_s},
                  {"down_s", f.down_s},
                  {"pid", pid},
                  {"killed_at_s", now_s}};
      std::fprintf(stderr, "seal-launch: fault: killed the discovery server at %.3f s\n", now_s);
    } else if (down_ && now_s >= f.at_s + f.down_s) {
      const std::string log = "discovery-server-restart-" + std::to_string(next_ + 1) + ".log";
      const int rc = server_.start(p_.server_cmd, p_.run_dir / log);
      current_["restarted_at_s"] = now_s;
      current_["up_at_s"] = scenario_s_since(*t0_ns_, p_.c.time_scale);
      current_["started"] = rc == 0;
      current_["log"] = (p_.run_dir / log).string();
      record_.push_back(current_);
      std::fprintf(stderr, "seal-launch: fault: restarted the discovery server at %.3f s (%s)\n",
                   now_s, log.c_str());
      down_ = false;
      ++next_;
    }
  }

  // What was done; a restart still waiting when the run ended has restarted_at_s null.
  [[nodiscard]] nlohmann::json record() const {
    nlohmann::json all = record_;
    if (down_) {
      nlohmann::json pending = current_;
      pending["restarted_at_s"] = nullptr;
      all.push_back(pending);
    }
    return all;
  }

 private:
  const LaunchPlan& p_;
  DiscoveryServer& server_;
  std::optional<std::int64_t> t0_ns_;
  std::size_t next_ = 0;
  bool down_ = false;
  nlohmann::json current_;
  nlohmann::json record_ = nlohmann::json::array();
};

// faults.world_stalls (closed loop): stops the world (SIGSTOP) and lets it go on (SIGCONT), wall
// seconds after it starts playing (its episodes.csv exists), recording what it did
// (results.json: launch.faults). release() lets a stopped world go on when the run is ended, so
// that it can take its SIGTERM.
class WorldFaults {
 public:
  explicit WorldFaults(const LaunchPlan& p) : p_(p) {}

  // One look at the clock; `world` is the live world's pid (0 when it has ended).
  void step(pid_t world) {
    const auto& all = p_.c.faults.world_stalls;
    if (world <= 0 || next_ >= all.size()) return;
    if (!playing_) {
      if (!fs::exists(p_.run_dir / "episodes.csv")) return;
      playing_ = std::chrono::steady_clock::now();
    }
    const double now_s = seconds_playing();
    const auto& f = all[next_];
    if (stopped_ == 0 && now_s >= f.at_s) {
      kill(world, SIGSTOP);
      stopped_ = world;
      current_ = {{"kind", "world_stall"},
                  {"at_s", f.at_s},
                  {"down_s", f.down_s},
                  {"pid", world},
                  {"stopped_at_s", now_s}};
      std::fprintf(stderr, "seal-launch: fault: stopped seal-world (pid %d) at %.3f s\n", world,
                   now_s);
    } else if (stopped_ != 0 && now_s >= f.at_s + f.down_s) {
      kill(stopped_, SIGCONT);
      current_["continued_at_s"] = now_s;
      record_.push_back(current_);
      std::fprintf(stderr, "seal-launch: fault: seal-world goes on at %.3f s\n", now_s);
      stopped_ = 0;
      ++next_;
    }
  }

  void release() {
    if (stopped_ == 0) return;
    kill(stopped_, SIGCONT);
    current_["continued_at_s"] = seconds_playing();
    current_["cut_short"] = "the run was ended during the stall";
    record_.push_back(current_);
    stopped_ = 0;
    ++next_;
  }

  // What was done; stalls the run did not reach say so.
  [[nodiscard]] nlohmann::json record() const {
    nlohmann::json all = record_;
    const auto& stalls = p_.c.faults.world_stalls;
    for (std::size_t i = next_; i < stalls.size(); ++i)
      all.push_back({{"kind", "world_stall"},
                     {"at_s", stalls[i].at_s},
                     {"down_s", stalls[i].down_s},
                     {"stopped_at_s", nullptr},
                     {"skipped", "the world ended first"}});
    return all;
  }

 private:
  [[nodiscard]] double seconds_playing() const {
    return playing_
               ? std::chrono::duration<double>(std::chrono::steady_clock::now() - *playing_).count()
               : 0.0;
  }

  const LaunchPlan& p_;
  std::optional<std::chrono::steady_clock::time_point> playing_;
  std::size_t next_ = 0;
  pid_t stopped_ = 0;
  nlohmann::json current_;
  nlohmann::json record_ = nlohmann::json::array();
};

// How the agents ended.
struct AgentsOutcome {
  std::map<std::string, int> exit_codes;  // "vehicle", "rsu"
  double wall_s = 0.0;
  bool timed_out = false;
  bool interrupted = false;
  nlohmann::json faults = nlohmann::json::array();  // what the fault injectors did
};

// Starts the agents (pids.json lists them; closed loop: the world too) and waits for them. They
// are stopped (SIGTERM, then SIGKILL after 10 s) on Ctrl-C, after the scenario's timeout, when
// the RSU outlives the vehicle by 10 s, and in closed loop 5 s after the world ended or as soon as
// the vehicle ended 5 s before it.
AgentsOutcome run_agents(const LaunchPlan& p, DiscoveryServer& server) {
  AgentsOutcome out;
  const auto t_start = std::chrono::steady_clock::now();
  std::map<pid_t, std::string> children;
  std::optional<std::chrono::steady_clock::time_point> vehicle_done;
  // An agent that cannot be started counts as failed with 127, as a shell reports it.
  // pids.json: the live agents (rewritten when faults start or restart the RSU).
  const auto write_pids = [&] {
    nlohmann::json pids;
    for (const auto& [pid, name] : children) pids[name] = pid;
    if (server.pid() > 0) pids["discovery_server"] = server.pid();
    seal::common::write_file_atomic(p.run_dir / "pids.json", pids.dump() + "\n");
  };
  const auto start = [&](const std::vector<std::string>& cmd, const std::string& name,
                         const std::string& log_name) {
    if (const auto pid = start_logged(cmd, p.run_dir / (log_name + ".log"))) {
      children[*pid] = name;
      return;
    }
    out.exit_codes[name] = 127;
    if (name == "vehicle") vehicle_done = std::chrono::steady_clock::now();
  };
  ServerFaults server_faults(p, server);
  WorldFaults world_faults(p);
  RsuFaults faults(p, [&](const std::string& log_name) {
    start(p.rsu_cmd, "rsu", log_name);
    write_pids();
  });
  start(p.vehicle_cmd, "vehicle", "vehicle");
  if (p.c.rsu.enabled && faults.starts_now()) start(p.rsu_cmd, "rsu", "rsu");
  if (p.c.closed_loop) start(p.world_cmd, "world", "world");
  std::optional<std::chrono::steady_clock::time_point> world_done;
  write_pids();
  std::fprintf(stderr, "seal-launch: started %zu agents on domain %d; logs in %s\n",
               children.size(), p.domain, p.run_dir.c_str());

  std::optional<std::chrono::steady_clock::time_point> term_sent;
  while (!children.empty()) {
    int status = 0;
    pid_t pid = 0;
    for (const auto& [child, name] : children) {
      if (waitpid(child, &status, WNOHANG) == child) {
        pid = child;
        break;
      }
    }
    if (pid > 0) {
      const std::string name = children[pid];
      children.erase(pid);
      if (faults.claim_exit(pid, seal::common::exit_code(status))) continue;
      out.exit_codes[name] = seal::common::exit_code(status);
      if (name == "vehicle") vehicle_done = std::chrono::steady_clock::now();
      if (name == "world") world_done = std::chrono::steady_clock::now();
      continue;
    }
    if (p.c.faults.any() && !term_sent) {
      pid_t rsu = 0;
      for (const auto& [child, name] : children) rsu = name == "rsu" ? child : rsu;
      faults.step(rsu);
      const pid_t server_before = server.pid();
      server_faults.step();
      if (server.pid() != server_before) write_pids();
      pid_t world = 0;
      for (const auto& [child, name] : children) world = name == "world" ? child : world;
      world_faults.step(world);
    }
    const auto now = std::chrono::steady_clock::now();
    const bool over_time = now - t_start > std::chrono::duration<double>(p.c.timeout_s);
    const bool rsu_lingers = vehicle_done && now - *vehicle_done > std::chrono::seconds(10);
    // Closed loop: the world's end ends the run (the agents leave on its FINISHED, or are
    // stopped 5 s later); without its vehicle the world has nobody to plan for.
    const bool world_over = world_done && now - *world_done > std::chrono::seconds(5);
    const bool world_alone = p.c.closed_loop && vehicle_done && !world_done &&
                             now - *vehicle_done > std::chrono::seconds(5);
    if ((g_stop || over_time || rsu_lingers || world_over || world_alone) && !term_sent) {
      out.interrupted = g_stop;
      out.timed_out = over_time && !g_stop;
      world_faults.release();
      for (const auto& [child, name] : children) kill(child, SIGTERM);
      term_sent = now;
    }
    if (term_sent && now - *term_sent > std::chrono::seconds(10)) {
      for (const auto& [child, name] : children) kill(child, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out.faults = faults.record();
  for (const auto& f : server_faults.record()) out.faults.push_back(f);
  for (const auto& f : world_faults.record()) out.faults.push_back(f);
  return out;
}

// results.json as the vehicle wrote it, with both sides' channel counters and the launch record.
nlohmann::json collect_results(const LaunchPlan& p, const AgentsOutcome& o,
                               const std::vector<std::string>& sets) {
  const ScenarioConfig& c = p.c;
  nlohmann::json results;
  const fs::path rpath = p.run_dir / "results.json";
  if (fs::exists(rpath)) {
    std::ifstream in(rpath);
    results = nlohmann::json::parse(in, nullptr, false);
  }
  if (results.is_discarded() || !results.is_object()) results = nlohmann::json::object();
  for (const char* side : {"rsu", "vehicle"}) {
    const fs::path f = p.run_dir / (std::string("channel-") + side + ".json");
    if (fs::exists(f)) {
      std::ifstream in(f);
      auto j = nlohmann::json::parse(in, nullptr, false);
      if (!j.is_discarded()) results["channel"][side] = j;
    }
  }
  if (const fs::path f = p.run_dir / "rsu.json"; fs::exists(f)) {  // what the RSU wrote
    std::ifstream in(f);
    auto j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_discarded()) results["rsu"] = j;
  }
  if (results.contains("run") && results["run"].contains("channel")) {
    results["channel"]["vehicle"] = results["run"]["channel"];
    results["run"].erase("channel");
  }
  results["launch"] = {
      {"exit_codes", o.exit_codes},
      {"wall_s", o.wall_s},
      {"timed_out", o.timed_out},
      {"interrupted", o.interrupted},
      {"faults", o.faults},
      {"domain_id", p.domain},
      {"set", sets},
      {"transport", seal::agents::transport_setting_name(c.transport)},
      {"discovery", seal::agents::discovery_setting_name(c.discovery.mode)},
      {"security", c.security.enabled},
      {"hosts",
       {{"vehicle", c.vehicle.placement.host.text()}, {"rsu", c.rsu.placement.host.text()}}},
      {"links",
       {{"rsu_to_vehicle", c.rsu_to_vehicle.profile.name},
        {"vehicle_to_rsu", c.vehicle_to_rsu.profile.name}}}};
  if (c.record.enabled) {  // each side's bag folder; null when that agent left none
    nlohmann::json bags = nlohmann::json::object();
    for (const char* side : {"rsu", "vehicle"}) {
      const fs::path bag = p.run_dir / (std::string("bag-") + side);
      bags[side] = fs::is_directory(bag) ? nlohmann::json(bag.string()) : nlohmann::json(nullptr);
    }
    results["launch"]["bags"] = bags;
  }
  return results;
}

// Replay runs with an RSU: records in results.json whether the vehicle got the RSU's START
// (launch.rsu_started) and, when it planned every tick without it, says so on stderr and in
// launch.warnings. True in that last case: the run is complete whatever ended the RSU.
bool note_rsu_start(const LaunchPlan& p, const AgentsOutcome& o, nlohmann::json& results) {
  results["launch"]["warnings"] = nlohmann::json::array();
  if (!p.c.rsu.enabled || p.c.closed_loop || !results.contains("run")) return false;
  const nlohmann::json& run = results["run"];
  const bool started = run.value("start_barrier", "") == "rsu";
  results["launch"]["rsu_started"] = started;
  // An RSU that started after the barrier (faults.rsu_start_delay_s) joins the run under way.
  const bool joined = !started && results.contains("overall") &&
                      results["overall"].value("infra_fresh_fraction", 0.0) > 0.0;
  results["launch"]["rsu_joined_late"] = joined;
  if (started || joined || !run.value("complete", false)) return false;
  const auto rsu = o.exit_codes.find("rsu");
  const int rrc = rsu == o.exit_codes.end() ? -1 : rsu->second;
  char barrier[32];
  std::snprintf(barrier, sizeof barrier, "%g", p.c.vehicle.barrier_timeout_s);
  // A failed RSU never started the run; one that ended well sent a START the link lost; none at
  // all was still waiting for its faults.rsu_start_delay_s.
  std::string who = rrc != 0 ? "seal-rsu never started the run (exit " + std::to_string(rrc) +
                                   ", see " + (p.run_dir / "rsu.log").string() + "): "
                             : "";
  if (rsu == o.exit_codes.end()) who = "seal-rsu was not started (faults.rsu_start_delay_s): ";
  const std::string warning = who + "no START from seal-rsu reached the vehicle within " +
                              "vehicle.barrier_timeout_s = " + barrier + " s, so it planned all " +
                              run.value("ticks_planned", nlohmann::json(0)).dump() +
                              " ticks without infrastructure data";
  results["launch"]["warnings"].push_back(warning);
  std::fprintf(stderr, "seal-launch: warning: %s\n", warning.c_str());
  return true;
}

// The launch's exit code from how the agents ended (the codes at the top of this file);
// `rsu_never_started`: note_rsu_start's verdict (a failed RSU then fails nothing).
int launch_exit_code(const LaunchPlan& p, const AgentsOutcome& o, bool rsu_never_started) {
  if (o.interrupted) return 130;
  if (o.timed_out) {
    std::fprintf(stderr, "seal-launch: timeout after %.0f s\n", p.c.timeout_s);
    return 5;
  }
  const auto code = [&](const char* name) {
    return o.exit_codes.count(name) ? o.exit_codes.at(name) : -1;
  };
  const int vrc = code("vehicle");
  // Closed loop: an agent stopped after the world had finished has done its part.
  const bool world_ok = p.c.closed_loop && code("world") == 0;
  const auto stopped = [](int rc) { return rc == 130 || rc == 143; };
  if (vrc != 0 && !(world_ok && stopped(vrc))) {
    std::fprintf(stderr, "seal-launch: seal-vehicle failed (exit %d), see %s\n", vrc,
                 (p.run_dir / "vehicle.log").c_str());
    return 4;
  }
  const int wrc = code("world");
  if (p.c.closed_loop && wrc != 0) {
    std::fprintf(stderr, "seal-launch: seal-world failed (exit %d), see %s\n", wrc,
                 (p.run_dir / "world.log").c_str());
    return 4;
  }
  const int rrc = code("rsu");
  if (world_ok) {
    // Closed loop: a lost RSU is a network fault the run measures, not a failed run.
    if (rrc != 0 && !stopped(rrc))
      std::fprintf(stderr,
                   "seal-launch: seal-rsu ended early (exit %d); the world drove on without it\n",
                   rrc);
    return 0;
  }
  if (p.c.rsu.enabled && o.exit_codes.count("rsu") && rrc != 0 && rrc != 143 &&
      !rsu_never_started) {
    std::fprintf(stderr, "seal-launch: seal-rsu failed (exit %d), see %s\n", rrc,
                 (p.run_dir / "rsu.log").c_str());
    return 4;
  }
  return 0;
}

// Everything after the dry-run point: dataset, resolved config, hosts, server, agents, results.
int launch(const LaunchPlan& p, const std::vector<std::string>& sets) {
  try {
    seal::common::create_folder(p.run_dir, "the run folder");
  } catch (const seal::common::FolderError& e) {
    std::fprintf(stderr, "seal-launch: %s\n", e.what());
    return 2;
  }
  const seal::agents::DatasetPrep prep{p.bin, p.run_dir / "dataset.log", "seal-launch"};
  if (!p.c.closed_loop) {  // closed loop renders its worlds; no dataset
    if (const int rc =
            seal::agents::ensure_dataset(p.c.dataset, p.c.dataset.weathers, prep, g_stop);
        rc != 0)
      return rc;
  }
  seal::common::write_file_atomic(p.run_dir / "resolved.yaml", p.c.resolved_yaml);
  if (const int rc = prepare_ssh_hosts(p); rc != 0) return rc;
  DiscoveryServer server;
  if (p.run_server) {
    if (const int rc = server.start(p.server_cmd, p.run_dir / "discovery-server.log"); rc != 0)
      return rc;
  }
  const AgentsOutcome outcome = run_agents(p, server);
  server.stop();
  fetch_ssh_outputs(p);
  nlohmann::json results = collect_results(p, outcome, sets);
  const bool rsu_never_started = note_rsu_start(p, outcome, results);
  seal::common::write_file_atomic(p.run_dir / "results.json", results.dump(2) + "\n");
  if (results.contains("overall")) print_summary(results, p.run_dir);
  if (results.contains("closed_loop")) print_closed_loop(results["closed_loop"], p.run_dir);
  return launch_exit_code(p, outcome, rsu_never_started);
}

}  // namespace

int main(int argc, char** argv) {
  LaunchArgs args;
  if (const auto rc = parse_args(argc, argv, args)) return *rc;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ScenarioConfig c;
  try {
    c = seal::agents::load_scenario(args.scenario_file, args.sets);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seal-launch: %s\n", e.what());
    return 2;
  }
  const LaunchPlan plan = make_plan(args, std::move(c));
  if (const int rc = check_security(plan.c); rc != 0) return rc;
  if (const int rc = check_inputs(plan); rc != 0) return rc;
  if (args.dry_run) {
    print_dry_run(plan, args.scenario_file);
    return 0;
  }
  return launch(plan, args.sets);
}
