// One planning tick of a replay-run vehicle, as frames.csv records it (tick_planner.hpp).
#pragma once

#include <cstddef>
#include <string>

#include "seal/metrics/summary.hpp"
#include "seal/scenarios/sample.hpp"

namespace seal::agents {

// One planning tick as recorded in frames.csv.
struct TickRecord {
  std::size_t tick = 0;
  const seal::scenarios::Sample* sample = nullptr;
  // planned | fallback_last_valid | fallback_stop | published_invalid
  std::string status = "planned";
  std::string reason;  // why the plan was not used as-is / infra not used
  bool infra_used = false;
  long infra_index = -1;
  double infra_age_ms = -1;
  bool fresh = false;
  int used_label = -1;
  int predicted_label = -1;
  seal::metrics::Latency latency;
  seal::metrics::FrameMetrics m;   // the published plan
  seal::metrics::FrameMetrics cv;  // the constant-velocity baseline
};

}  // namespace seal::agents
