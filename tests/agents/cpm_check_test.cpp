// RSU object list checks by hand: a list as seal-world builds it passes; each absurd field, an
// unknown class, too many objects and a measurement time outside [-10 s, +0.1 s] of the
// reference are named; the latest measurement time.
#include "seal/agents/cpm_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace {
using seal::agents::cpm_latest_measurement_ns;
using seal::agents::cpm_problem;
namespace idl = seal::idl;

idl::PerceivedObject car() {
  idl::PerceivedObject o;
  o.object_id(4);
  o.x(12.5f);
  o.y(-3.0f);
  o.vx(8.0f);
  o.heading(0.1f);
  o.length(4.5f);
  o.width(1.85f);
  o.object_class(0);
  o.class_confidence(100);
  o.existence_confidence(90);
  return o;
}

idl::CooperativePerception list(int objects = 2) {
  idl::CooperativePerception m;
  m.header().stamp().sec(7);
  m.header().stamp().nanosec(500'000'000);
  m.reference_x(-12.0);
  m.reference_y(30.0);
  for (int i = 0; i < objects; ++i) m.objects().push_back(car());
  return m;
}

std::string with(const std::function<void(idl::PerceivedObject&)>& change) {
  idl::CooperativePerception m = list();
  change(m.objects()[1]);
  return cpm_problem(m);
}

TEST(CpmCheck, AcceptsAPlausibleList) {
  EXPECT_EQ(cpm_problem(list()), "");
  EXPECT_EQ(cpm_problem(list(0)), "");
  EXPECT_EQ(cpm_problem(list(128)), "");
}

TEST(CpmCheck, NamesTheFirstAbsurdField) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(with([&](auto& o) { o.x(nan); }), "object 1: x nan m, not in [-2000, 2000]");
  EXPECT_EQ(with([](auto& o) { o.y(1e9f); }), "object 1: y 1e+09 m, not in [-2000, 2000]");
  EXPECT_EQ(with([](auto& o) { o.vx(300.0f); }), "object 1: vx 300 m/s, not in [-70, 70]");
  EXPECT_EQ(with([](auto& o) { o.heading(std::numeric_limits<float>::infinity()); }),
            "object 1: heading inf rad, not in [-10, 10]");
  EXPECT_EQ(with([](auto& o) { o.length(1e30f); }), "object 1: length 1e+30 m, not in (0, 30]");
  EXPECT_EQ(with([](auto& o) { o.length(0.0f); }), "object 1: length 0 m, not in (0, 30]");
  EXPECT_EQ(with([](auto& o) { o.width(-1.0f); }), "object 1: width -1 m, not in (0, 5]");
  EXPECT_EQ(with([](auto& o) { o.object_class(9); }), "object 1: class 9, not in [0, 5]");
  EXPECT_EQ(with([](auto& o) { o.existence_confidence(200); }),
            "object 1: existence confidence 200 %, not in [0, 100]");
  EXPECT_EQ(with([](auto& o) { o.time_offset_ms(5000.0f); }),
            "object 1: time offset 5000 ms, not in [-10000, 100]");
  EXPECT_EQ(with([](auto& o) { o.time_offset_ms(-20000.0f); }),
            "object 1: time offset -20000 ms, not in [-10000, 100]");
  EXPECT_EQ(cpm_problem(list(129)), "129 objects, more than 128");
  idl::CooperativePerception m = list();
  m.reference_x(std::nan(""));
  EXPECT_EQ(cpm_problem(m), "reference x nan m, not in [-1e+07, 1e+07]");
}

TEST(CpmCheck, LatestMeasurementTime) {
  idl::CooperativePerception m = list();
  EXPECT_EQ(cpm_latest_measurement_ns(m), 7'500'000'000);
  m.objects()[0].time_offset_ms(-250.0f);
  m.objects()[1].time_offset_ms(40.0f);
  EXPECT_EQ(cpm_latest_measurement_ns(m), 7'540'000'000);
  EXPECT_EQ(cpm_latest_measurement_ns(list(0)), 7'500'000'000);
}

}  // namespace
