// Chapter 5: the 6DOF cascade controller (approximate backstepping) - derivatives against automatic
// differentiation, the closed-loop structure along trajectories for every virtual control x
// attitude error x thrust law, planar consistency with the PVTOL cascade, hard starts, tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "cascade6_support.hpp"
#include "vtolkit/control/sampled_cascade6.hpp"

namespace vtolkit::test {
namespace {

using V3 = Vec3<double>;
using Loop4 = PvtolClosedLoop<Controller4<double>>;

// ---- derivatives -------------------------------------------------------------------------------

// r3d = F/|F| with F(t) = F0 + F1 t + F2 t^2/2: the analytic r3d', r3d'' of
// invert_thrust_direction against second-order forward-mode AD of the same normalisation.
TEST(Cascade6Inversion, DirectionDerivativesMatchAutodiff) {
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 200; ++trial) {
    V3 F0(u(rng), u(rng), u(rng)), F1(u(rng), u(rng), u(rng)), F2(u(rng), u(rng), u(rng));
    if (F0.norm() < 0.1) continue;
    const DesiredThrustDirection<double> d = invert_thrust_direction(F0, F1, F2, 1e-12);
    ASSERT_FALSE(d.singular);
    Vec3<AD2> F;
    for (int i = 0; i < 3; ++i) F[i] = jet2(F0[i], F1[i], F2[i]);
    const AD2 n = sqrt(F.x() * F.x() + F.y() * F.y() + F.z() * F.z());
    EXPECT_NEAR(d.k1, jet_value(n), 1e-12);
    EXPECT_NEAR(d.k1_dot, jet_d1(n), 1e-10);
    for (int i = 0; i < 3; ++i) {
      const AD2 r = F[i] / n;
      EXPECT_NEAR(d.r3d[i], jet_value(r), 1e-12);
      EXPECT_NEAR(d.r3d_dot[i], jet_d1(r), 1e-10 * (1 + std::abs(jet_d1(r))));
      EXPECT_NEAR(d.r3d_ddot[i], jet_d2(r), 1e-9 * (1 + std::abs(jet_d2(r))));
    }
  }
  // F = 0 is reported, not divided by
  EXPECT_TRUE(invert_thrust_direction(V3::Zero().eval(), V3::Ones().eval(), V3::Ones().eval(), 1e-12).singular);
}

// The 3D thrust laws' rates against first-order AD along F(t), r3(t).
TEST(Cascade6ThrustLaws, RatesMatchAutodiff) {
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> u(-2, 2);
  for (const LawSpec& spec : all_laws()) {
    const AnyThrustLaw<double> law = make_law<double>(spec);
    const AnyThrustLaw<AD> law_ad = make_law<AD>(spec);
    for (int trial = 0; trial < 100; ++trial) {
      V3 F(u(rng), u(rng), 9.81 + u(rng)), Fd(u(rng), u(rng), u(rng));
      V3 r3(u(rng), u(rng), u(rng));
      r3.normalize();
      const V3 w(u(rng), u(rng), u(rng));
      const V3 r3d = cross(w, r3);  // a rotation rate
      Vec3<AD> Fa, ra;
      for (int i = 0; i < 3; ++i) {
        Fa[i] = ad(F[i], Fd[i]);
        ra[i] = ad(r3[i], r3d[i]);
      }
      const AD v = law_ad.value(Fa, ra);
      if (std::abs(val(v)) < 1e-6) continue;  // the clamp's kink
      EXPECT_NEAR(law.value(F, r3), val(v), 1e-12) << spec.name();
      EXPECT_NEAR(law.rate(F, Fd, r3, r3d), der(v), 1e-9 * (1 + std::abs(der(v)))) << spec.name();
    }
  }
}

// The weighted law interpolates: rho = 1 is the modified law, rho = 0 is vertical feedback
// linearisation (a_dz + g)/(cos theta cos phi) (docs/chapter5.md#sec-2.3, the analogue of (3.70)).
TEST(Cascade6ThrustLaws, WeightedLimits) {
  const V3 F(0.7, -1.3, 8.2);
  for (double roll : {-0.6, 0.1, 1.2})
    for (double pitch : {-0.4, 0.3}) {
      const Mat3<double> R = rotation_from_euler(EulerAngles<double>{roll, pitch, 0.3});
      const V3 r3 = R.col(2);
      EXPECT_NEAR(WeightedThrustLaw<double>{1.0}.value(F, r3), ModifiedThrustLaw<double>{}.value(F, r3), 1e-12);
      EXPECT_NEAR(WeightedThrustLaw<double>{0.0}.value(F, r3), F.z() / (std::cos(pitch) * std::cos(roll)), 1e-12);
    }
}

// The angles error reports `singular` (instead of grinding through 1/cos rates) within its
// tolerance of the pitch singularity (cos theta < 1e-3) and of r3d = +-Ex (phi_d undefined); the
// sphere error has no such states.
TEST(Cascade6Attitude, AnglesReportTheirSingularitiesTheSphereDoesNot) {
  const EulerAttitudeBackstepping<double> angles;
  const SphereAttitudeBackstepping<double> sphere;
  DesiredThrustDirection<double> up;  // r3d = Ez, at rest
  const V3 w(0.1, -0.2, 0.0);
  for (double pitch : {kPiD / 2 - 5e-4, -kPiD / 2 + 5e-4, kPiD / 2 - 2e-3}) {
    const Mat3<double> R = rotation_from_euler(EulerAngles<double>{0.3, pitch, 0.2});
    const bool near = std::cos(pitch) < 1e-3;
    EXPECT_EQ(angles.compute(R, w, up).singular, near) << pitch;
    EXPECT_FALSE(sphere.compute(R, w, up).singular);
    EXPECT_TRUE(std::isfinite(sphere.compute(R, w, up).wx_dot));
  }
  DesiredThrustDirection<double> side;
  side.r3d = V3(1, 2e-4, 3e-4).normalized();
  const Mat3<double> R = rotation_from_euler(EulerAngles<double>{0.3, 0.2, 0.1});
  EXPECT_TRUE(angles.compute(R, w, side).singular);
  EXPECT_FALSE(sphere.compute(R, w, side).singular);
  side.r3d = V3(1, 0.1, 0.1).normalized();
  EXPECT_FALSE(angles.compute(R, w, side).singular);
}

// The sphere error alone (a fixed desired direction, the attitude kinematics and w' as commanded,
// RK4 at 2 ms): from 300 random large-angle starts inside the guaranteed set V(0) < d1 pi^2/2
// (tilt errors 1-3.1 rad, rates up to 1.5 rad/s, any yaw rate) and from the exactly inverted
// rest state, the direction error converges exponentially: V never increases and theta_e(t) stays
// below 2.5 A (1 + t) e^{-t} (the double pole of s^2 + 2 s + 1; A fitted per run on [0, 2] s),
// and after 15 s it is below 1e-4 rad.
TEST(Cascade6Attitude, SphereErrorConvergesExponentiallyFromLargeAngles) {
  const SphereAttitudeBackstepping<double> law;  // d1 = 1, d2 = 2
  DesiredThrustDirection<double> goal;           // r3d = Ez, at rest
  std::mt19937 rng(56);
  std::uniform_real_distribution<double> u(-1, 1), ang(1.0, 3.1);
  double worst_final = 0, worst_ratio = 0;
  int runs = 0, beyond_2_5 = 0;
  for (int trial = 0; trial < 301; ++trial) {
    Quaternion<double> q;
    Vec3<double> w;
    if (trial == 300) {  // exactly inverted at rest: the antipode rule must turn it
      q = Quaternion<double>{0, 1, 0, 0};
      w = V3::Zero();
    } else {
      const double tilt = ang(rng), az = kPiD * u(rng), yaw = kPiD * u(rng);
      const Quaternion<double> qt{std::cos(tilt / 2), -std::sin(az) * std::sin(tilt / 2), std::cos(az) * std::sin(tilt / 2), 0};
      const Quaternion<double> qz{std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
      q = qt * qz;
      w = V3(1.5 * u(rng), 1.5 * u(rng), 3 * u(rng));
    }
    AttitudeCommand6<double> c0 = law.compute(rotation_matrix(q), w, goal);
    if (trial < 300 && !(c0.lyapunov < 0.95 * kPiD * kPiD / 2)) continue;
    ++runs;
    const double dt = 2e-3, theta0 = c0.error_angle;
    double V_prev = c0.lyapunov, A = 0;
    auto rhs = [&](const Quaternion<double>& qq, const Vec3<double>& ww, Quaternion<double>& dq, Vec3<double>& dw) {
      const AttitudeCommand6<double> c = law.compute(rotation_matrix(qq), ww, goal);
      dq = quaternion_derivative(qq, ww, 1.0);
      dw = V3(c.wx_dot, c.wy_dot, 0.0);  // wz conserved (no yaw torque): the gyroscopic terms are the law's
    };
    auto axpy = [](const Quaternion<double>& a, double h, const Quaternion<double>& b) {
      return Quaternion<double>{a.w + h * b.w, a.x + h * b.x, a.y + h * b.y, a.z + h * b.z};
    };
    for (int k = 1; k <= 7500; ++k) {
      Quaternion<double> k1q, k2q, k3q, k4q;
      Vec3<double> k1w, k2w, k3w, k4w;
      rhs(q, w, k1q, k1w);
      rhs(axpy(q, dt / 2, k1q), w + dt / 2 * k1w, k2q, k2w);
      rhs(axpy(q, dt / 2, k2q), w + dt / 2 * k2w, k3q, k3w);
      rhs(axpy(q, dt, k3q), w + dt * k3w, k4q, k4w);
      q = Quaternion<double>{q.w + dt / 6 * (k1q.w + 2 * k2q.w + 2 * k3q.w + k4q.w),
                             q.x + dt / 6 * (k1q.x + 2 * k2q.x + 2 * k3q.x + k4q.x),
                             q.y + dt / 6 * (k1q.y + 2 * k2q.y + 2 * k3q.y + k4q.y),
                             q.z + dt / 6 * (k1q.z + 2 * k2q.z + 2 * k3q.z + k4q.z)};
      w += dt / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
      const AttitudeCommand6<double> c = law.compute(rotation_matrix(q), w, goal);
      const double t = k * dt;
      ASSERT_LE(c.lyapunov, V_prev + 1e-9 * (1 + V_prev)) << "trial " << trial << " t " << t;
      V_prev = c.lyapunov;
      const double env = (1 + t) * std::exp(-t);
      if (t <= 2.0) A = std::max(A, c.error_angle / env);
      else worst_ratio = std::max(worst_ratio, c.error_angle / (A * env));
      if (k == 7500) worst_final = std::max(worst_final, c.error_angle);
    }
    if (theta0 > 2.5) ++beyond_2_5;
  }
  std::printf("  %d runs (%d from beyond 2.5 rad): worst theta_e(15 s) %.3g rad, worst theta_e / (A (1+t) e^-t) after 2 s %.3g\n",
              runs, beyond_2_5, worst_final, worst_ratio);
  EXPECT_GT(runs, 150);
  EXPECT_GT(beyond_2_5, 30);  // beyond 143 degrees of error
  EXPECT_LT(worst_final, 1e-4);
  EXPECT_LT(worst_ratio, 2.5);  // within a constant of the linear envelope (measured 1.73)
}

// ---- closed-loop structure ---------------------------------------------------------------------

struct Trace {
  std::vector<double> t, V, ew2, z1, z2, z1d, z2d, err;
  std::vector<V3> a_d, a_d_dot;
  RunStatus status;
  std::size_t steps = 0;
};

template <class Loop>
Trace trace(const Loop& loop, const RigidBodyState<double>& s0, double duration, double period) {
  Trace tr;
  auto x = loop.initial_state(s0);
  SimulationOptions o;
  o.duration = duration;
  o.sample_period = period;
  o.rtol = o.atol = 1e-11;
  const double c = loop.controller.offset();
  auto on_sample = [&](double t, const typename Loop::State& xs, const typename Loop::Output& out) {
    const auto& a = out.diag.attitude;
    tr.t.push_back(t);
    tr.V.push_back(a.lyapunov);
    tr.ew2.push_back(a.zeta1_dot * a.zeta1_dot + a.zeta2_dot * a.zeta2_dot);
    tr.z1.push_back(a.zeta1);
    tr.z2.push_back(a.zeta2);
    tr.z1d.push_back(a.zeta1_dot);
    tr.z2d.push_back(a.zeta2_dot);
    tr.a_d.push_back(out.diag.a_d);
    tr.a_d_dot.push_back(out.diag.a_d_dot);
    // translational structure: lambda'' = a_d + psi with psi = (T_bar/m) r3 - F (2.48)
    const RigidBodyState<double> s = Loop::plant_state(xs);
    const V3 acc = control_point_acceleration(loop.plant, s, out.input, c);
    tr.err.push_back((acc - (out.diag.a_d + out.diag.psi)).norm());
  };
  const auto rep = simulate(loop, x, o, on_sample, [](double, const auto&, const auto&) {});
  tr.status = rep.status;
  tr.steps = rep.steps;
  return tr;
}

// Along trajectories of every virtual control x attitude error x thrust law (wz = 0):
//  - the control point obeys lambda'' = a_d + psi (the translational error is f + psi);
//  - angles: zeta follows the linear prediction zeta'' = -d1 zeta - d2 zeta' exactly;
//  - sphere: V(t) = V(0) - d2 int |e_w|^2 (V' = -d2 |e_w|^2);
//  - a_d' is the time derivative of a_d (finite differences of the samples).
TEST(Cascade6Structure, HoldsAlongTrajectoriesForEveryCombination) {
  const Vehicle6 veh;
  const double c = veh.Ixx / (veh.mass * veh.l);
  const RigidBodyState<double> s0 =
      state6(V3(0.8, -0.6, 0.4), V3(-0.3, 0.5, 0.2), 0.5, -0.3, 0.7, V3(0.4, -0.2, 0.0), c);
  int runs = 0;
  for_each_cascade6([&]<class VC, class Att>(int vi, int ai) {
    for (const LawSpec& law : all_laws()) {
      if (law.vertical_linearisation()) continue;  // singular at 90 degrees of tilt: not a global law
      const auto loop = make_loop6<VC, Att>(law, veh);
      const double dt = 1e-3;
      const Trace tr = trace(loop, s0, 6.0, dt);
      const std::string what = std::string(virtual6_name(vi)) + "/" + attitude6_name(ai) + "/" + law.name();
      ASSERT_EQ(tr.status, RunStatus::ok) << what;
      ++runs;
      double worst_acc = 0, worst_zeta = 0, worst_rate = 0, ew_int = 0;
      for (std::size_t k = 0; k < tr.t.size(); ++k) {
        worst_acc = std::max(worst_acc, tr.err[k]);
        if (ai == 0) {
          const auto p1 = second_order_solution(1, 2, tr.z1[0], tr.z1d[0], tr.t[k]);
          const auto p2 = second_order_solution(1, 2, tr.z2[0], tr.z2d[0], tr.t[k]);
          worst_zeta = std::max({worst_zeta, std::abs(tr.z1[k] - p1[0]), std::abs(tr.z2[k] - p2[0])});
        }
        if (k > 0) ew_int += 0.5 * dt * (tr.ew2[k] + tr.ew2[k - 1]);
        if (ai == 1) worst_zeta = std::max(worst_zeta, std::abs(tr.V[k] - (tr.V[0] - 2.0 * ew_int)));
        if (k > 0 && k + 1 < tr.t.size()) {
          const V3 fd = (tr.a_d[k + 1] - tr.a_d[k - 1]) / (2 * dt);
          worst_rate = std::max(worst_rate, (fd - tr.a_d_dot[k]).norm() / (1 + tr.a_d_dot[k].norm()));
        }
      }
      EXPECT_LT(worst_acc, 1e-9) << what;
      EXPECT_LT(worst_zeta, ai == 0 ? 1e-7 : 1e-5 * tr.V[0]) << what;
      EXPECT_LT(worst_rate, 2e-3) << what;  // central differences on a 1 ms grid, kinks of the clamp included
    }
  });
  EXPECT_EQ(runs, 6 * 9);
}

// The modified law minimises the interconnection: |psi_mod| = k1 sin(angle)/m <= |psi_conv| =
// 2 k1 sin(angle/2)/m at every state (3.41 in 3D), and T_mod = k1 cos(angle).
TEST(Cascade6Structure, ModifiedLawMinimisesInterconnection) {
  const Vehicle6 veh;
  const double c = veh.Ixx / (veh.mass * veh.l);
  auto conv = make_loop6<PlainVirtualControl6<double>, SphereAttitudeBackstepping<double>>({LawKind::conventional, 1}, veh);
  auto mod = make_loop6<PlainVirtualControl6<double>, SphereAttitudeBackstepping<double>>({LawKind::modified, 1}, veh);
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> u(-2, 2), ang(-3.1, 3.1);
  for (int trial = 0; trial < 500; ++trial) {
    const RigidBodyState<double> s =
        state6(V3(u(rng), u(rng), u(rng)), V3(u(rng), u(rng), u(rng)), ang(rng), 0.5 * ang(rng), ang(rng),
               V3(u(rng), u(rng), 0), c);
    const auto oc = conv.controller.compute(s, {}, 0.0);
    const auto om = mod.controller.compute(s, {}, 0.0);
    const double angle = om.diag.attitude.error_angle, k1 = om.diag.k1 / veh.mass;
    EXPECT_NEAR(om.diag.psi_norm, k1 * std::sin(angle), 1e-9 * (1 + k1));
    EXPECT_NEAR(oc.diag.psi_norm, 2 * k1 * std::sin(angle / 2), 1e-9 * (1 + k1));
    EXPECT_LE(om.diag.psi_norm, oc.diag.psi_norm + 1e-12);
    EXPECT_NEAR(om.diag.T_bar, om.diag.k1 * std::cos(angle), 1e-9 * (1 + k1));
  }
}

// ---- planar consistency ------------------------------------------------------------------------

// In the Ey-Ez plane (pitch = yaw = 0, wy = wz = 0) the 6DOF cascade is the PVTOL cascade:
// PVTOL (x, y, theta, u1, u2, eps) <-> 6DOF (y, z, roll, Tz/m, wx', c), with the PVTOL's x gains on
// the horizontal axes and its y gains on the vertical one. Checked for every thrust law with the
// plain and the saturated virtual control and both attitude errors, and for the radial added
// dynamics, against test_support's PVTOL loop (integration tolerance 1e-11).
TEST(Cascade6Planar, ReproducesThePvtolCascade) {
  const Vehicle6 veh{1.0, 1.0, 0.02, 0.01, 0.1};  // g = 1 as in the thesis's PVTOL runs
  const double c = veh.Ixx / (veh.mass * veh.l);  // = eps
  Config cfg;
  cfg.gravity = veh.gravity;
  cfg.epsilon = c;
  const std::vector<std::array<double, 6>> starts = {  // lambda_x, sigma_x, lambda_y, sigma_y, theta, omega
      {0.7, -0.2, -0.5, 0.3, 0.6, -0.4}, {-1.0, 0.5, 0.8, -0.6, -1.2, 0.8}, {0.2, 0.0, -1.0, 0.0, 2.5, 0.0}};
  int compared = 0;
  for_each_cascade6([&]<class VC, class Att>(int vi, int ai) {
    for (const LawSpec& law : all_laws()) {
      if (law.vertical_linearisation()) continue;
      for (const auto& st : starts) {
        // PVTOL
        Loop4 p4;
        p4.plant.params.gravity = cfg.gravity;
        p4.plant.params.epsilon = c;
        p4.controller.virtual_control.part = PlainVirtualControl<double>{};
        if (vi == 1) p4.controller.virtual_control = make_virtual<double>(0);  // tanh, b0 = 0.5
        if (vi == 2) p4.controller.virtual_control = make_virtual<double>(5);  // radial dynamics
        p4.controller.attitude.gains = {1.0, 2.0};
        p4.controller.thrust_law = make_law<double>(law);
        p4.controller.gravity = cfg.gravity;
        p4.controller.epsilon = c;
        ControlPointState<double> cp{st[0], st[1], st[2], st[3], st[4], st[5]};
        auto xp = p4.initial_state(to_centre_of_gravity(cp, c));
        // 6DOF
        auto loop = make_loop6<VC, Att>(law, veh, 0.5, /*deflect=*/false);
        if constexpr (requires { loop.controller.virtual_control.v_eps; }) loop.controller.virtual_control.c0 = 0.8;
        auto x6 = loop.initial_state(state6(V3(0, st[0], st[2]), V3(0, st[1], st[3]), st[4], 0, 0, V3(st[5], 0, 0), c));
        SimulationOptions o;
        o.duration = 8.0;
        o.sample_period = 0.05;
        o.rtol = o.atol = 1e-11;
        std::vector<std::array<double, 5>> a, b;
        simulate(p4, xp, o, [&](double, const auto& xs, const auto& out) {
          const ControlPointState<double> q = p4.control_point(xs);
          a.push_back({q.lambda_x, q.lambda_y, q.theta, out.u1, out.u2});
        }, [](double, const auto&, const auto&) {});
        simulate(loop, x6, o, [&](double, const auto& xs, const auto& out) {
          const auto s = decltype(loop)::plant_state(xs);
          const auto p = to_control_point(s, c);
          const EulerAngles<double> e = euler_from_rotation(rotation_matrix(s.attitude));
          const double wx_dot = out.input.torque.x() / veh.Ixx;  // l Ty / Ixx, wy = wz = 0
          b.push_back({p.lambda.y(), p.lambda.z(), e.roll, out.input.thrust / veh.mass, wx_dot});
          EXPECT_LT(std::abs(p.lambda.x()) + std::abs(e.pitch), 1e-9);
        }, [](double, const auto&, const auto&) {});
        const std::string what = std::string(virtual6_name(vi)) + "/" + attitude6_name(ai) + "/" + law.name();
        ASSERT_EQ(a.size(), b.size()) << what;
        for (std::size_t k = 0; k < a.size(); ++k) {
          EXPECT_NEAR(a[k][0], b[k][0], 1e-7) << what << " k=" << k;
          EXPECT_NEAR(a[k][1], b[k][1], 1e-7) << what << " k=" << k;
          EXPECT_NEAR(wrap_to_pi(a[k][2] - b[k][2]), 0.0, 1e-7) << what << " k=" << k;
          EXPECT_NEAR(a[k][3], b[k][3], 1e-6 * (1 + std::abs(a[k][3]))) << what << " k=" << k;
          EXPECT_NEAR(a[k][4], b[k][4], 1e-6 * (1 + std::abs(a[k][4]))) << what << " k=" << k;
        }
        ++compared;
      }
    }
  });
  EXPECT_EQ(compared, 6 * 9 * 3);
}

// ---- hard starts -------------------------------------------------------------------------------

// Inverted, large lateral offset, high rates, for every thrust law x cure x attitude error: the
// run reports a status (no non-finite value, no crash), and every global law settles (with the
// sphere error; with angles, or reports the Euler singularity). Settle times (|mu| < 0.05 from
// then on) are printed. Vertical feedback linearisation (rho = 0) is not global (singular at 90
// degrees of tilt): only the reporting is checked for it.
TEST(Cascade6HardStarts, RecoverOrReport) {
  const Vehicle6 veh;
  const double c = veh.Ixx / (veh.mass * veh.l);
  struct Start {
    const char* name;
    RigidBodyState<double> s;
  };
  const std::vector<Start> starts = {
      {"inverted", state6(V3(0.3, -0.2, -1.0), V3::Zero(), 3.1, 0.02, 0.0, V3::Zero(), c)},
      {"inverted-exact", state6(V3(0.0, 0.0, -1.0), V3::Zero(), kPiD, 0.0, 0.0, V3::Zero(), c)},
      {"lateral", state6(V3(12.0, -9.0, 4.0), V3(-3.0, 2.0, 1.0), 0.0, 0.0, 0.0, V3::Zero(), c)},
      {"rates", state6(V3(0.5, 0.5, 0.0), V3(1.0, -1.0, 0.5), 0.4, -0.2, 1.0, V3(8.0, -6.0, 0.0), c)},
      {"yaw-spin", state6(V3(0.5, -0.5, 0.5), V3::Zero(), 1.0, 0.5, 0.0, V3(1.0, 1.0, 5.0), c)}};
  for_each_cascade6([&]<class VC, class Att>(int vi, int ai) {
    for (const LawSpec& law : all_laws()) {
      const auto loop = make_loop6<VC, Att>(law, veh);
      for (const Start& st : starts) {
        auto x = loop.initial_state(st.s);
        SimulationOptions o;
        o.duration = 40.0;
        o.sample_period = 0.05;
        o.max_steps = 20000;
        double settle = -1, last_bad = 0, final_mu = 0;
        bool finite = true;
        const auto rep = simulate(loop, x, o, [&](double t, const auto&, const auto& out) {
          finite = finite && out.finite() && std::isfinite(out.diag.mu_norm);
          if (out.diag.mu_norm >= 0.05) last_bad = t;
          final_mu = out.diag.mu_norm;
        }, [](double, const auto&, const auto&) {});
        if (rep.status == RunStatus::ok && last_bad < o.duration - 1.0) settle = last_bad;
        const std::string what = std::string(virtual6_name(vi)) + "/" + attitude6_name(ai) + "/" + law.name() + "/" + st.name;
        EXPECT_TRUE(finite) << what;
        for (double v : x) EXPECT_TRUE(std::isfinite(v)) << what;
        std::printf("  %-52s %-9s settle %7.2f s  final |mu| %9.3g  steps %zu\n", what.c_str(), to_string(rep.status), settle,
                    final_mu, rep.steps);
        const bool global = !law.vertical_linearisation();
        EXPECT_TRUE(!global || rep.status == RunStatus::ok || (ai == 0 && rep.status == RunStatus::singular)) << what;
        // The saturated cure bounds the vertical acceleration by b0 (4.14): from a start that builds
        // up a large fall (the conventional law thrusts downwards while inverted) it recovers slowly
        // (a saturated double integrator) - status ok, no settling claim within 40 s.
        if (vi == 1 && law.kind == LawKind::conventional) continue;
        // angles: the pitch singularity may be met (reported as singular); the sphere is global
        if (global && ai == 1) {
          EXPECT_GE(settle, 0.0) << what;
        }
        if (global && ai == 0) {
          EXPECT_TRUE(settle >= 0.0 || rep.status == RunStatus::singular) << what;
        }
      }
    }
  });
}

// ---- tracking ------------------------------------------------------------------------------------

TEST(Cascade6Tracking, HelixAndStepReferences) {
  const Vehicle6 veh;
  const double c = veh.Ixx / (veh.mass * veh.l);
  for (int ai = 0; ai < 2; ++ai) {
    auto run = [&]<class Att>(const ReferenceTrajectory<double>& ref, double& final_mu, std::size_t& events) {
      auto loop = make_loop6<PlainVirtualControl6<double>, Att>({LawKind::nonneg_modified, 1}, veh);
      loop.controller.reference = ref;
      auto x = loop.initial_state(state6(V3(0, 0, 0), V3::Zero(), 0.2, -0.1, 0, V3::Zero(), c));
      SimulationOptions o;
      o.duration = 30;
      o.sample_period = 0.1;
      const auto rep = simulate(loop, x, o, [&](double, const auto&, const auto& out) { final_mu = out.diag.mu_norm; },
                                [](double, const auto&, const auto&) {});
      EXPECT_EQ(rep.status, RunStatus::ok);
      events = rep.events;
    };
    ReferenceTrajectory<double> helix;
    helix.kind = ReferenceKind::helix;
    helix.centre = V3(0, 0, 1);
    helix.radius = 2;
    helix.rate = 0.8;
    helix.climb = 0.3;
    ReferenceTrajectory<double> step;
    step.kind = ReferenceKind::step;
    step.p1 = V3(3, -2, 1);
    step.t_step = 2.0;
    double mu_h = 1, mu_s = 1;
    std::size_t ev_h = 0, ev_s = 0;
    if (ai == 0) {
      run.template operator()<EulerAttitudeBackstepping<double>>(helix, mu_h, ev_h);
      run.template operator()<EulerAttitudeBackstepping<double>>(step, mu_s, ev_s);
    } else {  // sphere
      run.template operator()<SphereAttitudeBackstepping<double>>(helix, mu_h, ev_h);
      run.template operator()<SphereAttitudeBackstepping<double>>(step, mu_s, ev_s);
    }
    EXPECT_LT(mu_h, 1e-6) << attitude6_name(ai);  // exponential tracking of the helix
    EXPECT_LT(mu_s, 1e-5) << attitude6_name(ai);
    EXPECT_GE(ev_s, 1u) << "the step is located as an event";
  }
}

// ---- added dynamics in 3D (docs/chapter5.md#sec-5) --------------------------------------------------

// F of (4.23) with the 3D h2: zero outside |s| < c0 g and continuous through it (f(c0 g) = 0);
// inside, F = f (h1 + h2) with h2 . v = 0 (all Prop. 4.3.1's storage argument needs), h2 normal to v
// on the side away from the singular point, |h2| <= K; without deflection F is radial.
TEST(Cascade6AddedDynamics, ForceProperties) {
  DynamicVirtualControl6<double> dyn;
  DynamicVirtualControl6<double> radial;
  radial.deflect = false;
  const double g = dyn.gravity, r = dyn.c0 * g;
  std::mt19937 rng(55);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    V3 sv(u(rng), u(rng), u(rng));
    sv *= 1.2 * r;
    const V3 value = sv - V3(0, 0, g);  // a_d_bar with s = sv
    const V3 rate = V3(u(rng), u(rng), u(rng)) * 3.0;
    const V3 F = dyn.force(value, rate), Fr = radial.force(value, rate);
    const double n = sv.norm();
    if (n >= r) {
      EXPECT_EQ(F.norm(), 0.0);
      continue;
    }
    ++inside;
    const double f = dyn.magnitude(n);
    const V3 h1 = sv / n, h2 = F / f - h1;
    EXPECT_NEAR(h2.dot(rate), 0.0, 1e-9 * (1 + rate.norm()));
    EXPECT_LE(h2.norm(), dyn.K * (1 + 1e-9));
    EXPECT_GE(h2.dot(h1), -1e-12);  // away from the singular point
    EXPECT_NEAR((Fr - h1 * f).norm(), 0.0, 1e-12 * (1 + f));
  }
  EXPECT_GT(inside, 500);
  // continuity at the boundary and at v -> 0
  const V3 rate(0.3, -0.2, 0.1);
  for (double eps : {1e-3, 1e-6, 1e-9}) {
    const V3 value = V3(r * (1 - eps), 0, 0) - V3(0, 0, g);
    EXPECT_LT(dyn.force(value, rate).norm(), 1e3 * eps);
    const V3 inner = V3(0.3 * r, 0.1 * r, 0) - V3(0, 0, g);
    EXPECT_NEAR((dyn.force(inner, rate * eps) - radial.force(inner, rate)).norm(), 0.0, 1e2 * eps * dyn.K);
  }
}

// Prop. 4.3.1 in 3D along trajectories aimed at the singularity: the Fig. 4.2 start (g = 1, at rest,
// upright, conventional law) lambda = k (-1.285, 0, 1.285) rotated by rot in the x-z plane, and
// pushed out of that plane by lambda_y. The plain law's a_d passes close to -g Ez; the added
// dynamics keep s = a_d_bar + g Ez away from 0 and cut the peak lateral angular acceleration.
// In the plane (k = 1, rot = 0, lambda_y = 0) this is Fig. 4.2 itself: the PVTOL's values are
// peak |u2| 1488 (A) and 62.4 (C) (tests/regression/chapter4_test.cpp).
TEST(Cascade6AddedDynamics, AimedStatesStayOffTheSingularity) {
  const Vehicle6 veh{1.0, 1.0, 0.02, 0.01, 0.1};
  const double c = veh.Ixx / (veh.mass * veh.l);
  int close = 0;
  for (double k : {0.9, 1.0, 1.1})
    for (double rot : {-0.05, 0.0, 0.05})
      for (double ly : {0.0, 0.05}) {
        const V3 lam(k * 1.285 * (-std::cos(rot) - std::sin(rot)), ly, k * 1.285 * (std::cos(rot) - std::sin(rot)));
        double min_s[2] = {1e9, 1e9}, peak_u2[2] = {0, 0};
        RunStatus status[2];
        auto run = [&]<class VC>(int which) {
          const auto loop = make_loop6<VC, SphereAttitudeBackstepping<double>>({LawKind::conventional, 1}, veh, 0.5);
          auto x = loop.initial_state(state6(lam, V3::Zero(), 0, 0, 0, V3::Zero(), c));
          SimulationOptions o;
          o.duration = 15;
          o.sample_period = 1e-3;
          o.max_steps = 50000;
          status[which] = simulate(loop, x, o, [&](double, const auto&, const auto& out) {
            V3 sv = out.diag.a_d;
            sv.z() += veh.gravity;
            min_s[which] = std::min(min_s[which], sv.norm());
            peak_u2[which] = std::max(peak_u2[which], std::hypot(out.input.torque.x(), out.input.torque.y()) / veh.Ixx);
          }, [](double, const auto&, const auto&) {}).status;
        };
        run.template operator()<PlainVirtualControl6<double>>(0);
        run.template operator()<DynamicVirtualControl6<double>>(1);
        std::printf("  k %.1f rot %+.2f lambda_y %.2f: plain %-3s min|s| %.4f peak|u2| %8.4g | dynamic %-3s min|s| %.4f peak|u2| %8.4g\n",
                    k, rot, ly, to_string(status[0]), min_s[0], peak_u2[0], to_string(status[1]), min_s[1], peak_u2[1]);
        EXPECT_EQ(status[1], RunStatus::ok);
        EXPECT_GE(min_s[1], std::min(min_s[0], 0.25));
        if (min_s[0] < 0.1) {
          ++close;
          EXPECT_GT(min_s[1], 0.25);
          EXPECT_LT(peak_u2[1] * 5, peak_u2[0]);
        }
        if (k == 1.0 && rot == 0.0 && ly == 0.0) {
          EXPECT_NEAR(peak_u2[0], 1488, 15);
          EXPECT_NEAR(peak_u2[1], 62.4, 1.0);
        }
      }
  EXPECT_GE(close, 6);
}

// Sampled-data control (the flight-software mode: update() at a fixed rate, inputs held) converges
// to the continuous closed loop as the rate grows.
TEST(Cascade6Sampled, ConvergesToTheContinuousLoop) {
  const Vehicle6 veh;
  const double c = veh.Ixx / (veh.mass * veh.l);
  const auto loop = make_loop6<DynamicVirtualControl6<double>, SphereAttitudeBackstepping<double>>({LawKind::nonneg_modified, 1}, veh);
  const RigidBodyState<double> s0 = state6(V3(1, -1, 0.5), V3(0.3, 0, 0), 1.0, 0.4, 0, V3(0.5, 0, 0), c);
  auto final_of = [&](double rate) {
    auto x = loop.initial_state(s0);
    SimulationOptions o;
    o.duration = 6;
    o.sample_period = 0.5;
    o.control_rate = rate;
    o.integrator = Integrator::rk4;
    o.fixed_step = rate > 0 ? 0.25 / rate : 1e-3;
    const auto rep = simulate(loop, x, o, [](double, const auto&, const auto&) {}, [](double, const auto&, const auto&) {});
    EXPECT_EQ(rep.status, RunStatus::ok);
    return decltype(loop)::plant_state(x).position;
  };
  const V3 ref = final_of(0);
  const double e100 = (final_of(100) - ref).norm(), e400 = (final_of(400) - ref).norm();
  std::printf("  |x(6) - continuous|: 100 Hz %.3g m, 400 Hz %.3g m\n", e100, e400);
  EXPECT_LT(e400, e100);
  EXPECT_LT(e400, 1e-2);
}

// The firmware form: SampledCascade6<Cascade6Controller<float, ...>>::update at 200 Hz on a plant
// integrated here with RK4 under zero-order hold, against simulate()'s sampled-data mode in double
// (the same update rules): the two trajectories agree to float precision.
TEST(Cascade6Sampled, FloatFirmwareLoopMatchesTheSampledSimulation) {
  const Vehicle6 veh;
  const double c = veh.Ixx / (veh.mass * veh.l);
  const double rate = 200, dt = 1 / rate, duration = 5;
  const RigidBodyState<double> s0 = state6(V3(1, -0.5, 0.5), V3(0.2, 0.1, 0), 0.8, -0.3, 0.2, V3(0.3, -0.2, 0), c);
  // reference: simulate() in sampled-data mode
  const auto loop = make_loop6<DynamicVirtualControl6<double>, SphereAttitudeBackstepping<double>>({LawKind::nonneg_modified, 1}, veh);
  auto x = loop.initial_state(s0);
  SimulationOptions o;
  o.duration = duration;
  o.sample_period = duration;
  o.control_rate = rate;
  o.integrator = Integrator::rk4;
  o.fixed_step = dt / 4;
  ASSERT_EQ(simulate(loop, x, o, [](double, const auto&, const auto&) {}, [](double, const auto&, const auto&) {}).status,
            RunStatus::ok);
  const RigidBodyState<double> ref = decltype(loop)::plant_state(x);
  // firmware: float controller, plant in double
  using CF = Cascade6Controller<float, DynamicVirtualControl6<float>, AnyThrustLaw<float>, SphereAttitudeBackstepping<float>>;
  CF kf;
  kf.vehicle = SymmetricVtolParams<float>{1.0f, 9.81f, 0.02f, 0.01f, 0.1f, 1.0f};
  kf.thrust_law = make_law<float>({LawKind::nonneg_modified, 1});
  kf.yaw_damping = 0.02f;
  SampledCascade6<CF> fw(kf);
  const Vtol6<double> plant{general_params(veh.params())};
  RigidBodyState<double> s = s0;
  using Arr = std::array<double, RigidBodyState<double>::size>;
  for (int k = 0; k < static_cast<int>(duration * rate + 0.5); ++k) {
    RigidBodyState<float> sf;
    sf.position = s.position.cast<float>();
    sf.velocity = s.velocity.cast<float>();
    sf.attitude = Quaternion<float>{float(s.attitude.w), float(s.attitude.x), float(s.attitude.y), float(s.attitude.z)};
    sf.body_rate = s.body_rate.cast<float>();
    CF::Output out;
    ASSERT_TRUE(fw.update(sf, float(dt), out)) << "k=" << k;
    Vtol6Input<double> u;
    u.thrust = out.input.thrust;
    u.torque = out.input.torque.cast<double>();
    auto f = [&](const Arr& a) {
      Arr d;
      plant.derivative(RigidBodyState<double>::read(a.begin()), u).write(d.begin());
      return d;
    };
    Arr a;
    s.write(a.begin());
    for (int sub = 0; sub < 4; ++sub) {  // RK4, four steps per control period as above
      const double h = dt / 4;
      Arr k1 = f(a), t1, t2, t3;
      for (std::size_t i = 0; i < a.size(); ++i) t1[i] = a[i] + 0.5 * h * k1[i];
      Arr k2 = f(t1);
      for (std::size_t i = 0; i < a.size(); ++i) t2[i] = a[i] + 0.5 * h * k2[i];
      Arr k3 = f(t2);
      for (std::size_t i = 0; i < a.size(); ++i) t3[i] = a[i] + h * k3[i];
      Arr k4 = f(t3);
      for (std::size_t i = 0; i < a.size(); ++i) a[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    s = RigidBodyState<double>::read(a.begin());
  }
  EXPECT_NEAR(fw.time(), duration, 1e-4);
  EXPECT_LT((s.position - ref.position).norm(), 1e-3);
  EXPECT_LT((s.velocity - ref.velocity).norm(), 1e-3);
  EXPECT_GT((ref.position - s0.position).norm(), 0.5);  // a non-trivial trajectory
}

// ---- scalar types ------------------------------------------------------------------------------

TEST(Cascade6Scalar, FloatAgreesWithDouble) {
  const Vehicle6 veh;
  const double c = veh.Ixx / (veh.mass * veh.l);
  using CF = Cascade6Controller<float, PlainVirtualControl6<float>, AnyThrustLaw<float>, SphereAttitudeBackstepping<float>>;
  CF kf;
  kf.vehicle = SymmetricVtolParams<float>{1.0f, 9.81f, 0.02f, 0.01f, 0.1f, 1.0f};
  kf.thrust_law = make_law<float>({LawKind::nonneg_modified, 1});
  const auto loop = make_loop6<PlainVirtualControl6<double>, SphereAttitudeBackstepping<double>>({LawKind::nonneg_modified, 1}, veh);
  std::mt19937 rng(54);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    const RigidBodyState<double> s = state6(V3(u(rng), u(rng), u(rng)), V3(u(rng), u(rng), u(rng)), 2 * u(rng), u(rng),
                                            3 * u(rng), V3(u(rng), u(rng), 0), c);
    RigidBodyState<float> sf;
    sf.position = s.position.cast<float>();
    sf.velocity = s.velocity.cast<float>();
    sf.attitude = Quaternion<float>{float(s.attitude.w), float(s.attitude.x), float(s.attitude.y), float(s.attitude.z)};
    sf.body_rate = s.body_rate.cast<float>();
    const auto od = loop.controller.compute(s, {}, 0.0);
    const auto of = kf.compute(sf, {}, 0.0f);
    EXPECT_NEAR(of.input.thrust, od.input.thrust, 1e-3 * (1 + std::abs(od.input.thrust)));
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(of.input.torque[i], od.input.torque[i], 2e-3 * (1 + od.input.torque.norm()));
  }
}

}  // namespace
}  // namespace vtolkit::test
