// Scenario label names (sample.hpp).
#include "seal/scenarios/sample.hpp"

namespace seal::scenarios {

const char* scenario_label_name(int label) {
  switch (label) {
    case 0: return "normal";
    case 1: return "snow";
    case 2: return "fog";
    default: return "unknown";
  }
}

}  // namespace seal::scenarios
