// Input coupling eps != 0 (sections 2.3.1-2.3.2, eqs. 2.24-2.26, docs/thesis-errata.md#2.25):
//   * the control point lambda = (x - eps sin theta, y + eps cos theta) decouples (2.24): its
//     acceleration, obtained by differentiating the transform along the plant vector field with AD,
//     does not depend on u2 and equals decoupled_derivative with u1_bar = u1 - eps omega^2;
//   * the printed (2.25), lambda = (x + eps cos theta, y - eps sin theta), does NOT decouple, and the
//     printed sign u1_bar = u1 + eps omega^2 is wrong: the tests would catch either trap;
//   * to_control_point / to_centre_of_gravity are inverse; the control point lies eps along the
//     thrust axis;
//   * the closed loop with eps = 0.3 converges from the inverted start of Fig. 3.6, keeps the
//     linear roll-error dynamics, and flies at the control point exactly the eps = 0 trajectory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "test_support.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test;

/// CG state as AD numbers seeded with the plant velocity: one evaluation of a function of the state
/// then carries its time derivative along the plant flow under input u.
PvtolState<AD> seeded(const PvtolState<double>& s, const PvtolState<double>& f) {
  return {ad(s.x, f.x),         ad(s.vx, f.vx), ad(s.y, f.y), ad(s.vy, f.vy),
          ad(s.theta, f.theta), ad(s.omega, f.omega)};
}

struct RandomInput {
  PvtolState<double> s;
  double u1, u2, u2_other;
};

RandomInput random_input(std::mt19937& rng) {
  std::uniform_real_distribution<double> thrust(-2.0, 5.0), roll(-10.0, 10.0);
  RandomInput r{random_state(rng), 0, 0, 0};
  r.u1 = thrust(rng);
  r.u2 = roll(rng);
  r.u2_other = roll(rng);
  return r;
}

// Expected: the time derivative of to_control_point along the plant flow (2.24), by AD (no use of
// (2.26)), compared with decoupled_derivative (2.26) and with the test's own (2.26):
// sigma_x' = -(u1 - eps w^2) sin theta, sigma_y' = (u1 - eps w^2) cos theta - g.
TEST(Coupling, ControlPointAccelerationIsDecoupledFromRollControl) {
  for (const double eps : {0.05, 0.3, 1.0}) {
    SCOPED_TRACE("eps=" + std::to_string(eps));
    Pvtol<double> plant;
    plant.params.epsilon = eps;
    plant.params.gravity = 1.0;
    std::mt19937 rng(2024);
    for (int i = 0; i < 500; ++i) {
      const RandomInput in = random_input(rng);
      const PvtolState<double>& s = in.s;
      auto cp_rate = [&](double u2) {
        return to_control_point(seeded(s, plant.derivative(s, {in.u1, u2})), AD(eps));
      };
      const ControlPointState<AD> a = cp_rate(in.u2), b = cp_rate(in.u2_other);
      // independent of u2 (the coupled CG acceleration is not: eps u2 cos theta != 0)
      EXPECT_NEAR(der(a.sigma_x), der(b.sigma_x), 1e-12 * (1 + std::abs(in.u2) + std::abs(in.u2_other)));
      EXPECT_NEAR(der(a.sigma_y), der(b.sigma_y), 1e-12 * (1 + std::abs(in.u2) + std::abs(in.u2_other)));
      // equals (2.26) with u1_bar = u1 - eps omega^2
      const ControlPointState<double> p = to_control_point(s, eps);
      const double u1_bar = control_point_thrust(in.u1, s.omega, eps);
      EXPECT_NEAR(u1_bar, in.u1 - eps * s.omega * s.omega, 1e-15 * (1 + std::abs(u1_bar)));
      const ControlPointState<double> d = decoupled_derivative(p, u1_bar, in.u2, 1.0);
      const double tol = 1e-12 * (1 + std::abs(in.u1) + std::abs(in.u2) + s.omega * s.omega);
      EXPECT_NEAR(der(a.lambda_x), d.lambda_x, tol);
      EXPECT_NEAR(der(a.sigma_x), d.sigma_x, tol);
      EXPECT_NEAR(der(a.lambda_y), d.lambda_y, tol);
      EXPECT_NEAR(der(a.sigma_y), d.sigma_y, tol);
      EXPECT_NEAR(der(a.theta), d.theta, tol);
      EXPECT_NEAR(der(a.omega), d.omega, tol);
      EXPECT_NEAR(der(a.sigma_x), -u1_bar * std::sin(s.theta), tol);
      EXPECT_NEAR(der(a.sigma_y), u1_bar * std::cos(s.theta) - 1.0, tol);
      // lambda' = sigma: the velocity of the transform is its sigma components
      EXPECT_NEAR(der(a.lambda_x), val(a.sigma_x), tol);
      EXPECT_NEAR(der(a.lambda_y), val(a.sigma_y), tol);
      // the thesis's sign u1 + eps w^2 is wrong: it is off by 2 eps w^2 along the thrust axis
      if (std::abs(s.omega) > 0.2) {
        const ControlPointState<double> wrong =
            decoupled_derivative(p, in.u1 + eps * s.omega * s.omega, in.u2, 1.0);
        EXPECT_NEAR(std::hypot(wrong.sigma_x - der(a.sigma_x), wrong.sigma_y - der(a.sigma_y)),
                    2 * eps * s.omega * s.omega, 1e-10);
      }
      // physical_thrust inverts control_point_thrust
      EXPECT_NEAR(physical_thrust(u1_bar, s.omega, eps), in.u1, 1e-13 * (1 + std::abs(in.u1)));
    }
  }
}

// The printed (2.25): lambda = (x + eps cos theta, y - eps sin theta). Its velocity (hand-derived,
// checked by AD here) is sigma = (vx - eps w sin theta, vy - eps w cos theta); differentiating that
// along (2.24) gives an acceleration whose u2-dependence is eps (cos theta - sin theta) in both
// components (x: +, y: -), i.e. the printed point does not decouple. A library that used it would
// fail the test above; this test shows that the check has teeth.
TEST(Coupling, PrintedTransformDoesNotDecouple) {
  const double eps = 0.3;
  Pvtol<double> plant;
  plant.params.epsilon = eps;
  std::mt19937 rng(225);
  int checked = 0;
  for (int i = 0; i < 1000 && checked < 300; ++i) {
    const RandomInput in = random_input(rng);
    const PvtolState<double>& s = in.s;
    const double k = std::cos(s.theta) - std::sin(s.theta);
    if (std::abs(k) < 0.1 || std::abs(in.u2 - in.u2_other) < 0.5) continue;  // theta ~ pi/4
    ++checked;
    auto printed_lambda = [&](const PvtolState<AD>& q) {
      return Vec2<AD>(q.x + AD(eps) * cos(q.theta), q.y - AD(eps) * sin(q.theta));
    };
    auto printed_sigma = [&](const PvtolState<AD>& q) {
      return Vec2<AD>(q.vx - AD(eps) * q.omega * sin(q.theta),
                      q.vy - AD(eps) * q.omega * cos(q.theta));
    };
    auto accel = [&](double u2) {
      const PvtolState<AD> q = seeded(s, plant.derivative(s, {in.u1, u2}));
      const Vec2<AD> l = printed_lambda(q), sg = printed_sigma(q);
      EXPECT_NEAR(der(l.x()), val(sg.x()), 1e-12);  // sigma is the velocity of the printed point
      EXPECT_NEAR(der(l.y()), val(sg.y()), 1e-12);
      return Vec2<double>(der(sg.x()), der(sg.y()));
    };
    const Vec2<double> a = accel(in.u2), b = accel(in.u2_other);
    const double du2 = in.u2 - in.u2_other;
    EXPECT_NEAR(a.x() - b.x(), eps * k * du2, 1e-11 * (1 + std::abs(du2)));
    EXPECT_NEAR(a.y() - b.y(), -eps * k * du2, 1e-11 * (1 + std::abs(du2)));
    EXPECT_GT((a - b).norm(), 0.01);
  }
  EXPECT_GE(checked, 300);
}

// Round trip and geometry: lambda - (x, y) = eps r(theta) with r = (-sin theta, cos theta) (the
// point eps ahead of the CG along the thrust axis); sigma is its rigid-body velocity.
TEST(Coupling, TransformsAreInverseAndPutThePointOnTheThrustAxis) {
  std::mt19937 rng(11);
  for (const double eps : {0.0, 0.1, 0.3, 2.0}) {
    for (int i = 0; i < 500; ++i) {
      const PvtolState<double> s = random_state(rng);
      const ControlPointState<double> p = to_control_point(s, eps);
      const PvtolState<double> back = to_centre_of_gravity(p, eps);
      const double tol = 1e-14 * (1 + eps) * 8;
      EXPECT_NEAR(back.x, s.x, tol);
      EXPECT_NEAR(back.vx, s.vx, tol);
      EXPECT_NEAR(back.y, s.y, tol);
      EXPECT_NEAR(back.vy, s.vy, tol);
      EXPECT_EQ(back.theta, s.theta);
      EXPECT_EQ(back.omega, s.omega);
      const ControlPointState<double> again = to_control_point(back, eps);
      EXPECT_NEAR(again.lambda_x, p.lambda_x, tol);
      EXPECT_NEAR(again.sigma_x, p.sigma_x, tol);
      EXPECT_NEAR(again.lambda_y, p.lambda_y, tol);
      EXPECT_NEAR(again.sigma_y, p.sigma_y, tol);
      EXPECT_NEAR(p.lambda_x - s.x, -eps * std::sin(s.theta), tol);
      EXPECT_NEAR(p.lambda_y - s.y, eps * std::cos(s.theta), tol);
      // sigma = v + omega x (eps r) in the plane: v + eps omega (-cos theta, -sin theta)
      EXPECT_NEAR(p.sigma_x - s.vx, -eps * s.omega * std::cos(s.theta), tol);
      EXPECT_NEAR(p.sigma_y - s.vy, -eps * s.omega * std::sin(s.theta), tol);
    }
  }
}

// Closed loop with eps = 0.3 (plant and controller), from the inverted start of Fig. 3.6 given at
// the control point. Expected: (i) |mu(20)| < 1e-4 (the eps = 0 runs reach ~1e-5); (ii) zeta1(t)
// follows the closed form (d1 = 1, d2 = 2); (iii) the control-point trajectory and theta(t) equal
// those of the eps = 0 loop (the decoupled dynamics (2.26) do not contain eps).
TEST(Coupling, ClosedLoopWithCouplingConvergesAndKeepsTheCascade) {
  const double eps = 0.3;
  for (const LawSpec& law : {LawSpec{LawKind::conventional, 1}, LawSpec{LawKind::modified, 1},
                             LawSpec{LawKind::nonneg_modified, 1}, LawSpec{LawKind::weighted, 4},
                             LawSpec{LawKind::nonneg_weighted, 0.5}}) {
    SCOPED_TRACE(law.name());
    Config cfg;
    cfg.epsilon = eps;
    const Loop loop = make_loop(law, cfg);
    const Loop loop0 = make_loop(law);
    const Trajectory tr = run(loop, to_centre_of_gravity(fig36_state(), eps), tight_options(20, 0.05));
    const Trajectory tr0 = run(loop0, to_centre_of_gravity(fig36_state(), 0.0), tight_options(20, 0.05));
    ASSERT_EQ(tr.report.status, RunStatus::ok);
    ASSERT_EQ(tr0.report.status, RunStatus::ok);
    ASSERT_EQ(tr.samples.size(), tr0.samples.size());
    EXPECT_LT(Loop::mu_norm(loop.control_point(tr.samples.back().x)), 1e-4);
    // the CG really is displaced from the control point
    EXPECT_NEAR(tr.samples.front().x[2], -1.0 + eps, 1e-15);

    const double z0 = kPiD - 0.0;  // theta(0) = pi, k2(0) = atan2(0, 1 + 1) = 0
    const double zd0 = tr.samples.front().out.diag.zeta2;
    EXPECT_NEAR(zd0, 0.0, 1e-14);  // omega = 0 and k2' = 0 by symmetry at t = 0
    for (std::size_t i = 0; i < tr.samples.size(); ++i) {
      const Sample& s = tr.samples[i];
      const auto z = second_order_solution(1, 2, z0, zd0, s.t);
      EXPECT_NEAR(s.x[4] - s.out.diag.k2, z[0], 1e-7 * (1 + z0)) << "t=" << s.t;
      const ControlPointState<double> p = loop.control_point(s.x), p0 = loop0.control_point(tr0.samples[i].x);
      const double tol = 1e-6 * (1 + Loop::mu_norm(p0));
      EXPECT_NEAR(p.lambda_x, p0.lambda_x, tol) << "t=" << s.t;
      EXPECT_NEAR(p.sigma_x, p0.sigma_x, tol) << "t=" << s.t;
      EXPECT_NEAR(p.lambda_y, p0.lambda_y, tol) << "t=" << s.t;
      EXPECT_NEAR(p.sigma_y, p0.sigma_y, tol) << "t=" << s.t;
      EXPECT_NEAR(p.theta, p0.theta, 1e-6) << "t=" << s.t;
      // physical thrust is the control-point thrust plus eps omega^2
      EXPECT_NEAR(s.out.u1, s.out.diag.u1_bar + eps * s.x[5] * s.x[5], 1e-12 * (1 + std::abs(s.out.u1)));
    }
  }
}

// Negative controls for the previous test: the zeta1 comparison does detect a coupling error.
// (a) a controller that ignores the coupling (eps = 0) on a plant with eps = 0.3; (b) the thesis's
// sign of the augmented thrust, u1 = u1_bar - eps omega^2, fed to the correct plant (integrated here
// with RK4, h = 1e-3, memory included). Both leave the closed form by far more than 1e-7.
TEST(Coupling, CouplingErrorsBreakTheRollErrorDynamics) {
  const double eps = 0.3;
  // the conventional law: a smooth closed loop, so that fixed-step RK4 is accurate to ~1e-12 (the
  // non-negative clamp makes u2 jump, which fixed-step RK4 integrates only to O(h^2))
  const LawSpec law{LawKind::conventional, 1};
  const PvtolState<double> cg0 = to_centre_of_gravity(fig36_state(), eps);
  {
    Loop mismatched = make_loop(law);  // controller eps = 0
    mismatched.plant.params.epsilon = eps;
    const Trajectory tr = run(mismatched, cg0, tight_options(6, 0.05));
    ASSERT_EQ(tr.report.status, RunStatus::ok);
    const double z0 = tr.samples.front().out.diag.zeta1, zd0 = tr.samples.front().out.diag.zeta2;
    double worst = 0;
    for (const Sample& s : tr.samples)
      worst = std::max(worst, std::abs(s.x[4] - s.out.diag.k2 -
                                       second_order_solution(1, 2, z0, zd0, s.t)[0]));
    EXPECT_GT(worst, 1e-3);
  }
  for (const double sign : {+1.0, -1.0}) {  // +1: the library's u1 = u1_bar + eps w^2; -1: thesis
    Config cfg;
    cfg.epsilon = eps;
    const Loop loop = make_loop(law, cfg);
    Loop::State x = loop.initial_state(cg0);
    auto rhs = [&](const Loop::State& xs) {
      Loop::Output out = loop.control(xs);
      const double w = xs[5];
      out.u1 = out.diag.u1_bar + sign * eps * w * w;
      Loop::State dx{};
      const PvtolState<double> d = loop.plant.derivative(Loop::plant_state(xs), {out.u1, out.u2});
      dx[0] = d.x; dx[1] = d.vx; dx[2] = d.y; dx[3] = d.vy; dx[4] = d.theta; dx[5] = d.omega;
      dx[Loop::memory_offset] = out.memory_rate.k2_ref;
      return dx;
    };
    const double h = 1e-3;
    const Loop::Output out0 = loop.control(x);
    const double z0 = out0.diag.zeta1, zd0 = out0.diag.zeta2;
    double worst = 0;
    for (int n = 1; n <= 6000; ++n) {
      Loop::State k1 = rhs(x), k2, k3, k4, tmp;
      for (int j = 0; j < Loop::size; ++j) tmp[j] = x[j] + h / 2 * k1[j];
      k2 = rhs(tmp);
      for (int j = 0; j < Loop::size; ++j) tmp[j] = x[j] + h / 2 * k2[j];
      k3 = rhs(tmp);
      for (int j = 0; j < Loop::size; ++j) tmp[j] = x[j] + h * k3[j];
      k4 = rhs(tmp);
      for (int j = 0; j < Loop::size; ++j) x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
      if (n % 50 == 0) {
        const double zeta1 = x[4] - loop.control(x).diag.k2;
        worst = std::max(worst, std::abs(zeta1 - second_order_solution(1, 2, z0, zd0, n * h)[0]));
      }
    }
    if (sign > 0) {
      EXPECT_LT(worst, 1e-7);
    } else {
      EXPECT_GT(worst, 1e-3);
    }
  }
}

}  // namespace
