// The world a sequence of an SPD folder was made from: follows seal/sequences.json's
// source_sequence links (a weather copy -> its original; a hazard twin -> its original; a
// weather copy of a twin -> the twin -> the original) until a sequence names itself, names
// nothing, or is not listed. Frames of one world are correlated, so statistics that resample or
// hold out worlds (seal-compare's bootstrap, seal-probe's validation split) group by this.
#pragma once

#include <map>
#include <string>

#include "seal/scenarios/spd.hpp"

namespace seal::scenarios {

[[nodiscard]] inline std::string source_world(
    const std::map<std::string, SidecarSequence>& sequences, std::string id) {
  for (int hops = 0; hops < 8; ++hops) {  // a cycle in a hand-edited file cannot loop forever
    const auto it = sequences.find(id);
    if (it == sequences.end() || it->second.source_sequence.empty() ||
        it->second.source_sequence == id)
      break;
    id = it->second.source_sequence;
  }
  return id;
}

}  // namespace seal::scenarios
