// The cascade structure of the closed loop (3.38), (3.51), (3.57), (3.63):
//   mu' = f(mu) + psi(mu, zeta1),   zeta1'' = -d1 zeta1 - d2 zeta1',
// checked along dopri5 trajectories (rtol = atol = 1e-10) and at random states, for every thrust
// law:
//   (a) zeta1(t) = theta(t) - k2(t) equals the closed-form solution of the linear roll-error ODE;
//   (b) sigma' (from the plant) - a_d = psi, lambda' = sigma;
//   (c) |psi_mod| <= |psi_nonneg| <= |psi_conv| (3.58), |psi_conv| = 2 k1 |sin(zeta1/2)| (3.42),
//       |psi_mod| = k1 |sin zeta1|, and the weighted law minimises |W psi| (3.67);
//   (d) k1 >= 0, the non-negative laws never command u1 < 0 and equal k1 cos zeta1 where
//       cos zeta1 > 0 (3.62);
//   (e) weight ratio 0 is vertical feedback linearisation (3.70)-(3.72), ratio 1 is the modified
//       law.
// Expected values come from the thesis formulas evaluated with the test's own trigonometry, or
// from closed-form solutions of linear ODEs; never from the expressions of the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test;

struct Start {
  std::string name;
  ControlPointState<double> p;
};

ControlPointState<double> cp(double lx, double sx, double ly, double sy, double th, double om) {
  ControlPointState<double> p;
  p.lambda_x = lx; p.sigma_x = sx; p.lambda_y = ly; p.sigma_y = sy; p.theta = th; p.omega = om;
  return p;
}

/// Fig. 3.4, 3.5, 3.6 (inverted) and 4 random states of the set (3.64).
std::vector<Start> starts() {
  std::vector<Start> s = {{"Fig3.4", cp(1, 0, -1, 0, 0, 0)},
                          {"Fig3.5", cp(1, 0, 1, 0, 0, 0)},
                          {"Fig3.6", fig36_state()}};
  std::mt19937 rng(3064);
  for (int i = 0; i < 4; ++i) s.push_back({"random" + std::to_string(i), random_set_364(rng)});
  return s;
}

/// Initial states the vertical-linearisation law (3.70) can fly: it is singular at
/// theta = +-pi/2, which the inverted and most large-angle starts cross.
std::vector<Start> vertical_linearisation_starts() {
  return {{"Fig3.4", cp(1, 0, -1, 0, 0, 0)},
          {"Fig3.5", cp(1, 0, 1, 0, 0, 0)},
          {"Fig3.8", cp(1, 0, 0, 0, 0, 0)}};
}

std::vector<Start> starts_for(const LawSpec& l) {
  return l.vertical_linearisation() ? vertical_linearisation_starts() : starts();
}

/// Principal k2 from the thesis formulas (3.19)-(3.22), computed by the test.
double principal_k2(const ControlPointState<double>& p, const Config& c) {
  const double adx = -c.c11 * p.lambda_x - c.c12 * p.sigma_x;  // (3.21)
  const double ady = -c.c21 * p.lambda_y - c.c22 * p.sigma_y;  // (3.22)
  return std::atan2(-adx, ady + c.gravity);                    // (3.20)
}

// (a) -----------------------------------------------------------------------------------------
// zeta1(0) = theta(0) - atan2(-a_dx, a_dy + g) by the test's own formula; zeta1'(0) = zeta2(0)
// from the controller (k2' itself is verified in derivative_test). The closed form for the
// double pole (d1 = 1, d2 = 2), distinct poles (d1 = 2, d2 = 3: -1, -2) and complex poles
// (d1 = 5, d2 = 2: -1 +- 2i) is in test_support.hpp.
TEST(ClosedLoopStructure, RollErrorFollowsTheLinearSecondOrderSolution) {
  struct Gains { double d1, d2; };
  for (const Gains gains : {Gains{1, 2}, Gains{2, 3}, Gains{5, 2}}) {
    for (const LawSpec& law : all_laws()) {
      for (const Start& st : starts_for(law)) {
        SCOPED_TRACE(law.name() + " from " + st.name + " d1=" + std::to_string(gains.d1) +
                     " d2=" + std::to_string(gains.d2));
        Config cfg;
        cfg.d1 = gains.d1;
        cfg.d2 = gains.d2;
        const Loop loop = make_loop(law, cfg);
        const Trajectory tr = run(loop, to_centre_of_gravity(st.p, 0.0), tight_options(10.0, 0.02));
        ASSERT_EQ(tr.report.status, RunStatus::ok) << tr.report.message;
        const double z0 = st.p.theta - principal_k2(st.p, cfg);
        ASSERT_NEAR(tr.samples.front().out.diag.zeta1, z0, 1e-14);  // principal branch at t = 0
        const double zd0 = tr.samples.front().out.diag.zeta2;
        const double scale = 1 + std::abs(z0) + std::abs(zd0);
        double worst = 0;
        for (const Sample& s : tr.samples) {
          const auto z = second_order_solution(cfg.d1, cfg.d2, z0, zd0, s.t);
          const double zeta1 = s.x[4] - s.out.diag.k2;  // theta - k2 from the plant state
          EXPECT_NEAR(zeta1, z[0], 1e-7 * scale) << "t=" << s.t;
          EXPECT_NEAR(s.out.diag.zeta2, z[1], 1e-7 * scale) << "t=" << s.t;
          worst = std::max(worst, std::abs(zeta1 - z[0]));
        }
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3g", worst);
        RecordProperty("worst_zeta1_error_" + law.name() + "_" + st.name + "_d1_" +
                           std::to_string(int(gains.d1)),
                       buf);
      }
    }
  }
}

// (b) -----------------------------------------------------------------------------------------
// At every sample of every trajectory: the control-point velocity and acceleration are obtained by
// differentiating to_control_point along the plant vector field (2.24) with AD; then
// lambda' = sigma and sigma' - a_d = psi (the interconnection term, an acceleration error), i.e.
// mu' = f(mu) + psi with f from (3.17). For the conventional law psi also equals (3.41)
// k1 (-sin(k2 + zeta1) + sin k2, cos(k2 + zeta1) - cos k2).
TEST(ClosedLoopStructure, TranslationalDynamicsAreDesiredPlusInterconnection) {
  for (const double eps : {0.0, 0.3}) {
    for (const LawSpec& law : all_laws()) {
      for (const Start& st : starts_for(law)) {
        SCOPED_TRACE(law.name() + " from " + st.name + " eps=" + std::to_string(eps));
        Config cfg;
        cfg.epsilon = eps;
        const Loop loop = make_loop(law, cfg);
        const Trajectory tr = run(loop, to_centre_of_gravity(st.p, eps), tight_options(8.0, 0.05));
        ASSERT_EQ(tr.report.status, RunStatus::ok);
        for (const Sample& s : tr.samples) {
          const PvtolState<double> cg = Loop::plant_state(s.x);
          const PvtolState<double> f = closed_loop_plant_rate(loop, cg, s.out);
          PvtolState<AD> cg_ad{ad(cg.x, f.x),         ad(cg.vx, f.vx),
                               ad(cg.y, f.y),         ad(cg.vy, f.vy),
                               ad(cg.theta, f.theta), ad(cg.omega, f.omega)};
          const ControlPointState<AD> p = to_control_point(cg_ad, AD(eps));
          const CascadeDiagnostics<double>& d = s.out.diag;
          const double tol = 1e-12 * (1 + d.k1 + std::abs(s.out.u1));
          EXPECT_NEAR(der(p.lambda_x), val(p.sigma_x), 1e-13 * (1 + std::abs(val(p.sigma_x))));
          EXPECT_NEAR(der(p.lambda_y), val(p.sigma_y), 1e-13 * (1 + std::abs(val(p.sigma_y))));
          // a_d from (3.21)-(3.22), by the test
          const double adx = -cfg.c11 * val(p.lambda_x) - cfg.c12 * val(p.sigma_x);
          const double ady = -cfg.c21 * val(p.lambda_y) - cfg.c22 * val(p.sigma_y);
          EXPECT_NEAR(d.a_d.x(), adx, 1e-13 * (1 + std::abs(adx)));
          EXPECT_NEAR(d.a_d.y(), ady, 1e-13 * (1 + std::abs(ady)));
          EXPECT_NEAR(der(p.sigma_x) - adx, d.psi.x(), tol) << "t=" << s.t;
          EXPECT_NEAR(der(p.sigma_y) - ady, d.psi.y(), tol) << "t=" << s.t;
          EXPECT_NEAR(d.psi_norm, std::hypot(d.psi.x(), d.psi.y()), 1e-13 * (1 + d.psi_norm));
          if (law.kind == LawKind::conventional) {  // (3.41)
            const double th = d.k2 + d.zeta1;
            EXPECT_NEAR(d.psi.x(), d.k1 * (-std::sin(th) + std::sin(d.k2)), 1e-10 * (1 + d.k1));
            EXPECT_NEAR(d.psi.y(), d.k1 * (std::cos(th) - std::cos(d.k2)), 1e-10 * (1 + d.k1));
          }
        }
      }
    }
  }
}

// (c), (d) at random states ----------------------------------------------------------------------
/// The five standard laws at one state and memory.
struct AllLaws {
  Loop::Output conv, mod, nonneg, weighted, nonneg_weighted;
};

AllLaws evaluate_all(const PvtolState<double>& cg, const Loop::Memory& mem, double rho,
                     const Config& cfg = {}) {
  return {make_controller<double>({LawKind::conventional, 1}, cfg).compute(cg, mem),
          make_controller<double>({LawKind::modified, 1}, cfg).compute(cg, mem),
          make_controller<double>({LawKind::nonneg_modified, 1}, cfg).compute(cg, mem),
          make_controller<double>({LawKind::weighted, rho}, cfg).compute(cg, mem),
          make_controller<double>({LawKind::nonneg_weighted, rho}, cfg).compute(cg, mem)};
}

/// Weighted squared norm of (3.67) divided by wy^2: rho psi_x^2 + psi_y^2.
double weighted_sq(const Vec2<double>& psi, double rho) {
  return rho * psi.x() * psi.x() + psi.y() * psi.y();
}

/// Checks (c) and (d) at one state (shared by the random-state and trajectory tests).
void check_interconnection_properties(const PvtolState<double>& cg, const Loop::Memory& mem,
                                      double rho) {
  const AllLaws o = evaluate_all(cg, mem, rho);
  const CascadeDiagnostics<double>& c = o.conv.diag;
  const double k1 = c.k1, z = c.zeta1;
  const double tol = 1e-12 * (1 + k1);
  // the state-only quantities do not depend on the thrust law
  EXPECT_EQ(o.mod.diag.k1, k1);
  EXPECT_EQ(o.mod.diag.zeta1, z);
  EXPECT_GE(k1, 0.0);  // (3.19)
  // (3.42) and its modified counterpart, with the test's trigonometry
  EXPECT_NEAR(c.psi_norm, 2 * k1 * std::abs(std::sin(z / 2)), tol);
  EXPECT_NEAR(o.mod.diag.psi_norm, k1 * std::abs(std::sin(z)), tol);
  // (3.58) and the inequality after (3.62): the constrained minimiser lies between the two
  EXPECT_LE(o.mod.diag.psi_norm, o.nonneg.diag.psi_norm + tol);
  EXPECT_LE(o.nonneg.diag.psi_norm, c.psi_norm + tol);
  // the modified psi is perpendicular to the thrust axis (Fig. 3.3)
  EXPECT_NEAR(o.mod.diag.psi.dot(Vec2<double>(-std::sin(cg.theta), std::cos(cg.theta))), 0.0, tol);
  // (d): thrust values. Conventional u1 = k1 (3.23); modified u1 = k1 cos zeta1 (3.55);
  // non-negative u1 = k1 cos zeta1 if cos zeta1 > 0, else 0 (3.62).
  EXPECT_NEAR(o.conv.diag.u1_bar, k1, tol);
  EXPECT_NEAR(o.mod.diag.u1_bar, k1 * std::cos(z), tol);
  EXPECT_GE(o.nonneg.diag.u1_bar, 0.0);
  EXPECT_GE(o.nonneg_weighted.diag.u1_bar, 0.0);
  if (std::cos(z) > 0) {
    EXPECT_NEAR(o.nonneg.diag.u1_bar, k1 * std::cos(z), tol);
  } else {
    EXPECT_EQ(o.nonneg.diag.u1_bar, 0.0);
  }
  // (3.69) with the test's trigonometry: q = k1 (rho sin k2 sin theta + cos k2 cos theta) /
  // (rho sin^2 theta + cos^2 theta)
  const double k2 = c.k2, th = cg.theta;
  const double q = k1 * (rho * std::sin(k2) * std::sin(th) + std::cos(k2) * std::cos(th)) /
                   (rho * std::sin(th) * std::sin(th) + std::cos(th) * std::cos(th));
  EXPECT_NEAR(o.weighted.diag.u1_bar, q, 1e-11 * (1 + std::abs(q)));
  EXPECT_NEAR(o.nonneg_weighted.diag.u1_bar, std::max(0.0, q), 1e-11 * (1 + std::abs(q)));
  // the weighted law minimises |W psi| over u1 (3.67): no other thrust does better
  const Vec2<double> F = c.a_d - Vec2<double>(0, -1);
  const Vec2<double> r(-std::sin(th), std::cos(th));
  auto wpsi = [&](double u) { return weighted_sq(r * u - F, rho); };
  const double best = weighted_sq(o.weighted.diag.psi, rho);
  EXPECT_NEAR(best, wpsi(q), 1e-10 * (1 + best));
  for (const double u : {k1, k1 * std::cos(z), 0.0, q + 1e-3, q - 1e-3, q + 1.0, q - 1.0})
    EXPECT_LE(best, wpsi(u) + 1e-12 * (1 + best));
  // and the non-negative weighted law minimises it subject to u1 >= 0
  const double best_nn = weighted_sq(o.nonneg_weighted.diag.psi, rho);
  for (const double u : {0.0, k1, std::max(0.0, k1 * std::cos(z)), std::max(0.0, q) + 1e-3})
    EXPECT_LE(best_nn, wpsi(u) + 1e-12 * (1 + best_nn));
}

TEST(ClosedLoopStructure, InterconnectionAndThrustPropertiesAtRandomStates) {
  std::mt19937 rng(358);
  std::uniform_int_distribution<int> branch(-1, 1);
  std::uniform_real_distribution<double> rho_dist(0.05, 20.0);
  int checked = 0;
  for (int i = 0; i < 3000 && checked < 1000; ++i) {
    const PvtolState<double> cg = random_state(rng);
    const double rho = rho_dist(rng);
    Loop::Memory mem = make_controller<double>({LawKind::conventional, 1})
                           .initial_memory(to_control_point(cg, 0.0));
    mem.k2_ref += 2 * kPiD * branch(rng);
    SCOPED_TRACE("state " + std::to_string(i));
    check_interconnection_properties(cg, mem, rho);
    ++checked;
  }
  EXPECT_EQ(checked, 1000);
}

// (c), (d) along trajectories: the same properties at every accepted step of every law's
// trajectory, and (d) the non-negative laws never command u1 < 0 between samples either.
TEST(ClosedLoopStructure, InterconnectionAndThrustPropertiesAlongTrajectories) {
  for (const LawSpec& law : all_laws()) {
    for (const Start& st : starts_for(law)) {
      SCOPED_TRACE(law.name() + " from " + st.name);
      const Loop loop = make_loop(law);
      const Trajectory tr = run(loop, to_centre_of_gravity(st.p, 0.0), tight_options(10.0, 0.1));
      ASSERT_EQ(tr.report.status, RunStatus::ok);
      const double rho = law.kind == LawKind::weighted || law.kind == LawKind::nonneg_weighted
                             ? std::max(law.rho, 0.05)  // (rho = 0 is checked in (e))
                             : 1.0;
      for (const Sample& s : tr.steps) {
        EXPECT_GE(s.out.diag.k1, 0.0);
        if (law.kind == LawKind::nonneg_modified || law.kind == LawKind::nonneg_weighted ||
            law.kind == LawKind::conventional) {
          ASSERT_GE(s.out.u1, 0.0) << "t=" << s.t;
        }
      }
      for (std::size_t i = 0; i < tr.steps.size(); i += 5)
        check_interconnection_properties(Loop::plant_state(tr.steps[i].x),
                                         Loop::memory(tr.steps[i].x), rho);
    }
  }
}

// (d): the non-negative law actually clamps from the inverted start (otherwise the u1 >= 0
// check above would be vacuous): the modified law commands negative thrust there.
TEST(ClosedLoopStructure, InvertedStartNeedsTheClamp) {
  const Trajectory mod = run(make_loop({LawKind::modified, 1}),
                             to_centre_of_gravity(fig36_state(), 0.0), tight_options(10.0, 0.1));
  const Trajectory nn = run(make_loop({LawKind::nonneg_modified, 1}),
                            to_centre_of_gravity(fig36_state(), 0.0), tight_options(10.0, 0.1));
  ASSERT_EQ(mod.report.status, RunStatus::ok);
  ASSERT_EQ(nn.report.status, RunStatus::ok);
  // at t = 0: theta = pi, k2 = 0, k1 = 2 (docs/thesis-errata.md#fig3.6-u1), so modified u1 = k1 cos(pi) = -2
  EXPECT_NEAR(mod.samples.front().out.u1, -2.0, 1e-12);
  EXPECT_NEAR(nn.samples.front().out.u1, 0.0, 1e-12);
  const Loop conv = make_loop({LawKind::conventional, 1});
  EXPECT_NEAR(conv.control(conv.initial_state(to_centre_of_gravity(fig36_state(), 0.0))).u1, 2.0,
              1e-12);
  int clamped = 0;
  for (const Sample& s : nn.steps) clamped += s.out.u1 == 0.0;
  EXPECT_GT(clamped, 5);
}

// (e) -----------------------------------------------------------------------------------------
// rho = 0 is vertical feedback linearisation (3.70): u1 = (a_dy + g)/cos theta, psi_y = 0 and
// psi_x = k1 (-cos k2 tan theta + sin k2) (3.71); small rho tends to it; rho = 1 is the modified
// law, value and rate.
TEST(WeightedThrustLaw, LimitsAtRandomStates) {
  std::mt19937 rng(370);
  std::uniform_real_distribution<double> f(-3.0, 3.0), ang(-kPiD, kPiD), w(-2.0, 2.0);
  const WeightedThrustLaw<double> vl{0.0}, near_vl{1e-9}, one{1.0};
  const ModifiedThrustLaw<double> mod;
  int checked = 0;
  for (int i = 0; i < 2000 && checked < 500; ++i) {
    const Vec2<double> a_d(f(rng), f(rng)), a_d_dot(f(rng), f(rng));
    const double g = 1.0, th = ang(rng), om = w(rng);
    const Vec2<double> F = a_d - Vec2<double>(0, -g);
    const double c = std::cos(th), s = std::sin(th);
    if (std::abs(c) < 0.1) continue;
    ++checked;
    const double u0 = (a_d.y() + g) / c;  // (3.70)
    EXPECT_NEAR(vl.value(F, c, s), u0, 1e-12 * (1 + std::abs(u0)));
    EXPECT_NEAR(near_vl.value(F, c, s), u0, 1e-6 * (1 + std::abs(u0)));
    // psi for rho = 0: the achieved vertical acceleration is exactly the desired one
    const Vec2<double> psi = Vec2<double>(-s, c) * vl.value(F, c, s) + Vec2<double>(0, -g) - a_d;
    const double k1 = F.norm(), k2 = std::atan2(-F.x(), F.y());
    EXPECT_NEAR(psi.y(), 0.0, 1e-12 * (1 + std::abs(u0)));
    EXPECT_NEAR(psi.x(), k1 * (-std::cos(k2) * std::tan(th) + std::sin(k2)),
                1e-11 * (1 + std::abs(u0)));  // (3.71)
    // rho = 1 is the modified law, value and rate
    EXPECT_NEAR(one.value(F, c, s), mod.value(F, c, s), 1e-14 * (1 + k1));
    EXPECT_NEAR(one.rate(F, a_d_dot, c, s, om), mod.rate(F, a_d_dot, c, s, om),
                1e-13 * (1 + k1 + a_d_dot.norm()));
  }
  EXPECT_GE(checked, 500);
}

// Along the closed loop with rho = 0, lambda_y obeys exactly lambda_y'' = -c21 lambda_y -
// c22 lambda_y' (3.72): compare with the closed-form solution for the thesis gains (double pole)
// and for c21 = 2, c22 = 3 (poles -1, -2), from Fig. 3.8's start and two others. As a negative
// control, the modified law (rho = 1) from Fig. 3.8's start visibly leaves that solution
// (Fig. 3.8 (b)), so the comparison is able to fail. (The non-negative variant is linear only on
// the runs where it never clamps; from Fig. 3.5 with c21 = 2 it must clamp at t = 0.)
TEST(WeightedThrustLaw, ZeroRatioLinearisesTheVerticalDynamicsAlongTheClosedLoop) {
  struct Gains { double c21, c22; };
  int linear_runs = 0;
  for (const Gains gains : {Gains{1, 2}, Gains{2, 3}}) {
    for (const Start& st : vertical_linearisation_starts()) {
      for (const LawSpec law : {LawSpec{LawKind::weighted, 0.0}, LawSpec{LawKind::nonneg_weighted, 0.0},
                                LawSpec{LawKind::weighted, 1.0}}) {
        SCOPED_TRACE(law.name() + " from " + st.name + " c21=" + std::to_string(gains.c21));
        Config cfg;
        cfg.c21 = gains.c21;
        cfg.c22 = gains.c22;
        const Loop loop = make_loop(law, cfg);
        const Trajectory tr = run(loop, to_centre_of_gravity(st.p, 0.0), tight_options(10.0, 0.02));
        ASSERT_EQ(tr.report.status, RunStatus::ok);
        // The non-negative variant linearises only while its clamp is inactive: where
        // (a_dy + g)/cos theta < 0 it commands 0 and then psi = g_vec - a_d.
        bool clamped = false;
        for (const Sample& s : tr.steps)
          clamped |= law.kind == LawKind::nonneg_weighted && s.out.u1 == 0.0 &&
                     s.out.diag.a_d.y() + 1.0 != 0.0;
        const bool linear = law.rho == 0.0 && !clamped;
        linear_runs += linear;
        double worst = 0;
        for (const Sample& s : tr.samples) {
          const ControlPointState<double> p = loop.control_point(s.x);
          const auto y = second_order_solution(gains.c21, gains.c22, st.p.lambda_y, st.p.sigma_y, s.t);
          worst = std::max({worst, std::abs(p.lambda_y - y[0]), std::abs(p.sigma_y - y[1])});
          if (linear) {
            EXPECT_NEAR(p.lambda_y, y[0], 1e-7) << "t=" << s.t;
            EXPECT_NEAR(p.sigma_y, y[1], 1e-7) << "t=" << s.t;
          }
          const bool clamp_now = law.kind == LawKind::nonneg_weighted && s.out.u1 == 0.0;
          if (law.rho == 0.0 && !clamp_now) {
            EXPECT_NEAR(s.out.diag.psi.y(), 0.0, 1e-12 * (1 + std::abs(s.out.u1)));
            EXPECT_NEAR(s.out.u1, (s.out.diag.a_d.y() + 1.0) / std::cos(s.x[4]),
                        1e-12 * (1 + std::abs(s.out.u1)));
          }
          if (law.rho == 0.0 && clamp_now) {
            EXPECT_LE((s.out.diag.a_d.y() + 1.0) / std::cos(s.x[4]), 0.0);
            EXPECT_NEAR(s.out.diag.psi.y(), -1.0 - s.out.diag.a_d.y(), 1e-12);
          }
        }
        // the unclamped law must always be linear, and the clamp must not be active everywhere
        if (law.kind == LawKind::weighted && law.rho == 0.0) {
          EXPECT_TRUE(linear);
        }
        if (law.rho == 1.0 && st.name == "Fig3.8") {
          EXPECT_GT(worst, 1e-2);
        }
      }
    }
  }
  // all 6 unclamped runs, and the non-negative ones except Fig. 3.5 with c21 = 2 (clamps at t = 0)
  EXPECT_EQ(linear_runs, 11);
}

// rho = 1 flies exactly the modified law's trajectory.
TEST(WeightedThrustLaw, UnitRatioTrajectoryEqualsModified) {
  for (const Start& st : starts()) {
    SCOPED_TRACE(st.name);
    const Trajectory a = run(make_loop({LawKind::weighted, 1.0}), to_centre_of_gravity(st.p, 0.0),
                             tight_options(10.0, 0.1));
    const Trajectory b = run(make_loop({LawKind::modified, 1.0}), to_centre_of_gravity(st.p, 0.0),
                             tight_options(10.0, 0.1));
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i)
      for (int j = 0; j < 6; ++j)
        EXPECT_NEAR(a.samples[i].x[j], b.samples[i].x[j], 1e-7) << "t=" << a.samples[i].t;
  }
}

}  // namespace
