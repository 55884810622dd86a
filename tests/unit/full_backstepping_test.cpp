// Chapter 7, full backstepping (docs/chapter7.md):
//   * the explicit time derivatives of the normal drag, A' and A'' by (7.1)-(7.10)
//     (aero/normal_drag_time_jet.hpp), against second-order forward-mode autodiff of normal_drag
//     along the same motion, at 1e5 random states;
//   * the controller (control/full_backstepping6.hpp): the z recursion (7.14) against the
//     hand-expanded errors; along closed-loop runs with the exact model (the drag at the control
//     point's airspeed), V' by central differences of the logged V equals -sum k_i |z_i|^2 to
//     integration accuracy; the model acceleration equals the plant's; T -> 0 is reported as
//     `singular`, finite; tracking converges on a helix and a figure-eight in wind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "test_support.hpp"
#include "vtolkit/aero/cylinder_vehicle.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/aero/normal_drag_time_jet.hpp"
#include "vtolkit/aero/aero_vtol6.hpp"
#include "vtolkit/control/full_backstepping6.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace {

using namespace vtolkit;
using vtolkit::test::AD2;
using vtolkit::test::jet2;
using vtolkit::test::jet_d1;
using vtolkit::test::jet_d2;
using vtolkit::test::jet_value;

Vec3<double> gaussian3(std::mt19937_64& rng, double sd) {
  std::normal_distribution<double> n(0.0, sd);
  return {n(rng), n(rng), n(rng)};
}

struct Motion {
  Vec3<double> v, v1, v2, r3, r31, r32;
};

/// A random motion: airspeed up to 25 m/s (a tenth of them below the smoothing-dominated 0.05 m/s,
/// a tenth along the axis), r3 on the sphere with r3' tangent and r3'' = tangent part - |r3'|^2 r3.
Motion random_motion(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Motion m;
  m.r3 = gaussian3(rng, 1.0).normalized();
  const double kind = u(rng);
  const Vec3<double> dir = gaussian3(rng, 1.0).normalized();
  if (kind < 0.1) m.v = dir * (0.05 * u(rng));
  else if (kind < 0.2) m.v = m.r3 * (25.0 * (2 * u(rng) - 1)) + dir * 1e-3 * u(rng);
  else m.v = dir * (25.0 * std::cbrt(u(rng)));
  m.v1 = gaussian3(rng, 10.0);
  m.v2 = gaussian3(rng, 30.0);
  auto tangent = [&](double sd) {
    const Vec3<double> x = gaussian3(rng, sd);
    return Vec3<double>(x - m.r3 * x.dot(m.r3));
  };
  m.r31 = tangent(2.0);
  m.r32 = tangent(10.0) - m.r3 * m.r31.squaredNorm();
  return m;
}

template <class Model>
void expect_time_jet_matches_autodiff(const aero::NormalDragParams<double>& p, const Model& model, int samples,
                                      unsigned seed, const char* what) {
  std::mt19937_64 rng(seed);
  double worst_rel[3] = {0, 0, 0}, worst_scaled[3] = {0, 0, 0};
  for (int i = 0; i < samples; ++i) {
    const Motion m = random_motion(rng);
    const aero::NormalDragTimeJet<double> j = aero::normal_drag_time_jet(p, model, m.v, m.v1, m.v2, m.r3, m.r31, m.r32);
    Vec3<AD2> v, r3;
    for (int k = 0; k < 3; ++k) {
      v[k] = jet2(m.v[k], m.v1[k], m.v2[k]);
      r3[k] = jet2(m.r3[k], m.r31[k], m.r32[k]);
    }
    const Vec3<AD2> A = aero::normal_drag(p, model, v, r3);
    Vec3<double> a0, a1, a2;
    for (int k = 0; k < 3; ++k) {
      a0[k] = jet_value(A[k]);
      a1[k] = jet_d1(A[k]);
      a2[k] = jet_d2(A[k]);
    }
    // relative to the size of the terms (the autodiff value is independent of (7.1)-(7.10)). Near
    // axial flow w = v - (v.r3) r3 cancels: both evaluations carry a relative rounding error of about
    // u |v| / |w| there (the problem's own conditioning), so the error is also reported over kappa.
    const Vec3<double> w = m.v - m.v.dot(m.r3) * m.r3;
    const double kappa = 1.0 + m.v.norm() / std::max(w.norm(), 1e-300);
    const double s0 = 1e-300 + a0.norm(), s1 = 1e-300 + a1.norm() + a0.norm(),
                 s2 = 1e-300 + a2.norm() + a1.norm() + a0.norm();
    const double e[3] = {(j.force - a0).norm() / s0, (j.rate - a1).norm() / s1, (j.accel - a2).norm() / s2};
    for (int k = 0; k < 3; ++k) {
      if (kappa < 100) worst_rel[k] = std::max(worst_rel[k], e[k]);
      worst_scaled[k] = std::max(worst_scaled[k], e[k] / kappa);
    }
    ASSERT_TRUE(j.accel.allFinite()) << what << " sample " << i;
  }
  std::printf("[time jet %s] %d motions: max relative error (|v|/|w| < 100) A %.2e, A' %.2e, A'' %.2e; "
              "over all, relative error / (1 + |v|/|w|) %.2e, %.2e, %.2e\n",
              what, samples, worst_rel[0], worst_rel[1], worst_rel[2], worst_scaled[0], worst_scaled[1], worst_scaled[2]);
  EXPECT_LT(worst_rel[0], 1e-11);
  EXPECT_LT(worst_rel[1], 1e-11);
  EXPECT_LT(worst_rel[2], 1e-11);
  for (double x : worst_scaled) EXPECT_LT(x, 1e-11);
}

TEST(FullBackstepping, DragTimeDerivativesMatchAutodiffAt1e5Motions) {
  const auto model = aero::cylinder_first_order_model<double>();
  auto p = aero::cylinder_drag_params<double>();
  expect_time_jet_matches_autodiff(p, model, 90000, 11, "Re from speed");
  p.reynolds = aero::ReynoldsVelocity::normal;
  expect_time_jet_matches_autodiff(p, model, 10000, 12, "Re from normal speed");
}

TEST(FullBackstepping, DragStagesAgreeWithTheOneCallJetAndTheJacobian) {
  // the staged evaluation (value, rate, accel) is the one-call jet, and directional() is the
  // analytic Jacobian of normal_drag_jet applied to the direction
  const auto model = aero::cylinder_first_order_model<double>();
  const auto p = aero::cylinder_drag_params<double>();
  std::mt19937_64 rng(13);
  for (int i = 0; i < 200; ++i) {
    const Motion m = random_motion(rng);
    const auto j = aero::normal_drag_time_jet(p, model, m.v, m.v1, m.v2, m.r3, m.r31, m.r32);
    auto st = aero::normal_drag_motion(p, model, m.v, m.r3);
    EXPECT_EQ(st.force, j.force);
    EXPECT_EQ(st.rate(m.v1, m.r31), j.rate);
    EXPECT_EQ(st.accel(m.v2, m.r32), j.accel);
    const auto jac = aero::normal_drag_jet(p, model, m.v, m.r3, aero::JetOrder::first);
    const Vec3<double> d = jac.d_v * m.v1 + jac.d_r3 * m.r31;
    EXPECT_LE((st.directional(m.v1, m.r31) - d).norm(), 1e-12 * (1 + d.norm())) << i;
    // A'' is affine in (v'', r3'') with the Jacobian as coefficient
    const Vec3<double> a_shift = st.accel(m.v2 + m.v1, m.r32 + m.r31) - st.accel(m.v2, m.r32);
    EXPECT_LE((a_shift - d).norm(), 1e-9 * (1 + d.norm() + j.accel.norm())) << i;
  }
}

// ---- the controller ------------------------------------------------------------------------

using Model = aero::FirstOrderAeroModel<double>;
using Full = FullBackstepping6Controller<double, Model>;

SymmetricVtolParams<double> vehicle() {
  SymmetricVtolParams<double> p;  // scenarios/chapter5/cylinder_wind.yaml: m 2, Ixx 0.05, Izz 0.03, l 0.2
  p.mass = 2.0;
  p.gravity = 9.81;
  p.Ixx = 0.05;
  p.Izz = 0.03;
  p.eccentricity = 0.2;
  return p;
}

/// The exact model of (7.11): AeroVtol6 with the drag evaluated at the control point's airspeed
/// sigma - w (the registered plants use the CG's, docs/chapter7.md section 1).
struct ControlPointDragVtol6 : aero::AeroVtol6<double, Model> {
  double airspeed_offset = 0;  ///< c: the drag sees v + c r3' - w
  State derivative(const State& s, const Input& u, const Mat3<double>& r) const noexcept {
    State d = Vtol6<double>{params}.derivative(s, u, r);  // (2.30)
    if (aero_enabled) {
      const Vec3<double> v = s.velocity + thrust_axis_rate(r, s.body_rate) * airspeed_offset - wind;
      d.velocity += aero::normal_drag(drag, coefficient, v, Vec3<double>(r.col(2))) / params.mass;
    }
    return d;
  }
  State derivative(const State& s, const Input& u) const noexcept { return derivative(s, u, rotation_matrix(s.attitude)); }
};
static_assert(ControllerFor<Full, RigidBodyPlant<ControlPointDragVtol6>>);

Full full_controller(const Vec3<double>& wind, bool aero_on = true) {
  Full k;
  k.vehicle = vehicle();
  k.gains.k = {1.0, 1.5, 2.0, 2.5};
  k.aero.enabled = aero_on;
  k.aero.mass = k.vehicle.mass;
  k.aero.drag = aero::cylinder_drag_params<double>();
  k.aero.coefficient = aero::cylinder_first_order_model<double>();
  k.wind = wind;
  return k;
}

ControlPointDragVtol6 exact_plant(const Full& k) {
  ControlPointDragVtol6 p;
  p.params = general_params(k.vehicle);
  p.aero_enabled = k.aero.enabled;
  p.drag = k.aero.drag;
  p.coefficient = k.aero.coefficient;
  p.wind = k.wind;
  p.airspeed_offset = k.offset();
  return p;
}

ReferenceTrajectory<double> helix(double radius, double rate, double climb) {
  ReferenceTrajectory<double> r;
  r.kind = ReferenceKind::helix;
  r.radius = radius;
  r.rate = rate;
  r.climb = climb;
  return r;
}

TEST(FullBackstepping, ErrorRecursionIsTheHandExpandedOne) {
  // z2 = e1 + k1 e0, z3 = e2 + (k1 + k2) e1 + (1 + k1 k2) e0,
  // z4 = e3 + (k1 + k2 + k3) e2 + (2 + k1 k2 + k1 k3 + k2 k3) e1 + (k1 + k3 + k1 k2 k3) e0
  Full k;
  k.gains.k = {0.7, 1.3, 2.9, 4.1};
  const auto c = k.z_coefficients();
  const double k1 = 0.7, k2 = 1.3, k3 = 2.9;
  const double expect[4][5] = {{1, 0, 0, 0, 0},
                               {k1, 1, 0, 0, 0},
                               {1 + k1 * k2, k1 + k2, 1, 0, 0},
                               {k1 + k3 + k1 * k2 * k3, 2 + k1 * k2 + k1 * k3 + k2 * k3, k1 + k2 + k3, 1, 0}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 5; ++j) EXPECT_NEAR(c[i][j], expect[i][j], 1e-14) << i << " " << j;
}

struct Logged {
  std::vector<double> t, V, Vdot_law;
  RunStatus status = RunStatus::ok;
  double final_error = 0, max_model_mismatch = 0, max_condition = 0, min_thrust = 1e300;
  bool finite = true;
};

/// A closed-loop run on the exact model, logging V and -sum k_i |z_i|^2 (from the logged z_i and the
/// gains, not the law's own rate) every `dt`.
Logged fly(const Full& k, const RigidBodyState<double>& s0, double duration, double dt, double tol = 1e-11) {
  Vtol6ClosedLoop<Full, ControlPointDragVtol6> loop;
  static_cast<ControlPointDragVtol6&>(loop.plant) = exact_plant(k);
  loop.plant.control_point_offset = k.offset();
  loop.controller = k;
  auto x = loop.initial_state(s0);
  SimulationOptions o;
  o.duration = duration;
  o.sample_period = dt;
  o.rtol = o.atol = tol;
  Logged L;
  auto on_sample = [&](double t, const auto& xs, const Full::Output& out) {
    L.t.push_back(t);
    L.V.push_back(out.diag.lyapunov);
    double r = 0;
    for (int i = 0; i < 4; ++i) r -= k.gains.k[i] * out.diag.z[i].squaredNorm();
    L.Vdot_law.push_back(r);
    L.finite = L.finite && out.finite() && std::isfinite(out.diag.lyapunov);
    L.max_condition = std::max(L.max_condition, out.diag.condition);
    L.min_thrust = std::min(L.min_thrust, out.diag.thrust);
    // the law's lambda'' = (T r3 + A)/m - g Ez against the plant's own control-point acceleration
    const RigidBodyState<double> st = decltype(loop)::plant_state(xs);
    const Vec3<double> acc = control_point_acceleration(static_cast<const ControlPointDragVtol6&>(loop.plant), st,
                                                        out.input, k.offset());
    const auto c = k.z_coefficients();
    // e2 = z3 - c21 e1 - c20 e0, with e0, e1 from the plant state
    const ControlPoint6<double> p = to_control_point(st, k.offset(), rotation_matrix(st.attitude));
    const Vec3<double> e0 = p.lambda - out.diag.reference.p, e1 = p.sigma - out.diag.reference.v;
    const Vec3<double> e2 = out.diag.z[2] - e1 * c[2][1] - e0 * c[2][0];
    L.max_model_mismatch = std::max(L.max_model_mismatch, (e2 + out.diag.reference.a - acc).norm());
    L.final_error = e0.norm();
  };
  L.status = simulate(loop, x, o, on_sample, [](double, const auto&, const auto&) {}).status;
  return L;
}

RigidBodyState<double> start_near(const Full& k, const Vec3<double>& offset, const Vec3<double>& velocity) {
  RigidBodyState<double> s;
  const ReferenceJet<double> r = k.reference.jet(0.0);
  s.position = r.p + offset - Vec3<double>(0, 0, k.offset());
  s.velocity = r.v + velocity;
  return s;
}

/// max over interior samples of |central-difference V' - (-sum k |z|^2)| / (|V'| + 1e-3 max V), the
/// difference over +-`stride` samples
double worst_lyapunov_identity(const Logged& L, std::size_t stride = 1) {
  double vmax = 0, worst = 0;
  for (double v : L.V) vmax = std::max(vmax, v);
  for (std::size_t i = stride; i + stride < L.V.size(); ++i) {
    const double fd = (L.V[i + stride] - L.V[i - stride]) / (L.t[i + stride] - L.t[i - stride]);
    worst = std::max(worst, std::abs(fd - L.Vdot_law[i]) / (std::abs(L.Vdot_law[i]) + 1e-3 * vmax));
  }
  return worst;
}

TEST(FullBackstepping, LyapunovRateIsMinusSumKzSquaredAlongTheExactModel) {
  // a climbing helix (r = 10 m at 0.5 rad/s, 5 m/s) in a 4 m/s wind, from 1 m and 1 m/s off
  Full k = full_controller(Vec3<double>(4, 0, 0));
  k.reference = helix(10.0, 0.5, 0.5);
  const Logged L = fly(k, start_near(k, Vec3<double>(1, -0.5, 0.5), Vec3<double>(0.5, 1, 0)), 6.0, 0.002);
  ASSERT_EQ(L.status, RunStatus::ok);
  ASSERT_TRUE(L.finite);
  const double worst = worst_lyapunov_identity(L), worst_2h = worst_lyapunov_identity(L, 2);
  std::printf("[full, exact model] helix in wind: V %.3g -> %.3g, worst relative |V'_fd - (-sum k|z|^2)| %.2e, "
              "model lambda'' vs plant %.2e m/s^2, cond(M) <= %.2f, T >= %.2f N\n",
              L.V.front(), L.V.back(), worst, L.max_model_mismatch, L.max_condition, L.min_thrust);
  std::printf("  with the difference over 4 ms instead of 2 ms: %.2e (the central difference's h^2 truncation)\n", worst_2h);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(worst_2h, 3.0 * worst);  // the residual is the difference quotient's, not the law's
  EXPECT_LT(L.max_model_mismatch, 1e-9);
  // V' < 0: V non-increasing sample to sample
  for (std::size_t i = 1; i < L.V.size(); ++i) EXPECT_LE(L.V[i], L.V[i - 1] * (1 + 1e-9)) << L.t[i];
}

TEST(FullBackstepping, ZeroThrustIsReportedSingularNeverNaN) {
  Full k = full_controller(Vec3<double>(4, 0, 0));
  RigidBodyState<double> s;
  s.velocity = Vec3<double>(3, 0, 0);
  s.body_rate = Vec3<double>(0.3, -0.2, 0);
  const RigidBodyKinematics<double> kin = rigid_body_kinematics(s);
  for (double T : {0.0, 1e-9, -1.0}) {
    const Full::Output out = k.compute(0.0, kin, Full::Memory{T, 0.0});
    EXPECT_TRUE(out.singular) << T;
    EXPECT_TRUE(out.finite()) << T;
  }
  EXPECT_FALSE(k.compute(0.0, kin, Full::Memory{19.6, 0.0}).singular);
  // closed loop: the extension's thrust driven through 0 (T(0) = 0.5 N, T'(0) = -50 N/s)
  Vtol6ClosedLoop<Full, ControlPointDragVtol6> loop;
  static_cast<ControlPointDragVtol6&>(loop.plant) = exact_plant(k);
  loop.controller = k;
  auto x = loop.initial_state(s);
  x[decltype(loop)::memory_offset] = 0.5;
  x[decltype(loop)::memory_offset + 1] = -50.0;
  SimulationOptions o;
  o.duration = 2.0;
  bool finite = true;
  const SimulationReport rep = simulate(
      loop, x, o, [&](double, const auto&, const Full::Output& out) { finite = finite && out.finite(); },
      [](double, const auto&, const auto&) {});
  EXPECT_EQ(rep.status, RunStatus::singular);
  EXPECT_LT(rep.t_end, 0.05);
  EXPECT_TRUE(finite);
  for (double v : x) EXPECT_TRUE(std::isfinite(v));
}

TEST(FullBackstepping, TracksAHelixAndAFigureEightInWind) {
  struct Case {
    const char* name;
    ReferenceTrajectory<double> ref;
    Vec3<double> wind;
  };
  ReferenceTrajectory<double> eight;
  eight.kind = ReferenceKind::figure_eight;
  eight.radius = 15.0;
  eight.rate = 0.4;
  eight.climb = 0.0;
  for (const Case& c : {Case{"helix r 20 m, 10 m/s, wind 4 m/s", helix(20.0, 0.5, 0.5), Vec3<double>(4, 0, 0)},
                        Case{"figure-eight r 15 m, wind (3, -2, 0) m/s", eight, Vec3<double>(3, -2, 0)}}) {
    Full k = full_controller(c.wind);
    k.reference = c.ref;
    const Logged L = fly(k, start_near(k, Vec3<double>(2, -1, 1), Vec3<double>(0, 0, 0)), 20.0, 0.05, 1e-9);
    std::printf("[full, exact model] %s: V %.3g -> %.3g, |e(20 s)| %.2e m, cond(M) <= %.2f, T in [%.2f, ...] N\n",
                c.name, L.V.front(), L.V.back(), L.final_error, L.max_condition, L.min_thrust);
    EXPECT_EQ(L.status, RunStatus::ok) << c.name;
    EXPECT_LT(L.final_error, 1e-4) << c.name;
    EXPECT_LT(L.V.back(), 1e-8 * L.V.front()) << c.name;
  }
}

}  // namespace
