// The recovery metrics (docs/metrics.md#recovery): recovery_time and altitude_loss, on synthetic
// samples against the definition, and on closed-loop runs against the same definition evaluated
// here from the recorded CSV columns (not from the accumulator).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/sim/metrics.hpp"

namespace vtolkit {
namespace {

PlantSample hover_sample(bool inside, double altitude) {
  PlantSample p;
  p.altitude = altitude;
  p.error_cg = inside ? 0.1 : 2.0;
  p.speed = inside ? 0.01 : 0.5;
  p.tilt = inside ? 0.01 : 3.0;
  p.rate = inside ? 0.01 : 4.0;
  return p;
}

TEST(RecoveryMetrics, RecoveryTimeIsTheFirstSampleOfTheLastStretchInside) {
  // outside, inside, outside (a relapse), then inside from t = 3 to the end
  const bool inside[] = {false, true, false, true, true, true};
  MetricsAccumulator acc(0.05);
  for (int k = 0; k < 6; ++k) acc.sample(k, hover_sample(inside[k], 10.0 - (k == 2 ? 4.0 : 0.0)));
  const RunMetrics m = acc.finish(nullptr, 0, true);
  ASSERT_TRUE(m.recovery_time.has_value());
  EXPECT_EQ(*m.recovery_time, 3.0);
  EXPECT_EQ(m.altitude_loss, 4.0);
  EXPECT_FALSE(acc.finish(nullptr, 0, false).recovery_time.has_value()) << "an incomplete run has not recovered";

  MetricsAccumulator always(0.05);
  for (int k = 0; k < 3; ++k) always.sample(k, hover_sample(true, 1.0 + k));
  EXPECT_EQ(always.finish(nullptr, 0, true).recovery_time.value_or(-1), 0.0);
  EXPECT_EQ(always.finish(nullptr, 0, true).altitude_loss, 0.0) << "climbing loses no altitude";

  MetricsAccumulator relapse(0.05);
  for (int k = 0; k < 3; ++k) relapse.sample(k, hover_sample(k != 2, 0.0));
  EXPECT_FALSE(relapse.finish(nullptr, 0, true).recovery_time.has_value()) << "ended outside the hover set";
}

TEST(RecoveryMetrics, EachBoundOfTheHoverSetCounts) {
  const HoverSet h{0.5, 0.1, 0.1, 0.1};
  PlantSample p = hover_sample(true, 0);
  EXPECT_TRUE(h.contains(p));
  for (int i = 0; i < 4; ++i) {
    PlantSample q = p;
    (i == 0 ? q.error_cg : i == 1 ? q.speed : i == 2 ? q.tilt : q.rate) = i == 0 ? 0.5 : 0.1;
    EXPECT_FALSE(h.contains(q)) << "bound " << i << " is strict";
  }
}

// The same definition evaluated from the recorded columns of a run (samples only).
struct FromColumns {
  double recovery_time = NAN, altitude_loss = 0;
};

FromColumns from_columns(const app::RunResult& r, bool rigid) {
  const auto& s = r.series;
  const auto c = [&](const char* n) { return s.column(n); };
  FromColumns f;
  double z0 = 0, zmin = INFINITY;
  bool outside = true;
  for (std::size_t i = 0; i < s.rows(); ++i) {
    double e2 = 0, v2 = 0, tilt = 0, rate = 0, z = 0;
    if (rigid) {
      for (const char* n : {"x", "y", "z", "vx", "vy", "vz"}) e2 += s.at(i, c(n)) * s.at(i, c(n));
      for (const char* n : {"vx", "vy", "vz"}) v2 += s.at(i, c(n)) * s.at(i, c(n));
      const double qx = s.at(i, c("qx")), qy = s.at(i, c("qy"));
      tilt = std::acos(std::clamp(1 - 2 * (qx * qx + qy * qy), -1.0, 1.0));  // R(2,2) of a unit quaternion
      rate = std::sqrt(std::pow(s.at(i, c("omega_x")), 2) + std::pow(s.at(i, c("omega_y")), 2) +
                       std::pow(s.at(i, c("omega_z")), 2));
      z = s.at(i, c("z"));
    } else {
      for (const char* n : {"x", "y", "vx", "vy"}) e2 += s.at(i, c(n)) * s.at(i, c(n));
      for (const char* n : {"vx", "vy"}) v2 += s.at(i, c(n)) * s.at(i, c(n));
      tilt = std::abs(std::remainder(s.at(i, c("theta")), 2 * M_PI));
      rate = std::abs(s.at(i, c("omega")));
      z = s.at(i, c("y"));
    }
    if (i == 0) z0 = z;
    zmin = std::min(zmin, z);
    const bool in = std::sqrt(e2) < 0.5 && std::sqrt(v2) < 0.1 && tilt < 0.1 && rate < 0.1;
    if (!in) outside = true;
    else if (outside) {
      f.recovery_time = s.at(i, c("t"));
      outside = false;
    }
  }
  if (outside) f.recovery_time = NAN;
  f.altitude_loss = std::max(0.0, z0 - zmin);
  return f;
}

void expect_metrics_match_columns(const std::string& yaml, bool rigid) {
  const app::Scenario sc = app::load_scenario_text(yaml, "<recovery>");
  const app::RunResult r = app::run_scenario(sc, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  const FromColumns f = from_columns(r, rigid);
  ASSERT_TRUE(std::isfinite(f.recovery_time)) << "the run should recover";
  EXPECT_GT(f.recovery_time, 1.0) << "it starts far outside the hover set";
  EXPECT_EQ(r.metric_or_nan("recovery_time"), f.recovery_time);
  // the metric also reads the accepted steps between samples: at least the sampled loss, and close
  EXPECT_GE(r.metric_or_nan("altitude_loss"), f.altitude_loss);
  EXPECT_LT(r.metric_or_nan("altitude_loss"), f.altitude_loss + 0.05);
  EXPECT_GT(f.altitude_loss, 0.1) << "an inverted start falls before it recovers";
}

TEST(RecoveryMetrics, ClosedLoopRunsAgreeWithTheirColumns) {
  // PVTOL inverted at rest (thesis Fig. 3.6 start), modified non-negative cascade
  expect_metrics_match_columns(
      "model: {type: pvtol, gravity: 1.0, epsilon: 0.0}\n"
      "controller: {type: cascade, thrust_law: modified-nonnegative, virtual_control: plain,"
      " gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}\n"
      "initial_state: {lambda_y: -1, theta: 3.141592653589793}\n"
      "simulation: {duration: 25, sample_period: 0.05}\n",
      false);
  // 6DOF, nearly inverted and spinning, geometric SE(3) on the CG set-point
  expect_metrics_match_columns(
      "model: {type: symmetric-vtol, mass: 1.0, gravity: 9.81, inertia: {xx: 0.02, zz: 0.01}, eccentricity: 0.1}\n"
      "controller: {type: se3-geometric}\n"
      "initial_state: {x: 1, y: -1, z: 0.5, roll: 2.5, pitch: 0.3, omega_x: 3}\n"
      "simulation: {duration: 20, sample_period: 0.05}\n",
      true);
}

}  // namespace
}  // namespace vtolkit
