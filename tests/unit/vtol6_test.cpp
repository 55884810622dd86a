// The 6DOF core of section 2.4: attitude (2.27)-(2.29), the general vehicle (2.30) with E
// (2.36)-(2.38), the symmetric vehicle (2.43)-(2.44) and the control point (2.46)-(2.48).
//   * R(eta) = Rx Ry Rz in closed form; the quaternion of eta gives the same R; T(eta) (2.29)
//     against a finite difference of R; the pitch singularity is detected;
//   * the quaternion plant conserves |q| and matches an integration of (2.30) in angles;
//   * energy, angular and linear momentum are conserved with zero input;
//   * (2.30) with E of (2.38) and tau = (l Ty, -l Tx, tau_z) is (2.43); the printed (2.36)/(2.44)
//     conventions are not;
//   * the control-point acceleration does not depend on Tx, Ty (c = Ixx/(m l), T_bar with the m);
//     with wz != 0 the extra term appears; without the m the augmentation is wrong;
//   * float and double agree to float precision; AutoDiffScalar instantiates and differentiates.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <random>

#include "vtol6_support.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test6;

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

EulerAngles<double> random_angles(std::mt19937& rng, double max_pitch = 1.4) {
  std::uniform_real_distribution<double> ang(-kPi6, kPi6), pitch(-max_pitch, max_pitch);
  return {ang(rng), pitch(rng), ang(rng)};
}

double mat_diff(const Mat3<double>& a, const Mat3<double>& b) { return (a - b).cwiseAbs().maxCoeff(); }

// ---- attitude -----------------------------------------------------------------------------------

TEST(Rotation, ClosedFormIsRollThenPitchThenYaw) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const auto e = random_angles(rng, kPi6);
    const Mat3<double> r = rotation_from_euler(e);
    EXPECT_LT(mat_diff(r, rotation_x(e.roll) * rotation_y(e.pitch) * rotation_z(e.yaw)), 1e-14);  // (2.27)
    EXPECT_LT(mat_diff(r * r.transpose(), Mat3<double>::Identity()), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
    EXPECT_LT(max_abs_diff(thrust_axis(e), r.col(2)), 1e-15);
  }
}

TEST(Rotation, ThrustAxisDoesNotDependOnYaw) {
  std::mt19937 rng(2);
  for (int i = 0; i < 50; ++i) {
    auto e = random_angles(rng);
    const Vec3<double> r3 = rotation_from_euler(e).col(2);
    e.yaw += 1.234;
    EXPECT_LT(max_abs_diff(rotation_from_euler(e).col(2), r3), 1e-15);
  }
}

TEST(Rotation, QuaternionOfAnglesHasTheSameMatrix) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const auto e = random_angles(rng, kPi6);
    const Quaternion<double> q = quaternion_from_euler(e);
    EXPECT_NEAR(q.squared_norm(), 1.0, 1e-15);
    EXPECT_LT(mat_diff(rotation_matrix(q), rotation_from_euler(e)), 1e-14);
    // R(q) normalises: a scaled quaternion is the same rotation
    const Quaternion<double> q3{3 * q.w, 3 * q.x, 3 * q.y, 3 * q.z};
    EXPECT_LT(mat_diff(rotation_matrix(q3), rotation_from_euler(e)), 1e-14);
  }
}

TEST(Rotation, AnglesRoundTripAwayFromTheSingularity) {
  std::mt19937 rng(4);
  for (int i = 0; i < 200; ++i) {
    const auto e = random_angles(rng, 1.5);
    const auto back = euler_from_quaternion(quaternion_from_euler(e));
    EXPECT_NEAR(back.roll, e.roll, 1e-12);
    EXPECT_NEAR(back.pitch, e.pitch, 1e-12);
    EXPECT_NEAR(back.yaw, e.yaw, 1e-12);
  }
}

// T(eta) of (2.29) against the definition skew(Omega) = R^T R' with R' from a central difference
// of R(eta(t)) along eta' = T(eta) Omega.
TEST(Rotation, VelocityJacobianMatchesTheDefinitionOfOmega) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> rate(-3, 3);
  for (int i = 0; i < 100; ++i) {
    const auto e = random_angles(rng, 1.3);
    const Vec3<double> w(rate(rng), rate(rng), rate(rng));
    const Vec3<double> d = velocity_jacobian(e) * w;  // (2.28)
    const double h = 1e-6;
    auto at = [&](double t) {
      return rotation_from_euler(EulerAngles<double>{e.roll + t * d.x(), e.pitch + t * d.y(), e.yaw + t * d.z()});
    };
    const Mat3<double> r_dot = (at(h) - at(-h)) / (2 * h);
    const Mat3<double> omega_hat = rotation_from_euler(e).transpose() * r_dot;
    EXPECT_LT(mat_diff(omega_hat, skew(w)), 1e-8) << i;
    EXPECT_LT(mat_diff(velocity_jacobian(e) * velocity_jacobian_inverse(e), Mat3<double>::Identity()),
              1e-12);
    // rows 1-2 of T have a zero third column: phi', theta' do not depend on wz
    EXPECT_EQ(velocity_jacobian(e)(0, 2), 0.0);
    EXPECT_EQ(velocity_jacobian(e)(1, 2), 0.0);
  }
}

TEST(Rotation, PitchSingularityIsDetected) {
  const EulerAngles<double> lock{0.3, kPi6 / 2, -0.2};
  EXPECT_TRUE(pitch_singular(lock));
  EXPECT_TRUE(euler_rates(lock, Vec3<double>(0.1, 0.2, 0.3)).singular);
  EXPECT_FALSE(pitch_singular(EulerAngles<double>{0.3, 1.5, -0.2}));
  EXPECT_FALSE(euler_rates(EulerAngles<double>{0.3, 1.5, -0.2}, Vec3<double>(0.1, 0.2, 0.3)).singular);
  // At the lock the angles of R still reproduce R (yaw folded into roll).
  for (double pitch : {kPi6 / 2, -kPi6 / 2}) {
    const EulerAngles<double> e{0.3, pitch, -0.2};
    const Mat3<double> r = rotation_from_euler(e);
    const auto back = euler_from_rotation(r);
    EXPECT_EQ(back.yaw, 0.0);
    EXPECT_LT(mat_diff(rotation_from_euler(back), r), 1e-12);
  }
  // The inverse Jacobian W(eta) stays regular there.
  EXPECT_NEAR(std::abs(velocity_jacobian_inverse(lock).determinant()), 0.0, 1e-15);  // det W = cos theta
  EXPECT_NEAR(velocity_jacobian_inverse(EulerAngles<double>{0.3, 0.4, 0.1}).determinant(), std::cos(0.4), 1e-15);
}

// ---- plant --------------------------------------------------------------------------------------

Vtol6<double> test_plant(double gravity = 9.81, double quaternion_gain = 1.0) {
  Vtol6<double> p;
  p.params = general_params(test_vehicle());
  p.params.inertia = Vec3<double>(0.071, 0.083, 0.043);  // general: Ixx != Iyy
  p.params.gravity = gravity;
  p.params.quaternion_gain = quaternion_gain;
  return p;
}

template <class Plant>
RigidBodyState<double> integrate(const Plant& plant, RigidBodyState<double> s, const typename Plant::Input& u,
                                 double duration, double h) {
  auto f = [&](const Array<13>& a) { return to_array(plant.derivative(from_array(a), u)); };
  Array<13> x = to_array(s);
  const int n = static_cast<int>(std::lround(duration / h));
  for (int i = 0; i < n; ++i) x = rk4<13>(f, x, h);
  return from_array(x);
}

TEST(Vtol6Model, QuaternionNormIsConservedAndRestored) {
  std::mt19937 rng(6);
  Vtol6Input<double> u;
  u.thrust = 20;
  u.torque = Vec3<double>(0.05, -0.03, 0.02);
  for (double k : {0.0, 1.0}) {
    const Vtol6<double> plant = test_plant(9.81, k);
    const auto s = integrate(plant, random_state(rng), u, 5.0, 2e-3);
    EXPECT_NEAR(std::sqrt(s.attitude.squared_norm()), 1.0, k > 0 ? 1e-12 : 1e-9) << "k = " << k;
  }
  // A perturbed |q| is pulled back to 1 by the re-normalisation term (and R(q) ignores it).
  const Vtol6<double> plant = test_plant(9.81, 1.0);
  RigidBodyState<double> s = random_state(rng);
  const Mat3<double> r0 = rotation_matrix(s.attitude);
  s.attitude = {1.1 * s.attitude.w, 1.1 * s.attitude.x, 1.1 * s.attitude.y, 1.1 * s.attitude.z};
  EXPECT_LT(mat_diff(rotation_matrix(s.attitude), r0), 1e-14);
  s = integrate(plant, s, u, 5.0, 2e-3);
  EXPECT_NEAR(std::sqrt(s.attitude.squared_norm()), 1.0, 1e-5);  // |q|^2 - 1 ~ 0.21 e^{-2 k t}
}

// The quaternion integration against (2.30) as printed (angles, eta' = T(eta) Omega) over a
// motion that stays away from pitch +-pi/2.
TEST(Vtol6Model, QuaternionPlantMatchesAngleIntegration) {
  const Vtol6<double> plant = test_plant();
  Vtol6Input<double> u;
  u.thrust = 25;
  u.torque = Vec3<double>(0.02, -0.015, 0.01);
  EulerRigidBodyState<double> e0;
  e0.position = Vec3<double>(0.1, -0.2, 0.3);
  e0.velocity = Vec3<double>(0.5, 0.2, -0.1);
  e0.attitude = {0.3, -0.4, 0.8};
  e0.body_rate = Vec3<double>(0.4, -0.3, 0.6);
  const auto q_end = integrate(plant, to_quaternion_state(e0), u, 1.0, 1e-3);

  auto pack = [](const EulerRigidBodyState<double>& s) {
    return Array<12>{s.position.x(), s.position.y(), s.position.z(), s.velocity.x(), s.velocity.y(),
                     s.velocity.z(), s.attitude.roll, s.attitude.pitch, s.attitude.yaw,
                     s.body_rate.x(), s.body_rate.y(), s.body_rate.z()};
  };
  auto unpack = [](const Array<12>& a) {
    EulerRigidBodyState<double> s;
    s.position = Vec3<double>(a[0], a[1], a[2]);
    s.velocity = Vec3<double>(a[3], a[4], a[5]);
    s.attitude = {a[6], a[7], a[8]};
    s.body_rate = Vec3<double>(a[9], a[10], a[11]);
    return s;
  };
  Array<12> x = pack(e0);
  double max_abs_pitch = 0;
  for (int i = 0; i < 1000; ++i) {
    x = rk4<12>([&](const Array<12>& a) { return pack(plant.euler_derivative(unpack(a), u)); }, x, 1e-3);
    max_abs_pitch = std::max(max_abs_pitch, std::abs(x[7]));
  }
  ASSERT_LT(max_abs_pitch, 1.3);  // away from the singularity
  const auto e_end = unpack(x);
  EXPECT_LT(max_abs_diff(q_end.position, e_end.position), 1e-10);
  EXPECT_LT(max_abs_diff(q_end.velocity, e_end.velocity), 1e-10);
  EXPECT_LT(max_abs_diff(q_end.body_rate, e_end.body_rate), 1e-10);
  EXPECT_LT(mat_diff(rotation_matrix(q_end.attitude), rotation_from_euler(e_end.attitude)), 1e-10);
}

TEST(Vtol6Model, ZeroInputConservesEnergyAndMomentumWithoutGravity) {
  std::mt19937 rng(7);
  const Vtol6<double> plant = test_plant(0.0);
  for (int trial = 0; trial < 3; ++trial) {
    const auto s0 = random_state(rng);
    const auto s1 = integrate(plant, s0, {}, 3.0, 1e-3);
    EXPECT_NEAR(plant.energy(s1), plant.energy(s0), 1e-10 * (1 + plant.energy(s0)));
    EXPECT_LT(max_abs_diff(plant.angular_momentum(s1), plant.angular_momentum(s0)), 1e-10);
    EXPECT_LT(max_abs_diff(s1.velocity, s0.velocity), 1e-14);  // linear momentum
    // the body really tumbles (Ixx != Iyy != Izz): the body rates change
    EXPECT_GT(max_abs_diff(s1.body_rate, s0.body_rate), 1e-3);
  }
}

TEST(Vtol6Model, ZeroInputConservesEnergyAndAngularMomentumWithGravity) {
  std::mt19937 rng(8);
  const Vtol6<double> plant = test_plant(9.81);
  const auto s0 = random_state(rng);
  const auto s1 = integrate(plant, s0, {}, 3.0, 1e-3);
  EXPECT_NEAR(plant.energy(s1), plant.energy(s0), 1e-9 * (1 + std::abs(plant.energy(s0))));
  EXPECT_LT(max_abs_diff(plant.angular_momentum(s1), plant.angular_momentum(s0)), 1e-10);
  EXPECT_NEAR(s1.velocity.z(), s0.velocity.z() - 9.81 * 3.0, 1e-10);  // free fall, m g Ez / m
}

// The weight is m g Ez (the printed (2.30) drops the m): hover needs Tz = m g.
TEST(Vtol6Model, HoverNeedsThrustEqualToWeight) {
  const Vtol6<double> plant = test_plant();
  Vtol6Input<double> u;
  u.thrust = plant.params.mass * plant.params.gravity;
  const auto d = plant.derivative(RigidBodyState<double>{}, u);
  EXPECT_LT(d.velocity.norm(), 1e-15);
}

// (2.30) with I = diag(Ixx, Ixx, Izz), E of (2.38) and tau = (l Ty, -l Tx, tau_z) is (2.43).
TEST(Vtol6Model, GeneralModelWithCouplingMatrixIsTheSymmetricModel) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> thrust(-10, 30), lateral(-5, 5), torque(-0.5, 0.5);
  SymmetricVtol<double> sym;
  sym.params = test_vehicle();
  Vtol6<double> gen;
  gen.params = general_params(sym.params);
  const double l = sym.params.eccentricity;
  for (int i = 0; i < 200; ++i) {
    const auto s = random_state(rng);
    const SymmetricVtolInput<double> u{lateral(rng), lateral(rng), thrust(rng), torque(rng)};
    const auto a = sym.derivative(s, u);
    const auto b = gen.derivative(s, general_input(u, l));
    EXPECT_LT(max_abs_diff(a.velocity, b.velocity), 1e-13);
    EXPECT_LT(max_abs_diff(a.body_rate, b.body_rate), 1e-12);
    // the body force of the general model is the lateral thrust: E tau = (Tx, Ty, 0)
    const Vec3<double> fc = gen.params.coupling * general_input(u, l).torque;
    EXPECT_LT(max_abs_diff(fc, Vec3<double>(u.Tx, u.Ty, 0)), 1e-13);
    const auto back = symmetric_input(general_input(u, l), l);
    EXPECT_NEAR(back.Tx, u.Tx, 1e-14);
    EXPECT_NEAR(back.Ty, u.Ty, 1e-14);
  }
}

// The printed conventions that do not reproduce (2.43): (2.36) tau = l ez x Fc (force above the
// CG) and the first row of (2.44). docs/thesis-errata.md#2.36.
TEST(Vtol6Model, PrintedCouplingConventionsContradictTheSymmetricModel) {
  const double l = 0.17;
  // (2.36): tau = l ez x Fc, so Fc = E' tau with E' = [0 1/l 0; -1/l 0 0; 0 0 0]
  const Vec3<double> fc(1.0, 2.0, 0.0);
  const Vec3<double> tau_236 = cross(unit_z<double>(), fc) * l;
  const Vec3<double> tau_243(l * fc.y(), -l * fc.x(), 0.0);  // (2.43): l Ty ex - l Tx ey
  EXPECT_LT(max_abs_diff(tau_236, -tau_243), 1e-15);         // opposite: force on the other side
  // (2.38) inverts (2.43)'s torque; the printed (2.44) E = [0 1/l 0; 1/l 0 0; 0 0 0] does not
  EXPECT_LT(max_abs_diff(coupling_matrix(l) * tau_243, fc), 1e-15);
  Mat3<double> e244 = Mat3<double>::Zero();
  e244(0, 1) = 1 / l;
  e244(1, 0) = 1 / l;
  EXPECT_GT(max_abs_diff(e244 * tau_243, fc), 1.0);
  // l < 0 models the force above the CG, i.e. the (2.36) convention
  EXPECT_LT(max_abs_diff(coupling_matrix(-l) * tau_236, fc), 1e-15);
}

// ---- control point ------------------------------------------------------------------------------

TEST(ControlPoint6, AccelerationDoesNotDependOnLateralThrusts) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> thrust(-10, 40), lateral(-20, 20), torque(-1, 1);
  SymmetricVtol<double> sym;
  sym.params = test_vehicle();
  const double c = control_point_offset(sym.params);
  EXPECT_NEAR(c, 0.071 / (2.3 * 0.17), 1e-15);
  for (int i = 0; i < 300; ++i) {
    const auto s = random_state(rng, /*zero_yaw_rate=*/true);
    const double Tz = thrust(rng), tau_z = torque(rng);
    const SymmetricVtolInput<double> u0{0, 0, Tz, tau_z};
    const SymmetricVtolInput<double> u1{lateral(rng), lateral(rng), Tz, tau_z};
    const Vec3<double> a0 = control_point_acceleration(sym, s, u0, c);
    const Vec3<double> a1 = control_point_acceleration(sym, s, u1, c);
    EXPECT_LT(max_abs_diff(a0, a1), 1e-12) << i;
    // and it is (2.48) with T_bar = Tz - m c (wx^2 + wy^2)
    const Mat3<double> r = rotation_matrix(s.attitude);
    const double T_bar = control_point_thrust(Tz, s.body_rate, sym.params.mass, c);
    EXPECT_LT(max_abs_diff(a1, decoupled_acceleration(sym.params, r, s.body_rate, T_bar)), 1e-12);
    Vec3<double> a248 = r.col(2) * (T_bar / sym.params.mass);
    a248.z() -= sym.params.gravity;
    EXPECT_LT(max_abs_diff(a1, a248), 1e-12);  // (2.48) exactly, wz = 0
    // the lateral thrusts do move the CG
    EXPECT_GT(max_abs_diff(sym.derivative(s, u0).velocity, sym.derivative(s, u1).velocity), 1e-3);
  }
}

TEST(ControlPoint6, YawRateAddsTheTermTheDecouplingAssumesAway) {
  std::mt19937 rng(11);
  SymmetricVtol<double> sym;
  sym.params = test_vehicle();
  const auto& p = sym.params;
  const double c = control_point_offset(p);
  for (int i = 0; i < 100; ++i) {
    auto s = random_state(rng);
    s.body_rate.z() = 1.5;
    const SymmetricVtolInput<double> u{3.0, -4.0, 25.0, 0.1};
    const Mat3<double> r = rotation_matrix(s.attitude);
    const Vec3<double> a = control_point_acceleration(sym, s, u, c);
    const double T_bar = control_point_thrust(u.Tz, s.body_rate, p.mass, c);
    EXPECT_LT(max_abs_diff(a, decoupled_acceleration(p, r, s.body_rate, T_bar)), 1e-12);
    Vec3<double> a248 = r.col(2) * (T_bar / p.mass);
    a248.z() -= p.gravity;
    const Vec3<double> extra = (r.col(0) * s.body_rate.x() + r.col(1) * s.body_rate.y()) *
                               (c * p.Izz / p.Ixx * s.body_rate.z());
    EXPECT_LT(max_abs_diff(a - a248, extra), 1e-12);
    // still independent of Tx, Ty
    const SymmetricVtolInput<double> u0{0.0, 0.0, 25.0, 0.1};
    EXPECT_LT(max_abs_diff(a, control_point_acceleration(sym, s, u0, c)), 1e-12);
  }
}

// The printed augmentation T_bar = Tz - c (wx^2 + wy^2) (without m) does not give (2.48), and an
// offset other than Ixx/(m l) does not decouple.
TEST(ControlPoint6, UncorrectedAugmentationAndOtherOffsetsFail) {
  std::mt19937 rng(12);
  SymmetricVtol<double> sym;
  sym.params = test_vehicle();
  const auto& p = sym.params;
  const double c = control_point_offset(p);
  double worst_printed = 0, worst_corrected = 0;
  for (int i = 0; i < 100; ++i) {
    const auto s = random_state(rng, true);
    const SymmetricVtolInput<double> u{2.0, -1.0, 25.0, 0.0};
    const Mat3<double> r = rotation_matrix(s.attitude);
    const Vec3<double> a = control_point_acceleration(sym, s, u, c);
    const double w2 = s.body_rate.x() * s.body_rate.x() + s.body_rate.y() * s.body_rate.y();
    auto model = [&](double T_bar) {
      Vec3<double> m = r.col(2) * (T_bar / p.mass);
      m.z() -= p.gravity;
      return m;
    };
    worst_printed = std::max(worst_printed, max_abs_diff(a, model(u.Tz - c * w2)));
    worst_corrected = std::max(worst_corrected, max_abs_diff(a, model(u.Tz - p.mass * c * w2)));
  }
  EXPECT_LT(worst_corrected, 1e-12);
  EXPECT_GT(worst_printed, 0.1);
  // offset 0.8 c: the acceleration depends on Tx
  const auto s = random_state(rng, true);
  const Vec3<double> a0 = control_point_acceleration(sym, s, SymmetricVtolInput<double>{0, 0, 20, 0}, 0.8 * c);
  const Vec3<double> a1 = control_point_acceleration(sym, s, SymmetricVtolInput<double>{5, 0, 20, 0}, 0.8 * c);
  EXPECT_GT(max_abs_diff(a0, a1), 0.1);
}

// The exact control-point acceleration is the derivative of sigma (2.46) along the plant.
TEST(ControlPoint6, SigmaIsTheVelocityOfLambdaAndRoundTrips) {
  std::mt19937 rng(13);
  SymmetricVtol<double> sym;
  sym.params = test_vehicle();
  const double c = control_point_offset(sym.params);
  const SymmetricVtolInput<double> u{2.0, -3.0, 24.0, 0.05};
  for (int i = 0; i < 20; ++i) {
    const auto s = random_state(rng);
    const double h = 1e-5;
    auto f = [&](const Array<13>& a) { return to_array(sym.derivative(from_array(a), u)); };
    const auto sp = from_array(rk4<13>(f, to_array(s), h)), sm = from_array(rk4<13>(f, to_array(s), -h));
    const auto p = to_control_point(s, c), pp = to_control_point(sp, c), pm = to_control_point(sm, c);
    EXPECT_LT(max_abs_diff((pp.lambda - pm.lambda) / (2 * h), p.sigma), 1e-8);
    EXPECT_LT(max_abs_diff((pp.sigma - pm.sigma) / (2 * h), control_point_acceleration(sym, s, u, c)), 1e-6);
    const auto back = cg_from_control_point(p, s.attitude, s.body_rate, c);
    EXPECT_LT(max_abs_diff(back.position, s.position), 1e-14);
    EXPECT_LT(max_abs_diff(back.velocity, s.velocity), 1e-14);
  }
}

// tau_z = -k wz (2.45): wz decays as exp(-k t / Izz) and the roll/pitch dynamics lose Omega x I Omega.
TEST(ControlPoint6, YawDampingRejectsYawRate) {
  SymmetricVtol<double> sym;
  sym.params = test_vehicle();
  const double k = 0.1;
  RigidBodyState<double> s;
  s.attitude = quaternion_from_euler(EulerAngles<double>{0.2, -0.1, 0.0});
  s.body_rate = Vec3<double>(0.3, -0.2, 2.0);
  auto f = [&](const Array<13>& a) {
    const auto st = from_array(a);
    const SymmetricVtolInput<double> u{0, 0, 20, yaw_damping_torque(st.body_rate.z(), k)};
    return to_array(sym.derivative(st, u));
  };
  Array<13> x = to_array(s);
  for (int i = 0; i < 1000; ++i) x = rk4<13>(f, x, 1e-3);
  EXPECT_NEAR(x[12], 2.0 * std::exp(-k / sym.params.Izz * 1.0), 1e-9);
}

// ---- scalar types -------------------------------------------------------------------------------

template <class S>
void expect_rhs_agrees(double tol) {
  std::mt19937 rng(14);
  Vtol6<double> pd = test_plant();
  Vtol6<S> ps;
  ps.params.mass = S(pd.params.mass);
  ps.params.gravity = S(pd.params.gravity);
  ps.params.inertia = pd.params.inertia.cast<S>();
  ps.params.coupling = pd.params.coupling.cast<S>();
  ps.params.quaternion_gain = S(pd.params.quaternion_gain);
  SymmetricVtol<double> symd;
  symd.params = test_vehicle();
  SymmetricVtol<S> syms;
  syms.params = {S(symd.params.mass), S(symd.params.gravity), S(symd.params.Ixx), S(symd.params.Izz),
                 S(symd.params.eccentricity), S(symd.params.quaternion_gain)};
  auto val = [](const S& v) {
    if constexpr (std::is_same_v<S, float>) return static_cast<double>(v);
    else if constexpr (std::is_same_v<S, double>) return v;
    else return v.value();
  };
  for (int i = 0; i < 50; ++i) {
    const auto s = random_state(rng);
    Vtol6Input<double> u;
    u.thrust = 22;
    u.torque = Vec3<double>(0.1, -0.2, 0.05);
    Vtol6Input<S> us;
    us.thrust = S(u.thrust);
    us.torque = u.torque.cast<S>();
    Array<13> a = to_array(pd.derivative(s, u)), b;
    std::array<S, 13> bs;
    ps.derivative(cast<S>(s), us).write(bs.begin());
    for (int k = 0; k < 13; ++k) b[k] = val(bs[k]);
    for (int k = 0; k < 13; ++k) EXPECT_NEAR(b[k], a[k], tol * (1 + std::abs(a[k]))) << k;
    // control point
    const double c = control_point_offset(symd.params);
    const SymmetricVtolInput<double> su{1.0, -2.0, 25.0, 0.1};
    const SymmetricVtolInput<S> sus{S(1.0), S(-2.0), S(25.0), S(0.1)};
    const Vec3<double> cp = control_point_acceleration(symd, s, su, c);
    const Vec3<S> cps = control_point_acceleration(syms, cast<S>(s), sus, control_point_offset(syms.params));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(val(cps[k]), cp[k], tol * (1 + std::abs(cp[k])));
    // attitude helpers
    const auto e = euler_from_quaternion(s.attitude);
    const auto es = euler_from_quaternion(cast<S>(s).attitude);
    EXPECT_NEAR(val(es.roll), e.roll, tol * 10);
    EXPECT_NEAR(val(es.pitch), e.pitch, tol * 10);
    EXPECT_NEAR(val(es.yaw), e.yaw, tol * 10);
  }
}

TEST(Vtol6ScalarTypes, FloatAgreesWithDoubleToFloatPrecision) { expect_rhs_agrees<float>(2e-5); }
TEST(Vtol6ScalarTypes, AutoDiffAgreesWithDouble) { expect_rhs_agrees<AD>(1e-14); }

// AutoDiff differentiates the plant: d(v')/d(Tz) = r3 / m and the control-point acceleration's
// derivative with respect to Tx is zero (the decoupling, to machine precision).
TEST(Vtol6ScalarTypes, AutoDiffDerivativesOfThePlant) {
  std::mt19937 rng(15);
  SymmetricVtol<AD> sym;
  const auto pd = test_vehicle();
  sym.params = {AD(pd.mass), AD(pd.gravity), AD(pd.Ixx), AD(pd.Izz), AD(pd.eccentricity), AD(1.0)};
  const AD c = control_point_offset(sym.params);
  for (int i = 0; i < 20; ++i) {
    const auto s = cast<AD>(random_state(rng, true));
    SymmetricVtolInput<AD> u{AD(1.0, Eigen::Matrix<double, 1, 1>(1.0)), AD(-2.0), AD(25.0), AD(0.0)};
    const Vec3<AD> a = control_point_acceleration(sym, s, u, c);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k].derivatives()[0], 0.0, 1e-12);
    SymmetricVtolInput<AD> uz{AD(1.0), AD(-2.0), AD(25.0, Eigen::Matrix<double, 1, 1>(1.0)), AD(0.0)};
    const auto d = sym.derivative(s, uz);
    const Mat3<double> r = rotation_matrix(s.attitude).unaryExpr([](const AD& v) { return v.value(); });
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d.velocity[k].derivatives()[0], r(k, 2) / pd.mass, 1e-14);
  }
}

}  // namespace
