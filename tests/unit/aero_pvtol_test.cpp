// The planar cylindrical vehicle of Chapter 6 (docs/chapter6.md sections 11-12): the PVTOL with the
// normal drag (aero::AeroPvtol), the planar aero cascade (AeroCascadePvtolController) and velocity
// tracking. Independent checks: the drag against the first-order cross-flow formula written out in
// the plane; the inversion residual through the plant's drag; the rates by nested autodiff of the
// tangential residual; the drag-free cascade bit for bit; closed-loop error dynamics against the
// closed-form solutions of the designed linear equations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "test_support.hpp"
#include "vtolkit/aero/aero_pvtol.hpp"
#include "vtolkit/aero/cylinder_vehicle.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/control/aero_cascade_pvtol_controller.hpp"
#include "vtolkit/control/any_virtual_control.hpp"
#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/plants.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace vtolkit {
namespace {

using test::AD2;
using test::jet2;
using test::jet_d1;
using test::jet_d2;
using Model = aero::FirstOrderAeroModel<double>;
using Plant = aero::AeroPvtol<double, Model>;
using Law = NonNegativeThrustLaw<double, ModifiedThrustLaw<double>>;
template <class VC>
using Ctrl = AeroCascadePvtolController<double, VC, Law, Model>;
constexpr double kG = 9.81, kMass = 2.0;

Plant cylinder_plant(const Vec2<double>& wind, double eps = 0.0) {
  Plant p;
  p.params.gravity = kG;
  p.params.epsilon = eps;
  p.aero_enabled = true;
  p.mass = kMass;
  p.drag = aero::cylinder_drag_params<double>();
  p.coefficient = aero::cylinder_first_order_model<double>();
  p.wind = wind;
  return p;
}

template <class VC = PlainVirtualControl<double>>
Ctrl<VC> controller_for(const Plant& p, AeroInversionMethod method = AeroInversionMethod::numerical) {
  Ctrl<VC> k;
  k.virtual_control.gains = {1, 2, 1, 2};
  k.attitude.gains = {4, 4};
  k.gravity = p.params.gravity;
  k.epsilon = p.params.epsilon;
  k.aero.enabled = p.aero_enabled;
  k.aero.mass = p.mass;
  k.aero.drag = p.drag;
  k.aero.coefficient = p.coefficient;
  k.wind = p.wind;
  k.method = method;
  k.newton.gravity = p.params.gravity;
  return k;
}

/// The first-order cross-flow drag in the plane, written out: A = -q CN0(Re(V)) n w (docs/chapter6.md
/// section 3: the smoothing cancels for CN = CN0 (1 - s^2)).
Vec2<double> hand_drag(const Plant& p, const Vec2<double>& v, double theta) {
  const Vec2<double> r(-std::sin(theta), std::cos(theta));
  const double eps = p.drag.smoothing_speed;
  const Vec2<double> w = v - r * v.dot(r);
  const double n = std::sqrt(w.squaredNorm() + eps * eps), V = std::sqrt(v.squaredNorm() + eps * eps);
  const double cn0 = p.coefficient.cross_flow(p.drag.density * V * p.drag.reference_length / p.drag.viscosity);
  return -0.5 * p.drag.density * p.drag.reference_area * cn0 * n * w;
}

PvtolState<double> random_state(std::mt19937_64& rng, double speed) {
  std::uniform_real_distribution<double> u(-1, 1);
  PvtolState<double> s;
  s.x = 5 * u(rng);
  s.y = 5 * u(rng);
  s.vx = speed * u(rng);
  s.vy = 0.5 * speed * u(rng);
  s.theta = 0.6 * u(rng);
  s.omega = u(rng);
  return s;
}

TEST(AeroPvtol, DragIsTheFirstOrderCrossFlowInThePlane) {
  const Plant p = cylinder_plant(Vec2<double>(3, -1));
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    const PvtolState<double> s = random_state(rng, 25);
    const Vec2<double> A = p.aero_force(s, std::cos(s.theta), std::sin(s.theta));
    const Vec2<double> B = hand_drag(p, p.air_velocity(s), s.theta);
    ASSERT_NEAR((A - B).norm(), 0.0, 1e-12 * (1 + B.norm()));
    const PvtolState<double> d = p.derivative(s, {kG, 0.3});
    ASSERT_NEAR(d.vx, -kG * std::sin(s.theta) + B.x() / kMass, 1e-12 * (1 + B.norm()));
    ASSERT_NEAR(d.vy, kG * std::cos(s.theta) - kG + B.y() / kMass, 1e-12 * (1 + B.norm()));
  }
}

TEST(AeroPvtol, InversionResidualAndRatesUnderAutodiff) {
  // eps = 0: the control point is the CG, so the model's sigma', sigma'' are the plant's exactly
  const Plant p = cylinder_plant(Vec2<double>(4, 0));
  const auto k = controller_for(p);
  std::mt19937_64 rng(11);
  int checked = 0;
  double worst_res = 0, worst_d1 = 0, worst_d2 = 0;
  for (int i = 0; i < 400; ++i) {
    const PvtolState<double> s = random_state(rng, 20);
    const auto kin = pvtol_kinematics(s);
    const auto mem = k.initial_memory(0.0, kin);
    const auto out = k.compute(0.0, kin, mem);
    if (out.inversion_status != AeroInversionStatus::converged) continue;
    ++checked;
    const auto& d = out.diag;
    const Vec2<double> F = d.a_d + Vec2<double>(0, kG);
    const Vec2<double> v = p.air_velocity(s);
    // residual through the plant's drag at roll k2
    const Vec2<double> r2(-std::sin(d.k2), std::cos(d.k2));
    const Vec2<double> res = r2 * d.k1 + hand_drag(p, v, d.k2) / kMass - F;
    worst_res = std::max(worst_res, res.norm());
    ASSERT_LT(res.norm(), 1e-10 * (1 + F.norm())) << i;
    // the model's acceleration is the plant's (exact knowledge, eps = 0)
    const PvtolState<double> dx = p.derivative(s, out.plant_input());
    ASSERT_NEAR(out.a.x(), dx.vx, 1e-12 * (1 + F.norm()));
    ASSERT_NEAR(out.a.y(), dx.vy, 1e-12 * (1 + F.norm()));
    // its rate: d/dt [r u_bar + A(v, r)/m] along theta' = omega, u_bar' and v' = a, by autodiff
    {
      const AD2 th = jet2(s.theta, s.omega, 0.0), ub = jet2(d.u1_bar, d.u1_bar_dot, 0.0);
      const Vec3<AD2> v3(jet2(v.x(), out.a.x(), 0.0), AD2(0.0), jet2(v.y(), out.a.y(), 0.0));
      const Vec3<AD2> r3(-sin(th), AD2(0.0), cos(th));
      const Vec3<AD2> A = aero::normal_drag(p.drag, p.coefficient, v3, r3);
      const AD2 ax = -sin(th) * ub + A.x() / AD2(kMass), ay = cos(th) * ub + A.z() / AD2(kMass);
      ASSERT_NEAR(jet_d1(ax), out.a_dot.x(), 1e-10 * (1 + out.a_dot.norm()));
      ASSERT_NEAR(jet_d1(ay), out.a_dot.y(), 1e-10 * (1 + out.a_dot.norm()));
    }
    // the plain virtual control's derivatives, -C1 sigma - C2 a and -C1 a - C2 a'
    ASSERT_NEAR(d.a_d_dot.x(), -s.vx - 2 * out.a.x(), 1e-12 * (1 + F.norm()));
    ASSERT_NEAR(out.a_d_ddot.y(), -out.a.y() - 2 * out.a_dot.y(), 1e-12 * (1 + out.a_dot.norm()));
    // the rates: the tangential residual (A(v, r(k2))/m - F).t(k2), t = dr/dk2, vanishes to second
    // order along F(t), v(t), k2(t) built from the controller's derivatives
    const AD2 psi = jet2(d.k2, d.k2_dot, d.k2_ddot);
    const Vec3<AD2> v3(jet2(v.x(), out.a.x(), out.a_dot.x()), AD2(0.0), jet2(v.y(), out.a.y(), out.a_dot.y()));
    const Vec3<AD2> r3(-sin(psi), AD2(0.0), cos(psi));
    const Vec3<AD2> A = aero::normal_drag(p.drag, p.coefficient, v3, r3);
    const AD2 Fx = jet2(F.x(), d.a_d_dot.x(), out.a_d_ddot.x()), Fy = jet2(F.y(), d.a_d_dot.y(), out.a_d_ddot.y());
    const AD2 f = -(A.x() / AD2(kMass) - Fx) * cos(psi) - (A.z() / AD2(kMass) - Fy) * sin(psi);
    const double scale = 1 + std::abs(d.k2_ddot) * F.norm() + out.a_d_ddot.norm();
    worst_d1 = std::max(worst_d1, std::abs(jet_d1(f)) / scale);
    worst_d2 = std::max(worst_d2, std::abs(jet_d2(f)) / scale);
    ASSERT_NEAR(jet_d1(f), 0.0, 1e-10 * scale) << i;
    ASSERT_NEAR(jet_d2(f), 0.0, 1e-9 * scale) << i;
  }
  std::printf("[ planar inversion ] %d of 400 converged; residual <= %.1e m/s^2; tangential residual d/dt <= %.1e, "
              "d2/dt2 <= %.1e (relative)\n",
              checked, worst_res, worst_d1, worst_d2);
  EXPECT_GT(checked, 360);
}

template <class VC>
void expect_drag_free_bit_for_bit(std::uint64_t seed) {
  Plant p = cylinder_plant(Vec2<double>(5, 0), 0.05);
  auto k = controller_for<VC>(p);
  k.aero.enabled = false;
  CascadeController<double, VC, Law> c;
  c.virtual_control = k.virtual_control;
  c.attitude = k.attitude;
  c.gravity = k.gravity;
  c.epsilon = k.epsilon;
  using Mem = typename Ctrl<VC>::Memory;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 300; ++i) {
    const PvtolState<double> s = random_state(rng, 5);
    std::array<double, Mem::size> raw{};
    for (auto& x : raw) x = n(rng);
    const Mem m = Mem::read(raw.begin());
    const auto kin = pvtol_kinematics(s);
    const auto a = c.compute(0.0, kin, m);
    const auto b = k.compute(0.0, kin, m);
    ASSERT_EQ(a.u1, b.u1) << i;
    ASSERT_EQ(a.u2, b.u2) << i;
    std::array<double, Mem::size> ra{}, rb{};
    a.memory_rate.write(ra.begin());
    b.memory_rate.write(rb.begin());
    for (int j = 0; j < Mem::size; ++j) ASSERT_EQ(ra[j], rb[j]) << i;
    ASSERT_EQ(c.initial_memory(0.0, kin).k2_ref, k.initial_memory(0.0, kin).k2_ref);
  }
}

TEST(AeroPvtol, WithTheModelOffItIsThePvtolCascadeBitForBit) {
  expect_drag_free_bit_for_bit<PlainVirtualControl<double>>(1);
  expect_drag_free_bit_for_bit<SaturatedVirtualControl<double>>(2);
  expect_drag_free_bit_for_bit<DynamicVirtualControl<double>>(3);
}

struct PlanarRun {
  RunStatus status{RunStatus::ok};
  double final_error = 0;       ///< |(lambda - lambda_r, sigma - v_r)| at the end
  double final_velocity_error = 0;
  double max_zeta_dev = 0;      ///< max |zeta1(t) - closed form|
  double max_error_dev = 0;     ///< max |e(t) - closed form| (starts with zeta1 = zeta1' = 0)
  double drag_over_weight = 0;  ///< |A| / (m g) at the end
  int not_converged = 0;
};

/// Fly `k` on `plant` from `s0`; compare zeta1 with (z0 + (z0' + 2 z0) t) e^{-2t} (d1 = d2 = 4) and, if
/// `expect_error`, the translational error with its designed solution.
template <class K, class Expect>
PlanarRun fly(const Plant& plant, const K& k, const PvtolState<double>& s0, double duration, Expect&& expect_error) {
  ClosedLoop<PvtolPlantOf<Plant>, K> loop;
  static_cast<Plant&>(loop.plant) = plant;
  loop.controller = k;
  auto x = loop.initial_state(s0);
  SimulationOptions o;
  o.duration = duration;
  o.sample_period = 0.05;
  o.rtol = o.atol = 1e-10;
  PlanarRun r;
  bool first = true;
  double z0 = 0, z0d = 0;
  auto on_sample = [&](double t, const auto& xs, const auto& out) {
    const auto kin = loop.kinematics(xs);
    const auto ref = k.reference.jet(t);
    if (first) {
      z0 = out.diag.zeta1;
      z0d = out.diag.zeta2;
      first = false;
    }
    r.max_zeta_dev = std::max(r.max_zeta_dev, std::abs(out.diag.zeta1 - (z0 + (z0d + 2 * z0) * t) * std::exp(-2 * t)));
    r.max_error_dev = std::max(r.max_error_dev, expect_error(t, kin.cg, ref));
    if (out.inversion_status != AeroInversionStatus::converged) ++r.not_converged;
    const Vec2<double> e(kin.cg.x - ref.p.x(), kin.cg.y - ref.p.y()), ev(kin.cg.vx - ref.v.x(), kin.cg.vy - ref.v.y());
    r.final_error = std::sqrt(e.squaredNorm() + ev.squaredNorm());
    r.final_velocity_error = ev.norm();
    r.drag_over_weight = loop.plant.aero_force(kin.cg, kin.c, kin.s).norm() / (plant.mass * kG);
  };
  r.status = simulate(loop, x, o, on_sample, [](double, const auto&, const auto&) {}).status;
  return r;
}

auto no_expectation = [](double, const PvtolState<double>&, const auto&) { return 0.0; };

/// A state on the attitude demand: theta = k2, omega = k2' (zeta1 = zeta1' = 0). k2 does not depend on
/// theta or omega and k2' not on omega (eps = 0, plain virtual control).
template <class K>
PvtolState<double> on_demand(const K& k, PvtolState<double> s) {
  for (int i = 0; i < 2; ++i) {
    const auto kin = pvtol_kinematics(s);
    const auto out = k.compute(0.0, kin, k.initial_memory(0.0, kin));
    s.theta = out.diag.k2;
    s.omega = out.diag.k2_dot;
  }
  return s;
}

TEST(AeroPvtol, NoSteadyOffsetInWindAtHoverAndInForwardFlight) {
  const Plant wind = cylinder_plant(Vec2<double>(8, 0));
  // hover in an 8 m/s wind: the drag-free PVTOL cascade stands off downwind, the aero cascade does not
  auto free = controller_for(wind);
  free.aero.enabled = false;
  const PlanarRun a = fly(wind, free, {}, 30, no_expectation);
  const PlanarRun b = fly(wind, controller_for(wind), {}, 30, no_expectation);
  const PlanarRun c = fly(wind, controller_for(wind, AeroInversionMethod::approximate), {}, 30, no_expectation);
  // steady forward flight at 12 m/s (position tracking of lambda_r = (12 t, 0)) in still air and into a
  // 5 m/s headwind, from rest
  const Plant still = cylinder_plant(Vec2<double>(0, 0)), head = cylinder_plant(Vec2<double>(-5, 0));
  auto fwd = [](const Plant& p) {
    auto k = controller_for(p);
    k.reference.from = k.reference.to = Vec2<double>(12, 0);
    return k;
  };
  const PlanarRun d = fly(still, fwd(still), {}, 30, no_expectation);
  const PlanarRun e = fly(head, fwd(head), {}, 30, no_expectation);
  for (const PlanarRun* r : {&a, &b, &c, &d, &e}) ASSERT_EQ(r->status, RunStatus::ok);
  std::printf("[ planar wind ] hover in 8 m/s: drag-free %.3f, numerical %.1e, approximate %.1e; forward 12 m/s: still "
              "air %.1e (drag %.2f of the weight), 5 m/s headwind %.1e (drag %.2f); not converged %d %d %d\n",
              a.final_error, b.final_error, c.final_error, d.final_error, d.drag_over_weight, e.final_error,
              e.drag_over_weight, b.not_converged, d.not_converged, e.not_converged);
  EXPECT_GT(a.final_error, 1.0);
  EXPECT_LT(b.final_error, 1e-6);
  EXPECT_LT(c.final_error, 0.05 * a.final_error);
  EXPECT_LT(d.final_error, 1e-6);
  EXPECT_LT(e.final_error, 1e-6);
  EXPECT_GT(d.drag_over_weight, 0.3);
  EXPECT_EQ(b.not_converged + d.not_converged + e.not_converged, 0);
}

TEST(AeroPvtol, DesignedErrorDynamicsAlongClosedLoopRuns) {
  const Plant p = cylinder_plant(Vec2<double>(6, 0));
  // (1) from an arbitrary start (off the attitude demand): zeta1'' = -d1 zeta1 - d2 zeta1'
  {
    auto k = controller_for(p);
    k.reference.from = k.reference.to = Vec2<double>(8, 0);
    PvtolState<double> s0;
    s0.x = 3;
    s0.y = -2;
    s0.vx = 1;
    s0.theta = 0.4;
    s0.omega = -0.5;
    const PlanarRun r = fly(p, k, s0, 10, no_expectation);
    ASSERT_EQ(r.status, RunStatus::ok);
    std::printf("[ planar error dynamics ] zeta1 against its closed form: %.1e rad\n", r.max_zeta_dev);
    EXPECT_LT(r.max_zeta_dev, 1e-6);
  }
  // (2) on the attitude demand at t = 0, position tracking: e'' = -C1 e - C2 e' per axis (c1 = 1, c2 = 2:
  // e = (e0 + (e0' + e0) t) e^{-t}), the speed-change reference included (septic blend 4 -> 10 m/s)
  {
    auto k = controller_for(p);
    k.reference.from = Vec2<double>(4, 0);
    k.reference.to = Vec2<double>(10, 1);
    k.reference.start = 1;
    k.reference.duration = 3;
    PvtolState<double> s0;
    s0.x = 2;
    s0.y = -1;
    s0.vx = 6;
    s0.vy = 0.5;
    s0 = on_demand(k, s0);
    const Vec2<double> e0(s0.x, s0.y), e0d(s0.vx - 4, s0.vy);
    auto expect = [&](double t, const PvtolState<double>& cg, const auto& ref) {
      const Vec2<double> e(cg.x - ref.p.x(), cg.y - ref.p.y());
      return (e - (e0 + (e0d + e0) * t) * std::exp(-t)).norm();
    };
    const PlanarRun r = fly(p, k, s0, 10, expect);
    ASSERT_EQ(r.status, RunStatus::ok);
    std::printf("[ planar error dynamics ] position tracking from the demand: |e - closed form| <= %.1e m, zeta1 %.1e\n",
                r.max_error_dev, r.max_zeta_dev);
    EXPECT_LT(r.max_error_dev, 1e-6);
  }
  // (3) velocity tracking on the demand: e_v' = -C2 e_v, e_v = e_v0 e^{-2t}, through the same blend
  {
    auto k = controller_for(p);
    k.tracking = PlanarTracking::velocity;
    k.reference.from = Vec2<double>(4, 0);
    k.reference.to = Vec2<double>(14, 0);
    k.reference.start = 1;
    k.reference.duration = 4;
    PvtolState<double> s0;
    s0.x = 7;  // the position is not tracked
    s0.vx = 6;
    s0.vy = -1;
    s0 = on_demand(k, s0);
    const Vec2<double> ev0(s0.vx - 4, s0.vy);
    auto expect = [&](double t, const PvtolState<double>& cg, const auto& ref) {
      return (Vec2<double>(cg.vx - ref.v.x(), cg.vy - ref.v.y()) - ev0 * std::exp(-2 * t)).norm();
    };
    const PlanarRun r = fly(p, k, s0, 10, expect);
    ASSERT_EQ(r.status, RunStatus::ok);
    std::printf("[ planar error dynamics ] velocity tracking from the demand: |e_v - closed form| <= %.1e m/s; "
                "final |e_v| %.1e, drag %.2f of the weight (14 m/s with a 6 m/s tailwind)\n",
                r.max_error_dev, r.final_velocity_error, r.drag_over_weight);
    EXPECT_LT(r.max_error_dev, 1e-6);
    EXPECT_LT(r.final_velocity_error, 1e-6);
  }
}

TEST(AeroPvtol, VelocityReferenceDerivativesAreThoseOfItsJet) {
  PlanarVelocityReference<double> ref;
  ref.from = Vec2<double>(1, -2);
  ref.to = Vec2<double>(5, 3);
  ref.start = 0.5;
  ref.duration = 2;
  const double h = 1e-5;
  for (double t : {0.0, 0.6, 1.3, 2.4, 3.0}) {
    const auto j = ref.jet(t), jp = ref.jet(t + h), jm = ref.jet(t - h);
    EXPECT_NEAR(((jp.p - jm.p) / (2 * h) - j.v).norm(), 0.0, 1e-8) << t;
    EXPECT_NEAR(((jp.v - jm.v) / (2 * h) - j.a).norm(), 0.0, 1e-7) << t;
    EXPECT_NEAR(((jp.a - jm.a) / (2 * h) - j.j).norm(), 0.0, 1e-6) << t;
    EXPECT_NEAR(((jp.j - jm.j) / (2 * h) - j.s).norm(), 0.0, 1e-5) << t;
  }
  // after the blend: v_r = to, and the position is from t + (to - from)(t - start - duration/2)
  const auto end = ref.jet(4.0);
  EXPECT_NEAR((end.v - ref.to).norm(), 0.0, 1e-15);
  EXPECT_NEAR((end.p - (ref.from * 4.0 + (ref.to - ref.from) * (4.0 - 0.5 - 1.0))).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace vtolkit
