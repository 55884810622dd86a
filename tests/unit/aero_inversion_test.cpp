// The outer-loop inversion of Chapter 6 with the normal drag (aero_thrust_inversion.hpp,
// docs/chapter6.md):
//   * drag_gain is the plant's normal_drag bit for bit (A = -c w);
//   * (b) the numerical inverse solves k r3 + A(v, r3)/m = F to a residual <= 1e-10 m/s^2 (checked
//     with the plant's normal_drag, not the solver's own numbers) at 1e5 random demands and airspeeds,
//     for the first-order model (Re from the speed and from the normal speed) and a fitted RBF network;
//     every failure is a status whose claim is checked independently, never a NaN;
//   * (a) the approximate inverse stays within its proven angle bound (6.9) wherever the bound applies;
//   * (c) the implicit-function rates r3', r3'', k', k'' match central differences of the solved root
//     along polynomial paths, and nested autodiff of the residual through normal_drag vanishes to
//     second order along (k, r3)(t) built from them;
//   * with the model off, both inverses are invert_thrust_direction bit for bit; with zero density the
//     approximate inverse is too, and the numerical inverse agrees to rounding;
//   * float and double agree;
//   * closed loop (AeroCascade6Controller): with the model off it is Cascade6Controller bit for bit;
//     in the cylinder-wind case (8 m/s wind, first-order drag in the plant) the drag-free cascade
//     settles metres downwind, the aero cascade with the numerical inverse at the set-point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "aero/rbf_fit.hpp"
#include "test_support.hpp"
#include "vtolkit/aero/cylinder_vehicle.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/aero/aero_vtol6.hpp"
#include "vtolkit/control/aero_cascade6_controller.hpp"
#include "vtolkit/control/aero_thrust_inversion.hpp"
#include "vtolkit/control/attitude_backstepping6.hpp"
#include "vtolkit/control/cascade6_controller.hpp"
#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/control/virtual_control6.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/sim/simulate.hpp"
#include "vtolkit/sim/closed_loop.hpp"

namespace {

using namespace vtolkit;
using vtolkit::test::AD2;
using vtolkit::test::jet2;
using vtolkit::test::jet_d1;
using vtolkit::test::jet_d2;
using vtolkit::test::jet_value;

constexpr double kG = 9.81;
constexpr double kPi = 3.14159265358979323846;

template <class S>
using FirstOrderInversion = AeroInversionModel<S, aero::FirstOrderAeroModel<S>>;

template <class S>
FirstOrderInversion<S> cylinder_model(aero::ReynoldsVelocity re = aero::ReynoldsVelocity::speed) {
  FirstOrderInversion<S> m;
  m.enabled = true;
  m.mass = S(2);
  m.drag = aero::cylinder_drag_params<S>();
  m.drag.reynolds = re;
  m.coefficient = aero::cylinder_first_order_model<S>();
  return m;
}

/// The RBF network of the cylinder: fitted (app::fit_rbf, SVD) to samples of the first-order model.
AeroInversionModel<double, app::AppRbfNetwork> cylinder_rbf_model() {
  const aero::FirstOrderAeroModel<double> fo = aero::cylinder_first_order_model<double>();
  std::vector<app::AeroSample> data;
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 12; ++j) {
      const double re = std::pow(10.0, 2.0 + 5.5 * i / 60.0);
      const double alpha = -kPi / 2 + kPi * j / 12.0;
      data.push_back({re, alpha, fo.normal(re, std::sin(alpha)), 0});
    }
  app::RbfFitOptions o;
  o.n_sin = 4;
  o.n_re = 40;
  o.holdout = 0.0;
  const app::RbfFitResult fit = app::fit_rbf(data, o);
  AeroInversionModel<double, app::AppRbfNetwork> m;
  m.enabled = true;
  m.mass = 2.0;
  m.drag = aero::cylinder_drag_params<double>();
  m.coefficient = fit.network;
  return m;
}

struct Demand {
  Vec3<double> F, v;
};

Vec3<double> random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3<double> u(n(rng), n(rng), n(rng));
  return u / u.norm();
}

/// F = a_d + g Ez with a_d uniform in the ball of radius 1.5 g (|F| >= 0.2 g), airspeed of uniform
/// direction and magnitude in [0, vmax] m/s (the cylinder's drag reaches the weight near 15 m/s).
Demand random_demand(std::mt19937_64& rng, double vmax = 25.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Demand d;
  do {
    d.F = random_unit(rng) * (1.5 * kG * std::cbrt(u(rng)));
    d.F.z() += kG;
  } while (d.F.norm() < 0.2 * kG);
  d.v = random_unit(rng) * (vmax * u(rng));
  return d;
}

template <class S, class C>
Vec3<S> drag_of(const AeroInversionModel<S, C>& m, const Vec3<S>& v, const Vec3<S>& r3) {
  return aero::normal_drag(m.drag, m.coefficient, v, r3);
}

/// |k r3 + A/m - F| with the plant's formula: the independent residual.
template <class S, class C>
double residual_of(const AeroInversionModel<S, C>& m, const Vec3<S>& F, const Vec3<S>& v, const AeroThrustInversion<S>& r) {
  const Vec3<S> res = r.direction.r3d * r.direction.k1 + drag_of(m, v, r.direction.r3d) / m.mass - F;
  return double(res.norm());
}

/// g(beta) of (6.4) with the plant's drag, for independent checks of the bracket claims.
template <class C>
double g_of(const AeroInversionModel<double, C>& m, const Vec3<double>& F, const Vec3<double>& v, double beta) {
  const Vec3<double> f = F.normalized();
  const Vec3<double> vp = v - f * v.dot(f);
  const Vec3<double> nh = vp.normalized();
  const Vec3<double> r3 = f * std::cos(beta) + nh * std::sin(beta);
  const Vec3<double> t = nh * std::cos(beta) - f * std::sin(beta);
  return (F - drag_of(m, v, r3) / m.mass).dot(t);
}

bool finite(const AeroThrustInversion<double>& r) {
  const auto& d = r.direction;
  return d.r3d.allFinite() && d.r3d_dot.allFinite() && d.r3d_ddot.allFinite() && std::isfinite(d.k1) &&
         std::isfinite(d.k1_dot) && std::isfinite(r.residual) && std::isfinite(r.angle);
}

TEST(AeroInversion, DragGainIsThePlantsNormalDragBitForBit) {
  std::mt19937_64 rng(11);
  for (auto re : {aero::ReynoldsVelocity::speed, aero::ReynoldsVelocity::normal}) {
    const auto m = cylinder_model<double>(re);
    for (int i = 0; i < 2000; ++i) {
      const Vec3<double> v = random_unit(rng) * (30.0 * std::uniform_real_distribution<double>(0, 1)(rng));
      const Vec3<double> r3 = random_unit(rng);
      const Vec3<double> w = v - v.dot(r3) * r3;
      const Vec3<double> A = drag_of(m, v, r3);
      const Vec3<double> B = w * (-drag_gain(m.drag, m.coefficient, v, r3));
      ASSERT_EQ(A.x(), B.x());
      ASSERT_EQ(A.y(), B.y());
      ASSERT_EQ(A.z(), B.z());
    }
  }
}

/// (b) at n random demands: residual <= 1e-10 m/s^2 wherever it converges; every other status is a
/// claim checked here (no_bracket: g has no sign change on [0, pi/2], scanned; never iteration_cap
/// with the default cap).
template <class C>
void expect_numerical_inverse_solves(const AeroInversionModel<double, C>& m, int n, const char* what,
                                     double vmax = 25.0) {
  std::mt19937_64 rng(2024);
  int converged = 0, no_bracket = 0, other = 0, total_iterations = 0, max_iterations = 0;
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const Demand d = random_demand(rng, vmax);
    const AeroThrustInversion<double> r = solve_aero_thrust_axis(m, d.F, d.v, Vec3<double>(d.F.normalized()));
    ASSERT_TRUE(finite(r)) << what << " sample " << i;
    if (r.status == AeroInversionStatus::converged) {
      ++converged;
      const double res = residual_of(m, d.F, d.v, r);
      worst = std::max(worst, res);
      ASSERT_LE(res, 1e-10) << what << " sample " << i;
      ASSERT_NEAR(r.direction.r3d.norm(), 1.0, 1e-14);
      ASSERT_GE(r.direction.k1, 0.0) << what << " sample " << i;  // T >= 0
      total_iterations += r.iterations;
      max_iterations = std::max(max_iterations, r.iterations);
    } else if (r.status == AeroInversionStatus::no_bracket) {
      ++no_bracket;
      // the claim: no sign change of g over [0, pi/2], and only against the air (v.F < 0)
      EXPECT_LT(d.v.dot(d.F), 0.0) << what << " sample " << i;
      const double g0 = g_of(m, d.F, d.v, 0.0);
      for (int k = 1; k <= 200; ++k) {
        const double gk = g_of(m, d.F, d.v, 0.5 * kPi * k / 200);
        ASSERT_GT(gk * g0, 0.0) << what << " sample " << i << " beta " << 0.5 * kPi * k / 200;
      }
    } else {
      ++other;
    }
  }
  EXPECT_EQ(other, 0) << what;
  EXPECT_GT(converged, int(0.97 * n)) << what;
  std::printf("[ numerical ] %s: %d samples, converged %d (mean %.2f, max %d Newton iterations), no_bracket %d, "
              "worst residual %.2e m/s^2\n",
              what, n, converged, double(total_iterations) / converged, max_iterations, no_bracket, worst);
}

TEST(AeroInversion, NumericalInverseResidualBelow1e10At1e5DemandsFirstOrderModel) {
  expect_numerical_inverse_solves(cylinder_model<double>(), 100000, "first-order, Re from speed");
}

TEST(AeroInversion, NumericalInverseResidualBelow1e10ReFromNormalSpeedAndRbfNetwork) {
  expect_numerical_inverse_solves(cylinder_model<double>(aero::ReynoldsVelocity::normal), 20000,
                                  "first-order, Re from normal speed");
  expect_numerical_inverse_solves(cylinder_rbf_model(), 20000, "RBF network (4 x 40 centres)");
}

TEST(AeroInversion, ApproximateInverseWithinItsProvenBound) {
  const auto m = cylinder_model<double>();
  std::mt19937_64 rng(7);
  const AeroInversionRatesInput<double> none{};
  int applicable = 0, compared = 0;
  double worst_ratio = 0;
  double worst_error[4] = {0, 0, 0, 0};        // passes 1..3, all applicable samples
  double worst_error_mild[4] = {0, 0, 0, 0};   // drag <= 30% of m|F| (delta <= 0.3)
  double worst_residual_mild[4] = {0, 0, 0, 0};
  for (int i = 0; i < 100000; ++i) {
    const Demand d = random_demand(rng);
    const AeroThrustInversion<double> exact = solve_aero_thrust_axis(m, d.F, d.v, Vec3<double>(d.F.normalized()));
    const AeroThrustInversion<double> one = approximate_aero_inversion(m, d.F, d.v, none, 1);
    ASSERT_TRUE(finite(one));
    const double b1 = first_order_pass_bound(m, d.F, d.v, one.angle, 1);
    if (b1 < 0) continue;
    ++applicable;
    if (exact.status != AeroInversionStatus::converged) continue;  // root beyond pi/2 (T < 0)
    ++compared;
    const double V2 = d.v.squaredNorm() + 1e-4;
    const double delta = m.drag.pressure_factor() * m.coefficient.cross_flow(m.drag.reynolds_per_speed() * std::sqrt(V2)) *
                         V2 / (m.mass * d.F.norm());
    for (int k = 1; k <= 3; ++k) {
      const AeroThrustInversion<double> a = approximate_aero_inversion(m, d.F, d.v, none, k);
      const double err = std::acos(std::clamp(a.direction.r3d.dot(exact.direction.r3d), -1.0, 1.0));
      const double bound = first_order_pass_bound(m, d.F, d.v, one.angle, k);
      ASSERT_LE(err, bound + 1e-7) << "sample " << i << " passes " << k;  // acos resolves ~1e-8
      if (bound > 1e-6) worst_ratio = std::max(worst_ratio, err / bound);
      worst_error[k] = std::max(worst_error[k], err);
      if (delta <= 0.3) {
        worst_error_mild[k] = std::max(worst_error_mild[k], err);
        worst_residual_mild[k] = std::max(worst_residual_mild[k], a.residual / d.F.norm());
      }
    }
  }
  EXPECT_GT(applicable, 50000);
  std::printf("[ approximate ] bound applies at %d of 1e5 demands (%d compared); max error/bound %.3f; "
              "max angle error [rad] passes 1,2,3: %.2e %.2e %.2e; with drag <= 0.3 m|F|: %.2e %.2e %.2e "
              "(relative residual %.2e %.2e %.2e)\n",
              applicable, compared, worst_ratio, worst_error[1], worst_error[2], worst_error[3], worst_error_mild[1],
              worst_error_mild[2], worst_error_mild[3], worst_residual_mild[1], worst_residual_mild[2],
              worst_residual_mild[3]);
}

struct Path {
  Vec3<double> F0, F1, F2, v0, v1, v2;
  Vec3<double> F(double t) const { return F0 + F1 * t + F2 * (t * t / 2); }
  Vec3<double> v(double t) const { return v0 + v1 * t + v2 * (t * t / 2); }
  AeroInversionRatesInput<double> rates() const { return {F1, F2, v1, v2}; }
};

Path random_path(std::mt19937_64& rng, double vmax) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Demand d = random_demand(rng, vmax);
  Path p;
  p.F0 = d.F;
  p.v0 = d.v;
  p.F1 = Vec3<double>(n(rng), n(rng), n(rng)) * 3.0;
  p.F2 = Vec3<double>(n(rng), n(rng), n(rng)) * 5.0;
  p.v1 = Vec3<double>(n(rng), n(rng), n(rng)) * 3.0;
  p.v2 = Vec3<double>(n(rng), n(rng), n(rng)) * 5.0;
  return p;
}

/// (c) rates against central differences of the solved root along a path.
template <class C>
void expect_rates_match_differences(const AeroInversionModel<double, C>& m, const char* what) {
  std::mt19937_64 rng(99);
  int checked = 0;
  double worst1 = 0, worst2 = 0;
  for (int i = 0; i < 400; ++i) {
    const Path p = random_path(rng, 15.0);
    const AeroThrustInversion<double> r = numerical_aero_inversion(m, p.F(0), p.v(0), p.rates(), Vec3<double>(p.F0.normalized()));
    if (!r.ok() || r.rates_singular) continue;
    const Vec3<double> warm = r.direction.r3d;
    auto at = [&](double t) {
      const AeroThrustInversion<double> s = solve_aero_thrust_axis(m, p.F(t), p.v(t), warm);
      EXPECT_TRUE(s.ok());
      return s;
    };
    // first: central difference (error ~ h^2 ~ 1e-10); second: Richardson-extrapolated second
    // differences at h and h/2 (error ~ h^4 ~ 1e-11 plus rounding 1e-14/h^2 ~ 1e-8)
    const double h1 = 1e-5, h2 = 2e-3;
    const auto a = at(h1), b = at(-h1), c = at(h2), e = at(-h2), c_half = at(h2 / 2), e_half = at(-h2 / 2);
    if (!a.ok() || !b.ok() || !c.ok() || !e.ok() || !c_half.ok() || !e_half.ok()) continue;
    ++checked;
    const Vec3<double> r_d = (a.direction.r3d - b.direction.r3d) / (2 * h1);
    const double k_d = (a.direction.k1 - b.direction.k1) / (2 * h1);
    auto second = [&](const auto& plus, const auto& minus, double h) {
      return std::make_pair(Vec3<double>((plus.direction.r3d - 2 * r.direction.r3d + minus.direction.r3d) / (h * h)),
                            (plus.direction.k1 - 2 * r.direction.k1 + minus.direction.k1) / (h * h));
    };
    const auto [rh, kh] = second(c, e, h2);
    const auto [rh2, kh2] = second(c_half, e_half, h2 / 2);
    const Vec3<double> r_dd = (4 * rh2 - rh) / 3;
    const double k_dd = (4 * kh2 - kh) / 3;
    const double s1 = 1 + r.direction.r3d_dot.norm() + std::abs(r.direction.k1_dot);
    const double s2 = 1 + r.direction.r3d_ddot.norm() + std::abs(r.k1_ddot) + s1 * s1;
    const double e1 = std::max((r_d - r.direction.r3d_dot).norm(), std::abs(k_d - r.direction.k1_dot)) / s1;
    const double e2 = std::max((r_dd - r.direction.r3d_ddot).norm(), std::abs(k_dd - r.k1_ddot)) / s2;
    worst1 = std::max(worst1, e1);
    worst2 = std::max(worst2, e2);
    EXPECT_LT(e1, 1e-6) << what << " sample " << i;
    EXPECT_LT(e2, 1e-4) << what << " sample " << i;  // differences; the autodiff test below is tight
  }
  EXPECT_GT(checked, 300) << what;
  std::printf("[ rates ] %s: %d paths, worst relative error vs central differences: first %.1e, second %.1e\n", what,
              checked, worst1, worst2);
}

TEST(AeroInversion, ImplicitFunctionRatesMatchCentralDifferencesOfTheRoot) {
  expect_rates_match_differences(cylinder_model<double>(), "first-order, Re from speed");
  expect_rates_match_differences(cylinder_model<double>(aero::ReynoldsVelocity::normal), "first-order, Re from normal");
  expect_rates_match_differences(cylinder_rbf_model(), "RBF network");
}

TEST(AeroInversion, ImplicitFunctionRatesAnnihilateTheResidualToSecondOrderUnderAutodiff) {
  // (k, r3)(t) = value + rate t + accel t^2/2 as second-order jets; the residual
  // k r3 + A(v(t), r3(t))/m - F(t), with A through normal_drag on nested AutoDiffScalar, must have
  // zero first and second derivatives at t = 0.
  const auto m = cylinder_model<double>();
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Path p = random_path(rng, 15.0);
    const AeroThrustInversion<double> r = numerical_aero_inversion(m, p.F(0), p.v(0), p.rates(), Vec3<double>(p.F0.normalized()));
    if (!r.ok() || r.rates_singular) continue;
    ++checked;
    Vec3<AD2> F, v, r3;
    for (int j = 0; j < 3; ++j) {
      F[j] = jet2(p.F0[j], p.F1[j], p.F2[j]);
      v[j] = jet2(p.v0[j], p.v1[j], p.v2[j]);
      r3[j] = jet2(r.direction.r3d[j], r.direction.r3d_dot[j], r.direction.r3d_ddot[j]);
    }
    const AD2 k = jet2(r.direction.k1, r.direction.k1_dot, r.k1_ddot);
    const Vec3<AD2> A = aero::normal_drag(m.drag, m.coefficient, v, r3);
    const double scale = 1 + r.direction.r3d_ddot.norm() + std::abs(r.k1_ddot) + p.F2.norm();
    for (int j = 0; j < 3; ++j) {
      const AD2 res = k * r3[j] + A[j] / AD2(m.mass) - F[j];
      EXPECT_NEAR(jet_value(res), 0.0, 1e-10);
      EXPECT_NEAR(jet_d1(res), 0.0, 1e-11 * scale) << "sample " << i;
      EXPECT_NEAR(jet_d2(res), 0.0, 1e-10 * scale) << "sample " << i;
    }
    // (6.15): in the plane basis the tangential block is diagonal with t.B t = -g', b.B b = k + (c/m) v.r3
    {
      const Vec3<double> f = p.F0.normalized();
      const Vec3<double> nh = (p.v0 - f * p.v0.dot(f)).normalized();
      const Vec3<double> t = nh * std::cos(r.angle) - f * std::sin(r.angle);
      const Vec3<double> b = cross(r.direction.r3d, t);
      const auto jet = aero::normal_drag_jet(m.drag, m.coefficient, p.v0, r.direction.r3d, aero::JetOrder::first);
      const Mat3<double> B = Mat3<double>::Identity() * r.direction.k1 + jet.d_r3 / m.mass;
      const double c = drag_gain(m.drag, m.coefficient, p.v0, r.direction.r3d) / m.mass;
      const double h = 1e-6;
      const double dg = (g_of(m, p.F0, p.v0, r.angle + h) - g_of(m, p.F0, p.v0, r.angle - h)) / (2 * h);
      const double sB = 1 + B.norm();
      EXPECT_NEAR(t.dot(B * b), 0.0, 1e-12 * sB);
      EXPECT_NEAR(b.dot(B * t), 0.0, 1e-12 * sB);
      EXPECT_NEAR(b.dot(B * b), r.direction.k1 + c * p.v0.dot(r.direction.r3d), 1e-12 * sB);
      EXPECT_NEAR(t.dot(B * t), -dg, 1e-6 * sB);
    }
    // and r3 stays on the sphere to second order
    EXPECT_NEAR(r.direction.r3d.dot(r.direction.r3d_dot), 0.0, 1e-13 * scale);
    EXPECT_NEAR(r.direction.r3d.dot(r.direction.r3d_ddot) + r.direction.r3d_dot.squaredNorm(), 0.0, 1e-12 * scale);
  }
  EXPECT_GT(checked, 250);
}

TEST(AeroInversion, ApproximateRatesAreThoseOfTheFrozenGainModel) {
  // (6.6): r3d(t) = normalise(F(t) + (c/m) v(t)) with c frozen at t = 0; check against central
  // differences of that closed form (an independent evaluation of the formula).
  const auto m = cylinder_model<double>();
  std::mt19937_64 rng(13);
  for (int i = 0; i < 200; ++i) {
    const Path p = random_path(rng, 15.0);
    for (int passes : {1, 2}) {
      const AeroThrustInversion<double> a = approximate_aero_inversion(m, p.F(0), p.v(0), p.rates(), passes);
      ASSERT_TRUE(a.ok());
      // the frozen gain: c of the last pass, at the previous pass's direction
      Vec3<double> r = p.F0.normalized();
      double c = 0;
      for (int j = 0; j < passes; ++j) {
        c = drag_gain(m.drag, m.coefficient, p.v0, r) / m.mass;
        r = (p.F0 + c * p.v0).normalized();
      }
      ASSERT_LT((r - a.direction.r3d).norm(), 1e-15);
      auto dir = [&](double t) { return Vec3<double>((p.F(t) + c * p.v(t)).normalized()); };
      const double h = 1e-4;
      const Vec3<double> d1 = (dir(h) - dir(-h)) / (2 * h);
      const Vec3<double> d2 = (dir(h) - 2 * dir(0) + dir(-h)) / (h * h);
      EXPECT_LT((d1 - a.direction.r3d_dot).norm(), 1e-7 * (1 + d1.norm()));
      EXPECT_LT((d2 - a.direction.r3d_ddot).norm(), 1e-4 * (1 + d2.norm()));
      EXPECT_NEAR(a.direction.k1, p.F0.dot(a.direction.r3d), 1e-14 * p.F0.norm());
    }
  }
}

void expect_bitwise(const DesiredThrustDirection<double>& a, const DesiredThrustDirection<double>& b, bool k1_too) {
  for (int j = 0; j < 3; ++j) {
    ASSERT_EQ(a.r3d[j], b.r3d[j]);
    ASSERT_EQ(a.r3d_dot[j], b.r3d_dot[j]);
    ASSERT_EQ(a.r3d_ddot[j], b.r3d_ddot[j]);
  }
  ASSERT_EQ(a.singular, b.singular);
  if (k1_too) {
    ASSERT_EQ(a.k1, b.k1);
    ASSERT_EQ(a.k1_dot, b.k1_dot);
  }
}

TEST(AeroInversion, ReducesExactlyToTheDragFreeInversionWhenTheModelIsOff) {
  auto off = cylinder_model<double>();
  off.enabled = false;
  auto still = cylinder_model<double>();
  still.drag.reference_area = 0.0;  // enabled, but A = 0 (zero density would give Re = 0)
  std::mt19937_64 rng(17);
  const double tol = kG * default_inversion_tolerance<double>();
  for (int i = 0; i < 5000; ++i) {
    const Path p = random_path(rng, 25.0);
    const DesiredThrustDirection<double> ref = invert_thrust_direction(p.F0, p.F1, p.F2, tol);
    expect_bitwise(approximate_aero_inversion(off, p.F0, p.v0, p.rates(), 2).direction, ref, true);
    expect_bitwise(numerical_aero_inversion(off, p.F0, p.v0, p.rates(), Vec3<double>(p.F0.normalized())).direction, ref, true);
    // zero density: the approximate inverse's direction and rates bit for bit, k1 = F.r3d to rounding
    const AeroThrustInversion<double> a = approximate_aero_inversion(still, p.F0, p.v0, p.rates(), 3);
    expect_bitwise(a.direction, ref, false);
    EXPECT_NEAR(a.direction.k1, ref.k1, 1e-15 * ref.k1);  // F.(F/|F|) against |F|
    // the numerical inverse with its implicit-function rates: equal to rounding
    const AeroThrustInversion<double> n = numerical_aero_inversion(still, p.F0, p.v0, p.rates(), Vec3<double>(p.F0.normalized()));
    ASSERT_TRUE(n.ok());
    const double s = 1 + ref.r3d_ddot.norm() + ref.r3d_dot.squaredNorm();
    EXPECT_LT((n.direction.r3d - ref.r3d).norm(), 1e-15);
    EXPECT_LT((n.direction.r3d_dot - ref.r3d_dot).norm(), 1e-14 * s);
    EXPECT_LT((n.direction.r3d_ddot - ref.r3d_ddot).norm(), 1e-13 * s);
    EXPECT_NEAR(n.direction.k1, ref.k1, 1e-14 * ref.k1);
    EXPECT_NEAR(n.direction.k1_dot, ref.k1_dot, 1e-13 * (1 + std::abs(ref.k1_dot)));
  }
  // and the drag-free singularity is reported the same way
  const Vec3<double> z = Vec3<double>::Zero();
  EXPECT_TRUE(numerical_aero_inversion(off, z, z, {}, Vec3<double>(Vec3<double>::UnitZ())).direction.singular);
  EXPECT_EQ(numerical_aero_inversion(still, z, z, {}, Vec3<double>(Vec3<double>::UnitZ())).status, AeroInversionStatus::singular);
}

TEST(AeroInversion, FailuresAreReportedNeverNaN) {
  const auto m = cylinder_model<double>();
  // 1. no root with T >= 0: a small thrust demand while descending at 20 m/s through the air
  {
    const Vec3<double> F(0, 0, 0.3 * kG), v(3, 0, -20);
    const AeroThrustInversion<double> r = numerical_aero_inversion(m, F, v, {}, Vec3<double>(Vec3<double>::UnitZ()));
    EXPECT_EQ(r.status, AeroInversionStatus::no_bracket);
    EXPECT_TRUE(finite(r));
    for (int k = 0; k <= 400; ++k) EXPECT_GT(g_of(m, F, v, 0.5 * kPi * k / 400), 0.0);  // the claim, scanned
  }
  // 2. the iteration cap: one Newton step from a wrong-sided warm start at 12 m/s of cross wind
  {
    const Vec3<double> F(0, 0, kG), v(12, 0, 0);
    AeroNewtonSettings<double> s;
    s.max_iterations = 1;
    const AeroThrustInversion<double> r = numerical_aero_inversion(m, F, v, {}, Vec3<double>(-1, 0, 1).normalized(), s);
    EXPECT_EQ(r.status, AeroInversionStatus::iteration_cap);
    EXPECT_EQ(r.iterations, 1);
    EXPECT_TRUE(finite(r));
    EXPECT_GT(r.residual, 1e-6);  // the fallback is not a root, and says so
    s.max_iterations = 30;
    EXPECT_TRUE(numerical_aero_inversion(m, F, v, {}, Vec3<double>(-1, 0, 1).normalized(), s).ok());
  }
  // 3. non-finite inputs
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Vec3<double> F(0, 0, kG), v(nan, 0, 0);
    for (const auto& r : {numerical_aero_inversion(m, F, v, {}, Vec3<double>(Vec3<double>::UnitZ())),
                          approximate_aero_inversion(m, F, v, {}, 2), numerical_aero_inversion(m, v, F, {}, Vec3<double>(Vec3<double>::UnitZ()))}) {
      EXPECT_EQ(r.status, AeroInversionStatus::singular);
      EXPECT_TRUE(r.direction.singular);
      EXPECT_TRUE(finite(r));
    }
  }
}

TEST(AeroInversion, FloatAgreesWithDouble) {
  const auto md = cylinder_model<double>();
  const auto mf = cylinder_model<float>();
  std::mt19937_64 rng(23);
  int compared = 0;
  double worst_angle = 0, worst_k = 0, worst_rate = 0;
  for (int i = 0; i < 10000; ++i) {
    const Path p = random_path(rng, 15.0);
    const AeroThrustInversion<double> d = numerical_aero_inversion(md, p.F0, p.v0, p.rates(), Vec3<double>(p.F0.normalized()));
    const AeroInversionRatesInput<float> rf{p.F1.cast<float>(), p.F2.cast<float>(), p.v1.cast<float>(), p.v2.cast<float>()};
    const AeroThrustInversion<float> f =
        numerical_aero_inversion(mf, Vec3<float>(p.F0.cast<float>()), Vec3<float>(p.v0.cast<float>()), rf,
                                 Vec3<float>(p.F0.normalized().cast<float>()));
    if (!d.ok() || d.rates_singular) continue;
    // conditioning: the float answer moves by ~ u / |g'| with |g'| = T + t.A_r3 t / m
    if (std::abs(d.direction.k1) < 0.2 * kG) continue;
    ASSERT_TRUE(f.ok()) << "sample " << i << " " << to_string(f.status);
    ++compared;
    EXPECT_LE(double(f.residual), 1e-5 * p.F0.norm());
    const double ang = (f.direction.r3d.cast<double>() - d.direction.r3d).norm();
    const double dk = std::abs(double(f.direction.k1) - d.direction.k1) / d.direction.k1;
    const double s = 1 + d.direction.r3d_dot.norm();
    const double dr = (f.direction.r3d_dot.cast<double>() - d.direction.r3d_dot).norm() / s;
    worst_angle = std::max(worst_angle, ang);
    worst_k = std::max(worst_k, dk);
    worst_rate = std::max(worst_rate, dr);
    // the float root is accepted at |g| <= 64 u_f max(|F|, 1); it moves the angle by that over
    // |g'| = k + t.A_r3 t/m ~ k (and k by |F| times the angle). |g'| ~ k is an estimate, not a
    // bound (the drag term can lower |g'|), so the factor is 4: clang's float code (the sanitizer
    // build) reached 1.8x of 2 * accept at 3 of ~10^4 samples; g++ stays inside 2x.
    const double accept = 64 * double(std::numeric_limits<float>::epsilon()) * std::max(p.F0.norm(), 1.0) / d.direction.k1;
    EXPECT_LT(ang, 4 * accept + 1e-6) << "sample " << i;
    EXPECT_LT(dk, 4 * accept * p.F0.norm() / d.direction.k1 + 1e-6) << "sample " << i;
    EXPECT_LT(dr, 1e-3) << "sample " << i;
    // the approximate inverse too
    const auto ad = approximate_aero_inversion(md, p.F0, p.v0, p.rates(), 2);
    const auto af = approximate_aero_inversion(mf, Vec3<float>(p.F0.cast<float>()), Vec3<float>(p.v0.cast<float>()), rf, 2);
    EXPECT_LT((af.direction.r3d.cast<double>() - ad.direction.r3d).norm(), 1e-5);
  }
  EXPECT_GT(compared, 8000);
  std::printf("[ float ] %d demands: max |r3d_f - r3d_d| %.1e, max rel k %.1e, max rel r3d' %.1e\n", compared,
              worst_angle, worst_k, worst_rate);
}

// ---- closed loop: the cylinder-wind case of scenarios/chapter5/cylinder_wind.yaml ----------------
using WindPlant = aero::AeroVtol6<double, aero::FirstOrderAeroModel<double>>;
using WindLaw = NonNegativeThrustLaw<double, ModifiedThrustLaw<double>>;
using WindVC = PlainVirtualControl6<double>;
using WindAtt = SphereAttitudeBackstepping<double>;
using DragFreeCascade = Cascade6Controller<double, WindVC, WindLaw, WindAtt>;
using AeroCascade = AeroCascade6Controller<double, WindVC, WindLaw, WindAtt, aero::FirstOrderAeroModel<double>>;
static_assert(ControllerFor<AeroCascade, RigidBodyPlant<WindPlant>>);

SymmetricVtolParams<double> wind_vehicle() {
  SymmetricVtolParams<double> p;  // the scenario's: m 2, Ixx 0.05, Izz 0.03, l 0.2
  p.mass = 2.0;
  p.gravity = kG;
  p.Ixx = 0.05;
  p.Izz = 0.03;
  p.eccentricity = 0.2;
  return p;
}

WindPlant wind_plant(const Vec3<double>& wind) {
  WindPlant p;
  p.params = general_params(wind_vehicle());
  p.aero_enabled = true;
  p.drag = aero::cylinder_drag_params<double>();
  p.coefficient = aero::cylinder_first_order_model<double>();
  p.wind = wind;
  return p;
}

template <class K>
void configure_cascade(K& k) {
  k.vehicle = wind_vehicle();
  k.virtual_control.gains = TranslationalGains6<double>{1, 2, 1, 2};
  k.attitude.d1 = 4;
  k.attitude.d2 = 4;
}

AeroCascade aero_cascade(const WindPlant& plant, AeroInversionMethod method, bool enabled = true) {
  AeroCascade k;
  configure_cascade(k);
  k.aero.enabled = enabled;
  k.aero.mass = plant.params.mass;
  k.aero.drag = plant.drag;
  k.aero.coefficient = plant.coefficient;
  k.wind = plant.wind;
  k.method = method;
  return k;
}

TEST(AeroCascade6, WithTheModelOffItIsTheDragFreeCascadeBitForBit) {
  const WindPlant plant = wind_plant(Vec3<double>(8, 0, 0));
  DragFreeCascade k0;
  configure_cascade(k0);
  std::mt19937_64 rng(31);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto method : {AeroInversionMethod::approximate, AeroInversionMethod::numerical}) {
    const AeroCascade k1 = aero_cascade(plant, method, false);
    for (int i = 0; i < 500; ++i) {
      RigidBodyState<double> s;
      s.position = Vec3<double>(n(rng), n(rng), n(rng)) * 3.0;
      s.velocity = Vec3<double>(n(rng), n(rng), n(rng)) * 3.0;
      const Vec3<double> q = random_unit(rng) * std::sin(0.5 * std::abs(n(rng)));
      s.attitude = Quaternion<double>{std::sqrt(1 - q.squaredNorm()), q.x(), q.y(), q.z()};
      s.body_rate = Vec3<double>(n(rng), n(rng), n(rng));
      const auto a = k0.compute(s, {}, 0.0);
      const auto b = k1.compute(s, {}, 0.0);
      ASSERT_EQ(a.input.thrust, b.input.thrust);
      for (int j = 0; j < 3; ++j) ASSERT_EQ(a.input.torque[j], b.input.torque[j]);
    }
  }
}

struct WindRun {
  RunStatus status{RunStatus::ok};
  double offset = 0, speed = 0, attitude_error = 0, psi = 0, max_psi_late = 0, max_error_late = 0,
         max_attitude_error_late = 0, final_mu = 0, settle_time = 0;
  int inversion_failures = 0, samples = 0;
  double max_iterations = 0;
};

template <class K>
WindRun fly_in_wind(const WindPlant& plant, const K& controller, const ReferenceTrajectory<double>& ref = {},
                    double duration = 30.0, double late = 20.0, const RigidBodyState<double>* start = nullptr) {
  Vtol6ClosedLoop<K, WindPlant> loop;  // RigidBodyPlant<WindPlant>: the aero plant with the metrics
  static_cast<WindPlant&>(loop.plant) = plant;
  loop.plant.control_point_offset = controller.offset();  // the plant's cost_mu at the control point
  loop.controller = controller;
  loop.controller.reference = ref;
  RigidBodyState<double> s0;
  s0.position = Vec3<double>(0, 0, -controller.offset());  // the control point at the set-point, upright at rest
  auto x = loop.initial_state(start ? *start : s0);
  SimulationOptions o;
  o.duration = duration;
  o.sample_period = 0.05;
  WindRun r;
  auto on_sample = [&](double t, const auto& xs, const typename K::Output& out) {
    if (t >= late) {
      const RigidBodyState<double> st = decltype(loop)::plant_state(xs);
      const auto err = loop.controller.tracking_error(st, rotation_matrix(st.attitude), loop.controller.reference.jet(t));
      r.max_error_late = std::max(r.max_error_late, err.e.norm());
      r.max_attitude_error_late = std::max(r.max_attitude_error_late, out.diag.attitude.error_angle);
    }
    ++r.samples;
    if (out.mu_norm >= 0.05) r.settle_time = t + 0.05;  // |mu| < 0.05 from then on
    if constexpr (requires { out.inversion_status; }) {
      if (out.inversion_status != AeroInversionStatus::converged) ++r.inversion_failures;
      r.max_iterations = std::max(r.max_iterations, double(out.inversion_iterations));
    }
    if (t >= late) r.max_psi_late = std::max(r.max_psi_late, out.diag.psi_norm);
  };
  r.status = simulate(loop, x, o, on_sample, [](double, const auto&, const auto&) {}).status;
  const RigidBodyState<double> s = decltype(loop)::plant_state(x);
  const auto e = loop.controller.tracking_error(s, rotation_matrix(s.attitude), loop.controller.reference.jet(duration));
  r.offset = e.e.norm();
  r.final_mu = std::sqrt(e.e.squaredNorm() + e.e_dot.squaredNorm());
  r.speed = e.e_dot.norm();
  const auto out = loop.control(duration, x);
  r.attitude_error = out.diag.attitude.error_angle;
  r.psi = out.diag.psi_norm;
  return r;
}

TEST(AeroCascade6, CylinderWindTracksWithNoStandingOffset) {
  const WindPlant plant = wind_plant(Vec3<double>(8, 0, 0));
  DragFreeCascade k0;
  configure_cascade(k0);
  const WindRun free = fly_in_wind(plant, k0);
  const WindRun exact = fly_in_wind(plant, aero_cascade(plant, AeroInversionMethod::numerical));
  const WindRun approx = fly_in_wind(plant, aero_cascade(plant, AeroInversionMethod::approximate));
  for (const auto* r : {&free, &exact, &approx}) ASSERT_EQ(r->status, RunStatus::ok);
  std::printf("[ wind ] at 30 s: drag-free offset %.3f m, attitude error %.3f rad; numerical: offset %.2e m, speed %.2e m/s, "
              "attitude error %.2e rad, |psi| %.2e (max after 20 s %.2e), %d/%d samples not converged, max %g "
              "iterations; approximate (2 passes): offset %.3e m, attitude error %.2e rad, |psi| %.2e\n",
              free.offset, free.attitude_error, exact.offset, exact.speed, exact.attitude_error, exact.psi,
              exact.max_psi_late, exact.inversion_failures, exact.samples, exact.max_iterations, approx.offset,
              approx.attitude_error, approx.psi);
  // the baseline: the documented standing offset of the drag-free cascade (7.7 m, 0.52 rad)
  EXPECT_GT(free.offset, 5.0);
  EXPECT_GT(free.attitude_error, 0.3);
  // the aero cascade with the exact (numerical) inverse: at the set-point, attitude on its demand, psi = 0
  EXPECT_LT(exact.offset, 1e-3);
  EXPECT_LT(exact.speed, 1e-3);
  EXPECT_LT(exact.attitude_error, 1e-3);
  EXPECT_LT(exact.psi, 1e-3);
  EXPECT_EQ(exact.inversion_failures, 0);
  // the approximate inverse leaves the offset its angle error implies (measured, bounded loosely here)
  EXPECT_LT(approx.offset, 0.05 * free.offset);
}

TEST(AeroCascade6, ClimbingHelixAt10MetresPerSecondWithAndWithoutWind) {
  // radius 20 m at 0.5 rad/s (10 m/s, drag about 45% of the weight in still air), climbing 1 m/s,
  // from rest at its start point. Steady circling turns the thrust axis (Omega != 0), so the
  // thesis's (2.71) v' ~ sigma' in the feed-forward is no longer exact: a small residual error is
  // expected from the numerical inverse, none from the drag model itself.
  ReferenceTrajectory<double> helix;
  helix.kind = ReferenceKind::helix;
  helix.radius = 20.0;
  helix.rate = 0.5;
  helix.climb = 1.0;
  helix.centre = Vec3<double>(-20.0, 0.0, 0.0);
  for (const Vec3<double>& wind : {Vec3<double>(0, 0, 0), Vec3<double>(4, 0, 0)}) {
    const WindPlant plant = wind_plant(wind);
    DragFreeCascade k0;
    configure_cascade(k0);
    const WindRun free = fly_in_wind(plant, k0, helix, 40.0, 30.0);
    const WindRun exact = fly_in_wind(plant, aero_cascade(plant, AeroInversionMethod::numerical), helix, 40.0, 30.0);
    const WindRun approx = fly_in_wind(plant, aero_cascade(plant, AeroInversionMethod::approximate), helix, 40.0, 30.0);
    for (const auto* r : {&free, &exact, &approx}) ASSERT_EQ(r->status, RunStatus::ok);
    std::printf("[ helix ] wind %.0f m/s, max |e| over 30-40 s: drag-free %.3f m (attitude %.3f rad), numerical %.2e m "
                "(attitude %.2e rad, |psi| %.2e, %d/%d not converged), approximate %.2e m\n",
                wind.norm(), free.max_error_late, free.max_attitude_error_late, exact.max_error_late,
                exact.max_attitude_error_late, exact.max_psi_late, exact.inversion_failures, exact.samples,
                approx.max_error_late);
    EXPECT_GT(free.max_error_late, 1.0);
    EXPECT_LT(exact.max_error_late, 0.02 * free.max_error_late);
    EXPECT_LT(approx.max_error_late, 0.1 * free.max_error_late);
    EXPECT_EQ(exact.inversion_failures, 0);
  }
}

TEST(AeroCascade6, ModelAccelerationIsThePlantsControlPointAcceleration) {
  // The controller's a = psi + a_d against the plant's sigma' = v' + c r3'', r3'' = R (Omega' x ez +
  // Omega x (Omega x ez)), from AeroVtol6::derivative with the commanded inputs, at random states with
  // wz = 0 (the yaw-rate term of sigma' is not modelled, as in Chapter 5). Exact at the value level:
  // the drag is evaluated at the CG airspeed the plant uses (docs/chapter6.md section 2).
  const WindPlant plant = wind_plant(Vec3<double>(3, -2, 0.5));
  std::mt19937_64 rng(41);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto method : {AeroInversionMethod::approximate, AeroInversionMethod::numerical}) {
    const AeroCascade k = aero_cascade(plant, method);
    const double c = k.offset();
    double worst = 0;
    for (int i = 0; i < 500; ++i) {
      RigidBodyState<double> s;
      s.position = Vec3<double>(n(rng), n(rng), n(rng)) * 3.0;
      s.velocity = Vec3<double>(n(rng), n(rng), n(rng)) * 5.0;
      const Vec3<double> q = random_unit(rng) * std::sin(0.5 * std::abs(n(rng)));
      s.attitude = Quaternion<double>{std::sqrt(1 - q.squaredNorm()), q.x(), q.y(), q.z()};
      s.body_rate = Vec3<double>(n(rng), n(rng), 0.0);
      const Mat3<double> R = rotation_matrix(s.attitude);
      const auto out = k.compute(s, R, {}, 0.0);
      const RigidBodyState<double> d = plant.derivative(s, out.input, R);
      const Vec3<double> ez = Vec3<double>::UnitZ();
      const Vec3<double> r3_ddot = R * (cross(d.body_rate, ez) + cross(s.body_rate, cross(s.body_rate, ez)));
      const Vec3<double> sigma_dot = d.velocity + r3_ddot * c;
      const Vec3<double> a_model = out.diag.psi + out.diag.a_d;
      worst = std::max(worst, (sigma_dot - a_model).norm());
      ASSERT_LT((sigma_dot - a_model).norm(), 1e-11 * (1 + sigma_dot.norm())) << "state " << i;
      // and the modelled drag is the plant's (normal_drag_jet against normal_drag: rounding apart)
      const Vec3<double> A = plant.aero_force(s, R);
      ASSERT_LT((out.drag - A).norm(), 1e-13 * (1 + A.norm()));
    }
    std::printf("[ model ] %s: max |sigma'_plant - a_model| = %.1e m/s^2 at 500 states\n",
                method == AeroInversionMethod::numerical ? "numerical" : "approximate", worst);
  }
}

TEST(AeroCascade6, HardStartsInTheWindRunByRun) {
  // The five Chapter 5 hard starts (scenarios/chapter5/hard_starts.yaml: nearly inverted, exactly
  // inverted at rest, 15 m away and moving, body rates (8, -6, 0) rad/s, a 5 rad/s yaw spin) on the
  // cylinder vehicle in the 8 m/s wind, 40 s. Nothing here is proven global; this records, run by run,
  // whether each design recovers, and fails if a run ends in a non-finite or failed status, or if a
  // design that recovered here (|mu| < 1e-3 at 40 s) stops doing so.
  struct Start {
    Vec3<double> lambda, sigma, omega;
    double roll, pitch, yaw;
  };
  const Start starts[] = {
      {{0.3, -0.2, -1.0}, {0, 0, 0}, {0, 0, 0}, 3.1, 0.02, 0},
      {{0, 0, -1.0}, {0, 0, 0}, {0, 0, 0}, kPi, 0, 0},
      {{12, -9, 4}, {-3, 2, 1}, {0, 0, 0}, 0, 0, 0},
      {{0.5, 0.5, 0}, {1, -1, 0.5}, {8, -6, 0}, 0.4, -0.2, 1.0},
      {{0.5, -0.5, 0.5}, {0, 0, 0}, {1, 1, 5}, 1.0, 0.5, 0},
  };
  const WindPlant plant = wind_plant(Vec3<double>(8, 0, 0));
  DragFreeCascade k0;
  configure_cascade(k0);
  const AeroCascade kn = aero_cascade(plant, AeroInversionMethod::numerical);
  const AeroCascade ka = aero_cascade(plant, AeroInversionMethod::approximate);
  int recovered_numerical = 0, recovered_approximate = 0;
  for (int i = 0; i < 5; ++i) {
    const Start& st = starts[i];
    ControlPoint6<double> p;
    p.lambda = st.lambda;
    p.sigma = st.sigma;
    const Quaternion<double> q = quaternion_from_euler(EulerAngles<double>{st.roll, st.pitch, st.yaw});
    const RigidBodyState<double> s0 = cg_from_control_point(p, q, st.omega, k0.offset());
    const WindRun f = fly_in_wind(plant, k0, {}, 40.0, 30.0, &s0);
    const WindRun n = fly_in_wind(plant, kn, {}, 40.0, 30.0, &s0);
    const WindRun a = fly_in_wind(plant, ka, {}, 40.0, 30.0, &s0);
    std::printf("[ hard start %d ] drag-free: %s, |mu(40)| %.2e, offset %.2f m | numerical: %s, |mu(40)| %.2e, settled %.1f s, "
                "%d/%d samples not converged | approximate: %s, |mu(40)| %.2e, settled %.1f s\n",
                i, to_string(f.status), f.final_mu, f.offset, to_string(n.status), n.final_mu, n.settle_time,
                n.inversion_failures, n.samples, to_string(a.status), a.final_mu, a.settle_time);
    for (const WindRun* r : {&f, &n, &a}) {
      EXPECT_EQ(r->status, RunStatus::ok) << "start " << i;
      EXPECT_TRUE(std::isfinite(r->final_mu)) << "start " << i;
    }
    recovered_numerical += n.final_mu < 1e-3;
    recovered_approximate += a.final_mu < 5e-2;
  }
  std::printf("[ hard starts ] recovered to the set-point: numerical %d/5, approximate (within 5 cm) %d/5\n",
              recovered_numerical, recovered_approximate);
  EXPECT_EQ(recovered_numerical, 5);
  EXPECT_EQ(recovered_approximate, 5);
}

/// The controller's CN scaled by a constant (the +-20% model-mismatch case of the issue).
struct ScaledFirstOrder {
  aero::FirstOrderAeroModel<double> model;
  double scale = 1.0;
  template <class T>
  T normal(const T& re, const T& s) const noexcept {
    return model.normal(re, s) * T(scale);
  }
  aero::CoefficientJet<double> normal_jet(double re, double s, aero::JetOrder order = aero::JetOrder::second) const noexcept {
    aero::CoefficientJet<double> j = model.normal_jet(re, s, order);
    for (double* x : {&j.value, &j.d_re, &j.d_s, &j.d_re_re, &j.d_re_s, &j.d_s_s}) *x *= scale;
    return j;
  }
};

TEST(AeroCascade6, CylinderWindWithTheControllersDragOff20Percent) {
  // The controller's CN is 0.8 or 1.2 times the plant's. The force error alone would leave about
  // 0.2 x 5.6 N / (2 kg x 1 s^-2) = 0.56 m; measured are 1.1-1.5 m with a standing attitude error of
  // 0.06-0.09 rad, because (as for the drag-free cascade) the modelled acceleration a != 0 at the
  // plant's equilibrium also corrupts the feed-forward a_d' = -C1 e' - C2 (a - ...), so r3d' != 0 there.
  // Against the drag-free 7.96 m this is still a factor 5-7.
  using Mismatched = AeroCascade6Controller<double, WindVC, WindLaw, WindAtt, ScaledFirstOrder>;
  const WindPlant plant = wind_plant(Vec3<double>(8, 0, 0));
  DragFreeCascade k0;
  configure_cascade(k0);
  const WindRun free = fly_in_wind(plant, k0);
  for (double scale : {0.8, 1.2}) {
    for (auto method : {AeroInversionMethod::numerical, AeroInversionMethod::approximate}) {
      Mismatched k;
      configure_cascade(k);
      k.aero.enabled = true;
      k.aero.mass = plant.params.mass;
      k.aero.drag = plant.drag;
      k.aero.coefficient = ScaledFirstOrder{plant.coefficient, scale};
      k.wind = plant.wind;
      k.method = method;
      const WindRun r = fly_in_wind(plant, k);
      ASSERT_EQ(r.status, RunStatus::ok);
      std::printf("[ mismatch ] CN x %.1f, %s: offset at 30 s %.3f m (drag-free %.3f m), attitude error %.1e rad\n", scale,
                  method == AeroInversionMethod::numerical ? "numerical" : "approximate", r.offset, free.offset,
                  r.attitude_error);
      EXPECT_LT(r.offset, 0.25 * free.offset);
      EXPECT_GT(r.offset, 0.1);  // a model error does leave an offset (no integral action)
      EXPECT_EQ(r.inversion_failures, 0);
    }
  }
}

}  // namespace
