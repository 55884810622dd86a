// Actuator limits and first-order lag (include/vtolkit/sim/actuators.hpp, docs/realism.md#actuators).
// The lag's responses are checked against their closed forms written out here (not the code under
// test): a step c from 0 gives a(t) = c (1 - e^{-t/tau}); with a rate bound r < c/tau the ramp
// a = r t up to t1 = (c - r tau)/r, then c - r tau e^{-(t - t1)/tau}. Registry runs check that the
// applied inputs respect the limits at every output sample, for every plant, and the metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace {

using namespace vtolkit;

/// A controller that commands a constant (u1, u2).
struct ConstantCommand {
  struct Output {
    double u1 = 0, u2 = 0;
    NoMemory<double> memory_rate{};
    bool singular = false;
    PvtolInput<double> plant_input() const noexcept { return {u1, u2}; }
    bool finite() const noexcept { return std::isfinite(u1) && std::isfinite(u2); }
  };
  using Memory = NoMemory<double>;
  double u1 = 0, u2 = 0;
  Memory initial_memory(double, const PvtolKinematics<double>&) const noexcept { return {}; }
  Output compute(double, const PvtolKinematics<double>&, const Memory&) const noexcept { return {u1, u2}; }
};
using Loop = PvtolClosedLoop<ConstantCommand>;

struct Applied {
  std::vector<double> t, u1, u2;
};

Applied run_lag(Loop& loop, double duration) {
  Loop::State x = loop.initial_state(PvtolState<double>{});
  for (int i = 0; i < Loop::actuator_size; ++i) x[Loop::actuator_offset + i] = 0.0;  // a step from 0
  SimulationOptions o;
  o.duration = duration;
  o.sample_period = 0.01;
  o.rtol = o.atol = 1e-11;
  Applied a;
  const auto rep = simulate(
      loop, x, o,
      [&](double t, const Loop::State& xs, const Loop::Output& out) {
        const PvtolInput<double> u = loop.applied_input(xs, out.plant_input());
        a.t.push_back(t), a.u1.push_back(u.u1), a.u2.push_back(u.u2);
      },
      [](double, const Loop::State&, const Loop::Output&) {});
  EXPECT_EQ(rep.status, RunStatus::ok);
  return a;
}

TEST(Actuators, LagStepResponseIsOneMinusExponential) {
  Loop loop;
  loop.controller = {2.0, -0.5};
  loop.actuators.time_constant = 0.2;
  const Applied a = run_lag(loop, 1.5);
  ASSERT_GT(a.t.size(), 100u);
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    const double shape = 1 - std::exp(-a.t[i] / 0.2);
    EXPECT_NEAR(a.u1[i], 2.0 * shape, 1e-8) << "t=" << a.t[i];
    EXPECT_NEAR(a.u2[i], -0.5 * shape, 1e-8) << "t=" << a.t[i];
  }
}

TEST(Actuators, RateLimitedLagIsARampThenTheExponential) {
  Loop loop;
  loop.controller = {2.0, 0.0};
  const double tau = 0.1, r = 4.0;  // c / tau = 20 > r: the ramp, then the exponential from c - r tau
  loop.actuators.time_constant = tau;
  loop.actuators.rate_max[0] = r;
  const Applied a = run_lag(loop, 1.0);
  const double t1 = (2.0 - r * tau) / r;
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    const double t = a.t[i];
    const double expected = t <= t1 ? r * t : 2.0 - r * tau * std::exp(-(t - t1) / tau);
    EXPECT_NEAR(a.u1[i], expected, 1e-6) << "t=" << t;  // the kink at t1 is inside a step
  }
}

TEST(Actuators, SaturationWithoutLagClampsTheCommand) {
  Loop loop;
  loop.controller = {5.0, -3.0};
  loop.actuators.upper = {1.5, 0.25};
  loop.actuators.lower = {0.0, -0.25};
  const Loop::State x = loop.initial_state(PvtolState<double>{});
  const PvtolInput<double> u = loop.applied_input(x, loop.control(x).plant_input());
  EXPECT_EQ(u.u1, 1.5);
  EXPECT_EQ(u.u2, -0.25);
  EXPECT_TRUE(loop.saturated(loop.control(x).plant_input()));
  Loop::State dx{};
  loop(x, dx, 0.0);
  EXPECT_EQ(dx[3], 1.5 - 1.0);  // vy' = u1 cos(0) - g with the clamped u1 (2.24)
  EXPECT_EQ(dx[5], -0.25);      // omega' = u2
}

/// Run a registry scenario and return the run.
app::RunResult run(const std::string& yaml) {
  return app::run_scenario(app::load_scenario_text(yaml, "<actuators_test>"));
}

void expect_within(const app::RunResult& r, const std::string& column, double lo, double hi) {
  const std::size_t c = r.series.column(column);
  const std::size_t n = r.series.columns.size();
  ASSERT_GT(r.series.data.size(), n);
  bool touched = false;
  for (std::size_t i = c; i < r.series.data.size(); i += n) {
    const double v = r.series.data[i];
    EXPECT_GE(v, lo - 1e-12) << column << " row " << i / n;
    EXPECT_LE(v, hi + 1e-12) << column << " row " << i / n;
    touched = touched || std::abs(v - hi) < 1e-9 * (1 + std::abs(hi)) || std::abs(v - lo) < 1e-9 * (1 + std::abs(lo));
  }
  EXPECT_TRUE(touched) << column << " never reached its limit: the test would not see a violation";
}

const char* kVtol6 = R"(
model: {type: vtol6}
controller: {type: lqr-hover, target: {x: 2, y: -1, z: 1}}
initial_state: {roll: 0.6, pitch: -0.4}
simulation: {duration: 6, sample_period: 0.01}
)";

TEST(Actuators, RigidBodyLimitsHoldAtEverySampleWithAndWithoutLag) {
  for (const char* lag : {"", ", time_constant: 0.05, thrust_rate_max: 40"}) {
    const std::string yaml = std::string(kVtol6) + "actuators: {thrust_min: 2, thrust_max: 10.5, torque_max: 0.05" +
                             lag + "}\n";
    const app::RunResult r = run(yaml);
    ASSERT_EQ(r.report.status, RunStatus::ok) << lag;
    expect_within(r, "T_z", 2, 10.5);
    for (const char* c : {"tau_x", "tau_y"}) expect_within(r, c, -0.05, 0.05);
    EXPECT_LE(*r.metric("peak_thrust"), 10.5 + 1e-12);
    EXPECT_LE(*r.metric("peak_torque"), std::sqrt(3.0) * 0.05 + 1e-12);
    EXPECT_GT(*r.metric("time_saturated"), 0.05);
    EXPECT_LE(*r.metric("time_saturated"), 6.0);
  }
  const app::RunResult free = run(kVtol6);
  EXPECT_EQ(*free.metric("time_saturated"), 0.0);
  EXPECT_GT(*free.metric("peak_thrust"), 10.5);  // the limits above were active
}

TEST(Actuators, SymmetricVehicleLateralThrustLimit) {
  const app::RunResult r = run(R"(
model: {type: symmetric-vtol, eccentricity: 0.1}
controller: {type: lqr-hover, target: {x: 2}}
initial_state: {x: 0}
simulation: {duration: 3, sample_period: 0.01}
actuators: {lateral_max: 0.3}
)");
  ASSERT_EQ(r.report.status, RunStatus::ok);
  expect_within(r, "T_x", -0.3, 0.3);
}

TEST(Actuators, PvtolLimitsHoldAtEverySample) {
  const app::RunResult r = run(R"(
model: {type: pvtol}
controller: {type: hover-pd, target: {x: 3, y: 2}}
initial_state: {x: 0}
simulation: {duration: 8, sample_period: 0.01, control_rate: 100}
actuators: {thrust_min: 0.2, thrust_max: 1.6, torque_max: 2, time_constant: 0.02}
)");
  ASSERT_EQ(r.report.status, RunStatus::ok);
  expect_within(r, "u1", 0.2, 1.6);
  expect_within(r, "u2", -2, 2);
  EXPECT_GT(*r.metric("time_saturated"), 0.0);
}

TEST(Actuators, BadKeysNameTheKey) {
  auto key_of = [](const std::string& actuators) -> std::string {
    try {
      app::load_scenario_text(std::string(kVtol6) + "actuators: " + actuators + "\n", "<t>");
    } catch (const app::ConfigError& e) {
      return e.key();
    }
    return "(accepted)";
  };
  EXPECT_EQ(key_of("{thrust_maxx: 1}"), "actuators.thrust_maxx");
  EXPECT_EQ(key_of("{thrust_min: 5, thrust_max: 4}"), "actuators.thrust_min");
  EXPECT_EQ(key_of("{thrust_rate_max: 5}"), "actuators.thrust_rate_max");
  EXPECT_EQ(key_of("{lateral_max: 1}"), "actuators.lateral_max");  // symmetric-vtol only
  EXPECT_EQ(key_of("{torque_max: 0}"), "actuators.torque_max");
  EXPECT_EQ(key_of("{time_constant: -1}"), "actuators.time_constant");
  EXPECT_EQ(key_of("3"), "actuators");
  EXPECT_EQ(key_of("{time_constant: 0.1, thrust_rate_max: 5}"), "(accepted)");
}

}  // namespace
