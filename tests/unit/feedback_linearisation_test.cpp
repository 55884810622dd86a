// Feedback linearisation at the CG (2.31)-(2.34) and its zero dynamics (2.39)-(2.42).
//   * the normal form (2.32): A u + b is the plant's (x'', psi'') for random states and inputs;
//   * in closed loop the outputs follow the linear response exactly (6DOF with psi, 6DOF with the
//     yaw channel damped, PVTOL with eps != 0);
//   * the internal motion with the outputs held obeys the corrected (2.41), not the printed one,
//     and the inputs are the corrected (2.40) (the printed tau_z has a sign slip for Ixx != Iyy);
//   * (2.42): with the sign convention of (2.43) the upright equilibrium is a saddle and the
//     inverted one a centre (numerical Jacobian of the whole closed loop); with the force above
//     the CG (the (2.36) convention, l < 0) it is the reverse;
//   * PVTOL: the zero dynamics are theta'' = (g/eps) sin theta; eps = 0 is singular;
//   * float and AutoDiffScalar instantiate and agree with double.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "test_support.hpp"
#include "vtol6_support.hpp"
#include "vtolkit/control/feedback_linearisation.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"
#include "vtolkit/sim/closed_loop.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test6;
using vtolkit::test::AD;
using vtolkit::test::second_order_solution;

/// A general vehicle (Ixx != Iyy != Izz) with a slow zero-dynamics time scale: l m g / Ixx ~ 4 /s^2.
Vtol6Params<double> slow_vehicle(double l = 0.05) {
  Vtol6Params<double> p;
  p.mass = 1.0;
  p.gravity = 9.81;
  p.inertia = Vec3<double>(0.12, 0.10, 0.07);
  p.coupling = coupling_matrix(l);
  return p;
}

Vtol6FeedbackLinearisation<double> make_fl(const Vtol6Params<double>& p, double kp = 2, double kd = 3) {
  Vtol6FeedbackLinearisation<double> c;
  c.model = p;
  c.kp = kp;
  c.kd = kd;
  c.yaw_kp = kp;
  c.yaw_kd = kd;
  return c;
}

using Loop6 = Vtol6ClosedLoop<Vtol6FeedbackLinearisation<double>>;

struct Sample6 {
  double t;
  RigidBodyState<double> s;
  Loop6::Output out;
};

std::vector<Sample6> run6(const Loop6& loop, const RigidBodyState<double>& s0, double duration,
                          SimulationReport* report = nullptr, double period = 0.01) {
  std::vector<Sample6> out;
  auto x = loop.initial_state(s0);
  SimulationOptions o;
  o.duration = duration;
  o.sample_period = period;
  o.rtol = 1e-11;
  o.atol = 1e-11;
  o.max_steps = 200'000;
  const auto rep = simulate(
      loop, x, o,
      [&](double t, const Loop6::State& xs, const Loop6::Output& u) { out.push_back({t, Loop6::plant_state(xs), u}); },
      [](double, const Loop6::State&, const Loop6::Output&) {});
  if (report) *report = rep;
  return out;
}

/// psi' = T3(eta) Omega as a function of the state (2.28).
double yaw_rate(const RigidBodyState<double>& s) {
  const auto e = euler_from_quaternion(s.attitude);
  return (velocity_jacobian(e) * s.body_rate).z();
}

// ---- normal form --------------------------------------------------------------------------------

TEST(NormalForm6, ReproducesThePlantsOutputAccelerations) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> torque(-0.3, 0.3), thrust(0, 30);
  Vtol6<double> plant;
  plant.params = slow_vehicle(0.13);
  for (int i = 0; i < 100; ++i) {
    const auto s = random_state(rng);
    Vtol6Input<double> u;
    u.torque = Vec3<double>(torque(rng), torque(rng), torque(rng));
    u.thrust = thrust(rng);
    const auto nf = normal_form(plant.params, s, rotation_matrix(s.attitude));
    ASSERT_FALSE(nf.singular);
    Eigen::Matrix<double, 4, 1> uu;
    uu << u.torque.x(), u.torque.y(), u.torque.z(), u.thrust;
    const Eigen::Matrix<double, 4, 1> zeta_ddot = nf.A * uu + nf.b;  // (2.32)
    const auto d = plant.derivative(s, u);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(zeta_ddot[k], d.velocity[k], 1e-12);
    // psi'' by a central difference of psi'(X) along X'
    const double h = 1e-6;
    auto moved = [&](double k) {
      Array<13> a = to_array(s), da = to_array(d);
      for (int j = 0; j < 13; ++j) a[j] += k * da[j];
      return from_array(a);
    };
    const double psi_ddot = (yaw_rate(moved(h)) - yaw_rate(moved(-h))) / (2 * h);
    EXPECT_NEAR(zeta_ddot[3], psi_ddot, 2e-6 * (1 + std::abs(psi_ddot))) << i;
    EXPECT_NEAR(nf.yaw_rate, yaw_rate(s), 1e-12);
  }
  // the psi row is undefined at pitch +-pi/2
  RigidBodyState<double> lock;
  lock.attitude = quaternion_from_euler(EulerAngles<double>{0.2, kPi6 / 2, 0.1});
  EXPECT_TRUE(normal_form(plant.params, lock, rotation_matrix(lock.attitude)).singular);
  EXPECT_TRUE(make_fl(plant.params).compute(lock).singular);
}

// ---- the outputs follow the linear design ---------------------------------------------------------

void expect_linear_outputs(const std::vector<Sample6>& samples, const RigidBodyState<double>& s0,
                           const Vec3<double>& target, double kp, double kd, double tol) {
  ASSERT_GT(samples.size(), 100u);
  for (const auto& smp : samples) {
    for (int k = 0; k < 3; ++k) {
      const auto z = second_order_solution(kp, kd, s0.position[k] - target[k], s0.velocity[k], smp.t);
      EXPECT_NEAR(smp.s.position[k] - target[k], z[0], tol) << "t = " << smp.t << " axis " << k;
      EXPECT_NEAR(smp.s.velocity[k], z[1], tol) << "t = " << smp.t << " axis " << k;
    }
  }
}

TEST(FeedbackLinearisation6, OutputsAndYawFollowTheLinearResponse) {
  Loop6 loop;
  loop.plant.params = slow_vehicle();
  loop.controller = make_fl(loop.plant.params);
  loop.controller.target_position = Vec3<double>(0.5, -0.3, 1.0);
  loop.controller.target_yaw = 0.2;
  RigidBodyState<double> s0;
  s0.position = Vec3<double>(0.1, 0.2, 0.3);
  s0.velocity = Vec3<double>(-0.1, 0.2, 0.0);
  s0.attitude = quaternion_from_euler(EulerAngles<double>{0.05, -0.04, 0.6});
  s0.body_rate = Vec3<double>(0.02, 0.03, -0.1);
  SimulationReport rep;
  const auto samples = run6(loop, s0, 1.2, &rep);
  ASSERT_EQ(rep.status, RunStatus::ok) << rep.message;
  expect_linear_outputs(samples, s0, loop.controller.target_position, 2, 3, 1e-7);
  const double psi0 = euler_from_quaternion(s0.attitude).yaw - 0.2;
  for (const auto& smp : samples) {
    const auto z = second_order_solution(2, 3, psi0, yaw_rate(s0), smp.t);
    EXPECT_NEAR(smp.out.diag.yaw_error, z[0], 1e-7) << smp.t;
  }
}

TEST(FeedbackLinearisation6, DampedYawChannelHoldsTheCgThroughAnyAttitude) {
  Loop6 loop;
  loop.plant.params = slow_vehicle();
  loop.controller = make_fl(loop.plant.params);
  loop.controller.yaw_channel = YawChannel::damp;
  loop.controller.yaw_damping = 0.0;
  RigidBodyState<double> s0;
  s0.position = Vec3<double>(0.4, -0.2, 0.1);
  s0.attitude = quaternion_from_euler(EulerAngles<double>{0.1, 0.05, 0.0});
  SimulationReport rep;
  const auto samples = run6(loop, s0, 4.0, &rep);
  ASSERT_EQ(rep.status, RunStatus::ok) << rep.message;
  expect_linear_outputs(samples, s0, Vec3<double>::Zero(), 2, 3, 1e-7);
  // the body goes through pitch +-pi/2 and beyond without a singularity: it tumbles
  double max_tilt = 0;
  for (const auto& smp : samples)
    max_tilt = std::max(max_tilt, std::acos(std::clamp(rotation_matrix(smp.s.attitude)(2, 2), -1.0, 1.0)));
  EXPECT_GT(max_tilt, kPi6 / 2);
}

// ---- zero dynamics (2.39)-(2.42) ------------------------------------------------------------------

ZeroDynamics6<double> zero_dynamics_of(const Vtol6Params<double>& p, double l) {
  ZeroDynamics6<double> z;
  z.mass = p.mass;
  z.gravity = p.gravity;
  z.eccentricity = l;
  z.inertia = p.inertia;
  return z;
}

/// The printed (2.41): sin theta for tan theta, Ixx^2 and Iyy^2.
Vec2<double> printed_241(const ZeroDynamics6<double>& z, double phi, double theta, double pd, double td) {
  const double k = z.eccentricity * z.mass * z.gravity, ixx = z.inertia.x(), iyy = z.inertia.y(),
               izz = z.inertia.z();
  return Vec2<double>(k / ixx / std::cos(theta) * std::sin(phi) -
                          ((izz - iyy) / (ixx * ixx) * std::sin(theta) - std::tan(theta)) * pd * td,
                      k / iyy * std::sin(theta) * std::cos(phi) -
                          (ixx - izz) / (iyy * iyy) * std::cos(theta) * std::sin(theta) * pd * pd);
}

/// The CG at rest on the target with psi = psi' = 0 and the given roll/pitch motion.
RigidBodyState<double> on_zero_dynamics_manifold(double phi, double theta, double pd, double td) {
  RigidBodyState<double> s;
  s.attitude = quaternion_from_euler(EulerAngles<double>{phi, theta, 0.0});
  s.body_rate = Vec3<double>(std::cos(theta) * pd, td, std::sin(theta) * pd);  // (2.28) with psi' = 0
  return s;
}

TEST(ZeroDynamics6, SimulatedInternalMotionObeysTheCorrected241) {
  const double l = 0.05;
  Loop6 loop;
  loop.plant.params = slow_vehicle(l);
  loop.controller = make_fl(loop.plant.params);
  const ZeroDynamics6<double> z = zero_dynamics_of(loop.plant.params, l);
  const double phi0 = 0.05, theta0 = -0.03, pd0 = 0.1, td0 = 0.05;
  const auto s0 = on_zero_dynamics_manifold(phi0, theta0, pd0, td0);
  ASSERT_NEAR(yaw_rate(s0), 0.0, 1e-15);
  SimulationReport rep;
  const auto samples = run6(loop, s0, 1.5, &rep, 0.05);
  ASSERT_EQ(rep.status, RunStatus::ok);

  // (2.41) corrected and as printed, integrated by RK4 on the same grid
  auto rhs = [&](auto accel) {
    return [&, accel](const Array<4>& y) {
      const Vec2<double> a = accel(y[0], y[1], y[2], y[3]);
      return Array<4>{y[2], y[3], a.x(), a.y()};
    };
  };
  auto corrected = rhs([&](double a, double b, double c, double d) { return z.acceleration(a, b, c, d); });
  auto printed = rhs([&](double a, double b, double c, double d) { return printed_241(z, a, b, c, d); });
  Array<4> yc{phi0, theta0, pd0, td0}, yp = yc;
  double t = 0, worst_corrected = 0, worst_printed = 0, worst_tz = 0, worst_tau = 0, worst_tau_z_printed = 0;
  double max_angle = 0;
  for (const auto& smp : samples) {
    while (t < smp.t - 1e-12) {
      const double h = std::min(1e-4, smp.t - t);
      yc = rk4<4>(corrected, yc, h);
      yp = rk4<4>(printed, yp, h);
      t += h;
    }
    const auto e = euler_from_quaternion(smp.s.attitude);
    EXPECT_NEAR(smp.s.position.norm(), 0.0, 1e-8);  // the outputs are held
    EXPECT_NEAR(e.yaw, 0.0, 1e-8);
    worst_corrected = std::max({worst_corrected, std::abs(e.roll - yc[0]), std::abs(e.pitch - yc[1])});
    worst_printed = std::max({worst_printed, std::abs(e.roll - yp[0]), std::abs(e.pitch - yp[1])});
    max_angle = std::max({max_angle, std::abs(e.roll), std::abs(e.pitch)});
    // the inputs that hold the outputs: (2.40) corrected
    const auto rates = euler_rates(e, smp.s.body_rate).rates;
    const auto u = z.inputs(e.roll, e.pitch, rates.roll, rates.pitch);
    worst_tau = std::max({worst_tau, std::abs(smp.out.input.torque.x() - u[0]),
                          std::abs(smp.out.input.torque.y() - u[1]), std::abs(smp.out.input.torque.z() - u[2])});
    worst_tz = std::max(worst_tz, std::abs(smp.out.input.thrust - u[3]));
    const double printed_tau_z =
        u[2] - 2 * (z.inertia.y() - z.inertia.x()) * std::cos(e.pitch) * rates.roll * rates.pitch;
    worst_tau_z_printed = std::max(worst_tau_z_printed, std::abs(smp.out.input.torque.z() - printed_tau_z));
  }
  EXPECT_GT(max_angle, 0.5);  // the internal motion has grown: the zero dynamics are unstable here
  EXPECT_LT(worst_corrected, 1e-6);
  EXPECT_GT(worst_printed, 1e-3);
  EXPECT_LT(worst_tz, 1e-6);
  EXPECT_LT(worst_tau, 1e-6);
  EXPECT_GT(worst_tau_z_printed, 1e-4);
}

/// Eigenvalues of the numerical Jacobian of the closed loop (2.30) + (2.33) in the 12 coordinates
/// (x, v, eta, Omega) at an equilibrium.
std::vector<std::complex<double>> closed_loop_eigenvalues(const Loop6& loop, const EulerAngles<double>& eta) {
  using Y = Eigen::Matrix<double, 12, 1>;
  auto f = [&](const Y& y) {
    EulerRigidBodyState<double> e;
    e.position = y.segment<3>(0);
    e.velocity = y.segment<3>(3);
    e.attitude = {y[6], y[7], y[8]};
    e.body_rate = y.segment<3>(9);
    const auto out = loop.controller.compute(to_quaternion_state(e));
    const auto d = loop.plant.euler_derivative(e, out.input);
    Y r;
    r << d.position, d.velocity, d.attitude.roll, d.attitude.pitch, d.attitude.yaw, d.body_rate;
    return r;
  };
  Y y0 = Y::Zero();
  y0[6] = eta.roll;
  y0[7] = eta.pitch;
  y0[8] = eta.yaw;
  EXPECT_LT(f(y0).norm(), 1e-12) << "not an equilibrium";
  Eigen::Matrix<double, 12, 12> jac;
  const double h = 1e-6;
  for (int j = 0; j < 12; ++j) {
    Y yp = y0, ym = y0;
    yp[j] += h;
    ym[j] -= h;
    jac.col(j) = (f(yp) - f(ym)) / (2 * h);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(jac), false);
  std::vector<std::complex<double>> v;
  for (int i = 0; i < 12; ++i) v.push_back(es.eigenvalues()[i]);
  return v;
}

/// Whether `v` contains an eigenvalue within tol of `expected` (and removes it).
bool take(std::vector<std::complex<double>>& v, std::complex<double> expected, double tol) {
  auto it = std::min_element(v.begin(), v.end(), [&](auto a, auto b) {
    return std::abs(a - expected) < std::abs(b - expected);
  });
  if (it == v.end() || std::abs(*it - expected) > tol) return false;
  v.erase(it);
  return true;
}

void expect_zero_dynamics_spectrum(double l, const EulerAngles<double>& eta, bool saddle) {
  Loop6 loop;
  loop.plant.params = slow_vehicle(l);
  loop.controller = make_fl(loop.plant.params, 2, 3);
  loop.controller.target_yaw = eta.yaw;
  auto ev = closed_loop_eigenvalues(loop, eta);
  // the linearised outputs: s^2 + 3 s + 2 per output (x, y, z, psi)
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(take(ev, -1.0, 1e-4)) << "pole -1";
    EXPECT_TRUE(take(ev, -2.0, 1e-4)) << "pole -2";
  }
  // the remaining four are the zero dynamics (2.42)
  const ZeroDynamics6<double> z = zero_dynamics_of(loop.plant.params, l);
  const int kf = static_cast<int>(std::lround(eta.roll / kPi6)), kt = static_cast<int>(std::lround(eta.pitch / kPi6));
  const Vec2<double> sq = z.squared_eigenvalues(kf, kt);
  for (int i = 0; i < 2; ++i) {
    const std::complex<double> lam = std::sqrt(std::complex<double>(sq[i], 0.0));
    EXPECT_TRUE(take(ev, lam, 1e-4)) << lam;
    EXPECT_TRUE(take(ev, -lam, 1e-4)) << -lam;
    EXPECT_EQ(sq[i] > 0, saddle);  // real pair: saddle; imaginary pair: centre
  }
}

// l > 0 (force below the CG, (2.43)): upright (k_phi + k_theta even) is the saddle. (The angle
// sets (phi, theta, psi) and (phi + pi, pi - theta, psi + pi) are the same attitude; the controller
// reads the angles of R with |theta| <= pi/2, so theta = pi appears as phi = pi, psi = pi.)
TEST(ZeroDynamics6, UprightIsTheSaddleAndInvertedTheCentre) {
  expect_zero_dynamics_spectrum(0.05, {0.0, 0.0, 0.0}, /*saddle=*/true);
  expect_zero_dynamics_spectrum(0.05, {kPi6, 0.0, 0.0}, /*saddle=*/false);
  expect_zero_dynamics_spectrum(0.05, {0.0, 0.0, 1.0}, /*saddle=*/true);   // any yaw target
  expect_zero_dynamics_spectrum(0.05, {kPi6, 0.0, -2.0}, /*saddle=*/false);
}

// (2.42) is the Jacobian of the corrected (2.41) at every equilibrium (k_phi pi, k_theta pi).
TEST(ZeroDynamics6, LinearisationOfTheClosedFormIs242) {
  for (double l : {0.05, -0.05}) {
    const ZeroDynamics6<double> z = zero_dynamics_of(slow_vehicle(l), l);
    for (int kf = -1; kf <= 2; ++kf)
      for (int kt = -1; kt <= 2; ++kt) {
        const double f0 = kf * kPi6, t0 = kt * kPi6, h = 1e-6;
        EXPECT_LT(z.acceleration(f0, t0, 0, 0).norm(), 1e-12);
        const Vec2<double> dphi = (z.acceleration(f0 + h, t0, 0, 0) - z.acceleration(f0 - h, t0, 0, 0)) / (2 * h);
        const Vec2<double> dtheta = (z.acceleration(f0, t0 + h, 0, 0) - z.acceleration(f0, t0 - h, 0, 0)) / (2 * h);
        const Vec2<double> sq = z.squared_eigenvalues(kf, kt);
        EXPECT_NEAR(dphi.x(), sq.x(), 1e-6);
        EXPECT_NEAR(dtheta.y(), sq.y(), 1e-6);
        EXPECT_NEAR(dphi.y(), 0.0, 1e-6);
        EXPECT_NEAR(dtheta.x(), 0.0, 1e-6);
        // velocity terms are quadratic: no first-order contribution
        EXPECT_NEAR((z.acceleration(f0, t0, h, 0) - z.acceleration(f0, t0, -h, 0)).norm() / (2 * h), 0.0, 1e-6);
        const bool upright = std::cos(f0) * std::cos(t0) > 0;  // r3 . Ez = cos theta cos phi
        EXPECT_EQ(sq.x() > 0, upright == (l > 0)) << kf << " " << kt;
      }
  }
}

// l < 0 (force above the CG, the convention of (2.36)) reverses it: this is the thesis's prose.
TEST(ZeroDynamics6, ForceAboveTheCgMakesUprightTheCentre) {
  expect_zero_dynamics_spectrum(-0.05, {0.0, 0.0, 0.0}, /*saddle=*/false);
  expect_zero_dynamics_spectrum(-0.05, {kPi6, 0.0, 0.0}, /*saddle=*/true);
}

// ---- PVTOL ----------------------------------------------------------------------------------------

using PvtolFlLoop = PvtolClosedLoop<PvtolFeedbackLinearisation<double>>;

PvtolFlLoop pvtol_fl_loop(double eps) {
  PvtolFlLoop loop;
  loop.plant.params.gravity = 1.0;
  loop.plant.params.epsilon = eps;
  loop.controller.epsilon = eps;
  loop.controller.gravity = 1.0;
  loop.controller.kp = 2;
  loop.controller.kd = 3;
  return loop;
}

TEST(FeedbackLinearisationPvtol, CgFollowsTheLinearResponseAndRollObeysZeroDynamics) {
  const double eps = 0.3;
  PvtolFlLoop loop = pvtol_fl_loop(eps);
  loop.controller.target = Vec2<double>(0.4, -0.2);
  PvtolState<double> cg0;
  cg0.x = 0.4;
  cg0.y = -0.2;
  cg0.theta = 0.01;
  cg0.omega = 0.0;
  auto x = loop.initial_state(cg0);
  SimulationOptions o = vtolkit::test::tight_options(3.0, 0.05);
  std::vector<std::array<double, 3>> rolls;  // t, theta, omega
  const auto rep = simulate(
      loop, x, o,
      [&](double t, const PvtolFlLoop::State& xs, const PvtolFlLoop::Output&) {
        EXPECT_NEAR(xs[0], 0.4, 1e-8);
        EXPECT_NEAR(xs[2], -0.2, 1e-8);
        rolls.push_back({t, xs[4], xs[5]});
      },
      [](double, const PvtolFlLoop::State&, const PvtolFlLoop::Output&) {});
  ASSERT_EQ(rep.status, RunStatus::ok);
  // theta'' = (g / eps) sin theta
  Array<2> y{0.01, 0.0};
  double t = 0, worst = 0;
  auto f = [&](const Array<2>& z) { return Array<2>{z[1], 1.0 / eps * std::sin(z[0])}; };
  for (const auto& r : rolls) {
    while (t < r[0] - 1e-12) {
      const double h = std::min(1e-4, r[0] - t);
      y = rk4<2>(f, y, h);
      t += h;
    }
    worst = std::max(worst, std::abs(r[1] - y[0]));
  }
  EXPECT_GT(std::abs(rolls.back()[1]), 1.0);  // upright is unstable: it falls away
  EXPECT_LT(worst, 1e-6);

  // and off the manifold the CG still follows the design exactly
  cg0 = {0.0, 0.3, 0.5, -0.1, 0.02, 0.0};
  x = loop.initial_state(cg0);
  simulate(
      loop, x, vtolkit::test::tight_options(1.5, 0.05),
      [&](double tt, const PvtolFlLoop::State& xs, const PvtolFlLoop::Output&) {
        const auto zx = second_order_solution(2, 3, 0.0 - 0.4, 0.3, tt);
        const auto zy = second_order_solution(2, 3, 0.5 + 0.2, -0.1, tt);
        EXPECT_NEAR(xs[0] - 0.4, zx[0], 1e-7);
        EXPECT_NEAR(xs[2] + 0.2, zy[0], 1e-7);
      },
      [](double, const PvtolFlLoop::State&, const PvtolFlLoop::Output&) {});
}

TEST(FeedbackLinearisationPvtol, UprightSaddleInvertedCentreAndEpsilonZeroSingular) {
  // Jacobian of theta'' = (g/eps) sin theta is (g/eps) cos theta: positive upright, negative inverted;
  // here from the closed loop itself, on the manifold.
  const double eps = 0.25, h = 1e-6;
  const PvtolFlLoop loop = pvtol_fl_loop(eps);
  for (double theta : {0.0, kPi6}) {
    auto accel = [&](double th) {
      PvtolState<double> cg{0, 0, 0, 0, th, 0};
      const auto out = loop.controller.compute(cg, {});
      return loop.plant.derivative(cg, {out.u1, out.u2}).omega;
    };
    const double slope = (accel(theta + h) - accel(theta - h)) / (2 * h);
    EXPECT_NEAR(slope, std::cos(theta) / eps, 1e-6);
  }
  const PvtolFlLoop zero = pvtol_fl_loop(0.0);
  EXPECT_TRUE(zero.controller.compute(PvtolState<double>{}, {}).singular);
  auto x = zero.initial_state(PvtolState<double>{});
  const auto rep = simulate(zero, x, vtolkit::test::tight_options(1.0), [](double, const auto&, const auto&) {},
                            [](double, const auto&, const auto&) {});
  EXPECT_EQ(rep.status, RunStatus::singular);
}

// ---- scalar types -------------------------------------------------------------------------------

template <class S>
double value_of(const S& v) {
  if constexpr (std::is_same_v<S, float> || std::is_same_v<S, double>) return static_cast<double>(v);
  else return v.value();
}

template <class S>
void expect_controller_agrees(double tol) {
  std::mt19937 rng(31);
  const auto pd = slow_vehicle(0.13);
  Vtol6FeedbackLinearisation<double> cd = make_fl(pd);
  cd.target_position = Vec3<double>(0.3, -0.2, 0.5);
  cd.target_yaw = 0.4;
  Vtol6FeedbackLinearisation<S> cs;
  cs.model.mass = S(pd.mass);
  cs.model.gravity = S(pd.gravity);
  cs.model.inertia = pd.inertia.cast<S>();
  cs.model.coupling = pd.coupling.cast<S>();
  cs.target_position = cd.target_position.cast<S>();
  cs.target_yaw = S(0.4);
  cs.kp = cs.yaw_kp = S(2);
  cs.kd = cs.yaw_kd = S(3);
  if constexpr (std::is_same_v<S, float>) cs.solve_tolerance = 1e-6;
  for (YawChannel ch : {YawChannel::linearise, YawChannel::damp}) {
    cd.yaw_channel = ch;
    cs.yaw_channel = ch;
    cd.yaw_damping = 0.05;
    cs.yaw_damping = S(0.05);
    for (int i = 0; i < 50; ++i) {
      auto s = random_state(rng);
      s.attitude = quaternion_from_euler(EulerAngles<double>{0.5, 0.6, -0.3});  // well away from the lock
      const auto a = cd.compute(s);
      const auto b = cs.compute(cast<S>(s));
      ASSERT_FALSE(a.singular);
      ASSERT_FALSE(b.singular);
      EXPECT_NEAR(value_of(b.input.thrust), a.input.thrust, tol * (1 + std::abs(a.input.thrust)));
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(value_of(b.input.torque[k]), a.input.torque[k], tol * (1 + std::abs(a.input.torque[k])));
    }
  }
  PvtolFeedbackLinearisation<double> pd2;
  pd2.epsilon = 0.3;
  PvtolFeedbackLinearisation<S> ps;
  ps.epsilon = S(0.3);
  const PvtolState<double> cg{0.1, 0.2, -0.3, 0.4, 0.5, -0.6};
  const PvtolState<S> cgs{S(0.1), S(0.2), S(-0.3), S(0.4), S(0.5), S(-0.6)};
  const auto a = pd2.compute(cg, {});
  const auto b = ps.compute(cgs, {});
  EXPECT_NEAR(value_of(b.u1), a.u1, tol * (1 + std::abs(a.u1)));
  EXPECT_NEAR(value_of(b.u2), a.u2, tol * (1 + std::abs(a.u2)));
}

TEST(FeedbackLinearisationScalarTypes, FloatAgreesWithDouble) { expect_controller_agrees<float>(1e-4); }
TEST(FeedbackLinearisationScalarTypes, AutoDiffAgreesWithDouble) { expect_controller_agrees<AD>(1e-13); }

}  // namespace
