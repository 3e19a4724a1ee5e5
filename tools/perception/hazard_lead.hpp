// seal-perceive --hazard-worlds: how long before the expert must yield to the hidden road user
// the RSU's tracks (frozen detector, detailed road users) hold it, in generated hidden-hazard
// worlds (docs/perception.md, "Hidden road users in the object list").
#pragma once

#include <atomic>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "seal/perception/detector.hpp"
#include "seal/perception/evaluation.hpp"

namespace seal::perception::tools {

struct HazardLeadOptions {
  int worlds = 100;        // hidden-hazard worlds drawn (four-way junctions)
  std::uint64_t seed = 1;  // world seeds: seed * 1000003 + k
  double max_time_s = 20;  // each world runs until the expert yields to the hazard, or this long
  double required_lead_s = 1.5;
  double gate_m = 3.0;  // a confirmed track this close to the road user holds it
  int width = 640, height = 360;
};

// Runs the worlds (progress on stderr, stops early when *stop turns true) and returns the
// summary. Half of the hidden-hazard worlds have their hazard vehicle; in those where the expert
// yields to it: the yield time, the first time a confirmed track held it (within gate_m), the
// lead, and the share of worlds with lead >= required_lead_s with its 95 % Wilson interval.
[[nodiscard]] nlohmann::json hazard_lead(const Detector& detector, const HazardLeadOptions& o,
                                         const std::atomic<bool>* stop);

// Prints the summary as a short report.
void print_hazard_lead(const nlohmann::json& summary);

// A proportion as seal-perceive writes it: {hits, total, value, ci95: [low, high]}.
[[nodiscard]] nlohmann::json proportion_json(const Proportion& p);

}  // namespace seal::perception::tools
