// Regression tests on the thesis's simulation figures 3.4, 3.5, 3.6 and 3.8 (Wood 2007, §3.3.5 and
// §3.4.2), through the same path as the CLI: scenarios/thesis/fig3_*.yaml -> load_scenario_file
// (with --set style overrides for the other thrust law or weight ratio) -> run_scenario.
//
// Every expected value is derived independently of the code under test, and says how:
//   [hand]   worked out by hand from the thesis equations (the derivation is in the comment);
//   [axis]   read off the axes of the thesis figure (the plotted range bounds the curve);
//   [text]   a claim of the thesis's prose, made quantitative;
//   [ref]    computed by the independent numpy/scipy implementation tests/regression/
//            reference_pvtol.py (DOP853, rtol = atol = 1e-12, switches located as events), which
//            shares no code with the C++ core.
// Conventions of the thesis's simulations: g = 1, eps = 0, c11 = c21 = d1 = 1, c12 = c22 = d2 = 2,
// so every closed-loop subsystem has a double pole at -1.
//
// Numbers quoted as "measured" are what this code produced when the test was written (each test
// also prints them, as "[ measured ]" lines). Tolerances on computed quantities ([hand], [ref])
// leave a margin of 10x or more over them; bounds from the figures and the prose ([axis], [text])
// are what the thesis shows, whatever the margin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

constexpr double kPi = 3.14159265358979323846;

/// A run of a thesis scenario, with its sampled columns at hand.
struct FigureRun {
  Scenario scenario;
  RunResult result;

  std::vector<double> col(const std::string& name) const {
    const TimeSeries& s = result.series;
    const std::size_t c = s.column(name);
    std::vector<double> v(s.rows());
    for (std::size_t r = 0; r < s.rows(); ++r) v[r] = s.at(r, c);
    return v;
  }
  double at(std::size_t row, const std::string& name) const {
    return result.series.at(row, result.series.column(name));
  }
  double max(const std::string& name) const {
    const auto v = col(name);
    return *std::max_element(v.begin(), v.end());
  }
  double min(const std::string& name) const {
    const auto v = col(name);
    return *std::min_element(v.begin(), v.end());
  }
  std::size_t rows() const { return result.series.rows(); }
  const RunMetrics& m() const { return result.metrics; }
};

FigureRun run_figure(const std::string& figure, const std::vector<Override>& overrides = {}) {
  FigureRun f;
  f.scenario = load_scenario_file(
      std::string(VTOLKIT_SOURCE_DIR) + "/scenarios/thesis/" + figure + ".yaml", overrides);
  f.result = run_scenario(f.scenario);
  EXPECT_EQ(f.result.report.status, RunStatus::ok) << figure;
  EXPECT_GT(f.result.series.rows(), 0u);
  return f;
}

const Override kConventional{"controller.thrust_law", "conventional"};
Override weight_ratio(const std::string& rho) {
  return {"controller.weight_ratio", rho};
}

/// Prints a measured quantity next to its bound, so that the log documents the margins.
void measured(const std::string& what, double value, double bound) {
  std::printf("[ measured ] %-58s %.6g  (bound %.3g)\n", what.c_str(), value, bound);
}

/// Largest |column - expected(t)| over the samples with t in [t0, t1].
double max_deviation(const FigureRun& f, const std::string& column,
                     const std::function<double(double)>& expected, double t0 = 0,
                     double t1 = std::numeric_limits<double>::infinity()) {
  const auto t = f.col("t"), v = f.col(column);
  double e = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) e = std::max(e, std::abs(v[i] - expected(t[i])));
  return e;
}

/// Solution of z'' = -z - 2 z' (d1 = 1, d2 = 2: double root -1) with z(0) = z0, z'(0) = zd0,
/// z(t) = (z0 + (zd0 + z0) t) e^{-t} [hand: characteristic polynomial (s + 1)^2].
double roll_error(double z0, double zd0, double t) {
  return (z0 + (zd0 + z0) * t) * std::exp(-t);
}

/// Bisection for the root of a continuous f on [lo, hi] with f(lo), f(hi) of opposite signs.
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  const bool lo_positive = f(lo) > 0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) > 0) == lo_positive ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ================================================================================================
// Fig. 3.6: stationary, inverted (theta = pi), one unit below the origin.
// At t = 0: a_dx = -c11*0 - c12*0 = 0 and a_dy = -c21*(-1) - c22*0 = 1 (3.21)-(3.22), so
// X = a_dx = 0, Y = a_dy + g = 2, k1 = sqrt(X^2 + Y^2) = 2 (3.19), k2 = atan2(-0, 2) = 0 (3.20),
// zeta1 = theta - k2 = pi.
// ================================================================================================

// [hand] (3.19)/(3.23): the conventional law demands u1(0) = k1 = 2 (the prose of §3.3.5.2 says
// 1; docs/thesis-errata.md#fig3.6-u1: follow the equations). (3.62): the modified non-negative law gives
// max(0, k1 cos zeta1) = max(0, 2 cos pi) = 0, "as used by the modified controller".
// u2(0) for both [hand]: with omega = 0 and k2' = 0 (below), u2 = k2'' - d1 pi. Conventional:
// u1 = 2, sigma' = (-2 sin pi, 2 cos pi - 1) = (0, -3), X' = -2 sigma_x' = 0, so X = X' = 0 and
// (3.26)-(3.27) give k2' = 0, k2'' = (X Y'' - X'' Y)/k1^2 = -X'' Y / 4 with X'' = -sigma_x' - 2
// sigma_x'' = -2(-u1' sin pi - u1 omega cos pi) = 0, so u2(0) = -pi. Modified: u1 = 0 (clamped, so
// u1' = 0), sigma' = (0, -1), X' = 0, X'' = 0 likewise: u2(0) = -pi.
TEST(ThesisFig3_6, InitialThrustAndRollControlFromTheInversion) {
  const FigureRun conv = run_figure("fig3_6", {kConventional});
  const FigureRun mod = run_figure("fig3_6");
  for (const FigureRun* f : {&conv, &mod}) {
    EXPECT_DOUBLE_EQ(f->at(0, "t"), 0.0);
    EXPECT_NEAR(f->at(0, "k1"), 2.0, 1e-15);
    EXPECT_NEAR(f->at(0, "k2"), 0.0, 1e-15);
    EXPECT_NEAR(f->at(0, "zeta1"), kPi, 1e-15);
    EXPECT_NEAR(f->at(0, "u2"), -kPi, 1e-12);
  }
  EXPECT_NEAR(conv.at(0, "u1"), 2.0, 1e-15);
  EXPECT_NEAR(conv.m().initial_u1, 2.0, 1e-15);
  EXPECT_EQ(mod.at(0, "u1"), 0.0);
  EXPECT_EQ(mod.m().initial_u1, 0.0);
}

// [hand] The modified non-negative law is in free fall until cos zeta1 = 0. While u1 = 0:
// sigma_x' = -u1 sin theta = 0, so lambda_x = sigma_x = 0 stay exactly 0, hence X = a_dx = 0,
// X' = X'' = 0 and k2 = atan2(0, Y) = 0 with k2' = k2'' = 0 (3.20), (3.26)-(3.27), as long as
// Y = a_dy + 1 > 0. The roll error then obeys zeta1'' = -zeta1 - 2 zeta1' with zeta1(0) = pi,
// zeta1'(0) = 0:  theta(t) = zeta1(t) = pi (1 + t) e^{-t},  omega = -pi t e^{-t},
// u2 = theta'' = pi (t - 1) e^{-t}. Vertically sigma_y' = -g = -1: sigma_y = -t,
// lambda_y = -1 - t^2/2, so a_dy = -lambda_y - 2 sigma_y = 1 + 2t + t^2/2 and
// k1 = Y = 2 + 2t + t^2/2 (> 0: the assumption holds). The interconnection term is
// psi = (sigma_x' - a_dx, sigma_y' - a_dy) = (0, -1 - a_dy), |psi| = k1.
// The thrust switches on at t* with pi (1 + t*) e^{-t*} = pi/2 (cos zeta1 = 0), t* ~ 1.678.
TEST(ThesisFig3_6, ModifiedLawFallsFreelyUntilCosZeta1Vanishes) {
  const double t_star =
      bisect([](double t) { return kPi * (1 + t) * std::exp(-t) - kPi / 2; }, 1.0, 2.0);
  EXPECT_NEAR(t_star, 1.678346990016661, 1e-12);  // [ref] event of the reference: 1.67834699002
  // Fine samples (1e-4 s) over the fall and the first moments of thrust.
  const FigureRun f =
      run_figure("fig3_6", {{"simulation.duration", "2.5"}, {"simulation.sample_period", "1e-4"}});
  const auto t = f.col("t"), u1 = f.col("u1"), lx = f.col("lambda_x"), sx = f.col("sigma_x"),
             k2 = f.col("k2");
  double last_zero = -1, first_on = 1e9;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t_star - 1e-6) {  // free fall: exact zeros (no rounding enters)
      EXPECT_EQ(u1[i], 0.0) << "t = " << t[i];
      EXPECT_EQ(lx[i], 0.0) << "t = " << t[i];
      EXPECT_EQ(sx[i], 0.0) << "t = " << t[i];
      EXPECT_EQ(k2[i], 0.0) << "t = " << t[i];
    }
    if (u1[i] == 0.0) last_zero = std::max(last_zero, t[i]);
    if (u1[i] > 0.0) first_on = std::min(first_on, t[i]);
  }
  // the switch lies between the last sample without thrust and the first with it
  EXPECT_LE(last_zero, t_star);
  EXPECT_GE(first_on, t_star);
  EXPECT_LE(first_on - last_zero, 1.0001e-4);
  EXPECT_GT(f.min("u1"), -1e-300);  // never negative
  // thrust stays on once switched on (cos zeta1 > 0 from then on: zeta1 decays monotonically)
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > t_star + 1e-6) {
      EXPECT_GT(u1[i], 0.0) << "t = " << t[i];
    }
  }

  const double T = t_star - 1e-6;
  const double e_theta = max_deviation(
      f, "theta", [](double s) { return kPi * (1 + s) * std::exp(-s); }, 0, T);
  const double e_omega = max_deviation(
      f, "omega", [](double s) { return -kPi * s * std::exp(-s); }, 0, T);
  const double e_u2 = max_deviation(
      f, "u2", [](double s) { return kPi * (s - 1) * std::exp(-s); }, 0, T);
  const double e_ly = max_deviation(
      f, "lambda_y", [](double s) { return -1 - s * s / 2; }, 0, T);
  const double e_sy = max_deviation(
      f, "sigma_y", [](double s) { return -s; }, 0, T);
  const double e_k1 = max_deviation(
      f, "k1", [](double s) { return 2 + 2 * s + s * s / 2; }, 0, T);
  const double e_psi = max_deviation(
      f, "psi_norm", [](double s) { return 2 + 2 * s + s * s / 2; }, 0, T);
  measured("Fig 3.6 free fall: max |theta - pi(1+t)e^-t|", e_theta, 1e-6);
  measured("Fig 3.6 free fall: max |omega + pi t e^-t|", e_omega, 1e-6);
  measured("Fig 3.6 free fall: max |u2 - pi(t-1)e^-t|", e_u2, 1e-6);
  measured("Fig 3.6 free fall: max |lambda_y + 1 + t^2/2|", e_ly, 1e-6);
  measured("Fig 3.6 free fall: max |sigma_y + t|", e_sy, 1e-6);
  measured("Fig 3.6 free fall: max |k1 - (2 + 2t + t^2/2)|, |psi| likewise", std::max(e_k1, e_psi),
           1e-6);
  EXPECT_LT(e_theta, 1e-6);
  EXPECT_LT(e_omega, 1e-6);
  EXPECT_LT(e_u2, 1e-6);
  EXPECT_LT(e_ly, 1e-6);
  EXPECT_LT(e_sy, 1e-6);
  EXPECT_LT(e_k1, 1e-6);
  EXPECT_LT(e_psi, 1e-6);
}

// [axis] Fig. 3.6 (a)-(g), conventional law: the plotted ranges are |mu| 0..30, lambda_x
// -20..5, lambda_y -10..15, u1 0..60, u2 -40..40, zeta1 0..4, |psi| 0..80; the |mu| curve of the
// conventional law is the one that fills the (a) axis, so its peak lies above 20 (measured 27.76).
TEST(ThesisFig3_6, ConventionalLawStaysWithinTheFigureAxes) {
  const FigureRun f = run_figure("fig3_6", {kConventional});
  measured("Fig 3.6 conventional peak |mu|", f.m().peak_mu, 30);
  measured("Fig 3.6 conventional peak u1", f.m().peak_u1, 60);
  measured("Fig 3.6 conventional peak |psi|", f.max("psi_norm"), 80);
  EXPECT_GT(f.m().peak_mu, 20.0);
  EXPECT_LE(f.m().peak_mu, 30.0);
  EXPECT_GE(f.min("lambda_x"), -20.0);
  EXPECT_LE(f.max("lambda_x"), 5.0);
  EXPECT_GE(f.min("lambda_y"), -10.0);
  EXPECT_LE(f.max("lambda_y"), 15.0);
  EXPECT_GE(f.m().min_u1, 0.0);
  EXPECT_LE(f.m().peak_u1, 60.0);
  EXPECT_LE(f.m().peak_abs_u2, 40.0);
  EXPECT_GE(f.min("zeta1"), 0.0);
  EXPECT_LE(f.max("zeta1"), 4.0);
  EXPECT_LE(f.max("psi_norm"), 80.0);
}

// [text] §3.3.5.2: "the modified controller achieves this significantly faster, and with
// significantly less primary thrust"; [axis] and its curves lie within the same axes.
// Made quantitative (measured ratios in parentheses): peak |mu| below 1/4 of the conventional
// (0.16), int |mu| dt below 1/2 (0.24), peak u1 below 1/5 (0.10), int (|u1| - g) dt below 1/10
// (0.022).
TEST(ThesisFig3_6, ModifiedLawIsFasterAndUsesFarLessThrust) {
  const FigureRun conv = run_figure("fig3_6", {kConventional});
  const FigureRun mod = run_figure("fig3_6");
  measured("Fig 3.6 peak |mu| modified / conventional", mod.m().peak_mu / conv.m().peak_mu, 0.25);
  measured("Fig 3.6 int|mu| modified / conventional", mod.m().costs[0] / conv.m().costs[0], 0.5);
  measured("Fig 3.6 peak u1 modified / conventional", mod.m().peak_u1 / conv.m().peak_u1, 0.2);
  measured("Fig 3.6 int(|u1|-g) modified / conventional", mod.m().costs[1] / conv.m().costs[1], 0.1);
  EXPECT_LT(mod.m().peak_mu, 0.25 * conv.m().peak_mu);
  EXPECT_LT(mod.m().costs[0], 0.5 * conv.m().costs[0]);
  EXPECT_LT(mod.m().peak_u1, 0.2 * conv.m().peak_u1);
  EXPECT_LT(mod.m().costs[1], 0.1 * conv.m().costs[1]);
  EXPECT_GE(mod.min("lambda_x"), -20.0);
  EXPECT_LE(mod.max("lambda_x"), 5.0);
  EXPECT_GE(mod.min("lambda_y"), -10.0);
  EXPECT_LE(mod.max("lambda_y"), 15.0);
  EXPECT_GE(mod.m().min_u1, 0.0);  // (3.62): never negative
  EXPECT_GE(mod.min("zeta1"), 0.0);
  EXPECT_LE(mod.max("zeta1"), 4.0);
  EXPECT_LE(mod.max("psi_norm"), 80.0);
}

// [text] §3.3.5.2: "Figure 3.6 (e) exhibits a sharp spike in the modified controller's roll
// control demand u2 ... due to the presence of a singularity [F = a_d - g_vec = 0, k1 = 0] ...
// only the trajectory of the modified controller passes close to it." Quantitative: the modified
// peak |u2| exceeds 20 (measured 30.95) but stays inside the (e) axis +-40, and exceeds 5x the
// conventional peak (3.14, at t = 0); the modified trajectory's smallest k1 is below 0.25 (measured
// 0.171, at t ~ 4.67 s) and the spike sits there (|u2| peak within 0.5 s of the k1 minimum), while
// the conventional k1 stays above 0.9 (measured min 1.024); the spike is sharp: |u2| > 10 (a
// third of the peak) for less than 0.75 s in total (measured 0.49 s at the 0.01 s samples).
TEST(ThesisFig3_6, ModifiedLawShowsTheU2SpikeNearTheSingularity) {
  const FigureRun conv = run_figure("fig3_6", {kConventional});
  const FigureRun mod = run_figure("fig3_6");
  measured("Fig 3.6 modified peak |u2|", mod.m().peak_abs_u2, 40);
  measured("Fig 3.6 conventional peak |u2|", conv.m().peak_abs_u2, mod.m().peak_abs_u2 / 5);
  measured("Fig 3.6 modified min k1", mod.min("k1"), 0.25);
  measured("Fig 3.6 conventional min k1", conv.min("k1"), 0.9);
  EXPECT_GT(mod.m().peak_abs_u2, 20.0);
  EXPECT_LE(mod.m().peak_abs_u2, 40.0);
  EXPECT_GT(mod.m().peak_abs_u2, 5 * conv.m().peak_abs_u2);
  EXPECT_LT(mod.min("k1"), 0.25);
  EXPECT_GT(conv.min("k1"), 0.9);
  const auto t = mod.col("t"), u2 = mod.col("u2"), k1 = mod.col("k1");
  const auto i_u2 = std::max_element(u2.begin(), u2.end(),
                                     [](double a, double b) { return std::abs(a) < std::abs(b); }) -
                    u2.begin();
  const auto i_k1 = std::min_element(k1.begin(), k1.end()) - k1.begin();
  EXPECT_NEAR(t[i_u2], t[i_k1], 0.5);
  double above = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (std::abs(u2[i]) > 10) above += t[i] - t[i - 1];
  measured("Fig 3.6 modified: time with |u2| > 10 [s]", above, 0.75);
  EXPECT_GT(above, 0.0);
  EXPECT_LT(above, 0.75);
}

// [ref] Net roll rotation (metrics.turns = (theta_end - theta_0)/2pi) and settling (|mu| < 0.05):
// the conventional law rolls from pi through a full extra turn to theta ~ -2pi (turns -1.501909),
// the modified law rolls half a turn back to upright (turns -0.496268). The conventional run
// settles at t = 9.759630 s; the modified run ends at |mu(10)| = 0.05445 > 0.05 (not settled in
// the 10 s of the figure) and settles at t = 10.110131 s when run for 12 s. Tolerances: 1e-4 in
// turns; 1e-4 s in settling time (the runner interpolates |mu| linearly between 0.01 s samples:
// measured error 2e-6 s).
TEST(ThesisFig3_6, RollTurnsAndSettlingTimes) {
  const FigureRun conv = run_figure("fig3_6", {kConventional});
  const FigureRun mod = run_figure("fig3_6");
  EXPECT_NEAR(conv.m().turns, -1.501909, 1e-4);
  EXPECT_NEAR(mod.m().turns, -0.496268, 1e-4);
  EXPECT_GT(std::abs(conv.m().turns), 1.0);  // a full turn
  EXPECT_LT(std::abs(mod.m().turns), 1.0);   // no full turn
  ASSERT_TRUE(conv.m().settle_time.has_value());
  EXPECT_NEAR(*conv.m().settle_time, 9.759630, 1e-4);
  EXPECT_FALSE(mod.m().settle_time.has_value());
  EXPECT_NEAR(mod.m().final_mu, 0.05445, 1e-4);
  const FigureRun mod12 = run_figure("fig3_6", {{"simulation.duration", "12"}});
  ASSERT_TRUE(mod12.m().settle_time.has_value());
  EXPECT_NEAR(*mod12.m().settle_time, 10.110131, 1e-4);
}

// ================================================================================================
// The roll-error subsystem of (3.38)/(3.51): zeta1'' = -d1 zeta1 - d2 zeta1' holds exactly along
// the closed loop for every thrust law, provided k2' and k2'' use the thrust actually applied
// (docs/thesis-errata.md#3.32). So zeta1(t) = (z0 + (zd0 + z0) t) e^{-t} on the whole run, with z0 = theta(0) - k2(0)
// and zd0 = omega(0) - k2'(0) worked out by hand below.
// ================================================================================================
struct RollErrorCase {
  const char* figure;
  std::vector<Override> overrides;
  double z0, zd0;
  const char* derivation;
};

TEST(ThesisFigures, RollErrorFollowsItsLinearDynamicsOnEveryFigure) {
  const double a = std::atan(0.5), r5 = std::sqrt(5.0);
  const std::vector<RollErrorCase> cases = {
      // Fig 3.4: lambda = (1, -1): X = -1, Y = 2, k1 = sqrt5, k2 = atan2(1, 2) = atan(1/2).
      // Conventional u1 = sqrt5: sigma' = (0, sqrt5 - 1), X' = 0, Y' = -2(sqrt5 - 1),
      // k2' = (X Y' - X' Y)/k1^2 = 2(sqrt5 - 1)/5.
      {"fig3_4", {kConventional}, -a, -2 * (r5 - 1) / 5, "Fig 3.4 conventional"},
      // Modified u1 = k1 cos zeta1 = Y = 2 (theta = 0): sigma' = (0, 1), Y' = -2, k2' = 2/5.
      {"fig3_4", {}, -a, -0.4, "Fig 3.4 modified"},
      // Fig 3.5: lambda = (1, 1): X = -1, Y = 0, k1 = 1, k2 = atan2(1, 0) = pi/2.
      // Conventional u1 = 1: sigma' = (0, 0), X' = Y' = 0, k2' = 0.
      {"fig3_5", {kConventional}, -kPi / 2, 0.0, "Fig 3.5 conventional"},
      // Modified u1 = max(0, cos(-pi/2)) = 0: sigma' = (0, -1), Y' = 2, k2' = -2.
      {"fig3_5", {}, -kPi / 2, 2.0, "Fig 3.5 modified"},
      // Fig 3.6: k2 = 0, X = X' = 0 (see above), k2' = 0.
      {"fig3_6", {kConventional}, kPi, 0.0, "Fig 3.6 conventional"},
      {"fig3_6", {}, kPi, 0.0, "Fig 3.6 modified"},
      // Fig 3.8: lambda = (1, 0): X = -1, Y = 1, k2 = atan2(1, 1) = pi/4; at theta = 0 (3.69)
      // gives u1 = Y = 1 for every ratio, so sigma' = 0, X' = Y' = 0, k2' = 0.
      {"fig3_8", {weight_ratio("0")}, -kPi / 4, 0.0, "Fig 3.8 ratio 0"},
      {"fig3_8", {weight_ratio("1")}, -kPi / 4, 0.0, "Fig 3.8 ratio 1"},
      {"fig3_8", {weight_ratio("16")}, -kPi / 4, 0.0, "Fig 3.8 ratio 16"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.derivation);
    const FigureRun f = run_figure(c.figure, c.overrides);
    EXPECT_NEAR(f.at(0, "zeta1"), c.z0, 1e-15);
    EXPECT_NEAR(f.at(0, "zeta2"), c.zd0, 1e-14);
    const double e =
        max_deviation(f, "zeta1", [&](double t) { return roll_error(c.z0, c.zd0, t); });
    const double e2 = max_deviation(f, "zeta2", [&](double t) {
      return (c.zd0 - (c.zd0 + c.z0) * t) * std::exp(-t);  // d/dt of roll_error
    });
    measured(std::string(c.derivation) + ": max |zeta1 - closed form|", e, 1e-6);
    measured(std::string(c.derivation) + ": max |zeta2 - closed form|", e2, 1e-6);
    EXPECT_LT(e, 1e-6);
    EXPECT_LT(e2, 1e-6);
  }
}

// ================================================================================================
// Fig. 3.4: upright, stationary, lambda = (1, -1).
// ================================================================================================

// [hand] t = 0 (derivation of X, Y, k1, k2, X', Y', k2' as in the roll-error cases above).
// Conventional: u1 = k1 = sqrt5; k1' = (X X' + Y Y')/k1 = -4(sqrt5 - 1)/sqrt5 = u1'; with
// theta = omega = 0, sigma'' = (0, u1'), X'' = 0, Y'' = -sigma_y' - 2 sigma_y'' = -(sqrt5 - 1) - 2
// u1'; k2'' = ((X Y'' - X'' Y) k1^2 - 2 (X Y' - X' Y)(X X' + Y Y'))/k1^4 (3.27) and u2 = k2'' -
// zeta1 - 2 zeta2 = k2'' + atan(1/2) + 2 k2' (3.25). Modified: u1 = Y = 2, u1' = d/dt (F .
// r(theta)) = Y' = -2 at theta = omega = 0, so sigma'' = (0, -2), Y'' = -1 + 4 = 3, k2'' = ((-3)(5)
// - 2(2)(-4))/25 = 1/25 and u2 = 1/25 + atan(1/2) + 4/5.
TEST(ThesisFig3_4, InitialThrustAndRollControl) {
  const double r5 = std::sqrt(5.0), a = std::atan(0.5);
  const FigureRun conv = run_figure("fig3_4", {kConventional});
  const FigureRun mod = run_figure("fig3_4");
  {
    const double X = -1, Y = 2, Xd = 0, Yd = -2 * (r5 - 1), k1 = r5;
    const double u1d = (X * Xd + Y * Yd) / k1;
    const double Xdd = 0, Ydd = -(r5 - 1) - 2 * u1d;
    const double n = X * Yd - Xd * Y;
    const double k2d = n / 5, k2dd = ((X * Ydd - Xdd * Y) * 5 - 2 * n * (X * Xd + Y * Yd)) / 25;
    EXPECT_NEAR(conv.at(0, "u1"), r5, 1e-15);
    EXPECT_NEAR(conv.at(0, "u2"), k2dd + a + 2 * k2d, 1e-12);
  }
  EXPECT_NEAR(mod.at(0, "u1"), 2.0, 1e-15);
  EXPECT_NEAR(mod.at(0, "u2"), 1.0 / 25 + a + 0.8, 1e-12);
  // |psi(0)|: conventional |psi1| = k1 sqrt(2 - 2 cos zeta1) (3.42) = sqrt5 sqrt(2 - 4/sqrt5)
  // = sqrt(10 - 4 sqrt5) (cos zeta1 = 2/sqrt5); modified: psi is the part of k1 r(k2) normal to
  // r(theta) (Fig. 3.3), |psi| = k1 |sin zeta1| = sqrt5 / sqrt5 = 1.
  EXPECT_NEAR(conv.at(0, "psi_norm"), std::sqrt(10 - 4 * r5), 1e-14);
  EXPECT_NEAR(mod.at(0, "psi_norm"), 1.0, 1e-14);
}

// [text] §3.3.5.2: "The behaviour of both controllers shown in Figure 3.4 differ little from one
// another." Quantitative: the two trajectories stay within 0.15 of each other in lambda_x and
// lambda_y at every sample, i.e. within 15% of the unit excursion (measured 0.039 / 0.092), and
// their int |mu| dt within 5% of each other (measured 3.9%); contrast Fig. 3.6, where peak |mu|
// differs by a factor 6.
// [axis] Fig. 3.4 (a)-(g): |mu| 0..1.5, lambda_x 0..1.2, lambda_y -1.2..0, u1 0..2.5, u2 -1..2,
// zeta1 -0.6..0.2, |psi| 0..1.2, for both laws.
TEST(ThesisFig3_4, LawsNearlyCoincideWithinTheFigureAxes) {
  const FigureRun conv = run_figure("fig3_4", {kConventional});
  const FigureRun mod = run_figure("fig3_4");
  ASSERT_EQ(conv.rows(), mod.rows());
  double dx = 0, dy = 0;
  for (std::size_t i = 0; i < conv.rows(); ++i) {
    dx = std::max(dx, std::abs(conv.at(i, "lambda_x") - mod.at(i, "lambda_x")));
    dy = std::max(dy, std::abs(conv.at(i, "lambda_y") - mod.at(i, "lambda_y")));
  }
  const double rel = std::abs(mod.m().costs[0] - conv.m().costs[0]) / conv.m().costs[0];
  measured("Fig 3.4 max |lambda_x conv - mod|", dx, 0.15);
  measured("Fig 3.4 max |lambda_y conv - mod|", dy, 0.15);
  measured("Fig 3.4 int|mu| relative difference", rel, 0.05);
  EXPECT_LT(dx, 0.15);
  EXPECT_LT(dy, 0.15);
  EXPECT_LT(rel, 0.05);
  for (const FigureRun* f : {&conv, &mod}) {
    EXPECT_LE(f->m().peak_mu, 1.5);
    EXPECT_GE(f->min("lambda_x"), 0.0);
    EXPECT_LE(f->max("lambda_x"), 1.2);
    EXPECT_GE(f->min("lambda_y"), -1.2);
    EXPECT_LE(f->max("lambda_y"), 0.0);
    EXPECT_GE(f->m().min_u1, 0.0);
    EXPECT_LE(f->m().peak_u1, 2.5);
    EXPECT_GE(f->min("u2"), -1.0);
    EXPECT_LE(f->max("u2"), 2.0);
    EXPECT_GE(f->min("zeta1"), -0.6);
    EXPECT_LE(f->max("zeta1"), 0.2);
    EXPECT_LE(f->max("psi_norm"), 1.2);
  }
}

// [ref] settling (|mu| < 0.05): conventional 7.656109 s, modified 7.617139 s; no roll turn
// (turns -0.000660 and -0.000637).
TEST(ThesisFig3_4, SettlingTimesAndNoTurn) {
  const FigureRun conv = run_figure("fig3_4", {kConventional});
  const FigureRun mod = run_figure("fig3_4");
  ASSERT_TRUE(conv.m().settle_time && mod.m().settle_time);
  EXPECT_NEAR(*conv.m().settle_time, 7.656109, 1e-4);
  EXPECT_NEAR(*mod.m().settle_time, 7.617139, 1e-4);
  EXPECT_NEAR(conv.m().turns, -0.000660, 1e-5);
  EXPECT_NEAR(mod.m().turns, -0.000637, 1e-5);
}

// ================================================================================================
// Fig. 3.5: upright, stationary, lambda = (1, 1).
// ================================================================================================

// [hand] t = 0: X = -1, Y = 0, k1 = 1, k2 = pi/2, zeta1 = -pi/2.
// Conventional: u1 = k1 = 1, sigma' = (0, 1 - 1) = 0, so X' = Y' = 0, k1' = k2' = 0, u1' = 0,
// sigma'' = 0, X'' = Y'' = 0, k2'' = 0 and u2 = 0 - (-pi/2) - 2 (0 - 0) = pi/2.
// Modified non-negative: u1 = max(0, k1 cos zeta1) = max(0, Y) = 0 -- the state starts exactly on
// the switching surface of (3.62), whose first branch holds on the closed interval
// zeta1 in [-pi/2, pi/2]. sigma' = (0, -1), X' = 0, Y' = -2 sigma_y' = 2, k1' = (X X' + Y Y')/k1 =
// 0, k2' = (X Y' - X' Y)/k1^2 = -2, zeta2 = omega - k2' = 2. The thrust's rate on the k1 cos zeta1
// branch is k1' cos zeta1 - k1 sin zeta1 zeta2 = 0 - (1)(-1)(2) = 2 > 0: the thrust switches on at
// once (u1(t) > 0 for t > 0), so the rate that the trajectory follows is u1' = 2 (the clamp's rate,
// 0, holds only at the single instant t = 0 and describes no motion). Then sigma'' = (0, u1') =
// (0, 2), X'' = 0, Y'' = -sigma_y' - 2 sigma_y'' = 1 - 4 = -3, k2'' = (X Y'' - X'' Y)/k1^2 -
// 2 (X Y' - X' Y)(X X' + Y Y')/k1^4 = 3, u2 = 3 + pi/2 - 4 = pi/2 - 1.
// (With u1' = 0 one would get Y'' = 1, k2'' = -1 and u2(0) = -1 + pi/2 - 4 = -3.43: outside the
// u2 axis -2..2 of Fig. 3.5 (e), and not the limit of u2(t) as t -> 0+.)
TEST(ThesisFig3_5, InitialThrustAndRollControl) {
  const FigureRun conv = run_figure("fig3_5", {kConventional});
  const FigureRun mod = run_figure("fig3_5");
  EXPECT_NEAR(conv.at(0, "u1"), 1.0, 1e-15);
  EXPECT_NEAR(conv.at(0, "u2"), kPi / 2, 1e-12);
  EXPECT_EQ(mod.at(0, "u1"), 0.0);
  EXPECT_NEAR(mod.at(0, "u2"), kPi / 2 - 1, 1e-12);
  EXPECT_NEAR(mod.at(0, "k2_ddot"), 3.0, 1e-12);
  // u2 is continuous from the right at t = 0: the first samples continue the t = 0 value
  // (u2'(0+) is finite, so over 0.01 s u2 moves by O(0.01 * |u2'|), measured 0.15).
  EXPECT_NEAR(mod.at(1, "u2"), mod.at(0, "u2"), 0.3);
}

// [text] §3.3.5.2: "Figure 3.5 shows the modified controller converging significantly faster ...
// [|psi|] is significantly lower for the modified controller at all values of time (see Figure
// 3.5 (g))". Quantitative: int |mu| dt of the modified law below 0.8x the conventional (measured
// 0.716); it settles (|mu| < 0.05) more than 1 s earlier ([ref] 6.414629 s vs 8.630196 s);
// |psi_mod| < |psi_conv| at every sample of the run (measured: the largest difference
// |psi_mod| - |psi_conv| is -6.6e-4, at t = 10 s).
// [axis] Fig. 3.5 (a)-(g): |mu| 0..1.5, lambda_x 0..1.2, lambda_y 0..1.2, u1 0..1.2, u2 -2..2,
// zeta1 -2..0.5, |psi| 0..1.5, for both laws.
TEST(ThesisFig3_5, ModifiedLawConvergesFasterWithinTheFigureAxes) {
  const FigureRun conv = run_figure("fig3_5", {kConventional});
  const FigureRun mod = run_figure("fig3_5");
  measured("Fig 3.5 int|mu| modified / conventional", mod.m().costs[0] / conv.m().costs[0], 0.8);
  EXPECT_LT(mod.m().costs[0], 0.8 * conv.m().costs[0]);
  ASSERT_TRUE(conv.m().settle_time && mod.m().settle_time);
  EXPECT_NEAR(*conv.m().settle_time, 8.630196, 1e-4);
  EXPECT_NEAR(*mod.m().settle_time, 6.414629, 1e-4);
  EXPECT_LT(*mod.m().settle_time, *conv.m().settle_time - 1.0);
  ASSERT_EQ(conv.rows(), mod.rows());
  double worst = -1e9;  // max of |psi_mod| - |psi_conv| over the samples
  for (std::size_t i = 0; i < conv.rows(); ++i)
    worst = std::max(worst, mod.at(i, "psi_norm") - conv.at(i, "psi_norm"));
  measured("Fig 3.5 max over samples of |psi_mod| - |psi_conv|", worst, 0);
  EXPECT_LT(worst, 0.0);
  for (const FigureRun* f : {&conv, &mod}) {
    EXPECT_LE(f->m().peak_mu, 1.5 + 1e-12);
    EXPECT_GE(f->min("lambda_x"), 0.0);
    EXPECT_LE(f->max("lambda_x"), 1.2);
    EXPECT_GE(f->min("lambda_y"), 0.0);
    EXPECT_LE(f->max("lambda_y"), 1.2);
    EXPECT_GE(f->m().min_u1, 0.0);
    EXPECT_LE(f->m().peak_u1, 1.2);
    EXPECT_LE(f->m().peak_abs_u2, 2.0);
    EXPECT_GE(f->min("zeta1"), -2.0);
    EXPECT_LE(f->max("zeta1"), 0.5);
    EXPECT_LE(f->max("psi_norm"), 1.5);
  }
}

// ================================================================================================
// Fig. 3.8: unit horizontal displacement, weighted law (3.69) at ratios wx^2/wy^2 = 0, 1, 16.
// ================================================================================================

// [hand] Ratio 0 is vertical feedback linearisation (3.70): u1 = (a_dy + g)/cos theta, so
// sigma_y' = u1 cos theta - g = a_dy. From lambda_y = sigma_y = 0, a_dy = -c21 lambda_y - c22
// sigma_y = 0 keeps sigma_y' = 0: lambda_y = sigma_y = 0 for all time (exactly, up to the rounding
// of (a_dy + g)/cos theta * cos theta - g: a few ulps; measured 6e-17). §3.4.2: "the vehicle does
// not deviate in the vertical direction".
TEST(ThesisFig3_8, RatioZeroKeepsTheVerticalDynamicsAtRest) {
  const FigureRun f = run_figure("fig3_8", {weight_ratio("0")});
  const double ly = std::max(std::abs(f.min("lambda_y")), std::abs(f.max("lambda_y")));
  const double sy = std::max(std::abs(f.min("sigma_y")), std::abs(f.max("sigma_y")));
  double thrust = 0;  // max |u1 cos theta - (a_dy + g)|
  for (std::size_t i = 0; i < f.rows(); ++i)
    thrust = std::max(
        thrust, std::abs(f.at(i, "u1") * std::cos(f.at(i, "theta")) - (f.at(i, "ad_y") + 1.0)));
  measured("Fig 3.8 ratio 0: max |lambda_y|", ly, 1e-12);
  measured("Fig 3.8 ratio 0: max |sigma_y|", sy, 1e-12);
  measured("Fig 3.8 ratio 0: max |u1 cos theta - (a_dy + g)|", thrust, 1e-12);
  EXPECT_LT(ly, 1e-12);
  EXPECT_LT(sy, 1e-12);
  EXPECT_LT(thrust, 1e-12);
}

// [hand] (3.69) with wx = wy is q = k1 (sin k2 sin theta + cos k2 cos theta) = k1 cos(theta - k2)
// = k1 cos zeta1, the modified law (3.56): the ratio-1 run is the modified run (agreement to the
// rounding of s^2 + c^2 = 1 in (3.69), amplified by the integration to the tolerance level:
// bound 1e-8, measured 7e-10).
TEST(ThesisFig3_8, RatioOneIsTheModifiedLaw) {
  const FigureRun w = run_figure("fig3_8", {weight_ratio("1")});
  const FigureRun m = run_figure("fig3_8", {{"controller.thrust_law", "modified"}});
  ASSERT_EQ(w.rows(), m.rows());
  double d = 0;
  for (const char* c : {"lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega", "u1", "u2"})
    for (std::size_t i = 0; i < w.rows(); ++i) d = std::max(d, std::abs(w.at(i, c) - m.at(i, c)));
  measured("Fig 3.8 ratio 1 vs modified law: max state/input difference", d, 1e-8);
  EXPECT_LT(d, 1e-8);
  EXPECT_NEAR(w.m().costs[0], m.m().costs[0], 1e-8 * m.m().costs[0]);
}

// [text] §3.4.2: "as the value of wx^2/wy^2 is increased, the vertical dynamics become more
// perturbed, and the horizontal dynamics behave closer to the desired dynamics. Furthermore, the
// control signals become larger". The desired horizontal dynamics from lambda_x = 1, sigma_x = 0
// are lambda_x(t) = (1 + t) e^{-t} [hand: double pole at -1]. Quantitative (measured):
//   max |lambda_y|:                  0 (ratio 0) < 0.043 (1)  < 0.398 (16)
//   max |lambda_x - (1 + t)e^{-t}|:  0.454 (0)  > 0.429 (1)  > 0.246 (16)
//   peak |u2|:                       0.785 (0)  = 0.785 (1)  < 10.09 (16) (1 and 0: the t = 0
//   value) peak u1:                         1.012 (0)  < 1.055 (1)  < 2.290 (16)
// [axis] Fig. 3.8: lambda_x 0..1.2 (a), lambda_y -0.5..0.5 (b), u1 0..4 (c), u2 -8..12 (d), and
// the phase plot (e) lambda_x -0.2..1.2, lambda_y -0.4..0.4. The third ratio is lost from the
// legend (docs/thesis-errata.md#fig3.8); 16 reaches the u2 axis as the figure's third curve does, 2 would not.
// The thrust of the weighted law may dip below 0 (measured min -0.026 at ratio 16): (c) starts at
// 0, so the bound on u1 from below is -0.05.
TEST(ThesisFig3_8, LargerRatiosPerturbTheVerticalMoreAndUseLargerControls) {
  const FigureRun r0 = run_figure("fig3_8", {weight_ratio("0")});
  const FigureRun r1 = run_figure("fig3_8", {weight_ratio("1")});
  const FigureRun r16 = run_figure("fig3_8", {weight_ratio("16")});
  auto peak_abs = [](const FigureRun& f, const char* c) {
    return std::max(std::abs(f.min(c)), std::abs(f.max(c)));
  };
  auto desired = [](double t) { return (1 + t) * std::exp(-t); };
  const double ly1 = peak_abs(r1, "lambda_y"), ly16 = peak_abs(r16, "lambda_y");
  const double dev0 = max_deviation(r0, "lambda_x", desired),
               dev1 = max_deviation(r1, "lambda_x", desired),
               dev16 = max_deviation(r16, "lambda_x", desired);
  measured("Fig 3.8 max |lambda_y| ratio 1", ly1, 0.5);
  measured("Fig 3.8 max |lambda_y| ratio 16", ly16, 0.4);
  measured("Fig 3.8 lambda_x deviation from desired, ratio 0", dev0, 1);
  measured("Fig 3.8 lambda_x deviation from desired, ratio 1", dev1, dev0);
  measured("Fig 3.8 lambda_x deviation from desired, ratio 16", dev16, dev1);
  measured("Fig 3.8 peak |u2| ratio 16", r16.m().peak_abs_u2, 12);
  EXPECT_GT(ly1, 1e-3);  // perturbed ...
  EXPECT_LE(ly1, 0.5);   // ... within the (b) axis
  EXPECT_GT(ly16, 2 * ly1);
  EXPECT_LE(ly16, 0.4);  // (e) axis
  EXPECT_LT(dev1, dev0);
  EXPECT_LT(dev16, dev1);
  EXPECT_GT(r16.m().peak_abs_u2, 5 * r1.m().peak_abs_u2);
  EXPECT_GT(r16.m().peak_u1, r1.m().peak_u1);
  EXPECT_GT(r1.m().peak_u1, r0.m().peak_u1);
  EXPECT_GT(r16.m().costs[2], 5 * r1.m().costs[2]);
  for (const FigureRun* f : {&r0, &r1, &r16}) {
    EXPECT_GE(f->min("lambda_x"), 0.0);
    EXPECT_LE(f->max("lambda_x"), 1.2);
    EXPECT_GE(f->m().min_u1, -0.05);
    EXPECT_LE(f->m().peak_u1, 4.0);
    EXPECT_GE(f->min("u2"), -8.0);
    EXPECT_LE(f->max("u2"), 12.0);
    EXPECT_LE(peak_abs(*f, "lambda_y"), 0.4);
  }
}

// [ref] settling (|mu| < 0.05): 7.784821 s (ratio 0), 7.748315 s (1), 8.017051 s (16); no turn.
TEST(ThesisFig3_8, SettlingTimes) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"0", 7.784821}, {"1", 7.748315}, {"16", 8.017051}};
  for (const auto& [rho, settle] : cases) {
    SCOPED_TRACE("ratio " + rho);
    const FigureRun f = run_figure("fig3_8", {weight_ratio(rho)});
    ASSERT_TRUE(f.m().settle_time.has_value());
    EXPECT_NEAR(*f.m().settle_time, settle, 1e-4);
    EXPECT_LT(std::abs(f.m().turns), 0.01);
  }
}

// ================================================================================================
// Numerics of the figure runs.
// ================================================================================================
struct FigureCase {
  const char* figure;
  std::vector<Override> overrides;
  const char* name;
};

std::vector<FigureCase> all_figure_cases() {
  return {{"fig3_4", {kConventional}, "Fig 3.4 conventional"},
          {"fig3_4", {}, "Fig 3.4 modified"},
          {"fig3_5", {kConventional}, "Fig 3.5 conventional"},
          {"fig3_5", {}, "Fig 3.5 modified"},
          {"fig3_6", {kConventional}, "Fig 3.6 conventional"},
          {"fig3_6", {}, "Fig 3.6 modified"},
          {"fig3_8", {weight_ratio("0")}, "Fig 3.8 ratio 0"},
          {"fig3_8", {weight_ratio("16")}, "Fig 3.8 ratio 16"}};
}

// The cost integrals are integrated states and the k2 branch is integrated memory, so the
// trajectory must not depend on where the output is sampled: with the sample period 0.01, 0.05 or
// 0.003 s the costs agree to 1e-12 relative (dense output: the accepted steps are the same).
TEST(ThesisFigures, CostsDoNotDependOnTheSamplePeriod) {
  for (const auto& c : all_figure_cases()) {
    SCOPED_TRACE(c.name);
    std::vector<RunMetrics> m;
    for (const char* period : {"0.01", "0.05", "0.003"}) {
      auto ov = c.overrides;
      ov.push_back({"simulation.sample_period", period});
      m.push_back(run_figure(c.figure, ov).m());
    }
    double worst = 0;
    for (std::size_t i = 1; i < m.size(); ++i) {
      worst = std::max({worst, std::abs(m[i].costs[0] - m[0].costs[0]) / std::abs(m[0].costs[0]),
                        std::abs(m[i].costs[1] - m[0].costs[1]) / (1 + std::abs(m[0].costs[1])),
                        std::abs(m[i].costs[2] - m[0].costs[2]) / std::abs(m[0].costs[2])});
      EXPECT_NEAR(m[i].costs[0], m[0].costs[0], 1e-12 * std::abs(m[0].costs[0]));
      EXPECT_NEAR(m[i].costs[1], m[0].costs[1], 1e-12 * (1 + std::abs(m[0].costs[1])));
      EXPECT_NEAR(m[i].costs[2], m[0].costs[2], 1e-12 * std::abs(m[0].costs[2]));
      EXPECT_NEAR(m[i].final_angle, m[0].final_angle, 1e-12);
    }
    measured(std::string(c.name) + ": costs, sample period 0.05 / 0.003 vs 0.01", worst, 1e-12);
  }
}

// dopri5 at rtol = atol = 1e-9 (the scenarios' setting) against 1e-12: the costs agree to ~1e-6
// relative (docs/numerics.md#integrator: ~1e-7 at 1e-9 against 1e-13).
//   int |mu| dt   smooth integrand: bound 1e-6 (measured worst 4e-8 over the cases and over
//                 initial_step in {1e-4 .. 3e-3}; 1e-10 typical).
//   int (|u1|-g)  bound 1e-6 (measured worst 8.8e-7: the weighted law at ratio 16 commands u1 < 0
//                 for a while, so |u1| has kinks; 6e-7 with the default initial step).
//   int |u2| dt   bound 5e-6, looser for a stated reason: u2 changes sign several times per run and
//                 the driver does not locate these kinks of |u2| (it locates only switches of the
//                 control law), so a step that straddles one commits an error its embedded
//                 estimate does not see. The error then depends on where the steps happen to
//                 fall: measured 1e-8 .. 1.5e-6 for Fig. 3.8 ratio 0 as initial_step varies over
//                 {1e-4 .. 3e-3}, worst 1.5e-6 with the default (the independent reference,
//                 which splits its integration at these kinks, agrees with the 1e-12 run to 2e-10).
TEST(ThesisFigures, CostsConvergeWithTheTolerance) {
  for (const auto& c : all_figure_cases()) {
    SCOPED_TRACE(c.name);
    auto tight = c.overrides;
    tight.push_back({"simulation.rtol", "1e-12"});
    tight.push_back({"simulation.atol", "1e-12"});
    const RunMetrics a = run_figure(c.figure, c.overrides).m();
    const RunMetrics b = run_figure(c.figure, tight).m();
    const double e_mu = std::abs(a.costs[0] - b.costs[0]) / std::abs(b.costs[0]);
    const double e_u1 = std::abs(a.costs[1] - b.costs[1]) / std::abs(b.costs[1]);
    const double e_u2 = std::abs(a.costs[2] - b.costs[2]) / std::abs(b.costs[2]);
    measured(std::string(c.name) + ": int|mu| 1e-9 vs 1e-12, relative", e_mu, 1e-6);
    measured(std::string(c.name) + ": int(|u1|-g) 1e-9 vs 1e-12, relative", e_u1, 1e-6);
    measured(std::string(c.name) + ": int|u2| 1e-9 vs 1e-12, relative", e_u2, 5e-6);
    EXPECT_LT(e_mu, 1e-6);
    EXPECT_LT(e_u1, 1e-6);
    EXPECT_LT(e_u2, 5e-6);
  }
}

}  // namespace
