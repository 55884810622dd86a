// Sensor noise and bias, and the computation delay, of the sampled-data mode
// (include/vtolkit/sim/sensors.hpp, docs/realism.md#sensors). The noise statistics are checked
// against the configured std and bias (sample moments of many controller samples); the delay
// against the integral of the applied input written out here.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "registry/run_loop.hpp"
#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace {

using namespace vtolkit;

TEST(Sensors, NoiseHasTheConfiguredMomentsAndDependsOnlyOnTheKey) {
  const app::PhiloxSensorNoise source{7, 3};
  SensorNoise n;
  n.position_std = 0.2, n.velocity_std = 0.05, n.attitude_std = 0.01, n.rate_std = 0.3;
  n.position_bias = 0.1, n.rate_bias = -0.02;
  n.source = &source;
  const RigidBodyState<double> s{};
  const int N = 20000;
  double sum[4] = {}, sq[4] = {};
  for (int k = 0; k < N; ++k) {
    const RigidBodyState<double> m = n.measured(s, static_cast<std::uint64_t>(k));
    const double e[4] = {m.position.x(), m.velocity.y(), 2 * m.attitude.x / m.attitude.w, m.body_rate.z()};
    for (int j = 0; j < 4; ++j) sum[j] += e[j], sq[j] += e[j] * e[j];
  }
  const double stdv[4] = {0.2, 0.05, 0.01, 0.3}, bias[4] = {0.1, 0, 0, -0.02};
  for (int j = 0; j < 4; ++j) {
    const double mean = sum[j] / N, var = sq[j] / N - mean * mean;
    EXPECT_NEAR(mean, bias[j], 5 * stdv[j] / std::sqrt(N)) << j;            // 5 sigma of the mean
    EXPECT_NEAR(std::sqrt(var), stdv[j], 5 * stdv[j] / std::sqrt(2.0 * N)) << j;  // 5 sigma of the std
  }
  // a draw is a function of (seed, run, sample) only
  const app::PhiloxSensorNoise same{7, 3}, other_run{7, 4};
  double a[12], b[12], c[12], d[12];
  source.standard_normals(123, a, 12);
  same.standard_normals(123, b, 12);
  other_run.standard_normals(123, c, 12);
  source.standard_normals(124, d, 12);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(a[i], b[i]);
  EXPECT_NE(a[0], c[0]);
  EXPECT_NE(a[0], d[0]);
  for (int i = 0; i < 12; ++i)  // samples k and k+1 do not share draws (12 blocks per sample)
    for (int j = 0; j < 12; ++j) EXPECT_NE(a[i], d[j]);
}

/// u2 = the sample time t_k: the applied input tells which sample is in force.
struct ClockCommand {
  struct Output {
    double u2 = 0;
    NoMemory<double> memory_rate{};
    bool singular = false;
    PvtolInput<double> plant_input() const noexcept { return {1.0, u2}; }
    bool finite() const noexcept { return std::isfinite(u2); }
  };
  using Memory = NoMemory<double>;
  Memory initial_memory(double, const PvtolKinematics<double>&) const noexcept { return {}; }
  Output compute(double t, const PvtolKinematics<double>&, const Memory&) const noexcept { return {t}; }
};

TEST(Sensors, ComputationDelayAppliesTheCommandOfTkFromTkPlusDelay) {
  using Loop = PvtolClosedLoop<ClockCommand>;
  Loop loop;
  SimulationOptions o;
  o.duration = 1.0;
  o.sample_period = 0.01;
  o.control_rate = 10;
  o.control_delay = 0.035;
  Loop::State x = loop.initial_state(PvtolState<double>{});
  std::vector<double> ts, u2, omega;
  simulate(
      loop, x, o,
      [&](double t, const Loop::State& xs, const Loop::Output& out) {
        ts.push_back(t), u2.push_back(out.u2), omega.push_back(xs[5]);
      },
      [](double, const Loop::State&, const Loop::Output&) {});
  ASSERT_EQ(ts.size(), 101u);
  // in force at t: the command of the last t_k with t_k + delay <= t (t_0's from t = 0)
  auto applied = [&](double t) { return t < 0.035 ? 0.0 : std::floor((t - 0.035) * 10 + 1e-12) / 10; };
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const double frac = std::fmod(ts[i] - 0.035 + 1.0, 0.1);
    if (frac < 1e-9 || frac > 0.1 - 1e-9) continue;  // at a switch either value is in force
    EXPECT_NEAR(u2[i], applied(ts[i]), 1e-12) << "t=" << ts[i];
  }
  // omega' = u2 (2.24): omega(1) = sum of t_k over [t_k + delay, t_{k+1} + delay) within [0, 1]
  double expected = 0;
  for (int k = 0; k < 10; ++k) {
    const double lo = k * 0.1 + 0.035, hi = std::min(1.0, (k + 1) * 0.1 + 0.035);
    expected += k * 0.1 * (hi - lo);
  }
  EXPECT_NEAR(omega.back(), expected, 1e-9);
}

TEST(Sensors, SampledRunsSeeTheNoiseAndStayReplayable) {
  const char* yaml = R"(
model: {type: pvtol}
controller: {type: hover-pd, target: {x: 1}}
initial_state: {x: 0}
simulation: {duration: 4, sample_period: 0.05, control_rate: 50, control_delay: 0.005}
sensors: {position_std: 0.05, attitude_std: 0.01, seed: 11}
)";
  const app::Scenario s = app::load_scenario_text(yaml, "<sensors_test>");
  const app::RunResult a = app::run_scenario(s), b = app::run_scenario(s);
  ASSERT_EQ(a.report.status, RunStatus::ok);
  EXPECT_EQ(a.series.data, b.series.data);  // replayable bit for bit
  app::Scenario quiet = s;
  quiet.sensors = {};
  const app::RunResult c = app::run_scenario(quiet);
  EXPECT_NE(a.series.data, c.series.data);
  app::Scenario reseeded = s;
  reseeded.sensors.seed = 12;
  EXPECT_NE(app::run_scenario(reseeded).series.data, a.series.data);
}

TEST(Sensors, BadKeysNameTheKey) {
  auto key_of = [](const std::string& yaml) -> std::string {
    try {
      app::load_scenario_text("model: {type: pvtol}\ncontroller: {type: hover-pd}\ninitial_state: {x: 0}\n" + yaml, "<t>");
    } catch (const app::ConfigError& e) {
      return e.key();
    }
    return "(accepted)";
  };
  EXPECT_EQ(key_of("simulation: {duration: 1}\nsensors: {position_std: 0.1}\n"), "simulation.control_rate");
  EXPECT_EQ(key_of("simulation: {duration: 1, control_rate: 10}\nsensors: {position_sd: 0.1}\n"),
            "sensors.position_sd");
  EXPECT_EQ(key_of("simulation: {duration: 1, control_rate: 10}\nsensors: {rate_std: -1}\n"), "sensors.rate_std");
  EXPECT_EQ(key_of("simulation: {duration: 1, control_rate: 10, control_delay: 0.1}\n"), "simulation.control_delay");
  EXPECT_EQ(key_of("simulation: {duration: 1, control_delay: 0.01}\n"), "simulation.control_delay");
  EXPECT_EQ(key_of("simulation: {duration: 1, control_rate: 10, control_delay: 0.05}\nsensors: {rate_std: 1}\n"),
            "(accepted)");
}

}  // namespace
