// Playing a recorded bag back onto DDS in place of the RSU (seal-replay): a live vehicle agent
// plans on the recorded stream as it would on the RSU's.
//
// The player is an RSU participant of the scenario (its domain, discovery, security and, with
// transport: shim, the rsu_to_vehicle link profile on top of what the recording went through).
// It waits for the vehicle's READY as the RSU does, then writes the bag's SEAL messages at their
// recorded times, shifted to now and divided by `rate`:
//   * an RSU bag (RUN/bag-rsu): every message at its publication time (what the RSU sent);
//   * a vehicle bag (RUN/bag-vehicle): the messages it received from the RSU (those with a
//     reception time) at their reception time, i.e. what came through the link; the vehicle's
//     own plans and RunControl are not played.
// RunControl START and FINISHED carry wall times (START: t0, scenario time 0); their stamps are
// shifted with the same mapping and resealed (checksum), so the vehicle's timeline lines up with
// the played frames exactly as in the recording.
//
// A closed-loop scenario (a closed_loop block) plays a closed-loop vehicle bag into a live
// closed-loop vehicle: the player also stands in for the world, writing the recorded
// observations and world control on board (the world's QoS), and starts when each of its
// writers has met the vehicle's reader (the closed-loop vehicle sends no READY).
//
// Frames, tokens, descriptors, object lists and observations are written as recorded (their
// stamps are scenario time); a sample that was damaged on the recorded link is played damaged
// and dropped by the vehicle again.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "seal/agents/run.hpp"

namespace seal::agents {

class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ReplayTimes { kAuto, kPublication, kReception };

struct ReplayOptions {
  std::filesystem::path bag;
  double rate = 1.0;                       // > 0; 2 plays twice as fast
  ReplayTimes times = ReplayTimes::kAuto;  // auto: reception times when the bag has received
                                           // /seal/infra/* messages (a vehicle bag)
  double ready_timeout_s = 60.0;           // wait for the vehicle's READY; <= 0: do not wait
  std::vector<std::string> peers, interfaces;
  std::function<void(std::size_t played, std::size_t total)> progress;  // after each message
};

struct ReplayStats {
  std::string times;         // "publication" | "reception"
  bool closed_loop = false;  // played as the world and the RSU of a closed-loop run
  bool vehicle_ready = false;
  std::map<std::string, std::uint64_t> written;  // per ROS topic
  std::uint64_t skipped_topics = 0;              // messages of topics the player does not publish
  std::uint64_t undecodable = 0;                 // messages whose CDR does not deserialize
  std::uint64_t not_written = 0;                 // DataWriter::write refused
  double max_late_ms = 0;                        // largest delay behind a message's target time
  double duration_s = 0;                         // wall time of the playing
};

// Plays the bag (docs/bag.md, "seal-replay"). Throws ReplayError for an unreadable bag (the file
// and problem named), a bag with nothing to play, or a bad rate; DdsError when DDS refuses.
// Returns early (what was played so far) when `stop` becomes true.
ReplayStats replay_bag(const ScenarioConfig& config, const ReplayOptions& options,
                       const std::atomic<bool>& stop);

[[nodiscard]] std::string replay_json(const ReplayStats& s);

}  // namespace seal::agents
