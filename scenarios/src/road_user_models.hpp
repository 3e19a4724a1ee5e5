// Road users with body shape for the renderer's detailed style (RoadUserStyle::kDetailed):
// convex prisms (a side profile extruded across the width) for underbody, body, glasshouse,
// cab and cargo box, and one-sided decals on their faces for windows, wheels, lights, grille and
// plate. Internal to seal::scenarios (renderer.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "seal/scenarios/world.hpp"

namespace seal::scenarios::detail {

using V3 = std::array<double, 3>;
using Rgb = std::array<std::uint8_t, 3>;

// A convex planar polygon in the local (world) frame, seen only from the side its normal points to.
struct Face {
  std::vector<V3> pts;
  V3 normal;
  Rgb rgb;
  bool ground = false;  // on the road (a contact shadow): road class, no instance, not in labels
};

// A convex solid: its faces cover it, so drawing the front-facing ones is exact for it alone.
// Parts of one road user are drawn by layer (underbody, body, what sits on the body), then far
// to near within a layer.
struct Part {
  std::vector<Face> faces;
  V3 centre;
  int layer = 1;
};

struct RoadUserModel {
  std::vector<Part> parts;
  std::vector<Face> decals;  // drawn after every part, front-facing ones only
};

// The model of a car, van, truck, bus or cyclist at its pose (pedestrians keep the box style).
[[nodiscard]] RoadUserModel road_user_model(const AgentState& a);

}  // namespace seal::scenarios::detail
