// Derivatives used by the backstepping feed-forward, checked against automatic differentiation
// (Eigen::AutoDiffScalar) and finite differences:
//   * k1', k2', k2'' of the inversion (3.19)-(3.20), (3.26), (3.27), (3.36);
//   * every thrust law's `rate` against the derivative of its `value`;
//   * the controller's diagnostics k2', k2'', a_d', u1_bar', k1', zeta1' and zeta2' against the time
//     derivatives of k2, k2', a_d, u1_bar, k1, zeta1, zeta2 along the closed-loop vector field (AD
//     seeded with the closed-loop velocity, and finite differences of dense trajectories), for every
//     thrust law, and also for the Chapter 4 virtual controls;
//   * the inversion identity r(k2) k1 + g_vec = a_d (4.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "test_support.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test;

// ------------------------------------------------------------------------------------------------
// Inversion: the expected k2', k2'' are the first and second derivatives of
// t -> atan2(-X(t), Y(t)) for the quadratic curve F(t) = F0 + F1 t + F2 t^2/2, computed by
// second-order forward-mode AD of atan2 itself (no use of (3.26)/(3.27)); likewise k1' from
// sqrt(X^2 + Y^2).
TEST(InversionDerivatives, MatchSecondOrderAutoDiffOfAtan2AndNorm) {
  std::mt19937 rng(20070101);
  std::uniform_real_distribution<double> f(-2.0, 2.0), fd(-3.0, 3.0), ref(-20.0, 20.0);
  int checked = 0;
  for (int i = 0; i < 2000 && checked < 500; ++i) {
    const Vec2<double> F0(f(rng), f(rng)), F1(fd(rng), fd(rng)), F2(fd(rng), fd(rng));
    if (F0.norm() < 0.05) continue;  // away from the singularity F = 0
    ++checked;
    const double k2_reference = ref(rng);
    const DesiredThrustAttitude<double> r =
        invert_thrust_attitude<double>(F0, F1, F2, k2_reference, 1.0);
    ASSERT_FALSE(r.singular);

    const AD2 X = jet2(F0.x(), F1.x(), F2.x()), Y = jet2(F0.y(), F1.y(), F2.y());
    const AD2 k2 = atan2(AD2(-X), Y);
    const AD2 k1 = sqrt(AD2(X * X + Y * Y));

    // value: a representative of atan2(-X, Y) + 2 pi n, the one nearest the reference
    const double turns = (r.k2 - jet_value(k2)) / (2.0 * kPiD);
    EXPECT_NEAR(turns, std::round(turns), 1e-9);
    EXPECT_LE(std::abs(r.k2 - k2_reference), kPiD + 1e-9);

    const double s = 1.0 / (F0.norm() * F0.norm());  // natural scale of k2' (1/k1^2)
    EXPECT_NEAR(r.k1, jet_value(k1), 1e-12 * (1 + r.k1));
    EXPECT_NEAR(r.k1_dot, jet_d1(k1), 1e-11 * (1 + std::abs(jet_d1(k1))));
    EXPECT_NEAR(r.k2_dot, jet_d1(k2), 1e-11 * s * (1 + std::abs(jet_d1(k2))));
    EXPECT_NEAR(r.k2_ddot, jet_d2(k2), 1e-10 * s * s * (1 + std::abs(jet_d2(k2))));
  }
  EXPECT_GE(checked, 500);
}

// The same derivatives by central finite differences of atan2 along F(t) (h = 1e-5, error
// O(h^2)): catches a sign slip even if AD and the code shared one.
TEST(InversionDerivatives, MatchCentralFiniteDifferences) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> f(-2.0, 2.0), fd(-3.0, 3.0);
  int checked = 0;
  for (int i = 0; i < 2000 && checked < 300; ++i) {
    const Vec2<double> F0(f(rng), f(rng)), F1(fd(rng), fd(rng)), F2(fd(rng), fd(rng));
    if (F0.norm() < 0.2) continue;
    ++checked;
    auto F = [&](double t) -> Vec2<double> { return F0 + F1 * t + F2 * (t * t / 2); };
    auto k2_at = [&](double t) {  // continuous branch near atan2 at t = 0
      const Vec2<double> Ft = F(t);
      return unwrap_near(std::atan2(-Ft.x(), Ft.y()), std::atan2(-F0.x(), F0.y()));
    };
    auto k1_at = [&](double t) { return F(t).norm(); };
    const double h = 1e-5;
    const double k2d = (k2_at(h) - k2_at(-h)) / (2 * h);
    const double k2dd = (k2_at(h) - 2 * k2_at(0) + k2_at(-h)) / (h * h);
    const double k1d = (k1_at(h) - k1_at(-h)) / (2 * h);
    const DesiredThrustAttitude<double> r = invert_thrust_attitude<double>(F0, F1, F2, 0.0, 1.0);
    EXPECT_NEAR(r.k2_dot, k2d, 1e-6 * (1 + std::abs(k2d)));
    EXPECT_NEAR(r.k2_ddot, k2dd, 2e-4 * (1 + std::abs(k2dd)));
    EXPECT_NEAR(r.k1_dot, k1d, 1e-6 * (1 + std::abs(k1d)));
    // The reverse order of (3.26), (X' Y - X Y')/k1^2, is wrong (docs/thesis-errata.md#3.26): it has the opposite
    // sign, so unless k2' = 0 it must disagree with the finite difference.
    const double reversed = (F1.x() * F0.y() - F0.x() * F1.y()) / F0.squaredNorm();
    if (std::abs(k2d) > 1e-3) {
      EXPECT_GT(std::abs(reversed - k2d), 1e-4);
    }
  }
  EXPECT_GE(checked, 300);
}

// (4.3): r(k2) k1 + g_vec = a_d, i.e. (-k1 sin k2, k1 cos k2 - g) = a_d, evaluated with the
// library's k1, k2 and the test's own trigonometry.
TEST(InversionDerivatives, InversionIdentityReproducesDesiredAcceleration) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> f(-5.0, 5.0), ref(-30.0, 30.0), grav(0.5, 9.81);
  for (int i = 0; i < 1000; ++i) {
    const double g = grav(rng);
    const Vec2<double> a_d(f(rng), f(rng));
    const Vec2<double> F = a_d - Vec2<double>(0, -g);
    if (F.norm() < 1e-3) continue;
    const DesiredThrustAttitude<double> r =
        invert_thrust_attitude<double>(F, Vec2<double>::Zero(), Vec2<double>::Zero(), ref(rng), g);
    EXPECT_NEAR(-r.k1 * std::sin(r.k2), a_d.x(), 1e-12 * (1 + std::abs(r.k2)) * (1 + r.k1));
    EXPECT_NEAR(r.k1 * std::cos(r.k2) - g, a_d.y(), 1e-12 * (1 + std::abs(r.k2)) * (1 + r.k1));
    EXPECT_GE(r.k1, 0.0);
  }
}

// ------------------------------------------------------------------------------------------------
// Thrust laws: `rate(F, F', c, s, omega)` must be d/dt value(F(t), cos theta(t), sin theta(t)) with
// F(t) = F + F' t, theta(t) = theta + omega t. Expected value by first-order AD through the law's
// own `value` (so `rate` is checked against `value`, whose formula is checked separately in
// closed_loop_structure_test), and by central differences (h = 1e-6).
TEST(ThrustLawRates, EveryLawRateIsTheDerivativeOfItsValue) {
  for (const LawSpec& spec : all_laws()) {
    SCOPED_TRACE(spec.name());
    const AnyThrustLaw<double> law = make_law<double>(spec);
    const AnyThrustLaw<AD> law_ad = make_law<AD>(spec);
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> f(-3.0, 3.0), ang(-kPiD, kPiD), w(-3.0, 3.0);
    int checked = 0;
    for (int i = 0; i < 5000 && checked < 300; ++i) {
      const Vec2<double> F(f(rng), f(rng)), Fd(f(rng), f(rng));
      const double th = ang(rng), om = w(rng);
      if (spec.vertical_linearisation() && std::abs(std::cos(th)) < 0.15) continue;  // (3.70) pole
      ++checked;
      const double c = std::cos(th), s = std::sin(th);
      const double rate = law.rate(F, Fd, c, s, om);

      const Vec2<AD> F_ad(ad(F.x(), Fd.x()), ad(F.y(), Fd.y()));
      const AD th_ad = ad(th, om);
      const AD u_ad = law_ad.value(F_ad, AD(cos(th_ad)), AD(sin(th_ad)));
      EXPECT_NEAR(val(u_ad), law.value(F, c, s), 1e-13 * (1 + std::abs(val(u_ad))));
      EXPECT_NEAR(rate, der(u_ad), 1e-11 * (1 + std::abs(der(u_ad))));

      const double h = 1e-6;
      auto u_at = [&](double t) {
        return law.value(F + Fd * t, std::cos(th + om * t), std::sin(th + om * t));
      };
      const double up = u_at(h), um = u_at(-h);
      // the clamp of (3.62) is not differentiable where it switches: skip a switching stencil
      const bool kink = (up == 0.0) != (um == 0.0) || (up == 0.0) != (u_at(0) == 0.0);
      if (!kink) {
        EXPECT_NEAR(rate, (up - um) / (2 * h), 2e-6 * (1 + std::abs(rate)));
      }
    }
    EXPECT_GE(checked, 300);
  }
}

// ------------------------------------------------------------------------------------------------
// The strong check. The closed loop is x' = f(x) with x = (CG state, k2 reference memory). Every
// diagnostic D(x) is a function of x alone, so its time derivative along solutions is the
// directional derivative grad D . f(x), obtained exactly by evaluating the controller in AD
// arithmetic at x + t f(x) (seed = f(x)). Expected: d/dt k2 = k2', d/dt k2' = k2'', d/dt a_d = a_d',
// d/dt u1_bar = u1_bar', d/dt k1 = k1', d/dt zeta1 = zeta2, d/dt zeta2 = -d1 zeta1 - d2 zeta2.
struct FlowCase {
  LawSpec law;
  Config cfg;
};

std::vector<FlowCase> flow_cases() {
  std::vector<FlowCase> cases;
  for (const LawSpec& l : all_laws()) {
    Config c;
    cases.push_back({l, c});
    c.epsilon = 0.3;  // with input coupling (CG measurement, controller converts, u1 = u1_bar + eps w^2)
    cases.push_back({l, c});
  }
  Config odd;  // non-repeated poles and g != 1
  odd.c11 = 2; odd.c12 = 3; odd.c21 = 3; odd.c22 = 4; odd.d1 = 2; odd.d2 = 3; odd.gravity = 9.81;
  odd.epsilon = 0.1;
  for (const LawSpec& l : all_laws()) cases.push_back({l, odd});
  return cases;
}

TEST(ClosedLoopDerivatives, DiagnosticsAreTimeDerivativesAlongTheFlow) {
  for (const FlowCase& fc : flow_cases()) {
    SCOPED_TRACE(fc.law.name() + " eps=" + std::to_string(fc.cfg.epsilon) +
                 " g=" + std::to_string(fc.cfg.gravity));
    const Loop loop = make_loop(fc.law, fc.cfg);
    const Controller<AD> ctl_ad = make_controller<AD>(fc.law, fc.cfg);
    std::mt19937 rng(99);
    std::uniform_int_distribution<int> branch(-2, 2);
    int checked = 0;
    for (int i = 0; i < 3000 && checked < 250; ++i) {
      PvtolState<double> cg = random_state(rng);
      if (fc.cfg.gravity > 1) {  // scale the box with g so that the regime is comparable
        cg.x *= fc.cfg.gravity; cg.y *= fc.cfg.gravity; cg.vx *= 3; cg.vy *= 3;
      }
      auto mem = loop.controller.initial_memory(to_control_point(cg, fc.cfg.epsilon));
      mem.k2_ref += 2.0 * kPiD * branch(rng);  // any branch: derivatives must not care
      const Loop::Output out = loop.controller.compute(cg, mem);
      const CascadeDiagnostics<double>& d = out.diag;
      if (d.k1 < 0.05 * fc.cfg.gravity) continue;  // near the singularity F = 0
      if (fc.law.vertical_linearisation() && std::abs(std::cos(cg.theta)) < 0.15) continue;
      ASSERT_FALSE(out.singular);
      ++checked;

      const PvtolState<double> f = closed_loop_plant_rate(loop, cg, out);
      PvtolState<AD> cg_ad;
      cg_ad.x = ad(cg.x, f.x);
      cg_ad.vx = ad(cg.vx, f.vx);
      cg_ad.y = ad(cg.y, f.y);
      cg_ad.vy = ad(cg.vy, f.vy);
      cg_ad.theta = ad(cg.theta, f.theta);
      cg_ad.omega = ad(cg.omega, f.omega);
      Controller<AD>::Memory mem_ad;
      mem_ad.k2_ref = ad(mem.k2_ref, out.memory_rate.k2_ref);
      const Controller<AD>::Output o = ctl_ad.compute(cg_ad, mem_ad);
      const CascadeDiagnostics<AD>& e = o.diag;

      // the AD evaluation must reproduce the double one exactly in its value part
      EXPECT_NEAR(val(o.u1), out.u1, 1e-12 * (1 + std::abs(out.u1)));
      EXPECT_NEAR(val(o.u2), out.u2, 1e-12 * (1 + std::abs(out.u2)));
      EXPECT_NEAR(val(e.k2), d.k2, 1e-12 * (1 + std::abs(d.k2)));

      // scale of the k2 derivatives: they grow like 1/k1^2, 1/k1^4 towards the singularity
      const double s = std::max(1.0, fc.cfg.gravity / d.k1);
      auto near = [&](double expected, double got, double tol, const char* what) {
        EXPECT_NEAR(got, expected, tol * (1 + std::abs(expected))) << what << " at case " << i;
      };
      near(der(e.k2), d.k2_dot, 1e-11 * s * s, "d/dt k2 vs k2'");
      near(der(e.k2_dot), d.k2_ddot, 1e-10 * s * s * s * s, "d/dt k2' vs k2''");
      near(der(e.k1), d.k1_dot, 1e-11 * s, "d/dt k1 vs k1'");
      near(der(e.a_d.x()), d.a_d_dot.x(), 1e-12, "d/dt a_dx vs a_dx'");
      near(der(e.a_d.y()), d.a_d_dot.y(), 1e-12, "d/dt a_dy vs a_dy'");
      near(der(e.u1_bar), d.u1_bar_dot, 1e-11 * s, "d/dt u1_bar vs u1_bar'");
      near(der(e.zeta1), d.zeta2, 1e-11 * s * s, "d/dt zeta1 vs zeta2");
      // (3.38): zeta1'' = -d1 zeta1 - d2 zeta1' exactly, for every thrust law
      near(der(e.zeta2), -fc.cfg.d1 * d.zeta1 - fc.cfg.d2 * d.zeta2, 1e-10 * s * s * s * s,
           "zeta2' vs -d1 zeta1 - d2 zeta2");
    }
    EXPECT_GE(checked, 200);
  }
}

// The same strong check for the virtual controls of Chapter 4 (saturated (4.14) with each
// saturation, and added dynamics (4.18)-(4.23) with each profile), whose memory (delta, delta')
// is integrated with the plant: the AD seed of the memory is its rate. States are drawn so that
// a_d_bar lies inside the active region |a_d_bar - g_vec| < c0 g about half of the time.
TEST(ClosedLoopDerivatives, Chapter4VirtualControlsAlongTheFlow) {
  for (int which = 0; which < kVirtualVariants; ++which) {
    for (const LawSpec& law : {LawSpec{LawKind::conventional, 1}, LawSpec{LawKind::nonneg_modified, 1},
                               LawSpec{LawKind::weighted, 4}}) {
      SCOPED_TRACE(std::string(virtual_name(which)) + " / " + law.name());
      Controller4<double> c;
      c.virtual_control = make_virtual<double>(which);
      c.thrust_law = make_law<double>(law);
      Controller4<AD> c_ad;
      c_ad.virtual_control = make_virtual<AD>(which);
      c_ad.thrust_law = make_law<AD>(law);
      Pvtol<double> plant;
      std::mt19937 rng(4242 + which);
      std::uniform_real_distribution<double> unit(-1.0, 1.0), radius(0.05, 1.2);
      int checked = 0, active = 0;
      for (int i = 0; i < 3000 && checked < 250; ++i) {
        const PvtolState<double> cg = random_state(rng);
        Controller4<double>::Memory mem = c.initial_memory(to_control_point(cg, 0.0));
        if (which >= 3) {  // put a_d_bar = a_d + delta at a random point near g_vec
          const Vec2<double> a_d = c.virtual_control.value(
              Vec2<double>(cg.x, cg.y), Vec2<double>(cg.vx, cg.vy), {});
          const double r = radius(rng) * 0.8, phi = kPiD * unit(rng);
          mem.virtual_control.delta =
              Vec2<double>(r * std::cos(phi), -1.0 + r * std::sin(phi)) - a_d;
          mem.virtual_control.delta_dot = Vec2<double>(unit(rng), unit(rng));
        }
        const Controller4<double>::Output out = c.compute(cg, mem);
        const CascadeDiagnostics<double>& d = out.diag;
        if (d.k1 < 0.05) continue;
        ++checked;
        if (which >= 3 && (d.a_d - Vec2<double>(0, -1)).norm() < 0.8) ++active;
        const PvtolState<double> f = plant.derivative(cg, {out.u1, out.u2});
        const PvtolState<AD> cg_ad{ad(cg.x, f.x),         ad(cg.vx, f.vx),
                                   ad(cg.y, f.y),         ad(cg.vy, f.vy),
                                   ad(cg.theta, f.theta), ad(cg.omega, f.omega)};
        Controller4<AD>::Memory mem_ad;
        mem_ad.k2_ref = ad(mem.k2_ref, out.memory_rate.k2_ref);
        const auto& vm = mem.virtual_control;
        const auto& vr = out.memory_rate.virtual_control;
        mem_ad.virtual_control.delta =
            Vec2<AD>(ad(vm.delta.x(), vr.delta.x()), ad(vm.delta.y(), vr.delta.y()));
        mem_ad.virtual_control.delta_dot = Vec2<AD>(ad(vm.delta_dot.x(), vr.delta_dot.x()),
                                                    ad(vm.delta_dot.y(), vr.delta_dot.y()));
        const Controller4<AD>::Output o = c_ad.compute(cg_ad, mem_ad);
        const CascadeDiagnostics<AD>& e = o.diag;
        const double s = std::max(1.0, 1.0 / d.k1);
        auto near = [&](double expected, double got, double tol, const char* what) {
          EXPECT_NEAR(got, expected, tol * (1 + std::abs(expected))) << what << " at case " << i;
        };
        near(val(o.u2), out.u2, 1e-12, "u2 value");
        near(der(e.a_d.x()), d.a_d_dot.x(), 1e-11, "d/dt a_dx");
        near(der(e.a_d.y()), d.a_d_dot.y(), 1e-11, "d/dt a_dy");
        near(der(e.k2), d.k2_dot, 1e-11 * s * s, "d/dt k2");
        near(der(e.k2_dot), d.k2_ddot, 1e-10 * s * s * s * s, "d/dt k2'");
        near(der(e.u1_bar), d.u1_bar_dot, 1e-11 * s, "d/dt u1_bar");
        near(der(e.zeta2), -d.zeta1 - 2 * d.zeta2, 1e-10 * s * s * s * s, "zeta2'");
        if (which < 3) {  // (4.14): the saturated vertical component never reaches g = 1
          EXPECT_LT(std::abs(d.a_d.y()), 0.5);
        }
      }
      EXPECT_GE(checked, 200);
      if (which >= 3) {
        EXPECT_GE(active, 50);  // the repulsive force is really exercised
      }
    }
  }
}

// The same identities by finite differences in time of a dense dopri5 trajectory
// (rtol = atol = 1e-10, samples every h = 5e-4 s, five-point stencil with O(h^4) truncation error;
// the error was checked to fall 16x per halving of h, i.e. it is truncation, not a mismatch):
// the derivative of the recorded diag.k2 / k2' / a_d / u1_bar must equal the recorded
// diag.k2' / k2'' / a_d' / u1_bar'. Stencils that straddle a switch of the non-negative clamp are
// skipped (u1_bar' and k2'' jump there).
TEST(ClosedLoopDerivatives, FiniteDifferencesOfDenseTrajectory) {
  ControlPointState<double> fig35;  // Fig. 3.5: upright, displaced by (1, 1)
  fig35.lambda_x = 1;
  fig35.lambda_y = 1;
  std::mt19937 rng(3);
  const ControlPointState<double> random_start = random_set_364(rng);
  for (const LawSpec& spec : all_laws()) {
    for (int start = 0; start < 2; ++start) {
      if (spec.vertical_linearisation() && start == 1) continue;  // may hit theta = pi/2 (3.70)
      const ControlPointState<double> p0 = start == 0 ? fig35 : random_start;
      SCOPED_TRACE(spec.name() + (start == 0 ? " Fig. 3.5" : " random (3.64)"));
      const Loop loop = make_loop(spec);
      const double h = 5e-4;
      const Trajectory tr = run(loop, to_centre_of_gravity(p0, 0.0), tight_options(4.0, h));
      ASSERT_EQ(tr.report.status, RunStatus::ok);
      const auto& S = tr.samples;
      auto d5 = [&](std::size_t i, auto get) {
        return (-get(S[i + 2]) + 8 * get(S[i + 1]) - 8 * get(S[i - 1]) + get(S[i - 2])) / (12 * h);
      };
      auto clamped = [](const Sample& s) { return s.out.diag.u1_bar == 0.0; };
      int checked = 0;
      for (std::size_t i = 2; i + 2 < S.size(); ++i) {
        bool kink = false;
        for (std::size_t j = i - 2; j <= i + 2; ++j) kink |= clamped(S[j]) != clamped(S[i]);
        if (kink) continue;
        ++checked;
        const CascadeDiagnostics<double>& d = S[i].out.diag;
        const double tol = 2e-6;
        EXPECT_NEAR(d5(i, [](const Sample& s) { return s.out.diag.k2; }), d.k2_dot,
                    tol * (1 + std::abs(d.k2_dot))) << "t=" << S[i].t;
        EXPECT_NEAR(d5(i, [](const Sample& s) { return s.out.diag.k2_dot; }), d.k2_ddot,
                    tol * (1 + std::abs(d.k2_ddot))) << "t=" << S[i].t;
        EXPECT_NEAR(d5(i, [](const Sample& s) { return s.out.diag.a_d.x(); }), d.a_d_dot.x(),
                    tol * (1 + std::abs(d.a_d_dot.x()))) << "t=" << S[i].t;
        EXPECT_NEAR(d5(i, [](const Sample& s) { return s.out.diag.a_d.y(); }), d.a_d_dot.y(),
                    tol * (1 + std::abs(d.a_d_dot.y()))) << "t=" << S[i].t;
        EXPECT_NEAR(d5(i, [](const Sample& s) { return s.out.diag.u1_bar; }), d.u1_bar_dot,
                    tol * (1 + std::abs(d.u1_bar_dot))) << "t=" << S[i].t;
      }
      EXPECT_GE(checked, 1500);
    }
  }
}

}  // namespace
