// What filter-based backstepping tends to as its command filter's bandwidth omega_n grows
// (docs/chapter7_filter.md section 7.2), measured on a plant both Chapter 7 laws are exact for: the
// symmetric vehicle without drag (so the drag's airspeed, CG or control point, does not matter) and
// wz = 0, on a climbing helix, from a start 1 m off at rest and upright.
//
// The limit is the "ideal" law, the one that would use u_d and its derivatives directly: by (7f.8)
// the compensated error e~ = e - xi1 obeys, for EVERY omega_n, the linear cascade
//   e~'' = -C1 e~ - C2 e~' + z/m,  z'' = -K1 z - K2 z',
// from an initial state that does not depend on omega_n (q(0) = u_d(0), q'(0) = 0, xi(0) = 0), and
// e = e~ + xi1 with xi1 = O(1/omega_n) by (7f.11). The test integrates that cascade here (a 4x4 matrix
// exponential per axis, from u_d(0) written out below) and measures sup_t |e(t) - e_ideal(t)| for
// omega_n = 10, 20, 40, 80, 160: it falls at least 1.7x per doubling (measured: 2.0x, 0.51 m to 0.031 m).
// Full backstepping (its default gains) from the same start is NOT that limit: its error obeys a
// different linear system (the chain of (7.14)); the distance to it levels off, which the test also
// checks, so the claim "the filter design approaches the full design" is not made.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

constexpr double kMass = 2.0, kG = 9.81, kRadius = 20.0, kRate = 0.5, kClimb = 0.5;
const std::array<double, 3> kStart = {0.6, -0.5, 0.4};  // lambda(0) - lambda_r(0) [m]

std::string scenario(const std::string& controller) {
  char b[2048];
  std::snprintf(b, sizeof b, R"(name: bandwidth-limit
model:
  type: symmetric-vtol
  mass: %g
  gravity: %g
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
controller: %s
initial_state: {lambda_x: %g, lambda_y: %g, lambda_z: %g, sigma_x: 0, sigma_y: %g, sigma_z: %g}
simulation: {duration: 8, sample_period: 0.01, rtol: 1.0e-10, atol: 1.0e-10, max_steps: 2000000}
)",
                kMass, kG, controller.c_str(), kStart[0], kStart[1], kStart[2], kRadius * kRate, kClimb);
  return b;
}
const char* kReference = "reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}";

std::string filter(double omega_n) {
  return "{type: filter-backstepping, gains: {c11: 1, c12: 2, c21: 1, c22: 2, k1: 16, k2: 8}, filter: {omega_n: " +
         std::to_string(omega_n) + ", zeta: 1}, " + kReference + "}";
}

struct Track {
  std::vector<double> t;
  std::vector<std::array<double, 3>> e;  ///< lambda - lambda_r
};
Track run(const std::string& controller) {
  const RunResult r = run_scenario(load_scenario_text(scenario(controller), "<test>"), true);
  EXPECT_EQ(r.report.status, RunStatus::ok);
  Track k;
  const auto& s = r.series;
  for (std::size_t i = 0; i < s.rows(); ++i) {
    k.t.push_back(s.at(i, s.column("t")));
    k.e.push_back({s.at(i, s.column("lambda_x")) - s.at(i, s.column("ref_x")),
                   s.at(i, s.column("lambda_y")) - s.at(i, s.column("ref_y")),
                   s.at(i, s.column("lambda_z")) - s.at(i, s.column("ref_z"))});
  }
  return k;
}

/// The ideal law's error at time t, per axis: x = (e~, e~', z/m, z'/m), x' = A x (7f.8), from
/// e(0) = kStart, e'(0) = 0, z(0) = T(0) r3 - u_d(0) with r3 = Ez and T(0) = u_d(0).Ez, z'(0) = 0 (at rest).
std::array<double, 3> ideal_error(double t) {
  // u_d(0)/m = lambda_r''(0) - C1 e(0) - C2 e'(0) + g Ez; the helix's lambda_r''(0) = (-R w^2, 0, 0)
  const std::array<double, 3> ud = {-kRadius * kRate * kRate - 1.0 * kStart[0], -1.0 * kStart[1], kG - 1.0 * kStart[2]};
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) {
    const double c1 = 1, c2 = 2, k1 = 16, k2 = 8;  // horizontal and vertical outer gains are equal here
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    A(0, 1) = 1;
    A(1, 0) = -c1, A(1, 1) = -c2, A(1, 2) = 1;
    A(2, 3) = 1;
    A(3, 2) = -k1, A(3, 3) = -k2;
    const double z0 = i == 2 ? 0.0 : -ud[std::size_t(i)];  // the horizontal part of u_d/m is not realised at t = 0
    const Eigen::Vector4d x0(kStart[std::size_t(i)], 0.0, z0, 0.0);
    out[std::size_t(i)] = (A * t).exp().row(0).dot(x0);
  }
  return out;
}

double sup_distance(const Track& a, const std::vector<std::array<double, 3>>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i)
    d = std::max(d, std::hypot(a.e[i][0] - b[i][0], a.e[i][1] - b[i][1], a.e[i][2] - b[i][2]));
  return d;
}

TEST(FilterBandwidthLimit, ApproachesTheIdealLawNotFullBackstepping) {
  const Track full = run("{type: full-backstepping, " + std::string(kReference) + "}");
  std::vector<double> to_ideal, to_full;
  for (const double wn : {10.0, 20.0, 40.0, 80.0, 160.0}) {
    const Track f = run(filter(wn));
    ASSERT_EQ(f.t.size(), full.t.size());
    std::vector<std::array<double, 3>> ideal;
    for (const double t : f.t) ideal.push_back(ideal_error(t));
    to_ideal.push_back(sup_distance(f, ideal));
    to_full.push_back(sup_distance(f, full.e));
    std::printf("omega_n = %5.0f: sup |e - e_ideal| = %.3e m, sup |e - e_full| = %.3e m\n", wn, to_ideal.back(),
                to_full.back());
  }
  for (std::size_t i = 1; i < to_ideal.size(); ++i) EXPECT_LT(to_ideal[i], to_ideal[i - 1] / 1.7) << i;
  EXPECT_LT(to_ideal.back(), 0.1 * to_full.back());  // the limit is the ideal law ...
  EXPECT_GT(to_full.back(), 0.5 * to_full[2]);         // ... and the distance to full backstepping levels off
}

}  // namespace
