// The geometric SE(3) baseline (control/geometric_se3.hpp) against the paper's equations
// (Lee, Leok, McClamroch, CDC 2010), written out here independently in the paper's own frame
// (e3 down, thrust -f R e3):
//   * thrust, moment, eR, eOmega, Psi and Rd of the z-up law equal the paper's law evaluated on the
//     same state mapped by F = diag(1, -1, -1) (docs/baselines.md#se3), with Omega_d neglected and
//     with the Omega_d, Omega_d' the law computes;
//   * Omega_d, Omega_d' (desired_rates: compute) are the time derivatives of Rd along the closed
//     loop (central differences of an RK4 solution of the torque-only vehicle);
//   * from inside the paper's region of attraction (Psi(0) < 2, |eOmega(0)|^2 < 2 kR (2 - Psi(0)) /
//     lambda_min(J)), on the Crazyflie-class vehicle: V = 1/2 eOmega.J eOmega + kR Psi does not
//     increase (V' = -kOmega |eOmega|^2), and the CG converges to a helical reference;
//   * on the symmetric vehicle (torque by lateral thrusts, E tau unmodelled) a set-point is reached.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtol6_support.hpp"
#include "vtolkit/control/geometric_se3.hpp"

namespace {
using namespace vtolkit;
using namespace vtolkit::test6;
using M3 = Eigen::Matrix3d;
using V3 = Eigen::Vector3d;

// ---- the paper's law, in the paper's frame ------------------------------------------------------
V3 vee_paper(const M3& m) { return V3(m(2, 1), m(0, 2), m(1, 0)); }
M3 hat_paper(const V3& a) {
  M3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}
struct PaperLaw {
  double f;
  V3 M, eR, eOmega;
  M3 Rd;
  double Psi;
};
PaperLaw paper_law(double m, const M3& J, double g, double kx, double kv, double kR, double kOmega, const V3& x,
                   const V3& v, const M3& R, const V3& Omega, const V3& xd, const V3& vd, const V3& xd_dd,
                   const V3& b1d, const V3& Omega_d, const V3& Omega_d_dot) {
  const V3 e3(0, 0, 1);
  const V3 ex = x - xd, ev = v - vd;
  const V3 A = -kx * ex - kv * ev - m * g * e3 + m * xd_dd;
  PaperLaw p;
  p.f = -A.dot(R * e3);
  const V3 b3d = -A / A.norm();
  const V3 b2d = b3d.cross(b1d).normalized();
  p.Rd.col(0) = b2d.cross(b3d);
  p.Rd.col(1) = b2d;
  p.Rd.col(2) = b3d;
  p.eR = 0.5 * vee_paper(p.Rd.transpose() * R - R.transpose() * p.Rd);
  p.eOmega = Omega - R.transpose() * p.Rd * Omega_d;
  p.M = -kR * p.eR - kOmega * p.eOmega + Omega.cross(J * Omega) -
        J * (hat_paper(Omega) * R.transpose() * p.Rd * Omega_d - R.transpose() * p.Rd * Omega_d_dot);
  p.Psi = 0.5 * (3.0 - (p.Rd.transpose() * R).trace());
  return p;
}

GeometricSe3Controller<double> helix_controller(double mass, const V3& inertia, DesiredRates rates) {
  GeometricSe3Controller<double> c;
  c.mass = mass;
  c.gravity = 9.81;
  c.inertia = inertia;
  c.gains = {16 * mass / 4.34, 5.6 * mass / 4.34, 8.81 * inertia.x() / 0.082, 2.54 * inertia.x() / 0.082};
  c.reference.kind = ReferenceKind::helix;
  c.reference.radius = 0.7;
  c.reference.rate = 1.3;
  c.reference.climb = 0.2;
  c.reference.phase = 0.4;
  c.yaw = 0.6;
  c.desired_rates = rates;
  return c;
}

TEST(GeometricSe3, LawEqualsThePapersInItsFrame) {
  const M3 F = V3(1, -1, -1).asDiagonal();
  std::mt19937 rng(2010);
  const double mass = 1.7;
  const V3 inertia(0.082, 0.0845, 0.1377);
  for (DesiredRates rates : {DesiredRates::neglect, DesiredRates::compute}) {
    const auto c = helix_controller(mass, inertia, rates);
    int checked = 0;
    for (int i = 0; i < 200; ++i) {
      const RigidBodyState<double> s = random_state(rng);
      const double t = 0.37 * i;
      const M3 R = rotation_matrix(s.attitude);
      const auto out = c.compute(t, s, R);
      if (out.singular) continue;
      ++checked;
      const ReferenceJet<double> ref = c.reference.jet(t);
      const V3 b1d(std::cos(c.yaw), std::sin(c.yaw), 0);
      const PaperLaw p = paper_law(mass, M3(inertia.asDiagonal()), 9.81, c.gains.kx, c.gains.kv, c.gains.kR,
                                   c.gains.kOmega, F * s.position, F * s.velocity, F * R * F, F * s.body_rate,
                                   F * ref.p, F * ref.v, F * ref.a, F * b1d, F * out.omega_d, F * out.omega_d_dot);
      const double scale = 1 + p.M.norm();
      EXPECT_NEAR(out.input.thrust, p.f, 1e-12 * (1 + std::abs(p.f)));
      EXPECT_LT((out.input.torque - F * p.M).norm(), 1e-12 * scale);
      EXPECT_LT((out.errors.e_R - F * p.eR).norm(), 1e-13);
      EXPECT_LT((out.errors.e_Omega - F * p.eOmega).norm(), 1e-12 * (1 + p.eOmega.norm()));
      EXPECT_NEAR(out.errors.psi, p.Psi, 1e-13);
      EXPECT_LT((out.Rd - F * p.Rd * F).norm(), 1e-13);
      EXPECT_GE(out.errors.psi, -1e-15);
      EXPECT_LE(out.errors.psi, 2 + 1e-15);
      if (rates == DesiredRates::neglect) {
        EXPECT_EQ(out.omega_d.norm(), 0.0);
      }
    }
    EXPECT_GT(checked, 190);
  }
}

/// Closed loop of the law on the vehicle it assumes (no coupling), time as the 14th state so that
/// RK4 evaluates the law at each stage's own time.
Array<14> closed_loop_rate(const GeometricSe3Controller<double>& c, const Vtol6<double>& plant, const Array<14>& x) {
  Array<13> y;
  std::copy(x.begin(), x.begin() + 13, y.begin());
  const RigidBodyState<double> s = from_array(y);
  const auto out = c.compute(x[13], s, rotation_matrix(s.attitude));
  const Array<13> d = to_array(plant.derivative(s, out.input));
  Array<14> r;
  std::copy(d.begin(), d.end(), r.begin());
  r[13] = 1;
  return r;
}

TEST(GeometricSe3, DesiredRatesAreTheDerivativesOfRdAlongTheClosedLoop) {
  const V3 inertia(0.082, 0.0845, 0.1377);
  const auto c = helix_controller(4.34, inertia, DesiredRates::compute);
  Vtol6<double> plant;
  plant.params.mass = 4.34;
  plant.params.inertia = inertia;
  plant.params.quaternion_gain = 0;
  std::mt19937 rng(7);
  const double h = 1e-4;
  for (int i = 0; i < 20; ++i) {
    RigidBodyState<double> s0 = random_state(rng);
    s0.attitude = quaternion_from_euler(EulerAngles<double>{0.3 * (i % 5) - 0.6, 0.2, 0.1 * i});  // Rd well defined
    const double t0 = 0.5 + 0.1 * i;
    auto integrate = [&](double dt) {  // to t0 + dt in 10 RK4 steps (dt may be negative)
      Array<14> x;
      const Array<13> x0 = to_array(s0);
      std::copy(x0.begin(), x0.end(), x.begin());
      x[13] = t0;
      for (int k = 0; k < 10; ++k)
        x = rk4<14>([&](const Array<14>& y) { return closed_loop_rate(c, plant, y); }, x, dt / 10);
      Array<13> y;
      std::copy(x.begin(), x.begin() + 13, y.begin());
      return from_array(y);
    };
    auto law_at = [&](double dt, const RigidBodyState<double>& s) {
      return c.compute(t0 + dt, s, rotation_matrix(s.attitude));
    };
    const auto o0 = law_at(0, s0);
    ASSERT_FALSE(o0.singular);
    const auto op = law_at(h, integrate(h)), om = law_at(-h, integrate(-h));
    const M3 dRd = (op.Rd - om.Rd) / (2 * h);
    const V3 dOmega_d = (op.omega_d - om.omega_d) / (2 * h);
    const M3 expected = o0.Rd * skew(o0.omega_d);  // Rd' = Rd hat(Omega_d)
    EXPECT_LT((dRd - expected).norm(), 1e-5 * (1 + expected.norm())) << i;
    EXPECT_LT((dOmega_d - o0.omega_d_dot).norm(), 1e-4 * (1 + o0.omega_d_dot.norm())) << i;
  }
}

/// A scenario on the Crazyflie-class vehicle (m = 0.03 kg, J = diag(1.43e-5, 1.43e-5, 2.89e-5)).
std::string crazyflie_scenario(const std::string& initial, double duration, const std::string& extra = "") {
  return "model: {type: vtol6, mass: 0.03, inertia: {xx: 1.43e-5, yy: 1.43e-5, zz: 2.89e-5}, eccentricity: 0}\n"
         "controller: {type: se3-geometric, reference: {type: helix, radius: 0.5, rate: 1.0, climb: 0.1}" +
         extra + "}\ninitial_state: " + initial + "\nsimulation: {duration: " + std::to_string(duration) +
         ", sample_period: 0.005}\n";
}

TEST(GeometricSe3, FromInsideTheRegionOfAttractionVDecreasesAndTheCgConverges) {
  // Psi(0) of a 2.6 rad roll from the (near-upright) Rd(0) is about 1 - cos 2.6 = 1.86 < 2
  const app::Scenario s = app::load_scenario_text(crazyflie_scenario("{x: 0.5, roll: 2.6, pitch: 0.2, omega_x: 3}", 20.0),
                                        "<se3>");
  const app::RunResult r = app::run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  const auto& ts = r.series;
  const std::size_t psi = ts.column("psi_R"), ew = ts.column("e_Omega_x");
  const double kR = s.controller.number("gains.kR"), kOmega = s.controller.number("gains.kOmega");
  EXPECT_NEAR(kR, 8.81 * 1.43e-5 / 0.082, 1e-12);
  EXPECT_GT(kOmega, 0);
  const V3 J(1.43e-5, 1.43e-5, 2.89e-5);
  auto V = [&](std::size_t row) {
    double v = kR * ts.at(row, psi);
    for (int k = 0; k < 3; ++k) v += 0.5 * J[k] * std::pow(ts.at(row, ew + k), 2);
    return v;
  };
  // the start is inside the paper's region: Psi(0) < 2 and |eOmega(0)|^2 < 2 kR (2 - Psi(0)) / lambda_min(J)
  const double psi0 = ts.at(0, psi);
  double ew0 = 0;
  for (int k = 0; k < 3; ++k) ew0 += std::pow(ts.at(0, ew + k), 2);
  ASSERT_GT(psi0, 1.5);
  ASSERT_LT(psi0, 2.0);
  ASSERT_LT(ew0, 2 * kR * (2 - psi0) / J.minCoeff());
  double worst_increase = 0;
  for (std::size_t i = 1; i < ts.rows(); ++i) worst_increase = std::max(worst_increase, V(i) - V(i - 1));
  EXPECT_LT(worst_increase, 1e-7 * V(0)) << "V(0) = " << V(0);
  EXPECT_LT(V(ts.rows() - 1), 1e-8 * V(0));
  EXPECT_LT(r.metric_or_nan("final_error_cg"), 1e-3);  // position and velocity on the helix
}

TEST(GeometricSe3, NeglectingTheDesiredRatesLeavesATrackingLag) {
  const app::Scenario s = app::load_scenario_text(
      crazyflie_scenario("{x: 0.5, roll: 2.6, pitch: 0.2, omega_x: 3}", 20.0, ", desired_rates: neglect"), "<se3>");
  const app::RunResult r = app::run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  // on a helix Rd turns at the reference's rate: with Omega_d = 0 the moment damps the turn the
  // reference needs, Psi settles at a non-zero lag and the CG stays off the helix (bounded)
  EXPECT_GT(r.series.at(r.series.rows() - 1, r.series.column("psi_R")), 1e-8);
  EXPECT_GT(r.metric_or_nan("final_error_cg"), 1e-2);
  EXPECT_LT(r.metric_or_nan("final_error_cg"), 2.0);
}

TEST(GeometricSe3, SymmetricVehicleReachesASetPointThroughItsLateralThrusts) {
  const app::Scenario s = app::load_scenario_text(
      "model: {type: symmetric-vtol}\n"
      "controller: {type: se3-geometric, reference: {type: constant, position: {x: 1, y: -0.5, z: 0.5}}}\n"
      "initial_state: {roll: 0.5}\nsimulation: {duration: 15, sample_period: 0.05}\n",
      "<se3-sym>");
  const app::RunResult r = app::run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  EXPECT_LT(r.metric_or_nan("final_error_cg"), 1e-3);
  const std::size_t tx = r.series.column("T_x");
  double peak = 0;
  for (std::size_t i = 0; i < r.series.rows(); ++i) peak = std::max(peak, std::abs(r.series.at(i, tx)));
  EXPECT_GT(peak, 0.0);  // the torque reaches the vehicle as lateral thrust
}

TEST(GeometricSe3, FloatInstantiates) {
  GeometricSe3Controller<float> c;
  c.mass = 0.03f;
  c.inertia = Vec3<float>(1.43e-5f, 1.43e-5f, 2.89e-5f);
  RigidBodyState<float> s;
  s.position = Vec3<float>(0.1f, 0, 0);
  const auto out = c.compute(0.0f, s, rotation_matrix(s.attitude));
  EXPECT_TRUE(out.finite());
  EXPECT_FALSE(out.singular);
}

}  // namespace
