// Multi-host tests on one machine: RSU and vehicle in different network namespaces (made by
// deploy/netns/netns-up.sh, multicast off on every interface) through unicast peers and a
// discovery server, compared with the same scenario on one host; DDS Security (make-pki.sh
// identities): a secured run completes, a participant without a valid identity receives nothing
// and reaches no one, and access control refuses camera frames from a vehicle identity.
// All on real UDP traffic between real processes. Needs root; otherwise skipped with the reason.
// Checkpoint: $SEAL_MULTIHOST_MODEL, else $SEAL_E2E_MODEL, else models/seal-base.pt.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "seal/common/files.hpp"
#include "seal/common/process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kBin = SEAL_BIN_DIR;
const fs::path kTests = SEAL_TEST_DIR;

// What a user sees when DDS Security refuses an identity (our diagnosis in the participant's
// error; Fast DDS 2.9 logs only "validate_local_identity" or nothing) or an endpoint (Fast DDS's
// log line). docs/deploy.md lists them.
constexpr const char* kExpiredLogLine = "has expired: it was valid until 2020-02-01 00:00:00 UTC";
constexpr const char* kTamperedLogLine = "its signature does not verify with the permissions CA";
constexpr const char* kPartitionLogLine = "zone-b partition not found in rule";
const fs::path kSource = SEAL_SOURCE_DIR;

using seal::common::wait_exit;

// The file's text; empty when it does not exist (a log an agent never wrote).
std::string slurp(const fs::path& p) {
  return fs::exists(p) ? seal::common::read_file(p) : std::string();
}

// Starts a command with its output in the file `out`; -1 when it cannot be started.
pid_t start(const std::vector<std::string>& args, const fs::path& out) {
  seal::common::SpawnOptions o;
  o.log = out;
  o.truncate_log = true;
  try {
    return seal::common::spawn(args, o);
  } catch (const std::runtime_error&) {
    return -1;
  }
}

// Runs a command to completion (-1: not started); its output in `output`, kept in `out_file`
// when given.
int run(const std::vector<std::string>& args, std::string* output = nullptr,
        const fs::path& out_file = {}) {
  if (out_file.empty()) return seal::common::run_capture(args, output);
  const pid_t pid = start(args, out_file);
  if (pid < 0) return -1;
  const int rc = wait_exit(pid);
  if (output) *output = slurp(out_file);
  return rc;
}

fs::path model() {
  for (const char* v : {"SEAL_MULTIHOST_MODEL", "SEAL_E2E_MODEL"}) {
    if (const char* env = std::getenv(v)) return env;
  }
  return kSource / "models" / "seal-base.pt";
}

class MultiHost : public ::testing::Test {
 protected:
  static constexpr int kHosts =
      4;  // h1 discovery server / intruder, h2 RSU, h3 vehicle, h4 intruder

  // Namespaces of an earlier run of this test that was killed before its teardown (its folder
  // seal-multihost-<pid> is left and <pid> is gone).
  static void remove_stale_runs() {
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path())) {
      const std::string n = e.path().filename().string();
      if (n.rfind("seal-multihost-", 0) != 0) continue;
      const std::string pid_text = n.substr(std::string("seal-multihost-").size());
      if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos)
        continue;
      const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
      if (pid == getpid() || kill(pid, 0) == 0 || errno != ESRCH) continue;
      run({(kSource / "deploy/netns/netns-down.sh").string(), "--prefix", "sealmh" + pid_text,
           "--state-dir", (e.path() / "netns").string()});
      fs::remove_all(e.path());
    }
  }

  static void SetUpTestSuite() {
    if (geteuid() == 0) remove_stale_runs();
    root_ = fs::temp_directory_path() / ("seal-multihost-" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    prefix_ = "sealmh" + std::to_string(getpid());
    if (geteuid() != 0) {
      skip_ = "multihost tests need root (network namespaces); run ctest -L multihost as root";
      return;
    }
    if (!fs::exists(model())) {
      skip_ = "no checkpoint at " + model().string() + " (set SEAL_MULTIHOST_MODEL)";
      return;
    }
    std::string log;
    if (run({(kSource / "deploy/netns/netns-up.sh").string(), "--prefix", prefix_, "--hosts",
             std::to_string(kHosts), "--subnet", "198.18.0", "--state-dir",
             (root_ / "netns").string()},
            &log) != 0) {
      skip_ = "cannot create network namespaces here (netns-up.sh: " + log + ")";
      return;
    }
    netns_up_ = true;
    data_ = root_ / "data";
    ASSERT_EQ(run({(kBin / "seal-gen").string(), "--out", data_.string(), "--sequences", "2",
                   "--frames-per-sequence", "6", "--seed", "3", "--resolution", "480x270"},
                  &log),
              0)
        << log;
    ASSERT_EQ(
        run({(kSource / "deploy/security/make-pki.sh").string(), "--out", (root_ / "pki").string()},
            &log),
        0)
        << log;
    // An attacker's own CA issuing an "rsu" identity: valid to itself, unknown to the deployment.
    ASSERT_EQ(run({(kSource / "deploy/security/make-pki.sh").string(), "--out",
                   (root_ / "rogue-pki").string(), "--agent", "rsu:rsu", "--ca-name", "Rogue CA"},
                  &log),
              0)
        << log;
    // A deployment that revoked one of its identities; the revoked party's own copy of the PKI
    // has no revocation list (it would not use one).
    const fs::path rv = root_ / "rv-pki";
    ASSERT_EQ(run({(kSource / "deploy/security/make-pki.sh").string(), "--out", rv.string(),
                   "--agent", "rsu:rsu", "--agent", "vehicle:vehicle", "--agent", "revoked:rsu"},
                  &log),
              0)
        << log;
    ASSERT_EQ(
        run({(kSource / "deploy/security/revoke.sh").string(), "--pki", rv.string(), "revoked"},
            &log),
        0)
        << log;
    fs::copy(rv, root_ / "rv-pki-no-crl", fs::copy_options::recursive);
    fs::remove(root_ / "rv-pki-no-crl" / "crl.pem");
    // Identities of the deployment's own CA with one flaw each (expired, partition-bound) and a
    // copy of the PKI whose governance was edited after signing.
    ASSERT_EQ(run({(kSource / "tests/multihost/make-bad-identities.sh").string(),
                   (root_ / "pki").string(), (root_ / "tampered-pki").string()},
                  &log),
              0)
        << log;
  }

  static void TearDownTestSuite() {
    if (netns_up_) {
      run({(kSource / "deploy/netns/netns-down.sh").string(), "--prefix", prefix_, "--state-dir",
           (root_ / "netns").string()});
    }
    fs::remove_all(root_);
  }

  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
  }

  static std::string ns(int host) { return prefix_ + "-h" + std::to_string(host); }
  static std::string ip(int host) { return "198.18.0." + std::to_string(host); }

  // A tiny scenario (12 ticks at 8 Hz, stored JPEGs, ideal link); `extra` appended.
  static fs::path scenario(const std::string& name, int domain, const std::string& extra) {
    const fs::path p = root_ / (name + ".yaml");
    std::ofstream out(p);
    out << "name: " << name << "\nseed: 3\nrate_hz: 8\ntimeout_s: 120\ndomain_id: " << domain
        << "\ndataset: {path: " << data_.string()
        << ", generate: false, resolution: 480x270, weathers: [normal]}\n"
        << extra;
    return p;
  }

  static std::string rsu(const std::string& placement) {
    return "rsu: {encoding: jpeg-stored" + placement + "}\n";
  }
  static std::string vehicle(const std::string& placement) {
    return "vehicle: {model: " + model().string() +
           ", label_source: descriptor, policy: wait, wait_ms: 2000, barrier_timeout_s: 20" +
           placement + "}\n";
  }
  static std::string in_ns(int host) {
    return ", host: netns:" + ns(host) + ", address: " + ip(host);
  }

  static json launch(const fs::path& scenario_file, const std::string& run_name,
                     std::string* log_out = nullptr) {
    std::string log;
    const fs::path dir = root_ / run_name;
    const int code =
        run({(kBin / "seal-launch").string(), scenario_file.string(), "--out", dir.string()}, &log);
    EXPECT_EQ(code, 0) << log << "\nvehicle.log:\n"
                       << slurp(dir / "vehicle.log") << "\nrsu.log:\n"
                       << slurp(dir / "rsu.log");
    if (log_out) *log_out = log;
    if (!fs::exists(dir / "results.json")) return json();
    std::ifstream in(dir / "results.json");
    return json::parse(in);
  }

  // The same scenario on one host (run once, shared by the comparisons).
  static const json& one_host() {
    if (one_host_.is_null())
      one_host_ = launch(scenario("one-host", 61, rsu("") + vehicle("")), "one-host");
    return one_host_;
  }

  static void expect_same_metrics(const json& a, const json& b, const std::string& where) {
    ASSERT_TRUE(a.contains("overall") && b.contains("overall")) << where;
    for (const auto* part : {"overall", "normal"}) {
      const json& x = std::string(part) == "overall" ? a["overall"] : a["by_weather"][part];
      const json& y = std::string(part) == "overall" ? b["overall"] : b["by_weather"][part];
      ASSERT_EQ(x["frames"], y["frames"]) << where << " " << part;
      for (const char* key : {"l2_at", "l2_avg", "col_at", "col_any"}) {
        for (const char* h : {"2.5", "3.5", "4.5"}) {
          EXPECT_NEAR(x[key][h].get<double>(), y[key][h].get<double>(), 1e-4)
              << where << " " << part << " " << key << "@" << h;
        }
      }
      EXPECT_DOUBLE_EQ(x["infra_fresh_fraction"].get<double>(),
                       y["infra_fresh_fraction"].get<double>())
          << where;
    }
  }

  static void expect_complete(const json& r, const std::string& where) {
    ASSERT_TRUE(r.contains("run")) << where;
    EXPECT_EQ(r["run"]["ticks_planned"], r["run"]["ticks_expected"]) << where;
    EXPECT_EQ(r["run"]["start_barrier"], "rsu") << where;
    EXPECT_DOUBLE_EQ(r["overall"]["infra_fresh_fraction"].get<double>(), 1.0) << where;
  }

  struct Probe {
    int host;
    std::vector<std::string> args;
  };

  // Runs the probes at once, each in its namespace, peers = every probe's address; returns
  // their JSON outputs in order.
  // `texts` (when given) receives each probe's whole output: Fast DDS's log lines, then the JSON.
  static std::vector<json> run_probes(const std::vector<Probe>& probes, int domain, double seconds,
                                      std::vector<std::string>* texts = nullptr) {
    std::vector<pid_t> pids;
    std::vector<fs::path> outs;
    for (std::size_t i = 0; i < probes.size(); ++i) {
      std::vector<std::string> a = {"ip",
                                    "netns",
                                    "exec",
                                    ns(probes[i].host),
                                    (kTests / "seal-dds-probe").string(),
                                    "--domain",
                                    std::to_string(domain),
                                    "--seconds",
                                    std::to_string(seconds),
                                    "--interface",
                                    ip(probes[i].host)};
      for (const auto& p : probes) {
        if (p.host != probes[i].host) a.insert(a.end(), {"--peer", ip(p.host)});
      }
      a.insert(a.end(), probes[i].args.begin(), probes[i].args.end());
      outs.push_back(root_ /
                     ("probe-" + std::to_string(domain) + "-" + std::to_string(i) + ".out"));
      pids.push_back(start(a, outs.back()));
    }
    std::vector<json> results;
    for (std::size_t i = 0; i < pids.size(); ++i) {
      const int rc = wait_exit(pids[i]);
      const std::string text = slurp(outs[i]);
      if (texts) texts->push_back(text);
      const auto brace = text.rfind("\n{");
      const std::string line = text.substr(brace == std::string::npos ? 0 : brace + 1);
      json j = json::parse(line, nullptr, false);
      EXPECT_FALSE(j.is_discarded()) << "probe " << i << " (exit " << rc << "): " << text;
      results.push_back(j.is_discarded() ? json::object() : j);
    }
    return results;
  }

  static int received(const json& probe, const std::string& topic, const std::string& from) {
    if (!probe.contains("readers") || !probe["readers"].contains(topic)) return -1;
    const json& r = probe["readers"][topic];
    if (!r.contains("received")) return -1;
    return r["received"].contains(from) ? r["received"][from].get<int>() : 0;
  }

  static int total_received(const json& probe, const std::string& topic) {
    int n = 0;
    if (probe.contains("readers") && probe["readers"].contains(topic) &&
        probe["readers"][topic].contains("received")) {
      for (const auto& [k, v] : probe["readers"][topic]["received"].items()) n += v.get<int>();
    }
    return n;
  }

  std::vector<std::string> identity(const std::string& pki, const std::string& id,
                                    const std::string& name) const {
    return {"--pki", (root_ / pki).string(), "--identity", id, "--name", name};
  }

  static inline fs::path root_;
  static inline fs::path data_;
  static inline std::string prefix_;
  static inline std::string skip_;
  static inline bool netns_up_ = false;
  static inline json one_host_;
};

TEST_F(MultiHost, UnicastPeersAcrossNamespacesEqualOneHost) {
  const json& base = one_host();
  expect_complete(base, "one host");
  const json r = launch(
      scenario("peers", 62, "discovery: {mode: peers}\n" + rsu(in_ns(2)) + vehicle(in_ns(3))),
      "peers");
  expect_complete(r, "peers");
  EXPECT_EQ(r["launch"]["hosts"]["rsu"], "netns:" + ns(2));
  EXPECT_EQ(r["launch"]["hosts"]["vehicle"], "netns:" + ns(3));
  EXPECT_EQ(r["launch"]["discovery"], "peers");
  expect_same_metrics(r, base, "peers vs one host");
  EXPECT_GT(r["overall"]["bps_wire"].get<double>(), 0.0);
}

TEST_F(MultiHost, DiscoveryServerAcrossNamespacesEqualsOneHost) {
  const json& base = one_host();
  const json r = launch(scenario("server", 63,
                                 "discovery: {mode: server, server: {address: " + ip(1) +
                                     ", port: 11811, id: 0, host: netns:" + ns(1) + "}}\n" +
                                     rsu(in_ns(2)) + vehicle(in_ns(3))),
                        "server");
  expect_complete(r, "server");
  EXPECT_EQ(r["launch"]["discovery"], "server");
  expect_same_metrics(r, base, "discovery server vs one host");
  EXPECT_NE(slurp(root_ / "server" / "discovery-server.log").find("Server is running"),
            std::string::npos);
  // The server did not outlive seal-launch.
  std::string pids;
  run({"ip", "netns", "pids", ns(1)}, &pids);
  EXPECT_TRUE(pids.empty()) << "left running in " << ns(1) << ": " << pids;
}

// faults.discovery_server_restarts: the server is killed 0.25 s into the run and started again
// 0.5 s later. The RSU and the vehicle matched through it before t0, and matched endpoints talk
// directly, so every tick still has fresh RSU data while the server is down; the new server
// comes up on the same address and id.
TEST_F(MultiHost, DiscoveryServerKilledMidRunLeavesMatchedAgentsTalking) {
  const json r = launch(scenario("server-restart", 64,
                                 "discovery: {mode: server, server: {address: " + ip(1) +
                                     ", port: 11811, id: 0, host: netns:" + ns(1) + "}}\n" +
                                     rsu(in_ns(2)) + vehicle(in_ns(3)) +
                                     "faults: {discovery_server_restarts: [{at_s: 0.25, "
                                     "down_s: 0.5}]}\n"),
                        "server-restart");
  expect_complete(r, "server restart");
  ASSERT_EQ(r["launch"]["faults"].size(), 1u) << r["launch"].dump();
  const json f = r["launch"]["faults"][0];
  EXPECT_EQ(f["kind"], "discovery_server_restart");
  EXPECT_NEAR(f["killed_at_s"].get<double>(), 0.25, 0.2);
  EXPECT_NEAR(f["restarted_at_s"].get<double>(), 0.75, 0.2);
  EXPECT_EQ(f["started"], true);
  EXPECT_NE(slurp(f["log"].get<std::string>()).find("Server is running"), std::string::npos);
  std::string pids;
  run({"ip", "netns", "pids", ns(1)}, &pids);
  EXPECT_TRUE(pids.empty()) << "left running in " << ns(1) << ": " << pids;
  std::printf(
      "discovery server killed at %.3f s, restarted at %.3f s, up at %.3f s; RSU data "
      "fresh on every tick\n",
      f["killed_at_s"].get<double>(), f["restarted_at_s"].get<double>(),
      f["up_at_s"].get<double>());
}

TEST_F(MultiHost, XmlProfileFromTheEnvironmentGivesUnicastDiscovery) {
  // deploy/profiles/unicast.xml lists 198.18.0.2 and .3 as initial peers (the netns hosts);
  // discovery.mode auto keeps the profile's discovery while the agents keep the shim transport.
  const json& base = one_host();
  setenv("FASTRTPS_DEFAULT_PROFILES_FILE", (kSource / "deploy/profiles/unicast.xml").c_str(), 1);
  const json r =
      launch(scenario("xml-profile", 64, rsu(in_ns(2)) + vehicle(in_ns(3))), "xml-profile");
  unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  expect_complete(r, "xml profile");
  expect_same_metrics(r, base, "xml profile vs one host");
  EXPECT_GT(r["overall"]["bps_wire"].get<double>(), 0.0) << "the shim transport must stay in place";
}

TEST_F(MultiHost, SecuredAgentsCompleteAScenario) {
  const json& base = one_host();
  const std::string agents = rsu(in_ns(2)) + vehicle(in_ns(3));
  const json plain = launch(scenario("plain", 65, "discovery: {mode: peers}\n" + agents), "plain");
  const json secured = launch(scenario("secured", 66,
                                       "discovery: {mode: peers}\nsecurity: {enabled: true, pki: " +
                                           (root_ / "pki").string() + "}\n" + agents),
                              "secured");
  expect_complete(secured, "secured");
  EXPECT_EQ(secured["launch"]["security"], true);
  expect_same_metrics(secured, base, "secured vs one host");
  expect_same_metrics(plain, base, "plain vs one host");
  // Informational: the wire overhead is measured on the default scenario (docs/deploy.md);
  // on 12 ticks the window's heartbeat/ACK timing noise is as large as the encryption overhead.
  std::printf("bps_wire plain %.0f secured %.0f; latency total p50 plain %.2f secured %.2f ms\n",
              plain["overall"]["bps_wire"].get<double>(),
              secured["overall"]["bps_wire"].get<double>(),
              plain["overall"]["latency_ms"]["total"]["p50"].get<double>(),
              secured["overall"]["latency_ms"]["total"]["p50"].get<double>());
}

TEST_F(MultiHost, ParticipantWithoutValidIdentityReceivesNothingAndReachesNoOne) {
  const std::vector<std::string> intruder_topics = {
      "--publish",   "camera", "--publish",   "trajectory", "--publish",   "control",
      "--subscribe", "camera", "--subscribe", "trajectory", "--subscribe", "control"};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const auto out = run_probes(
      {
          {2, with(identity("pki", "rsu", "rsu"),
                   {"--publish", "camera", "--publish", "control", "--subscribe", "trajectory",
                    "--subscribe", "control"})},
          {3, with(identity("pki", "vehicle", "vehicle"),
                   {"--publish", "trajectory", "--publish", "control", "--subscribe", "camera",
                    "--subscribe", "control"})},
          {1, with({"--name", "intruder-plain"}, intruder_topics)},
          {4, with(identity("rogue-pki", "rsu", "intruder-rogue-ca"), intruder_topics)},
      },
      67, 6.0);
  ASSERT_EQ(out.size(), 4u);
  const json &rsu_p = out[0], &veh = out[1];
  // The legitimate pair talks (positive control).
  EXPECT_GT(received(veh, "camera", "rsu"), 0) << veh.dump();
  EXPECT_GT(received(veh, "control", "rsu"), 0) << veh.dump();
  EXPECT_GT(received(rsu_p, "trajectory", "vehicle"), 0) << rsu_p.dump();
  for (std::size_t i : {2u, 3u}) {
    const json& in = out[i];
    const std::string who = in.value("name", "?");
    ASSERT_EQ(in.value("participant", ""), "created") << in.dump();
    int readers = 0, writers = 0;
    for (const char* t : {"camera", "trajectory", "control"}) {
      // (the rogue CA's own permissions, an RSU grant, stop it from making some endpoints locally)
      const bool has_reader = in["readers"][t].value("created", false);
      const bool has_writer = in["writers"][t].value("created", false);
      if (has_reader) {
        ++readers;
        EXPECT_EQ(total_received(in, t), 0) << who << " received " << t << ": " << in.dump();
        EXPECT_EQ(in["readers"][t]["matched_max"].get<int>(), 0) << who << " " << t;
      }
      if (has_writer) {
        ++writers;
        EXPECT_EQ(in["writers"][t]["matched_max"].get<int>(), 0) << who << " " << t;
        EXPECT_GT(in["writers"][t]["written"].get<int>(), 0) << who << " " << t;
        EXPECT_EQ(received(veh, t, who), veh["readers"].contains(t) ? 0 : -1)
            << who << " reached the vehicle on " << t;
        EXPECT_EQ(received(rsu_p, t, who), rsu_p["readers"].contains(t) ? 0 : -1)
            << who << " reached the RSU on " << t;
      }
      // Its own endpoints work (it hears itself): the silence above is the others refusing it.
      if (has_reader && has_writer) {
        EXPECT_GT(in["readers"][t]["received_self"].get<int>(), 0) << who << " " << t;
      }
    }
    EXPECT_GE(readers, 2) << who;
    EXPECT_GE(writers, 2) << who;
  }
}

TEST_F(MultiHost, AccessControlRefusesCameraFramesFromAVehicleIdentity) {
  const auto out = run_probes(
      {
          {2,
           {"--pki", (root_ / "pki").string(), "--identity", "rsu", "--name", "rsu", "--publish",
            "camera", "--subscribe", "trajectory"}},
          {3,
           {"--pki", (root_ / "pki").string(), "--identity", "vehicle", "--name", "vehicle",
            "--subscribe", "camera"}},
          {4,
           {"--pki", (root_ / "pki").string(), "--identity", "vehicle", "--name", "fake-rsu",
            "--publish", "camera", "--publish", "trajectory"}},
      },
      68, 5.0);
  ASSERT_EQ(out.size(), 3u);
  const json &rsu_p = out[0], &veh = out[1], &fake = out[2];
  ASSERT_EQ(fake.value("participant", ""), "created") << fake.dump();
  // Access control refuses the camera writer of a vehicle identity...
  EXPECT_FALSE(fake["writers"]["camera"]["created"].get<bool>()) << fake.dump();
  // ...while the same identity is authenticated and may publish what vehicles publish.
  ASSERT_TRUE(fake["writers"]["trajectory"]["created"].get<bool>()) << fake.dump();
  EXPECT_GT(received(rsu_p, "trajectory", "fake-rsu"), 0) << rsu_p.dump();
  // The vehicle gets the RSU's frames and none from the vehicle identity.
  EXPECT_GT(received(veh, "camera", "rsu"), 0) << veh.dump();
  EXPECT_EQ(received(veh, "camera", "fake-rsu"), 0) << veh.dump();
  EXPECT_EQ(veh["readers"]["camera"]["matched_max"].get<int>(), 1) << veh.dump();
}

// A participant whose own identity or governance is invalid is refused at creation: the probe
// exits 3, says "refused", and Fast DDS logs the reason a user would search for.
TEST_F(MultiHost, ExpiredCertificateAndTamperedGovernanceAreRefused) {
  std::vector<std::string> logs;
  const auto out = run_probes(
      {
          {2,
           {"--pki", (root_ / "pki").string(), "--identity", "expired", "--name", "expired",
            "--publish", "camera"}},
          {3,
           {"--pki", (root_ / "tampered-pki").string(), "--identity", "rsu", "--name", "tampered",
            "--publish", "camera"}},
          {4,
           {"--pki", (root_ / "pki").string(), "--identity", "rsu", "--name", "valid", "--publish",
            "camera"}},
      },
      69, 2.0, &logs);
  ASSERT_EQ(out.size(), 3u);
  ASSERT_EQ(logs.size(), 3u);
  EXPECT_EQ(out[0].value("participant", ""), "refused") << logs[0];
  EXPECT_NE(logs[0].find(kExpiredLogLine), std::string::npos) << logs[0];
  EXPECT_EQ(out[1].value("participant", ""), "refused") << logs[1];
  EXPECT_NE(logs[1].find(kTamperedLogLine), std::string::npos) << logs[1];
  // Positive control: the same CA's valid identity, same options.
  EXPECT_EQ(out[2].value("participant", ""), "created") << logs[2];
  EXPECT_TRUE(out[2]["writers"]["camera"]["created"].get<bool>()) << logs[2];
}

// Permissions that grant the camera topic only in partition zone-a: the same identity's writer is
// refused in zone-b (with the log line) and created in zone-a, where another participant of the
// same identity receives its frames.
TEST_F(MultiHost, PermissionsBoundToAPartitionRefuseTheTopicInAnother) {
  auto zoned = [&](const std::string& name, const std::string& partition,
                   const std::string& direction) {
    return std::vector<std::string>{
        "--pki",   (root_ / "pki").string(), "--identity", "zoned", "--name", name, "--partition",
        partition, "--" + direction,         "camera"};
  };
  std::vector<std::string> logs;
  const auto out = run_probes({{2, zoned("zone-a-writer", "zone-a", "publish")},
                               {3, zoned("zone-a-reader", "zone-a", "subscribe")},
                               {4, zoned("zone-b-writer", "zone-b", "publish")}},
                              70, 5.0, &logs);
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    ASSERT_EQ(out[i].value("participant", ""), "created") << logs[i];
  EXPECT_TRUE(out[0]["writers"]["camera"]["created"].get<bool>()) << logs[0];
  EXPECT_GT(received(out[1], "camera", "zone-a-writer"), 0) << out[1].dump();
  EXPECT_FALSE(out[2]["writers"]["camera"]["created"].get<bool>()) << logs[2];
  EXPECT_NE(logs[2].find(kPartitionLogLine), std::string::npos) << logs[2];
  EXPECT_EQ(received(out[1], "camera", "zone-b-writer"), 0) << out[1].dump();
}

// deploy/security/revoke.sh lists an identity in crl.pem: participants that have the list refuse
// it in the handshake (it uses a copy of the PKI without the list, as a stolen identity would),
// so it receives nothing and reaches no one while the others talk.
TEST_F(MultiHost, RevokedIdentityIsRefusedByParticipantsWithTheRevocationList) {
  const std::string rv = (root_ / "rv-pki").string(), stolen = (root_ / "rv-pki-no-crl").string();
  const std::vector<std::string> rsu_topics = {"--publish", "camera",      "--publish",
                                               "control",   "--subscribe", "control"};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const auto out = run_probes(
      {
          {2, with({"--pki", rv, "--identity", "rsu", "--name", "rsu"}, rsu_topics)},
          {3,
           {"--pki", rv, "--identity", "vehicle", "--name", "vehicle", "--subscribe", "camera",
            "--subscribe", "control"}},
          {4, with({"--pki", stolen, "--identity", "revoked", "--name", "revoked"}, rsu_topics)},
      },
      71, 6.0);
  ASSERT_EQ(out.size(), 3u);
  const json &rsu_p = out[0], &veh = out[1], &revoked = out[2];
  ASSERT_EQ(revoked.value("participant", ""), "created") << revoked.dump();
  EXPECT_GT(received(veh, "camera", "rsu"), 0) << veh.dump();  // positive control
  EXPECT_GT(received(veh, "control", "rsu"), 0) << veh.dump();
  for (const char* t : {"camera", "control"}) {
    EXPECT_EQ(received(veh, t, "revoked"), 0) << t << " " << veh.dump();
    EXPECT_EQ(revoked["writers"][t]["matched_max"].get<int>(), 0) << t << " " << revoked.dump();
  }
  EXPECT_EQ(received(rsu_p, "control", "revoked"), 0) << rsu_p.dump();
  EXPECT_EQ(total_received(revoked, "control"), 0) << revoked.dump();
  EXPECT_GT(revoked["readers"]["control"]["received_self"].get<int>(), 0) << revoked.dump();
  // The list is what refuses it: a vehicle without the list accepts the same identity.
  const auto open = run_probes(
      {{3,
        {"--pki", stolen, "--identity", "vehicle", "--name", "vehicle", "--subscribe", "control"}},
       {4, with({"--pki", stolen, "--identity", "revoked", "--name", "revoked"}, rsu_topics)}},
      72, 4.0);
  ASSERT_EQ(open.size(), 2u);
  EXPECT_GT(received(open[0], "control", "revoked"), 0) << open[0].dump();
}

}  // namespace
