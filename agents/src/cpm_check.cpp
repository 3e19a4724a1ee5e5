// RSU object list checks (cpm_check.hpp).
#include "seal/agents/cpm_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "seal/idl/time.hpp"

namespace seal::agents {
namespace {

// "" when lo < v <= hi (lo_open) or lo <= v <= hi, else "<what> <v> <unit>, not in ...".
std::string outside(const char* what, double v, double lo, double hi, const char* unit,
                    bool lo_open = false) {
  if (std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi) return "";
  std::ostringstream s;
  s << what << ' ' << v << (*unit ? " " : "") << unit << ", not in " << (lo_open ? '(' : '[') << lo
    << ", " << hi << ']';
  return s.str();
}

std::string object_problem(const idl::PerceivedObject& o) {
  for (const std::string& p :
       {outside("x", o.x(), -2000, 2000, "m"), outside("y", o.y(), -2000, 2000, "m"),
        outside("vx", o.vx(), -70, 70, "m/s"), outside("vy", o.vy(), -70, 70, "m/s"),
        outside("heading", o.heading(), -10, 10, "rad"),
        outside("length", o.length(), 0, 30, "m", true),
        outside("width", o.width(), 0, 5, "m", true),
        outside("time offset", o.time_offset_ms(), -10000, 100, "ms"),
        outside("class", o.object_class(), 0, 5, ""),
        outside("class confidence", o.class_confidence(), 0, 100, "%"),
        outside("existence confidence", o.existence_confidence(), 0, 100, "%")})
    if (!p.empty()) return p;
  return "";
}

}  // namespace

std::string cpm_problem(const idl::CooperativePerception& m) {
  if (m.objects().size() > kMaxCpmObjects)
    return std::to_string(m.objects().size()) + " objects, more than " +
           std::to_string(kMaxCpmObjects);
  for (const std::string& p : {outside("reference x", m.reference_x(), -1e7, 1e7, "m"),
                               outside("reference y", m.reference_y(), -1e7, 1e7, "m")})
    if (!p.empty()) return p;
  for (std::size_t i = 0; i < m.objects().size(); ++i) {
    const std::string p = object_problem(m.objects()[i]);
    if (!p.empty()) return "object " + std::to_string(i) + ": " + p;
  }
  return "";
}

std::int64_t cpm_latest_measurement_ns(const idl::CooperativePerception& m) {
  float latest = 0;
  for (const idl::PerceivedObject& o : m.objects()) latest = std::max(latest, o.time_offset_ms());
  return idl::to_ns(m.header().stamp()) + static_cast<std::int64_t>(std::llround(latest * 1e6));
}

}  // namespace seal::agents
