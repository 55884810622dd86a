// The virtual controls of Chapter 4 as parts of the cascade: plain (4.2), saturated (4.14) and
// with added dynamics (4.18)-(4.23), (4.44)-(4.45).
//
//   1. derivatives: the saturation functions' phi', phi'' against finite differences and closed
//      forms; the saturated and dynamic parts' `rate` / `accel` against second-order automatic
//      differentiation of their `value` along the flow (lambda' = sigma, sigma' = a, a' = a_dot,
//      delta'' from (4.22) with F written by the test); the same identities by finite differences
//      of dense closed-loop trajectories, away from the switches of F;
//   2. the closed-loop structure for every virtual control x thrust law: zeta1 = theta - k2 is the
//      closed-form solution of zeta1'' = -d1 zeta1 - d2 zeta1', and a - a_d_bar = psi;
//   3. the force F of (4.23): support, continuity at the c0 g circle, h2 . a_d_bar' = 0, the
//      magnitude (4.44) and the divergence of its integral, the degenerate points a_d_bar' = 0 and
//      the switching surface, and the Filippov (sliding) value of the thesis profile.
// Expected values are computed by the test from the thesis formulas, by AD of the code's *values*
// (never of its derivative expressions), or by finite differences; each check says which.
// Tolerances leave a margin of 10x or more over what was measured when the test was written
// (printed as "[ measured ]" lines).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "vtolkit/control/any_virtual_control.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test;

using V2 = Vec2<double>;

template <class S>
using Cascade4 = CascadeController<S, AnyVirtualControl<S>, AnyThrustLaw<S>>;
using Loop4 = PvtolClosedLoop<Cascade4<double>>;

void measured(const std::string& what, double value, double bound) {
  std::printf("[ measured ] %-62s %.4g  (bound %.3g)\n", what.c_str(), value, bound);
}

// ---- the virtual controls under test ------------------------------------------------------------
enum class Part { plain, sat_tanh, sat_algebraic, sat_arctan, dyn_thesis, dyn_raw, dyn_none, dyn_inverse };

const char* part_name(Part p) {
  switch (p) {
    case Part::plain: return "plain";
    case Part::sat_tanh: return "saturated-tanh";
    case Part::sat_algebraic: return "saturated-algebraic";
    case Part::sat_arctan: return "saturated-arctan";
    case Part::dyn_thesis: return "dynamic-thesis";
    case Part::dyn_raw: return "dynamic-thesis-raw";
    case Part::dyn_none: return "dynamic-no-deflection";
    case Part::dyn_inverse: return "dynamic-inverse-repulsion";
  }
  return "?";
}
bool is_saturated(Part p) {
  return p == Part::sat_tanh || p == Part::sat_algebraic || p == Part::sat_arctan;
}
bool is_dynamic(Part p) { return !is_saturated(p) && p != Part::plain; }

SaturationKind saturation_of(Part p) {
  return p == Part::sat_algebraic ? SaturationKind::algebraic
         : p == Part::sat_arctan  ? SaturationKind::arctan
                                  : SaturationKind::tanh;
}

/// Thesis values (section 4.3.3.1): b0 = 0.5, c0 = 0.8, D1 = 100, D2 = 20, K = 50, g = 1.
template <class S>
DynamicVirtualControl<S> make_dynamic(Part p) {
  DynamicVirtualControl<S> d;
  if (p == Part::dyn_raw) d.deflection = DeflectionProfile::thesis_raw;
  if (p == Part::dyn_none) d.deflection = DeflectionProfile::none;
  if (p == Part::dyn_inverse) d.repulsion = RepulsionProfile::inverse;
  return d;
}

template <class S>
AnyVirtualControl<S> make_part(Part p) {
  AnyVirtualControl<S> v;
  if (is_saturated(p)) {
    SaturatedVirtualControl<S> s;
    s.saturation = saturation_of(p);
    v.part = s;
  } else if (is_dynamic(p)) {
    v.part = make_dynamic<S>(p);
  }
  return v;
}

Loop4 make_loop4(Part p, const LawSpec& law) {
  Loop4 l;
  l.controller.virtual_control = make_part<double>(p);
  l.controller.thrust_law = make_law<double>(law);
  return l;
}

struct Sample4 {
  double t;
  Loop4::State x;
  Loop4::Output out;
};
struct Traj4 {
  SimulationReport report;
  std::vector<Sample4> samples;
};

Traj4 run4(const Loop4& loop, const PvtolState<double>& cg0, const SimulationOptions& o) {
  Traj4 tr;
  auto x = loop.initial_state(cg0);
  tr.report = simulate(
      loop, x, o,
      [&](double t, const Loop4::State& xs, const Loop4::Output& out) {
        tr.samples.push_back({t, xs, out});
      },
      [](double, const Loop4::State&, const Loop4::Output&) {});
  return tr;
}

/// Fig. 4.2: lambda(0) = (-1.285, 1.285), at rest, upright (eps = 0: CG = control point).
PvtolState<double> fig42_state(double scale = 1.0, double rotation = 0.0) {
  PvtolState<double> s;
  const double c = std::cos(rotation), sn = std::sin(rotation);
  s.x = scale * (-1.285 * c - 1.285 * sn);
  s.y = scale * (-1.285 * sn + 1.285 * c);
  return s;
}

// ---- the test's own Chapter 4 formulas -------------------------------------------------------
constexpr double kG = 1.0, kC0 = 0.8, kD1 = 100, kD2 = 20, kK = 50, kB0 = 0.5;
const V2 kGVec(0.0, -kG);

/// -C1 p - C2 v with the thesis gains c11 = c21 = 1, c12 = c22 = 2 (4.2), (4.9), (4.10).
V2 lin(const V2& p, const V2& v) { return -p - 2.0 * v; }

/// f of (4.44) in its factored form (1/s)(1 - s/(c0 g))^2, or the inverse profile 1/s - 1/(c0 g).
double f_expected(double s, bool inverse, double r = kC0 * kG) {
  return inverse ? 1.0 / s - 1.0 / r : (1.0 / s) * (1.0 - s / r) * (1.0 - s / r);
}

/// F of (4.23) with h2 of (4.45) taken literally (sign(0) = 0, h2 = 0 at a_d_bar' = 0), or h2 = 0.
V2 force_expected(const V2& value, const V2& rate, bool deflect, bool inverse = false) {
  const V2 e = value - kGVec;
  const double n = e.norm();
  if (n >= kC0 * kG) return V2::Zero();
  const double f = f_expected(n, inverse);
  V2 h = e / n;  // h1
  const double vn = rate.norm();
  if (deflect && vn > 0) {
    const V2 jv = V2(rate.y(), -rate.x()) / vn;  // [0 1; -1 0] a_d_bar' / |a_d_bar'|
    const double s = e.dot(jv);
    h += kK * (s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0)) * jv;
  }
  return h * f;
}

/// Control-point acceleration a = sigma' from the plant (2.24) and its time derivative
/// a' = d/dt (-u1 sin theta, u1 cos theta) = u1' r(theta) + u1 omega r'(theta), with u1' the
/// controller's u1_bar' (checked against AD in derivative_test). eps = 0 throughout.
struct Kinematics {
  V2 a, a_dot;
};
Kinematics kinematics(const Loop4& loop, const Loop4::State& x, const Loop4::Output& out) {
  const PvtolState<double> cg = Loop4::plant_state(x);
  const PvtolState<double> f = loop.plant.derivative(cg, {out.u1, out.u2});
  const double c = std::cos(cg.theta), s = std::sin(cg.theta);
  const double u = out.diag.u1_bar, ud = out.diag.u1_bar_dot;
  return {V2(f.vx, f.vy), V2(-s, c) * ud + V2(-c, -s) * (u * cg.omega)};
}

// The parts' defaults are the thesis's values (section 4.3.3.1, docs/thesis-errata.md#conventions): b0 = 0.5 with tanh,
// c0 = 0.8, D1 = 100, D2 = 20, K = 50, f of (4.44), h2 of (4.45), g = 1 - and the thesis constants
// used by this test's own formulas are the same numbers.
TEST(VirtualControlDefaults, AreTheThesisValues) {
  const SaturatedVirtualControl<double> sat;
  EXPECT_EQ(sat.b0, kB0);
  EXPECT_EQ(sat.saturation, SaturationKind::tanh);
  const DynamicVirtualControl<double> dyn;
  EXPECT_EQ(dyn.gravity, kG);
  EXPECT_EQ(dyn.c0, kC0);
  EXPECT_EQ(dyn.D1, kD1);
  EXPECT_EQ(dyn.D2, kD2);
  EXPECT_EQ(dyn.K, kK);
  EXPECT_EQ(dyn.repulsion, RepulsionProfile::thesis);
  EXPECT_EQ(dyn.deflection, DeflectionProfile::thesis);
  const TranslationalGains<double> g;
  EXPECT_EQ(lin(V2(1, 0), V2(0, 0)), g.apply(V2(1, 0), V2(0, 0)));
  EXPECT_EQ(lin(V2(0, 1), V2(0, 1)), g.apply(V2(0, 1), V2(0, 1)));
}

// ================================================================================================
// 1. Derivatives
// ================================================================================================

// phi, phi', phi'' of the three saturations on a grid s in [-8, 8]:
//  * phi against the closed forms tanh s, s/sqrt(1+s^2), (2/pi) atan(pi s/2) evaluated by the test;
//  * phi' against the central difference (phi(s+h) - phi(s-h))/2h, h = 1e-5 (truncation
//    h^2 |phi'''|/6 < 1e-10, rounding 1e-16/h = 1e-11), tolerance 1e-8;
//  * phi'' against the central difference of phi' (same h) and against the second difference of
//    phi (h = 1e-4: truncation < 1e-8, rounding 4e-16/h^2 = 4e-8), tolerance 1e-6;
//  * the defining properties of a smooth saturation (section 4.3.1): odd, phi(0) = 0, phi'(0) = 1,
//    strictly increasing, |phi| < 1.
TEST(VirtualControlSaturation, JetIsTheFunctionAndItsFirstTwoDerivatives) {
  const double pi = kPiD;
  struct Kind {
    SaturationKind kind;
    const char* name;
    std::function<double(double)> phi;
  };
  const Kind kinds[] = {
      {SaturationKind::tanh, "tanh", [](double s) { return std::tanh(s); }},
      {SaturationKind::algebraic, "algebraic", [](double s) { return s / std::sqrt(1 + s * s); }},
      {SaturationKind::arctan, "arctan",
       [pi](double s) { return (2 / pi) * std::atan(pi * s / 2); }}};
  for (const Kind& k : kinds) {
    SCOPED_TRACE(k.name);
    const SaturationJet<double> j0 = saturation_jet(k.kind, 0.0);
    EXPECT_EQ(j0.value, 0.0);
    EXPECT_NEAR(j0.d1, 1.0, 1e-15);
    EXPECT_NEAR(j0.d2, 0.0, 1e-15);
    double worst_d1 = 0, worst_d2 = 0, prev = -2;
    for (int i = -512; i <= 512; ++i) {
      const double s = i / 64.0;
      const SaturationJet<double> j = saturation_jet(k.kind, s);
      EXPECT_NEAR(j.value, k.phi(s), 1e-15) << "s=" << s;
      EXPECT_LT(std::abs(j.value), 1.0);
      EXPECT_GT(j.value, prev) << "not increasing at s=" << s;
      prev = j.value;
      EXPECT_EQ(saturation_jet(k.kind, -s).value, -j.value);  // odd
      EXPECT_GT(j.d1, 0.0);
      auto val = [&](double x) { return saturation_jet(k.kind, x).value; };
      auto d1 = [&](double x) { return saturation_jet(k.kind, x).d1; };
      const double h = 1e-5, H = 1e-4;
      const double fd1 = (val(s + h) - val(s - h)) / (2 * h);
      const double fd2 = (d1(s + h) - d1(s - h)) / (2 * h);
      const double fd2b = (val(s + H) - 2 * val(s) + val(s - H)) / (H * H);
      EXPECT_NEAR(j.d1, fd1, 1e-8) << "s=" << s;
      EXPECT_NEAR(j.d2, fd2, 1e-8) << "s=" << s;
      EXPECT_NEAR(j.d2, fd2b, 1e-6) << "s=" << s;
      worst_d1 = std::max(worst_d1, std::abs(j.d1 - fd1));
      worst_d2 = std::max(worst_d2, std::abs(j.d2 - fd2b));
    }
    measured(std::string(k.name) + ": max |phi' - FD|", worst_d1, 1e-8);
    measured(std::string(k.name) + ": max |phi'' - second difference|", worst_d2, 1e-6);
  }
}

// Saturated part (4.14): along the flow lambda' = sigma, sigma' = a, a' = a_dot the quantities
// lambda(t) = lambda + sigma t + a t^2/2, sigma(t) = sigma + a t + a_dot t^2/2 are second-order
// jets at t = 0; second-order AD of the part's `value` (through saturation_jet's value only)
// gives d/dt a_d_bar and d^2/dt^2 a_d_bar, which must equal `rate` and `accel` (tolerance 1e-12
// relative; measured ~1e-16). The value itself is compared with [a_dx, b0 phi(a_dy)] written by
// the test.
TEST(VirtualControlSaturated, RateAndAccelAreTheTimeDerivativesOfTheValue) {
  for (const Part p : {Part::sat_tanh, Part::sat_algebraic, Part::sat_arctan}) {
    SCOPED_TRACE(part_name(p));
    SaturatedVirtualControl<double> sat;
    sat.saturation = saturation_of(p);
    SaturatedVirtualControl<AD2> sat2;
    sat2.saturation = saturation_of(p);
    std::mt19937 rng(414 + static_cast<unsigned>(p));
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    double worst = 0;
    for (int i = 0; i < 400; ++i) {
      const V2 lam(u(rng), u(rng)), sig(u(rng), u(rng)), a(u(rng), u(rng)), jk(u(rng), u(rng));
      const V2 value = sat.value(lam, sig, {});
      const V2 rate = sat.rate(lam, sig, a, value, {});
      const V2 accel = sat.accel(lam, sig, a, jk, value, rate, {});
      const Vec2<AD2> lam2(jet2(lam.x(), sig.x(), a.x()), jet2(lam.y(), sig.y(), a.y()));
      const Vec2<AD2> sig2(jet2(sig.x(), a.x(), jk.x()), jet2(sig.y(), a.y(), jk.y()));
      const Vec2<AD2> v2 = sat2.value(lam2, sig2, {});
      const V2 plain = lin(lam, sig);
      const double phi = saturation_jet(sat.saturation, plain.y()).value;
      EXPECT_NEAR(value.x(), plain.x(), 1e-15 * (1 + std::abs(plain.x())));
      EXPECT_NEAR(value.y(), kB0 * phi, 1e-16);
      for (int c = 0; c < 2; ++c) {
        EXPECT_NEAR(rate[c], jet_d1(v2[c]), 1e-12 * (1 + std::abs(jet_d1(v2[c]))));
        EXPECT_NEAR(accel[c], jet_d2(v2[c]), 1e-12 * (1 + std::abs(jet_d2(v2[c]))));
        worst = std::max({worst, std::abs(rate[c] - jet_d1(v2[c])), std::abs(accel[c] - jet_d2(v2[c]))});
      }
    }
    measured(std::string(part_name(p)) + ": max |rate, accel - AD2 of value|", worst, 1e-12);
  }
}

// (4.14)-(4.17): |a_d_bar_y| < b0 < g, so Y = a_d_bar_y + g >= g - b0 > 0 and the inversion is
// never singular, whatever the state. Checked through the whole cascade at random states with
// |lambda|, |sigma| up to 10^4 (a_dy up to ~3 10^4): k1 >= g - b0, not singular, u2 finite.
// Strictness: in double precision tanh(s) rounds to exactly 1 for s > ~19.06 (and the algebraic
// and arctan forms for much larger s), so |a_d_bar_y| = b0 can occur there; strict inequality is
// asserted for |a_dy| <= 15, where 1 - tanh(15) = 1.9e-13 is representable.
TEST(VirtualControlSaturated, BoundedVerticalComponentAndNeverSingular) {
  for (const Part p : {Part::sat_tanh, Part::sat_algebraic, Part::sat_arctan}) {
    SCOPED_TRACE(part_name(p));
    for (const LawSpec& law : {LawSpec{LawKind::conventional, 1}, LawSpec{LawKind::nonneg_modified, 1},
                               LawSpec{LawKind::weighted, 4}}) {
      Cascade4<double> c;
      c.virtual_control = make_part<double>(p);
      c.thrust_law = make_law<double>(law);
      std::mt19937 rng(99);
      std::uniform_real_distribution<double> ang(-kPiD, kPiD), unit(-1, 1), expo(-2, 4);
      double min_k1 = 1e300;
      for (int i = 0; i < 2000; ++i) {
        const double scale = std::pow(10.0, expo(rng));
        PvtolState<double> cg{scale * unit(rng), scale * unit(rng), scale * unit(rng),
                              scale * unit(rng), ang(rng), unit(rng)};
        const auto mem = c.initial_memory(to_control_point(cg, 0.0));
        const auto out = c.compute(cg, mem);
        const double ady = -cg.y - 2 * cg.vy;
        EXPECT_FALSE(out.singular);
        EXPECT_LE(std::abs(out.diag.a_d.y()), kB0);
        if (std::abs(ady) <= 15) {
          EXPECT_LT(std::abs(out.diag.a_d.y()), kB0) << "a_dy=" << ady;
        }
        EXPECT_GE(out.diag.k1, kG - kB0 - 1e-15);
        EXPECT_TRUE(std::isfinite(out.u2) && std::isfinite(out.diag.k2_ddot));
        min_k1 = std::min(min_k1, out.diag.k1);
      }
      if (law.kind == LawKind::conventional)
        measured(std::string(part_name(p)) + ": min k1 over 2000 states (>= g - b0)", min_k1, 0.5);
    }
  }
}

// Dynamic part (4.18)-(4.22), each profile: with (lambda, sigma, delta) as first-order jets
// along the flow (derivatives sigma, a, delta'), AD of `value` must give `rate`
// (a_d_bar' = a_d' + delta'); with (sigma, a, delta') as jets (derivatives a, a', delta'' where
// delta'' = -D1 delta - D2 delta' + F is computed by the test), AD of `rate` must give `accel`
// (a_d_bar'' = a_d'' + delta''), and memory_rate must be (delta', delta''). F is the test's
// literal (4.23)/(4.44)/(4.45) for the raw, none and inverse profiles. For the thesis profile
// the test cannot write F without repeating the sliding value, so there delta'' is checked for
// consistency (accel - a_d'' = memory_rate.delta_dot = -D1 delta - D2 delta' + F, with F the
// part's `force` at the same arguments) and against the literal F where the switching surface
// does not attract (approaching side, e . a_d_bar' <= 0). The states put a_d_bar inside the
// c0 g circle about 90% of the time.
TEST(VirtualControlDynamic, RateAccelAndMemoryRateFollowFromTheAddedDynamics) {
  for (const Part p : {Part::dyn_thesis, Part::dyn_raw, Part::dyn_none, Part::dyn_inverse}) {
    SCOPED_TRACE(part_name(p));
    const DynamicVirtualControl<double> dyn = make_dynamic<double>(p);
    const DynamicVirtualControl<AD> dyn_ad = make_dynamic<AD>(p);
    const AnyVirtualControl<double> any = make_part<double>(p);
    std::mt19937 rng(2718 + static_cast<unsigned>(p));
    std::uniform_real_distribution<double> u(-2.0, 2.0), rad(0.02, 1.1), ang(-kPiD, kPiD);
    int inside = 0, literal_checks = 0;
    double worst = 0;
    for (int i = 0; i < 600; ++i) {
      const V2 lam(u(rng), u(rng)), sig(u(rng), u(rng)), a(u(rng), u(rng)), jk(u(rng), u(rng));
      // a_d_bar = g_vec + r (cos phi, sin phi): delta makes up the difference
      const double r = rad(rng) * kC0, phi = ang(rng);
      DynamicMemory<double> m;
      m.delta = kGVec + r * V2(std::cos(phi), std::sin(phi)) - lin(lam, sig);
      m.delta_dot = V2(u(rng), u(rng));
      const V2 value = dyn.value(lam, sig, m);
      const V2 rate = dyn.rate(lam, sig, a, value, m);
      const V2 accel = dyn.accel(lam, sig, a, jk, value, rate, m);
      const DynamicMemory<double> mr = dyn.memory_rate(a, jk, value, rate, m);
      if ((value - kGVec).norm() < kC0 * kG) ++inside;
      EXPECT_NEAR((value - (lin(lam, sig) + m.delta)).norm(), 0.0, 1e-15);  // (4.18)
      // expected delta''
      const V2 linear = -kD1 * m.delta - kD2 * m.delta_dot;
      const V2 plain_accel = lin(a, jk);  // a_d'' (4.10)
      V2 F;
      const bool inverse = p == Part::dyn_inverse;
      if (p == Part::dyn_thesis || inverse) {
        F = dyn.force(value, rate, plain_accel + linear);
        if ((value - kGVec).dot(rate) <= 0) {  // approaching: the literal (4.45)
          const V2 lit = force_expected(value, rate, true, inverse);
          EXPECT_NEAR((F - lit).norm(), 0.0, 1e-11 * (1 + lit.norm()));
          ++literal_checks;
        }
      } else {
        F = force_expected(value, rate, p == Part::dyn_raw);
        EXPECT_NEAR((dyn.force(value, rate) - F).norm(), 0.0, 1e-11 * (1 + F.norm()));
        ++literal_checks;
      }
      const V2 dd = linear + F;  // (4.22)
      // rate = d/dt value
      DynamicMemory<AD> m1;
      m1.delta = Vec2<AD>(ad(m.delta.x(), m.delta_dot.x()), ad(m.delta.y(), m.delta_dot.y()));
      m1.delta_dot = Vec2<AD>(ad(m.delta_dot.x(), dd.x()), ad(m.delta_dot.y(), dd.y()));
      const Vec2<AD> lamA(ad(lam.x(), sig.x()), ad(lam.y(), sig.y()));
      const Vec2<AD> sigA(ad(sig.x(), a.x()), ad(sig.y(), a.y()));
      const Vec2<AD> aA(ad(a.x(), jk.x()), ad(a.y(), jk.y()));
      const Vec2<AD> vA = dyn_ad.value(lamA, sigA, m1);
      const Vec2<AD> rA = dyn_ad.rate(lamA, sigA, aA, vA, m1);
      const double sc = 1 + dd.norm();
      for (int c = 0; c < 2; ++c) {
        EXPECT_NEAR(rate[c], der(vA[c]), 1e-13 * (1 + std::abs(rate[c])));
        EXPECT_NEAR(accel[c], der(rA[c]), 1e-12 * sc);
        EXPECT_NEAR(mr.delta[c], m.delta_dot[c], 0.0);
        EXPECT_NEAR(mr.delta_dot[c], dd[c], 1e-12 * sc);
        worst = std::max({worst, std::abs(accel[c] - der(rA[c])) / sc,
                          std::abs(mr.delta_dot[c] - dd[c]) / sc});
      }
      // the run-time wrapper dispatches to the same part
      EXPECT_EQ(any.value(lam, sig, m), value);
      EXPECT_EQ(any.rate(lam, sig, a, value, m), rate);
      EXPECT_EQ(any.accel(lam, sig, a, jk, value, rate, m), accel);
      EXPECT_EQ(any.memory_rate(a, jk, value, rate, m).delta_dot, mr.delta_dot);
    }
    EXPECT_GE(inside, 400);
    EXPECT_GE(literal_checks, 200);
    measured(std::string(part_name(p)) + ": max rel |accel, delta'' - expected|", worst, 1e-12);
  }
}

// The same identities by finite differences of dense closed-loop trajectories (dopri5,
// rtol = atol = 1e-10, events located, samples every h = 5e-4 s, five-point stencil with O(h^4)
// truncation error: measured up to 5e-7 relative, where a_d_bar passes closest to g_vec and F
// varies fastest; tolerance 5e-6): the derivatives of the recorded a_d_bar, a_d_bar', delta and
// delta' must equal a_d_bar' (diag), a_d_bar'' (the part's `accel` at the sampled state, with a
// and a' from the plant), delta' and delta''. delta'' is also compared with
// a_d_bar'' - a_d'' where a_d'' = -C1 a - C2 a' is computed by the test (4.10), i.e. (4.22)
// along the closed loop. Stencils that straddle a discontinuity of F are skipped: the c0 g circle,
// a sign change of the deflection's switching function e . J a_d_bar', and (thesis profile) a
// change between approaching and receding. Runs: Fig. 4.2 (lambda(0) = (-1.285, 1.285)), which
// enters the circle at t ~ 0.95 s and leaves at ~1.66 s, and two starts aimed at the singularity
// (the Fig. 4.2 position rotated by 0.05 rad, conventional law; scaled by 0.8, weighted law with
// wx^2/wy^2 = 16: in the circle for t ~ 0.35-1.33 s); 3 s each. (The modified laws do not enter
// the circle from these starts.)
TEST(VirtualControlDynamic, FiniteDifferencesOfDenseClosedLoopTrajectories) {
  struct Case {
    const char* name;
    PvtolState<double> start;
    LawSpec law;
  };
  const Case cases[] = {{"Fig4.2 conventional", fig42_state(), {LawKind::conventional, 1}},
                        {"aimed 1.0/+0.05 conventional", fig42_state(1.0, 0.05), {LawKind::conventional, 1}},
                        {"aimed 0.8/0 weighted 16", fig42_state(0.8, 0.0), {LawKind::weighted, 16}}};
  for (const Part p : {Part::dyn_thesis, Part::dyn_raw, Part::dyn_none, Part::dyn_inverse}) {
    for (const Case& cs : cases) {
      SCOPED_TRACE(std::string(part_name(p)) + " / " + cs.name);
      const Loop4 loop = make_loop4(p, cs.law);
      const auto& dyn = *loop.controller.virtual_control.dynamic();
      const double h = 5e-4;
      const Traj4 tr = run4(loop, cs.start, tight_options(3.0, h));
      ASSERT_EQ(tr.report.status, RunStatus::ok);
      const auto& S = tr.samples;
      // per-sample quantities
      struct Q {
        V2 ad, add, addd, delta, delta_d, delta_dd, plain_dd;
        bool inside, side_positive, receding;
      };
      std::vector<Q> q(S.size());
      int inside_samples = 0;
      for (std::size_t i = 0; i < S.size(); ++i) {
        const auto& d = S[i].out.diag;
        const Kinematics k = kinematics(loop, S[i].x, S[i].out);
        const auto m = Loop4::memory(S[i].x).virtual_control;
        const V2 lam(S[i].x[0], S[i].x[2]), sig(S[i].x[1], S[i].x[3]);
        const V2 e = d.a_d - kGVec;
        q[i] = {d.a_d, d.a_d_dot, dyn.accel(lam, sig, k.a, k.a_dot, d.a_d, d.a_d_dot, m),
                m.delta, m.delta_dot, S[i].out.memory_rate.virtual_control.delta_dot,
                lin(k.a, k.a_dot), e.norm() < kC0 * kG,
                e.x() * d.a_d_dot.y() - e.y() * d.a_d_dot.x() > 0, e.dot(d.a_d_dot) > 0};
        inside_samples += q[i].inside;
      }
      auto d5 = [&](std::size_t i, auto get) -> V2 {
        return (-get(q[i + 2]) + 8 * get(q[i + 1]) - 8 * get(q[i - 1]) + get(q[i - 2])) / (12 * h);
      };
      int checked = 0, checked_inside = 0, skipped = 0;
      double worst = 0;
      for (std::size_t i = 2; i + 2 < S.size(); ++i) {
        bool straddles = false;
        for (std::size_t j = i - 2; j <= i + 2; ++j)
          straddles |= q[j].inside != q[i].inside ||
                       (q[i].inside && (q[j].side_positive != q[i].side_positive ||
                                        q[j].receding != q[i].receding));
        if (straddles) {
          ++skipped;
          continue;
        }
        ++checked;
        checked_inside += q[i].inside;
        auto cmp = [&](const V2& fd, const V2& expected, const char* what) {
          const double err = (fd - expected).norm() / (1 + expected.norm());
          worst = std::max(worst, err);
          EXPECT_LT(err, 5e-6) << what << " at t=" << S[i].t;
        };
        cmp(d5(i, [](const Q& x) { return x.ad; }), q[i].add, "d/dt a_d_bar vs a_d_bar'");
        cmp(d5(i, [](const Q& x) { return x.add; }), q[i].addd, "d/dt a_d_bar' vs a_d_bar''");
        cmp(d5(i, [](const Q& x) { return x.delta; }), q[i].delta_d, "d/dt delta vs delta'");
        cmp(d5(i, [](const Q& x) { return x.delta_d; }), q[i].delta_dd, "d/dt delta' vs delta''");
        cmp(q[i].addd - q[i].plain_dd, q[i].delta_dd, "a_d_bar'' - a_d'' vs delta''");
      }
      EXPECT_GE(checked, 5900);
      EXPECT_GE(inside_samples, 200);
      EXPECT_GE(checked_inside, 150);
      char what[160];
      std::snprintf(what, sizeof what, "%s/%s: max rel FD error (%d skipped)", part_name(p), cs.name,
                    skipped);
      measured(what, worst, 5e-6);
    }
  }
}

// ================================================================================================
// 2. Closed-loop structure: every virtual control x every thrust law
// ================================================================================================

/// a_d_bar written by the test: (4.2), (4.14) with the test's own phi, (4.18) with delta from the
/// integrated memory.
V2 expected_virtual_control(Part p, const Loop4::State& x) {
  const V2 plain = lin(V2(x[0], x[2]), V2(x[1], x[3]));
  if (p == Part::plain) return plain;
  if (is_saturated(p)) {
    const double s = plain.y();
    const double phi = p == Part::sat_tanh        ? std::tanh(s)
                       : p == Part::sat_algebraic ? s / std::sqrt(1 + s * s)
                                                  : (2 / kPiD) * std::atan(kPiD * s / 2);
    return V2(plain.x(), kB0 * phi);
  }
  return plain + Loop4::memory(x).virtual_control.delta;
}

struct Start {
  std::string name;
  PvtolState<double> cg;
};
std::vector<Start> structure_starts() {
  std::vector<Start> s = {{"Fig4.2", fig42_state()},
                          {"aimed 1.0/+0.05", fig42_state(1.0, 0.05)},
                          {"aimed 0.8/0", fig42_state(0.8, 0.0)}};
  std::mt19937 rng(4031);
  for (int i = 0; i < 2; ++i)
    s.push_back({"random" + std::to_string(i), to_centre_of_gravity(random_set_364(rng), 0.0)});
  return s;
}

// (a) zeta1 = theta - k2 along dopri5 trajectories (rtol = atol = 1e-10, events located) equals
// the closed form of zeta1'' = -d1 zeta1 - d2 zeta1' (test_support's second_order_solution, d1 = 1,
// d2 = 2) from zeta1(0) = theta(0) - atan2(-X, Y) computed by the test with its own a_d_bar(0)
// and zeta1'(0) = zeta2(0): u2 = k2'' - d1 zeta1 - d2 zeta2 makes theta'' - k2'' = -d1 zeta1 - d2
// zeta1' hold pointwise, also where k2'' jumps with F (4.23), so the whole run is checked.
// Tolerance 1e-7 (1 + |zeta1(0)| + |zeta1'(0)|), as for the Chapter 3 cascades.
// (b) at every sample: a_d_bar = the test's (4.2)/(4.14)/(4.18), and psi = a - a_d_bar with
// a = sigma' from the plant (2.24) (tolerance 1e-12 (1 + k1 + |u1|)).
// 8 virtual controls x 5 thrust laws x 5 starts (Fig. 4.2, two aimed at the singularity, two
// from (3.64)), 10 s each. The thesis-raw profile's literal sign() chatters where the switching
// surface attracts (the header comment of dynamic_virtual_control.hpp; measured: 3 of its 25 runs,
// from t = 4.9 s on); those runs are stopped at 4000 steps and checked up to there.
TEST(VirtualControlClosedLoop, RollErrorIsTheLinearSolutionAndPsiIsTheAccelerationError) {
  const Part parts[] = {Part::plain,      Part::sat_tanh, Part::sat_algebraic, Part::sat_arctan,
                        Part::dyn_thesis, Part::dyn_raw,  Part::dyn_none,      Part::dyn_inverse};
  const LawSpec laws[] = {{LawKind::conventional, 1},
                          {LawKind::modified, 1},
                          {LawKind::nonneg_modified, 1},
                          {LawKind::weighted, 16},
                          {LawKind::nonneg_weighted, 4}};
  const std::vector<Start> starts = structure_starts();
  for (const Part p : parts) {
    double worst_zeta = 0, worst_psi = 0;
    int entered = 0, chattered = 0;
    double min_chatter_time = 1e300;
    std::size_t max_steps = 0;
    for (const LawSpec& law : laws) {
      for (const Start& st : starts) {
        SCOPED_TRACE(std::string(part_name(p)) + " / " + law.name() + " / " + st.name);
        const Loop4 loop = make_loop4(p, law);
        SimulationOptions o = tight_options(10.0, 0.02);
        if (p == Part::dyn_raw) o.max_steps = 4'000;  // chattering is detected long before
        const Traj4 tr = run4(loop, st.cg, o);
        if (p == Part::dyn_raw && tr.report.status == RunStatus::max_steps) {
          // the literal sign() chatters where the switching surface attracts (header comment):
          // the structure is still checked on the part of the run completed
          ++chattered;
          min_chatter_time = std::min(min_chatter_time, tr.report.t_end);
        } else {
          ASSERT_EQ(tr.report.status, RunStatus::ok) << tr.report.message;
        }
        max_steps = std::max(max_steps, tr.report.steps);
        const Loop4::State& x0 = tr.samples.front().x;
        const V2 F0 = expected_virtual_control(p, x0) - kGVec;
        const double z0 = st.cg.theta - std::atan2(-F0.x(), F0.y());
        ASSERT_NEAR(tr.samples.front().out.diag.zeta1, z0, 1e-14);
        const double zd0 = tr.samples.front().out.diag.zeta2;
        const double scale = 1 + std::abs(z0) + std::abs(zd0);
        bool inside = false;
        for (const Sample4& s : tr.samples) {
          const CascadeDiagnostics<double>& d = s.out.diag;
          const auto z = second_order_solution(1.0, 2.0, z0, zd0, s.t);
          const double zeta1 = s.x[4] - d.k2;
          EXPECT_NEAR(zeta1, z[0], 1e-7 * scale) << "t=" << s.t;
          EXPECT_NEAR(d.zeta2, z[1], 1e-7 * scale) << "t=" << s.t;
          worst_zeta = std::max(worst_zeta, std::abs(zeta1 - z[0]) / scale);
          const V2 adb = expected_virtual_control(p, s.x);
          EXPECT_NEAR((d.a_d - adb).norm(), 0.0, 1e-13 * (1 + adb.norm()));
          const PvtolState<double> f = loop.plant.derivative(Loop4::plant_state(s.x), {s.out.u1, s.out.u2});
          const V2 psi = V2(f.vx, f.vy) - adb;
          const double tol = 1e-12 * (1 + d.k1 + std::abs(s.out.u1));
          EXPECT_NEAR((d.psi - psi).norm(), 0.0, tol) << "t=" << s.t;
          worst_psi = std::max(worst_psi, (d.psi - psi).norm() / (1 + d.k1 + std::abs(s.out.u1)));
          inside |= (adb - kGVec).norm() < kC0 * kG;
        }
        entered += inside;
      }
    }
    char what[160];
    std::snprintf(what, sizeof what, "%s: max |zeta1 - closed form|/scale (%d/25 runs enter c0 g, steps <= %zu)",
                  part_name(p), entered, max_steps);
    measured(what, worst_zeta, 1e-7);
    measured(std::string(part_name(p)) + ": max |psi - (a - a_d_bar)| (relative)", worst_psi, 1e-12);
    if (p == Part::dyn_raw)
      measured("thesis-raw: runs stopped by 4000 steps (chattering): " + std::to_string(chattered) +
                   ", earliest at t [s]",
               chattered ? min_chatter_time : 0.0, 0);
    if (p != Part::dyn_raw) {
      EXPECT_EQ(chattered, 0);
    }
  }
}

// Event location and the roll error. F jumps where a_d_bar crosses the c0 g circle and where the
// deflection sign flips; k2'' and u2 jump with it. With the switches located as events (no step
// straddles one), zeta1 follows its closed form over whole runs to the same accuracy as
// elsewhere (< 1e-7; measured 1.4e-10). Without event location the integrator's error control
// has to absorb the jumps; the error is measured and bounded by 1e-5 - measured: the same
// 1.4e-10 (F enters only k2'', i.e. zeta1 and theta'' = u2 jump together, so zeta1 itself stays
// smooth and dopri5 loses nothing across the jumps). Fig. 4.2 and an aimed start, conventional
// law, thesis and thesis-raw profiles; 6 s, 1 ms samples.
TEST(VirtualControlClosedLoop, EventLocationKeepsTheRollErrorOnItsClosedFormAcrossSwitches) {
  for (const Part p : {Part::dyn_thesis, Part::dyn_raw}) {
    for (const Start& st : {Start{"Fig4.2", fig42_state()}, Start{"aimed 1.0/+0.05", fig42_state(1.0, 0.05)}}) {
      double err[2] = {0, 0};
      std::size_t steps[2] = {0, 0}, events[2] = {0, 0};
      for (int located = 0; located < 2; ++located) {
        SCOPED_TRACE(std::string(part_name(p)) + " / " + st.name + (located ? " events" : " no events"));
        const Loop4 loop = make_loop4(p, {LawKind::conventional, 1});
        SimulationOptions o = tight_options(6.0, 1e-3);
        o.locate_events = located == 1;
        const Traj4 tr = run4(loop, st.cg, o);
        ASSERT_EQ(tr.report.status, RunStatus::ok);
        const double z0 = tr.samples.front().out.diag.zeta1, zd0 = tr.samples.front().out.diag.zeta2;
        for (const Sample4& s : tr.samples) {
          const auto z = second_order_solution(1.0, 2.0, z0, zd0, s.t);
          err[located] = std::max(err[located], std::abs(s.x[4] - s.out.diag.k2 - z[0]));
        }
        steps[located] = tr.report.steps;
        events[located] = tr.report.events;
      }
      char what[200];
      std::snprintf(what, sizeof what, "%s/%s: max zeta1 error, events located (%zu steps, %zu events)",
                    part_name(p), st.name.c_str(), steps[1], events[1]);
      measured(what, err[1], 1e-7);
      std::snprintf(what, sizeof what, "%s/%s: max zeta1 error, not located (%zu steps)", part_name(p),
                    st.name.c_str(), steps[0]);
      measured(what, err[0], 1e-5);
      EXPECT_GE(events[1], 2u);  // at least the entry into and the exit from the c0 g circle
      EXPECT_LT(err[1], 1e-7);
      EXPECT_LT(err[0], 1e-5);
    }
  }
}

// ================================================================================================
// 3. The force F of (4.23)
// ================================================================================================

/// Every combination of profiles (the thesis values otherwise).
std::vector<std::pair<std::string, DynamicVirtualControl<double>>> all_profiles() {
  std::vector<std::pair<std::string, DynamicVirtualControl<double>>> v;
  for (const auto rep : {RepulsionProfile::thesis, RepulsionProfile::inverse})
    for (const auto def : {DeflectionProfile::thesis, DeflectionProfile::thesis_raw, DeflectionProfile::none}) {
      DynamicVirtualControl<double> d;
      d.repulsion = rep;
      d.deflection = def;
      v.emplace_back(std::string(rep == RepulsionProfile::thesis ? "f(4.44)" : "f inverse") + "/" +
                         (def == DeflectionProfile::thesis       ? "h2 thesis"
                          : def == DeflectionProfile::thesis_raw ? "h2 raw"
                                                                 : "h2 none"),
                     d);
    }
  return v;
}

/// A random point at distance n from g_vec, a random rate and a random smooth acceleration.
struct ForceCase {
  V2 value, rate, smooth;
};
ForceCase random_case(std::mt19937& rng, double n) {
  std::uniform_real_distribution<double> ang(-kPiD, kPiD), u(-3, 3), lg(-4, 1);
  const double phi = ang(rng), rn = std::pow(10.0, lg(rng)), psi = ang(rng);
  return {kGVec + n * V2(std::cos(phi), std::sin(phi)), rn * V2(std::cos(psi), std::sin(psi)),
          V2(u(rng), u(rng))};
}

// (4.23): F = 0 (exactly) wherever |a_d_bar - g_vec| >= c0 g, for every profile, rate and
// smooth acceleration; and F is continuous across the circle: f(c0 g) = 0 for both magnitudes
// [hand: (1/s)(1 - s/(c0 g))^2 and 1/s - 1/(c0 g) vanish at s = c0 g], and just inside, at
// s = c0 g (1 - eta), |F| <= (1 + K) f(s) with f(s) = eta^2/s (4.44) or eta/s (inverse) [hand],
// which -> 0 as eta -> 0.
TEST(VirtualControlForce, ZeroOutsideTheRegionAndContinuousAtItsEdge) {
  const double r = kC0 * kG;
  for (const auto& [name, d] : all_profiles()) {
    SCOPED_TRACE(name);
    EXPECT_NEAR(d.magnitude(r), 0.0, 1e-15);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> out(1.0, 4.0);
    for (int i = 0; i < 500; ++i) {
      const ForceCase c = random_case(rng, r * out(rng));
      EXPECT_EQ(d.force(c.value, c.rate, c.smooth), V2::Zero());
    }
    EXPECT_EQ(d.force(kGVec + V2(r, 0), V2(0, 1)), V2::Zero());  // on the circle itself
    for (const double eta : {1e-2, 1e-4, 1e-6}) {
      for (int i = 0; i < 100; ++i) {
        const ForceCase c = random_case(rng, r * (1 - eta));
        const double s = r * (1 - eta);
        const double f = d.repulsion == RepulsionProfile::thesis ? eta * eta / s : eta / s;
        EXPECT_LE(d.force(c.value, c.rate, c.smooth).norm(), (1 + kK) * f * (1 + 1e-6) + 1e-15)
            << "eta=" << eta;
      }
    }
  }
}

// h2 . a_d_bar' = 0, so that (4.27) holds and the storage function (4.25) obeys (4.28):
// F . a_d_bar' = f h1 . a_d_bar' for every profile, at random states inside the circle with
// |a_d_bar'| from 1e-4 to 10 (below and above v_eps) and random smooth accelerations; and the
// deflection is bounded: |F - f h1| <= K f. h1 = (a_d_bar - g_vec)/|a_d_bar - g_vec| is radial:
// with no deflection F = f h1 exactly, i.e. F x e = 0, F . e = f |e| > 0 (pointing away from g).
TEST(VirtualControlForce, DeflectionIsPerpendicularToTheMotionAndH1IsRadial) {
  for (const auto& [name, d] : all_profiles()) {
    SCOPED_TRACE(name);
    const bool inverse = d.repulsion == RepulsionProfile::inverse;
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> rad(1e-3, 0.999);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
      const double n = kC0 * kG * rad(rng);
      const ForceCase c = random_case(rng, n);
      const V2 F = d.force(c.value, c.rate, c.smooth);
      const V2 e = c.value - kGVec;
      const double f = f_expected(e.norm(), inverse);
      const V2 h1 = e / e.norm();
      const V2 deflection = F - f * h1;
      // rounding: f and h1 are O(1/n) sums evaluated differently by the code and the test
      const double fr = f + 1e-3 * (1 + 1 / n);
      const double tol = 1e-12 * fr * (1 + kK) * c.rate.norm();
      EXPECT_NEAR(deflection.dot(c.rate), 0.0, tol);
      worst = std::max(worst, std::abs(deflection.dot(c.rate)) / (fr * (1 + kK) * c.rate.norm()));
      EXPECT_LE(deflection.norm(), kK * (f + 1e-12 * fr));
      if (d.deflection == DeflectionProfile::none) {
        EXPECT_NEAR(F.x() * e.y() - F.y() * e.x(), 0.0, 1e-14 * F.norm() * e.norm());
        EXPECT_NEAR(F.dot(e), f * e.norm(), 1e-12 * fr * e.norm());
        EXPECT_GT(F.dot(e), 0.0);
      }
    }
    measured(name + ": max |h2 . a_d_bar'| / ((1 + K) (f + 1e-3 (1 + 1/n)) |a_d_bar'|)", worst, 1e-12);
  }
}

// (4.44): the magnitude equals (1/s)(1 - s/(c0 g))^2 on (0, c0 g) [the thesis's expanded form
// 1/s + s/(c0 g)^2 - 2/(c0 g) factored by hand], is positive and decreasing there, for g = 1 and
// 9.81 and c0 = 0.3, 0.8, 0.95; the inverse profile equals 1/s - 1/(c0 g). The requirement
// lim_{s->0} int_s^{c0 g} f = infinity: the integral of the code's f by composite Simpson in
// u = ln x (f(x) x du, 400 panels per decade) equals the hand primitive
//   int_s^r f = ln(r/s) - 2 (r - s)/r + (r^2 - s^2)/(2 r^2)   (4.44),  ln(r/s) - (r - s)/r (inverse)
// (relative 1e-9), which grows without bound like ln(r/s): > 15 at s = 1e-8 r.
TEST(VirtualControlForce, MagnitudeProfileAndTheDivergenceOfItsIntegral) {
  for (const double g : {1.0, 9.81}) {
    for (const double c0 : {0.3, 0.8, 0.95}) {
      for (const auto rep : {RepulsionProfile::thesis, RepulsionProfile::inverse}) {
        const bool inverse = rep == RepulsionProfile::inverse;
        SCOPED_TRACE("g=" + std::to_string(g) + " c0=" + std::to_string(c0) + (inverse ? " inverse" : " (4.44)"));
        DynamicVirtualControl<double> d;
        d.gravity = g;
        d.c0 = c0;
        d.repulsion = rep;
        const double r = c0 * g;
        double prev = 1e300;
        for (int i = 1; i < 1000; ++i) {
          const double s = r * i / 1000.0;
          const double f = d.magnitude(s);
          EXPECT_NEAR(f, f_expected(s, inverse, r), 1e-14 * (1 + 1 / s) / r + 1e-13 * f);
          EXPECT_GT(f, 0.0);
          EXPECT_LT(f, prev);
          prev = f;
        }
        auto primitive = [&](double s) {
          return inverse ? std::log(r / s) - (r - s) / r
                         : std::log(r / s) - 2 * (r - s) / r + (r * r - s * s) / (2 * r * r);
        };
        double previous_integral = 0;
        for (int decade = 1; decade <= 8; ++decade) {
          const double s = r * std::pow(10.0, -decade);
          const int panels = 400 * decade;  // even
          const double a = std::log(s), b = std::log(r), hu = (b - a) / panels;
          auto integrand = [&](double uu) { return d.magnitude(std::exp(uu)) * std::exp(uu); };
          double sum = integrand(a) + integrand(b);
          for (int k = 1; k < panels; ++k) sum += (k % 2 ? 4 : 2) * integrand(a + k * hu);
          const double integral = sum * hu / 3;
          EXPECT_NEAR(integral, primitive(s), 1e-9 * primitive(s)) << "s=" << s;
          EXPECT_GT(integral, previous_integral);
          previous_integral = integral;
        }
        EXPECT_GT(previous_integral, 15.0);
      }
    }
  }
}

// a_d_bar' = 0: the direction of (4.45) is undefined; the part sets h2 = 0 there (header
// comment), so F = f h1: finite, for both the thesis and the raw profile, whatever the smooth
// acceleration. Approaching a_d_bar' = 0, the thesis profile's h2 is scaled by |a_d_bar'|/v_eps
// and so tends to 0 continuously (|F - f h1| <= K f |a_d_bar'|/v_eps), while the raw profile
// keeps |h2| = K f up to the point itself (the documented discontinuity).
TEST(VirtualControlForce, FiniteAndRadialAtZeroRate) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> rad(0.01, 0.99);
  for (const Part p : {Part::dyn_thesis, Part::dyn_raw, Part::dyn_none}) {
    SCOPED_TRACE(part_name(p));
    const DynamicVirtualControl<double> d = make_dynamic<double>(p);
    for (int i = 0; i < 300; ++i) {
      const ForceCase c = random_case(rng, kC0 * kG * rad(rng));
      const V2 e = c.value - kGVec;
      const double f = f_expected(e.norm(), false);
      const double rounding = 1e-13 * f + 1e-15 * (1 + 1 / e.norm());  // expanded vs factored f
      const V2 F = d.force(c.value, V2::Zero(), c.smooth);
      ASSERT_TRUE(std::isfinite(F.x()) && std::isfinite(F.y()));
      EXPECT_NEAR((F - f * e / e.norm()).norm(), 0.0, rounding);
      for (const double vn : {1e-3, 1e-6, 1e-12}) {
        const V2 rate = vn * c.rate / c.rate.norm();
        const double defl = (d.force(c.value, rate, c.smooth) - f * e / e.norm()).norm();
        const V2 jv = V2(rate.y(), -rate.x()) / vn;
        const bool on_surface = std::abs(e.dot(jv)) < 1e-12;
        if (p == Part::dyn_thesis) {
          EXPECT_LE(defl, kK * f * vn / d.v_eps * (1 + 1e-9) + kK * rounding);
        } else if (p == Part::dyn_raw && !on_surface) {
          EXPECT_NEAR(defl, kK * f, kK * rounding + 1e-9 * kK * f);
        }
      }
    }
  }
}

// The switching surface s = (a_d_bar - g_vec) . J a_d_bar'/|a_d_bar'| = 0 (a_d_bar moving straight
// towards or away from g_vec): sign(0) = 0, so h2 = 0 and F = f h1 for the raw profile, on both
// sides (approaching and receding); for the thesis profile on the approaching side. The cases are
// chosen so that s is exactly 0 in floating point (e along an axis, or e and a_d_bar' with equal
// components). Just off the surface the raw h2 is +-K f J v: a jump of 2 K f across it.
TEST(VirtualControlForce, ZeroDeflectionOnTheSwitchingSurface) {
  const DynamicVirtualControl<double> raw = make_dynamic<double>(Part::dyn_raw);
  const DynamicVirtualControl<double> th = make_dynamic<double>(Part::dyn_thesis);
  const V2 es[] = {V2(0, 0.4), V2(0.3, 0), V2(0.25, 0.25), V2(-0.125, 0.125), V2(0, -0.5)};
  for (const V2& e : es) {
    const V2 value = kGVec + e;
    const double f = f_expected(e.norm(), false);
    const V2 radial = f * e / e.norm();
    for (const double alpha : {2.0, 0.5, -0.5, -2.0}) {  // > 0 receding, < 0 approaching
      SCOPED_TRACE("e=(" + std::to_string(e.x()) + "," + std::to_string(e.y()) + ") alpha=" + std::to_string(alpha));
      const V2 rate = alpha * e;
      const V2 v = rate / rate.norm();
      ASSERT_EQ(e.x() * v.y() - e.y() * v.x(), 0.0);  // exactly on the surface
      EXPECT_NEAR((raw.force(value, rate) - radial).norm(), 0.0, 1e-14 * f);
      if (alpha < 0) {
        EXPECT_NEAR((th.force(value, rate) - radial).norm(), 0.0, 1e-14 * f);
      }
      // just off the surface: rotate the rate by +-1e-6 rad
      for (const double tilt : {1e-6, -1e-6}) {
        const V2 rt(std::cos(tilt) * rate.x() - std::sin(tilt) * rate.y(),
                    std::sin(tilt) * rate.x() + std::cos(tilt) * rate.y());
        const V2 jv = V2(rt.y(), -rt.x()) / rt.norm();
        const double sgn = e.dot(jv) > 0 ? 1.0 : -1.0;
        EXPECT_NEAR((raw.force(value, rt) - (radial + kK * f * sgn * jv)).norm(), 0.0, 1e-12 * kK * f);
      }
    }
  }
}

/// d/dt of s = e . J v_hat along a_d_bar(t) = value + rate t, a_d_bar'(t) = rate + accel t, by AD
/// of the test's own expression for s.
double switching_rate(const V2& value, const V2& rate, const V2& accel) {
  const Vec2<AD> e(ad(value.x(), rate.x()), ad(value.y() + kG, rate.y()));
  const Vec2<AD> r(ad(rate.x(), accel.x()), ad(rate.y(), accel.y()));
  const AD vn = sqrt(AD(r.x() * r.x() + r.y() * r.y()));
  const AD s = (e.x() * r.y() - e.y() * r.x()) / vn;
  return der(s);
}

// The thesis profile's Filippov value on the receding side (e . a_d_bar' > 0), at the level of F:
// with a_d_bar'' = smooth + F, the rate of the switching function s is affine in the deflection
// coefficient c of F = f (h1 + c K J v_hat); the test gets s'(c) by AD (switching_rate) at
// c = 0 and c = 1 and solves s'(c*) = -k_s s. Then:
//  * inside the band (|c*| <= 1): the part's F gives s' = -k_s s (by AD, relative 1e-9), i.e. the
//    motion converges to the surface at the rate k_s = sliding_rate and then slides;
//  * outside it the part uses the clamped value: F = f (h1 + clamp(c*) K J v_hat); where
//    clamp(c*) = sign(s) - the sliding condition holds or the free motion moves away from the
//    surface - this is the raw sign of (4.45) (checked against the raw profile).
//  * Finding (reported, not asserted): where the free motion already approaches the surface
//    faster than k_s |s| (s q < 0 with |q| > k_s |s| |a_d_bar'| + K f e.v_hat), clamp(c*) =
//    -sign(s): the thesis profile then differs from the raw sign although the clamp is active.
//    (The header of dynamic_virtual_control.hpp states this.)
// Only |a_d_bar'| >= v_eps is used here: below v_eps the part scales h2 by |a_d_bar'|/v_eps
// without compensating the sliding value, so s' = -k_s s does not hold there (measured and
// printed: relative deviation up to 0.87 at |a_d_bar'| in [1e-3, 1e-2]; the documented scaled
// value is what is asserted there).
TEST(VirtualControlForce, FilippovValueOnTheRecedingSide) {
  const DynamicVirtualControl<double> th = make_dynamic<double>(Part::dyn_thesis);
  const DynamicVirtualControl<double> raw = make_dynamic<double>(Part::dyn_raw);
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> rad(0.02, 0.99), tilt(-0.2, 0.2), lg(-3, 1), u(-20, 20);
  int in_band = 0, clamped_raw = 0, clamped_opposite = 0;
  double worst = 0, worst_slow = 0;
  for (int i = 0; i < 20000; ++i) {
    const ForceCase c0 = random_case(rng, kC0 * kG * rad(rng));
    const V2 e = c0.value - kGVec;
    // receding, a small angle beta off the radial direction (s = -|e| sin beta): near the surface
    const double beta = tilt(rng) * (i % 2 ? 1.0 : 0.01);
    const double vn = std::pow(10.0, lg(rng));
    const V2 eh = e / e.norm();
    const V2 rate = vn * (std::cos(beta) * eh + std::sin(beta) * V2(eh.y(), -eh.x()));
    const V2 smooth(u(rng), u(rng));
    const double f = f_expected(e.norm(), false);
    const V2 vh = rate / rate.norm(), jv(vh.y(), -vh.x());
    const double s = e.dot(jv);
    auto F_of = [&](double coef) -> V2 { return f * (eh + coef * kK * jv); };
    const double sd0 = switching_rate(c0.value, rate, smooth + F_of(0));
    const double sd1 = switching_rate(c0.value, rate, smooth + F_of(1));
    const double target = -th.sliding_rate * s;
    const double cstar = (target - sd0) / (sd1 - sd0);
    const V2 F = th.force(c0.value, rate, smooth);
    if (vn < th.v_eps) {  // the documented scaling, and how far it is from s' = -k_s s
      const double scale = vn / th.v_eps;
      const V2 expected = f * (eh + std::clamp(cstar, -1.0, 1.0) * scale * kK * jv);
      EXPECT_NEAR((F - expected).norm(), 0.0, 1e-9 * kK * f);
      if (std::abs(cstar) < 1)
        worst_slow = std::max(worst_slow, std::abs(switching_rate(c0.value, rate, smooth + F) - target) /
                                              (std::abs(target) + std::abs(sd1 - sd0)));
      continue;
    }
    if (std::abs(cstar) <= 1) {
      ++in_band;
      const double sd = switching_rate(c0.value, rate, smooth + F);
      const double err = std::abs(sd - target) / (std::abs(target) + std::abs(sd1 - sd0));
      EXPECT_LT(err, 1e-9) << "case " << i;
      worst = std::max(worst, err);
    } else {
      const double cl = std::clamp(cstar, -1.0, 1.0);
      EXPECT_NEAR((F - F_of(cl)).norm(), 0.0, 1e-9 * kK * f) << "case " << i;
      if ((cl > 0) == (s > 0)) {
        ++clamped_raw;
        EXPECT_NEAR((F - raw.force(c0.value, rate, smooth)).norm(), 0.0, 1e-9 * kK * f) << "case " << i;
      } else {
        ++clamped_opposite;
      }
    }
  }
  EXPECT_GE(in_band, 1000);
  EXPECT_GE(clamped_raw, 1000);
  measured("receding, |a_d_bar'| >= v_eps: max rel |s' + k_s s| in band (" + std::to_string(in_band) +
               " cases)", worst, 1e-9);
  measured("out of band with clamp = sign(s) = raw (cases)", clamped_raw, 0);
  measured("out of band with clamp = -sign(s) != raw (cases; see comment)", clamped_opposite, 0);
  measured("receding, |a_d_bar'| < v_eps, in band: max rel |s' + k_s s| (not sliding)", worst_slow, 0);
}

/// The switching function s = e . J v_hat at a closed-loop state, from the controller's a_d_bar and
/// a_d_bar' (the latter checked against AD and finite differences above), and the coefficient c*
/// of the deflection that would give s' = -k_s s (by the test's AD of s, as in
/// FilippovValueOnTheRecedingSide): the sliding value is inside the band where |c*| <= 1.
struct Sliding {
  double s, cstar;
  bool receding_inside;
};
Sliding sliding_at(const Loop4& loop, const Loop4::State& x) {
  const Loop4::Output out = loop.control(x);
  const CascadeDiagnostics<double>& d = out.diag;
  const V2 e = d.a_d - kGVec;
  const double vn = d.a_d_dot.norm();
  const V2 vh = d.a_d_dot / vn, jv(vh.y(), -vh.x());
  const double s = e.dot(jv);
  const Kinematics k = kinematics(loop, x, out);
  const auto m = Loop4::memory(x).virtual_control;
  const V2 smooth = lin(k.a, k.a_dot) - kD1 * m.delta - kD2 * m.delta_dot;
  const double f = f_expected(e.norm(), false);
  const double sd0 = switching_rate(d.a_d, d.a_d_dot, smooth + f * e / e.norm());
  const double sd1 = switching_rate(d.a_d, d.a_d_dot, smooth + f * (e / e.norm() + kK * jv));
  const double ks = loop.controller.virtual_control.dynamic()->sliding_rate;
  return {s, (-ks * s - sd0) / (sd1 - sd0), e.norm() < kC0 * kG && e.dot(d.a_d_dot) > 0 && vn >= 0.01};
}

// The Filippov value along the closed loop: at closed-loop states with a_d_bar inside the circle
// and receding almost radially (a_d_bar' a small angle beta off e, set through the memory delta'),
// the time derivative of s = e . J v_hat along the closed-loop vector field - by the central
// difference (s(x + h x') - s(x - h x'))/2h of the whole augmented state, h = 1e-7 (truncation
// ~3e-8 relative, measured to scale as h^2; rounding ~1e-9) - must be -k_s s (tolerance 1e-6
// relative) wherever the sliding value is inside the band (margin |c*| < 0.9 from the clamp's
// kink). Then, integrating the closed loop (dopri5,
// 1e-10) from such a state, s(t) = s(0) e^{-k_s t} (relative 1e-6; measured 5e-8 over 5 ms) for
// as long as the state stays in the band: a_d_bar converges to the surface and slides along it.
TEST(VirtualControlForce, SlidingDecayAlongTheClosedLoop) {
  int in_band = 0, decays = 0;
  double worst = 0, worst_decay = 0, longest = 0;
  for (const LawSpec& law : {LawSpec{LawKind::conventional, 1}, LawSpec{LawKind::nonneg_modified, 1},
                             LawSpec{LawKind::weighted, 4}}) {
    SCOPED_TRACE(law.name());
    const Loop4 loop = make_loop4(Part::dyn_thesis, law);
    const double ks = loop.controller.virtual_control.dynamic()->sliding_rate;
    std::mt19937 rng(15);
    std::uniform_real_distribution<double> rad(0.1, 0.9), ang(-kPiD, kPiD), beta_d(0.001, 0.05),
        lg(-1, 0.7);
    for (int i = 0; i < 300; ++i) {
      const PvtolState<double> cg = random_state(rng);
      Loop4::State x = loop.initial_state(cg);
      auto mem = Loop4::memory(x);
      const V2 plain = lin(V2(cg.x, cg.y), V2(cg.vx, cg.vy));
      const double r = kC0 * kG * rad(rng), phi = ang(rng);
      mem.virtual_control.delta = kGVec + r * V2(std::cos(phi), std::sin(phi)) - plain;
      mem.write(x.begin() + Loop4::memory_offset);
      const V2 plain_rate = loop.control(x).diag.a_d_dot;  // delta' = 0 so far
      const V2 eh(std::cos(phi), std::sin(phi)), jeh(eh.y(), -eh.x());
      const double beta = (i % 2 ? 1 : -1) * beta_d(rng), vn = std::pow(10.0, lg(rng));
      const V2 target = vn * (std::cos(beta) * eh + std::sin(beta) * jeh);
      mem.virtual_control.delta_dot = target - plain_rate;
      mem.write(x.begin() + Loop4::memory_offset);
      ASSERT_NEAR((loop.control(x).diag.a_d_dot - target).norm(), 0.0, 1e-12 * (1 + plain_rate.norm()));
      const Sliding sl = sliding_at(loop, x);
      ASSERT_TRUE(sl.receding_inside);
      if (std::abs(sl.cstar) >= 0.9) continue;
      ++in_band;
      Loop4::State dx{}, xp = x, xm = x;
      loop(x, dx, 0.0);
      const double h = 1e-7;
      for (std::size_t j = 0; j < x.size(); ++j) {
        xp[j] += h * dx[j];
        xm[j] -= h * dx[j];
      }
      const double sd = (sliding_at(loop, xp).s - sliding_at(loop, xm).s) / (2 * h);
      const double err = std::abs(sd + ks * sl.s) / (1 + ks * std::abs(sl.s));
      EXPECT_LT(err, 1e-6) << "state " << i << " s=" << sl.s;
      worst = std::max(worst, err);
      // integrate 5 ms (5 time constants) and compare with s(0) e^{-k_s t} while in the band
      if (decays < 30) {
        SimulationOptions o = tight_options(0.005, 1e-4);
        std::vector<std::pair<double, double>> st;
        bool left = false;
        Loop4::State xs = x;
        simulate(loop, xs, o,
                 [&](double t, const Loop4::State& y, const Loop4::Output&) {
                   const Sliding q = sliding_at(loop, y);
                   left |= !q.receding_inside || std::abs(q.cstar) > 0.99;
                   if (!left) st.emplace_back(t, q.s);
                 },
                 [](double, const Loop4::State&, const Loop4::Output&) {});
        if (st.size() > 10) {
          ++decays;
          longest = std::max(longest, st.back().first);
          for (const auto& [t, sv] : st) {
            const double dev = std::abs(sv - sl.s * std::exp(-ks * t)) / std::abs(sl.s);
            EXPECT_LT(dev, 1e-6) << "state " << i << " t=" << t;
            worst_decay = std::max(worst_decay, dev);
          }
        }
      }
    }
  }
  EXPECT_GE(in_band, 100);
  EXPECT_GE(decays, 20);
  measured("closed loop, in band: max |s' + k_s s| / (1 + k_s |s|) by FD (" + std::to_string(in_band) +
               " states)", worst, 1e-6);
  measured("closed loop: max |s(t) - s(0) e^{-k_s t}| / |s(0)| (" + std::to_string(decays) +
               " runs, up to t [ms] = " + std::to_string(1000 * longest) + ")", worst_decay, 1e-6);
}

}  // namespace
