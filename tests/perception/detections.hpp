// A detection built in one line, for the perception tests.
#pragma once

#include "seal/perception/detector.hpp"

namespace seal::perception::testing {

inline Detection det(int cls, float score, float x0, float y0, float x1, float y1) {
  Detection d;
  d.class_id = cls;
  d.score = score;
  d.x0 = x0, d.y0 = y0, d.x1 = x1, d.y1 = y1;
  return d;
}

}  // namespace seal::perception::testing
