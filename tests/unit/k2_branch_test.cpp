// Continuity of the k2 branch (footnote to section 3.3.2, docs/thesis-errata.md#k2-branch): k2 is not confined to
// (-pi, pi], so the vehicle may complete full 2 pi rolls and settle at theta = 2 pi n. The branch is
// carried as integrated controller memory, so it is a function of the integrated state and not of
// the integrator's step history.
//
// Runs that make a full turn (found by simulation, all with dopri5 at rtol = atol = 1e-10):
//   conventional law from the inverted start of Fig. 3.6        -> theta(20) = -2 pi
//   conventional law, upright at the origin with omega(0) = 20  -> theta(20) = -2 pi
//   non-negative modified law, omega(0) = 10                    -> theta(20) = -2 pi
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "test_support.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test;

struct TurnCase {
  std::string name;
  LawSpec law;
  ControlPointState<double> p0;
};

std::vector<TurnCase> turn_cases() {
  ControlPointState<double> spin20, spin10;
  spin20.omega = 20.0;
  spin10.omega = 10.0;
  return {{"conventional Fig3.6", {LawKind::conventional, 1}, fig36_state()},
          {"conventional omega0=20", {LawKind::conventional, 1}, spin20},
          {"nonneg_modified omega0=10", {LawKind::nonneg_modified, 1}, spin10}};
}

/// Principal value of (3.20) at a control-point state, by the test (thesis gains, g = 1).
double principal_k2(const ControlPointState<double>& p) {
  const double adx = -p.lambda_x - 2 * p.sigma_x, ady = -p.lambda_y - 2 * p.sigma_y;
  return std::atan2(-adx, ady + 1.0);
}

// Expected, sample by sample (dt = 5 ms): k2 - principal(k2) is a multiple of 2 pi; the principal
// value jumps by ~2 pi at least once (the run really crosses the cut at +-pi) while k2 never moves
// by more than its trapezoidal increment (k2'(t) + k2'(t+dt)) dt / 2 (+ O(dt^3) truncation, bound
// 1e-4); the integrated branch memory equals k2; zeta1 keeps its closed form through the turn; and
// at T = 20: |theta - k2| < 1e-5, theta and k2 within 1e-3 of 2 pi n with n != 0, |mu| < 1e-3.
TEST(K2Branch, ContinuousThroughAFullTurn) {
  for (const TurnCase& tc : turn_cases()) {
    SCOPED_TRACE(tc.name);
    const Loop loop = make_loop(tc.law);
    const double dt = 0.005;
    const Trajectory tr = run(loop, to_centre_of_gravity(tc.p0, 0.0), tight_options(20.0, dt));
    ASSERT_EQ(tr.report.status, RunStatus::ok);
    const auto& S = tr.samples;
    int cut_crossings = 0;
    double worst_increment = 0;
    const double z0 = S.front().out.diag.zeta1, zd0 = S.front().out.diag.zeta2;
    for (std::size_t i = 0; i < S.size(); ++i) {
      const CascadeDiagnostics<double>& d = S[i].out.diag;
      const double principal = principal_k2(loop.control_point(S[i].x));
      const double turns = (d.k2 - principal) / (2 * kPiD);
      EXPECT_NEAR(turns, std::round(turns), 1e-9) << "t=" << S[i].t;
      EXPECT_NEAR(Loop::memory(S[i].x).k2_ref, d.k2, 1e-6) << "t=" << S[i].t;
      EXPECT_NEAR(S[i].x[4] - d.k2, second_order_solution(1, 2, z0, zd0, S[i].t)[0], 1e-7 * (1 + z0));
      if (i == 0) continue;
      const CascadeDiagnostics<double>& prev = S[i - 1].out.diag;
      const double prev_principal = principal_k2(loop.control_point(S[i - 1].x));
      if (std::abs(principal - prev_principal) > kPiD) ++cut_crossings;
      const double increment = d.k2 - prev.k2;
      const double trapezoid = (d.k2_dot + prev.k2_dot) * dt / 2;
      worst_increment = std::max(worst_increment, std::abs(increment - trapezoid));
      EXPECT_NEAR(increment, trapezoid, 1e-4) << "t=" << S[i].t;
      EXPECT_LT(std::abs(increment), 0.5) << "t=" << S[i].t;  // never a 2 pi jump
    }
    EXPECT_GE(cut_crossings, 1);
    const Sample& end = S.back();
    const double theta = end.x[4], k2 = end.out.diag.k2;
    const double n = std::round(theta / (2 * kPiD));
    EXPECT_NE(n, 0.0);
    EXPECT_NEAR(theta - k2, 0.0, 1e-5);
    EXPECT_NEAR(theta, 2 * kPiD * n, 1e-3);
    EXPECT_NEAR(k2, 2 * kPiD * n, 1e-3);
    EXPECT_LT(Loop::mu_norm(loop.control_point(end.x)), 1e-3);
  }
}

// The same turns flown by the sampled-data controller (simulate's sampled mode at 200 Hz: the
// branch reference snaps to the last k2, the "immediate past value" of the footnote). Expected: no
// jump of the commanded k2 between samples, the same number of turns as the continuous run, and
// convergence to theta = 2 pi n.
TEST(K2Branch, SampledControllerKeepsTheBranch) {
  for (const TurnCase& tc : turn_cases()) {
    SCOPED_TRACE(tc.name);
    const Loop loop = make_loop(tc.law);
    const PvtolState<double> cg0 = to_centre_of_gravity(tc.p0, 0.0);
    const Trajectory cont = run(loop, cg0, tight_options(20.0, 0.05));
    SimulationOptions o = tight_options(20.0, 0.005);
    o.control_rate = 200.0;
    const Trajectory tr = run(loop, cg0, o);
    ASSERT_EQ(cont.report.status, RunStatus::ok);
    ASSERT_EQ(tr.report.status, RunStatus::ok);
    for (std::size_t i = 1; i < tr.samples.size(); ++i)
      EXPECT_LT(std::abs(tr.samples[i].out.diag.k2 - tr.samples[i - 1].out.diag.k2), 0.5)
          << "t=" << tr.samples[i].t;
    const double n_cont = std::round(cont.samples.back().x[4] / (2 * kPiD));
    const double theta = tr.samples.back().x[4];
    EXPECT_NE(n_cont, 0.0);
    EXPECT_NEAR(theta, 2 * kPiD * n_cont, 1e-3);
  }
}

// The controller is 2 pi periodic in (theta, k2 reference) jointly: shifting both by 2 pi m
// changes nothing but k2 (by exactly 2 pi m); shifting theta alone does change the command (the
// vehicle would be asked to unwind a full turn), so the branch matters.
TEST(K2Branch, ControllerIsPeriodicInThetaAndBranchJointly) {
  std::mt19937 rng(2718);
  for (const LawSpec& law : all_laws()) {
    SCOPED_TRACE(law.name());
    const Controller<double> c = make_controller<double>(law);
    for (int i = 0; i < 200; ++i) {
      const PvtolState<double> s = random_state(rng);
      const Loop::Memory m = c.initial_memory(to_control_point(s, 0.0));
      const Loop::Output o = c.compute(s, m);
      if (o.diag.k1 < 0.05) continue;
      for (const int turns : {-2, 1, 3}) {
        PvtolState<double> s2 = s;
        s2.theta += 2 * kPiD * turns;
        Loop::Memory m2 = m;
        m2.k2_ref += 2 * kPiD * turns;
        const Loop::Output o2 = c.compute(s2, m2);
        const double tol = 1e-9 * (1 + std::abs(o.u2) + std::abs(o.diag.k2_ddot));
        EXPECT_NEAR(o2.u1, o.u1, 1e-9 * (1 + std::abs(o.u1)));
        EXPECT_NEAR(o2.u2, o.u2, tol);
        EXPECT_NEAR(o2.diag.zeta1, o.diag.zeta1, 1e-12 * (1 + std::abs(turns)));
        EXPECT_NEAR(o2.diag.k2 - o.diag.k2, 2 * kPiD * turns, 1e-12 * (1 + std::abs(turns)));
        // theta shifted alone: zeta1 grows by 2 pi m and u2 changes by -d1 2 pi m (d1 = 1)
        const Loop::Output o3 = c.compute(s2, m);
        EXPECT_NEAR(o3.diag.zeta1 - o.diag.zeta1, 2 * kPiD * turns, 1e-9);
        EXPECT_NEAR(o3.u2 - o.u2, -2 * kPiD * turns, tol);
      }
    }
  }
}

// Reproducibility (docs/numerics.md#k2-memory): the branch is a function of integrated state, so the trajectory does
// not depend on the integrator's step history. Two runs of a full turn with very different step
// controls must agree to integration accuracy, including the final number of turns.
TEST(K2Branch, ResultDoesNotDependOnStepHistory) {
  const TurnCase tc = turn_cases().front();
  const Loop loop = make_loop(tc.law);
  const PvtolState<double> cg0 = to_centre_of_gravity(tc.p0, 0.0);
  SimulationOptions a = tight_options(20.0, 0.1);
  SimulationOptions b = a;
  b.initial_step = 0.5;  // large first trial steps, many rejections
  b.max_step = 0.0;
  a.initial_step = 1e-6;
  a.max_step = 0.01;  // small bounded steps
  const Trajectory ta = run(loop, cg0, a), tb = run(loop, cg0, b);
  ASSERT_EQ(ta.report.status, RunStatus::ok);
  ASSERT_EQ(tb.report.status, RunStatus::ok);
  EXPECT_NE(ta.report.steps, tb.report.steps);
  ASSERT_EQ(ta.samples.size(), tb.samples.size());
  for (std::size_t i = 0; i < ta.samples.size(); ++i) {
    for (int j = 0; j < 7; ++j)  // plant state and branch memory
      EXPECT_NEAR(ta.samples[i].x[j], tb.samples[i].x[j], 1e-6) << "t=" << ta.samples[i].t;
    EXPECT_NEAR(ta.samples[i].out.diag.k2, tb.samples[i].out.diag.k2, 1e-6);
  }
}

}  // namespace
