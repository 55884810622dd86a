// The Hauser-Sastry-Meyer approximate linearisation (control/approximate_linearisation.hpp):
//   * on the approximate model itself (eps = 0) the outputs follow the linear error dynamics
//     x'''' = -k4 x''' - k3 x'' - k2 x' - k1 (x - x_r) exactly: the closed-loop run equals an RK4
//     solution of that linear ODE started from the derivatives the paper's model (eps = 0) gives;
//   * on the true plant (eps = 0.1) the law, which ignores eps, still reaches the set-point (an
//     equilibrium of the true closed loop: the eps terms vanish at hover) from a small offset.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"

namespace {
using namespace vtolkit;

/// e'''' = -k4 e''' - k3 e'' - k2 e' - k1 e from (e, e', e'', e''') by RK4 to time t.
double linear_solution(std::array<double, 4> e, const std::array<double, 4>& k, double t) {
  auto f = [&](const std::array<double, 4>& y) {
    return std::array<double, 4>{y[1], y[2], y[3], -k[3] * y[3] - k[2] * y[2] - k[1] * y[1] - k[0] * y[0]};
  };
  const int n = int(std::lround(t / 1e-3));
  const double h = t / n;
  for (int i = 0; i < n; ++i) {
    auto add = [](std::array<double, 4> a, double s, const std::array<double, 4>& b) {
      for (int j = 0; j < 4; ++j) a[j] += s * b[j];
      return a;
    };
    const auto k1 = f(e), k2 = f(add(e, h / 2, k1)), k3 = f(add(e, h / 2, k2)), k4 = f(add(e, h, k3));
    for (int j = 0; j < 4; ++j) e[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return e[0];
}

TEST(ApproximateLinearisation, OnTheApproximateModelTheOutputsAreLinear) {
  const double g = 1.0, th = 0.4, om = -0.3, x0 = 0.8, vx0 = 0.2, y0 = -0.5, vy0 = 0.1, xr = 0.1, yr = 0.2;
  const app::Scenario s = app::load_scenario_text(
      "model: {type: pvtol, epsilon: 0}\n"
      "controller: {type: approximate-linearisation, target: {x: 0.1, y: 0.2}, gains: {k1: 2, k2: 7, k3: 9, k4: 5}}\n"
      "initial_state: {x: 0.8, vx: 0.2, y: -0.5, vy: 0.1, theta: 0.4, omega: -0.3}\n"
      "simulation: {duration: 6, sample_period: 0.5}\n",
      "<hsm>");
  const app::RunResult r = app::run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  // the paper's model with eps = 0 at t = 0 (xi1 = g, xi2 = 0):
  // x'' = -sin th xi1, x''' = -cos th om xi1; y'' = cos th xi1 - g, y''' = -sin th om xi1
  const std::array<double, 4> k = {2, 7, 9, 5};
  const std::array<double, 4> ex = {x0 - xr, vx0, -std::sin(th) * g, -std::cos(th) * om * g};
  const std::array<double, 4> ey = {y0 - yr, vy0, std::cos(th) * g - g, -std::sin(th) * om * g};
  const std::size_t cx = r.series.column("x"), cy = r.series.column("y"), ct = r.series.column("t");
  int checked = 0;
  for (std::size_t i = 1; i < r.series.rows(); ++i) {
    const double t = r.series.at(i, ct);
    EXPECT_NEAR(r.series.at(i, cx) - xr, linear_solution(ex, k, t), 1e-7) << t;
    EXPECT_NEAR(r.series.at(i, cy) - yr, linear_solution(ey, k, t), 1e-7) << t;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(ApproximateLinearisation, OnTheTruePlantTheSetPointIsReached) {
  const app::Scenario s = app::load_scenario_text(
      "model: {type: pvtol, epsilon: 0.1}\ncontroller: {type: approximate-linearisation}\n"
      "initial_state: {x: 0.3, y: -0.2, theta: 0.1}\nsimulation: {duration: 30, sample_period: 0.1}\n",
      "<hsm-eps>");
  const app::RunResult r = app::run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  EXPECT_LT(r.metric_or_nan("final_error_cg"), 1e-4);
}

}  // namespace
