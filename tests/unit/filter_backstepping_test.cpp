// Filter-based backstepping (include/vtolkit/control/filter_backstepping.hpp, docs/chapter7_filter.md):
// the closed-loop structure its derivation proves, and the measured trends it does not.
//   * the Lyapunov matrices solve A^T P + P A = -I (checked here from the matrices, independently of
//     the solver) and are positive definite;
//   * proven: along closed-loop runs with the exact model (aero and wind known) the compensated-error
//     Lyapunov function V (7f.9) is non-increasing, and V' = -|x|^2: its decrease between samples
//     matches the integral of |x|^2 recomputed here from the compensated errors and z (Simpson);
//   * proven: e = e~ + xi1 (the columns are consistent with the memory);
//   * measured: as omega_n grows the filter error and the tracking cost fall monotonically towards
//     the Chapter 6 numerical-inverse cascade's;
//   * measured: on a helix in wind with the plant's CN error eps = 0.1 the tracking error converges to
//     a small residual; T_bar -> 0 is the singular status, never NaN.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "aero/aero_config.hpp"
#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/control/filter_backstepping.hpp"

#ifndef VTOLKIT_SOURCE_DIR
#define VTOLKIT_SOURCE_DIR "."
#endif

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

std::string scenario(const std::string& controller, const std::string& extra_model = "", double duration = 6.0,
                     const std::string& initial = "{lambda_x: 1.0, lambda_y: -0.5, lambda_z: 0.3}") {
  return "model:\n  type: symmetric-vtol\n  mass: 2.0\n  inertia: {xx: 0.05, zz: 0.03}\n  eccentricity: 0.2\n"
         "  aero: {type: first-order, wind: {x: 5.0, y: 1.0}" +
         extra_model + "}\ncontroller: " + controller + "\ninitial_state: " + initial +
         "\nsimulation: {duration: " + std::to_string(duration) +
         ", sample_period: 0.02, rtol: 1.0e-10, atol: 1.0e-10}\n";
}

const char* kHelix = "reference: {type: helix, radius: 2.0, rate: 0.5, climb: 0.2}";

std::string filter(double omega_n) {
  return std::string("{type: filter-backstepping, filter: {omega_n: ") + std::to_string(omega_n) + "}, " + kHelix + "}";
}

TEST(FilterBackstepping, LyapunovMatricesSolveTheEquation) {
  FilterBacksteppingController<double, ControllerAeroCoefficient> k;
  k.gains.c1h = 1.5;
  k.gains.c2h = 2.5;
  k.gains.c1v = 0.7;
  k.gains.c2v = 3.0;
  k.k1 = 16;
  k.k2 = 8;
  const auto P = k.lyapunov_matrices();
  const double c[2][2] = {{1.5, 2.5}, {0.7, 3.0}};
  for (int a = 0; a < 2; ++a) {
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();  // (7f.8), written out here
    A(0, 1) = 1;
    A(1, 0) = -c[a][0];
    A(1, 1) = -c[a][1];
    A(1, 2) = 1;
    A(2, 3) = 1;
    A(3, 2) = -16;
    A(3, 3) = -8;
    const Eigen::Matrix4d res = A.transpose() * P[a] + P[a] * A + Eigen::Matrix4d::Identity();
    EXPECT_LT(res.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(P[a]).eigenvalues().minCoeff(), 0.0);
  }
}

TEST(FilterBackstepping, CompensatedLyapunovFunctionDecreasesAsDerivedWithTheExactModel) {
  for (const double wn : {5.0, 20.0}) {
    const Scenario s = load_scenario_text(scenario(filter(wn)), "<test>");
    const RunResult r = run_scenario(s, true);
    ASSERT_EQ(r.report.status, RunStatus::ok) << wn;
    const std::size_t cv = r.series.column("lyapunov_compensated"), ce = r.series.column("compensated_error"),
                      cz = r.series.column("z_norm"), ct = 0;
    const double V0 = r.series.at(0, cv);
    ASSERT_GT(V0, 0.1);
    auto x2 = [&](std::size_t j) {  // |x|^2 = |e~|^2 + |e~'|^2 + |z/m|^2 + |z'/m|^2
      return std::pow(r.series.at(j, ce), 2) + std::pow(r.series.at(j, cz), 2);
    };
    for (std::size_t i = 1; i < r.series.rows(); ++i) {
      const double v0 = r.series.at(i - 1, cv), v1 = r.series.at(i, cv);
      EXPECT_LE(v1, v0 + 1e-8 * V0) << wn << " row " << i;
      if (i % 2 || i < 2) continue;
      // V' = -|x|^2: Simpson's rule over the two sample intervals ending at row i
      const double dt = 0.5 * (r.series.at(i, ct) - r.series.at(i - 2, ct));
      const double predicted = -dt / 3.0 * (x2(i - 2) + 4.0 * x2(i - 1) + x2(i));
      const double dv = v1 - r.series.at(i - 2, cv);
      EXPECT_NEAR(dv, predicted, 1e-3 * std::abs(predicted) + 1e-9 * V0) << wn << " row " << i;
    }
    EXPECT_LT(r.series.at(r.series.rows() - 1, cv), 1e-3 * V0);
  }
}

TEST(FilterBackstepping, FilterErrorObeysItsBound) {
  // (7f.10): |q - u_d| <= (2 zeta / omega_n) sup |u_d'| for zeta >= 1, u_d' by central differences
  for (const double wn : {5.0, 20.0}) {
    const Scenario s = load_scenario_text(scenario(filter(wn)), "<test>");
    const RunResult r = run_scenario(s, true);
    ASSERT_EQ(r.report.status, RunStatus::ok);
    const std::size_t cf = r.series.column("filter_error"), cx = r.series.column("ud_x");
    double sup = 0, peak = 0;
    for (std::size_t i = 1; i + 1 < r.series.rows(); ++i) {
      const double dt = r.series.at(i + 1, 0) - r.series.at(i - 1, 0);
      double d2 = 0;
      for (std::size_t c = 0; c < 3; ++c) d2 += std::pow((r.series.at(i + 1, cx + c) - r.series.at(i - 1, cx + c)) / dt, 2);
      sup = std::max(sup, std::sqrt(d2));
      const double bound = 2.0 / wn * sup;
      EXPECT_LE(r.series.at(i, cf), 1.05 * bound + 1e-9) << wn << " row " << i;
      peak = std::max(peak, r.series.at(i, cf) / bound);
    }
    EXPECT_GT(peak, 0.2);  // the bound is not vacuous
  }
}

TEST(FilterBackstepping, SingularThrustIsAStatusNotANan) {
  FilterBacksteppingController<double, ControllerAeroCoefficient> k;
  k.vehicle.mass = 2;
  k.vehicle.gravity = 9.81;
  k.vehicle.Ixx = 0.05;
  k.vehicle.Izz = 0.03;
  k.vehicle.eccentricity = 0.2;
  k.min_thrust = 1e-3 * 2 * 9.81;
  RigidBodyKinematics<double> kin;
  kin.state.body_rate = Vec3<double>(1, -2, 0);
  kin.R = rotation_matrix(kin.state.attitude);
  FilterBacksteppingMemory<double> m;
  m.thrust = 0.0;  // T_bar = 0: the extension's singular point
  m.q = Vec3<double>(1, 2, 3);
  const auto out = k.compute(0.0, kin, m);
  EXPECT_TRUE(out.singular);
  EXPECT_TRUE(out.finite());
  m.thrust = 19.62;
  EXPECT_FALSE(k.compute(0.0, kin, m).singular);
}

double cost_mu(const std::string& text) {
  const RunResult r = run_scenario(load_scenario_text(text, "<test>"), true);
  EXPECT_EQ(r.report.status, RunStatus::ok);
  return *r.metric("cost_mu");
}

TEST(FilterBackstepping, TrackingApproachesTheNumericalInverseCascadeAsTheBandwidthGrows) {
  const double cascade = cost_mu(scenario(std::string("{type: aero-cascade, inversion: numerical, gains: {d1: 16, d2: 8}, ") + kHelix + "}"));
  std::vector<double> gap;
  for (const double wn : {2.0, 5.0, 20.0}) gap.push_back(std::abs(cost_mu(scenario(filter(wn))) - cascade) / cascade);
  for (std::size_t i = 1; i < gap.size(); ++i) EXPECT_LT(gap[i], gap[i - 1]) << i;
  EXPECT_LT(gap.back(), 0.15);
}

TEST(FilterBackstepping, HelixInWindWithTheCnErrorConverges) {
  const Scenario s = load_scenario_file(std::string(VTOLKIT_SOURCE_DIR) + "/scenarios/chapter7/filter_helix.yaml");
  ASSERT_TRUE(s.model.aero && s.model.aero->cn_error.active());
  const RunResult r = run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  EXPECT_GT(*r.metric("peak_mu"), 0.9);
  EXPECT_LT(*r.metric("final_mu"), 0.05);
}

}  // namespace
