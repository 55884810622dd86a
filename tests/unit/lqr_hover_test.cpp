// LQR about hover (control/lqr_hover.hpp, math/riccati.hpp). The comparison with SciPy's
// solve_continuous_are is tests/python/test_baselines.py; here:
//   * the sign-function CARE solver against closed forms (scalar; double integrator P = [sqrt 3, 1;
//     1, sqrt 3]) and its refusal of an unstabilisable pair;
//   * the autodiff linearisations of (2.24) and (2.30) against the ones written out by hand;
//   * closed loop through the registry: from near hover the value e^T P e decreases and the
//     set-point is reached (PVTOL, and vtol6 with the coupling).
#include <gtest/gtest.h>

#include <cmath>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/control/lqr_hover.hpp"

namespace {
using namespace vtolkit;

TEST(Riccati, ScalarAndDoubleIntegratorClosedForms) {
  {  // a p + p a - p^2 b^2 / r + q = 0: p = r (a + sqrt(a^2 + b^2 q / r)) / b^2
    const double a = 0.7, b = 1.3, q = 2.0, r = 0.5;
    const auto s = solve_continuous_are<1, 1>(Eigen::Matrix<double, 1, 1>(a), Eigen::Matrix<double, 1, 1>(b),
                                              Eigen::Matrix<double, 1, 1>(q), Eigen::Matrix<double, 1, 1>(r));
    ASSERT_TRUE(s.converged);
    EXPECT_NEAR(s.P(0, 0), r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b), 1e-13);
  }
  Eigen::Matrix2d A;
  A << 0, 1, 0, 0;
  const Eigen::Vector2d B(0, 1);
  const auto s = solve_continuous_are<2, 1>(A, B, Eigen::Matrix2d::Identity(), Eigen::Matrix<double, 1, 1>(1.0));
  ASSERT_TRUE(s.converged);
  EXPECT_LT(s.residual, 1e-13);
  EXPECT_NEAR(s.P(0, 0), std::sqrt(3.0), 1e-13);
  EXPECT_NEAR(s.P(0, 1), 1.0, 1e-13);
  EXPECT_NEAR(s.P(1, 0), 1.0, 1e-13);
  EXPECT_NEAR(s.P(1, 1), std::sqrt(3.0), 1e-13);
  const auto K = lqr_gain<2, 1>(B, Eigen::Matrix<double, 1, 1>(1.0), s.P);
  EXPECT_NEAR(K(0, 0), 1.0, 1e-13);
  EXPECT_NEAR(K(0, 1), std::sqrt(3.0), 1e-13);
}

TEST(Riccati, AnUnstabilisablePairIsReportedNotSolved) {
  Eigen::Matrix2d A;
  A << 1, 0, 0, -1;  // the unstable mode is not reached by B
  const auto s = solve_continuous_are<2, 1>(A, Eigen::Vector2d(0, 1), Eigen::Matrix2d::Identity(),
                                            Eigen::Matrix<double, 1, 1>(1.0));
  EXPECT_FALSE(s.converged);
}

TEST(LqrHover, AutodiffLinearisationsAreTheHandWrittenOnes) {
  PvtolParams<double> p;
  p.gravity = 1.3;
  p.epsilon = 0.25;
  const auto l = pvtol_hover_linearisation(p);
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A(0, 1) = A(2, 3) = A(4, 5) = 1;
  A(1, 4) = -1.3;  // vx' = -g theta
  Eigen::Matrix<double, 6, 2> B = Eigen::Matrix<double, 6, 2>::Zero();
  B(1, 1) = 0.25;  // eps u2
  B(3, 0) = 1;
  B(5, 1) = 1;
  EXPECT_LT((l.A - A).norm(), 1e-15);
  EXPECT_LT((l.B - B).norm(), 1e-15);

  Vtol6Params<double> q;
  q.mass = 1.7;
  q.inertia = Vec3<double>(0.021, 0.025, 0.013);
  q.coupling = coupling_matrix(0.12);
  const double yaw = -0.6, g = q.gravity;
  const auto l6 = vtol6_hover_linearisation(q, yaw);
  const Mat3<double> Rz = rotation_z(yaw);
  Eigen::Matrix<double, 12, 12> A6 = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 4> B6 = Eigen::Matrix<double, 12, 4>::Zero();
  A6.block<3, 3>(0, 3).setIdentity();
  Mat3<double> tilt;  // g phi x ez = g (phi_y, -phi_x, 0)
  tilt << 0, g, 0, -g, 0, 0, 0, 0, 0;
  A6.block<3, 3>(3, 6) = Rz * tilt;
  A6.block<3, 3>(6, 9).setIdentity();
  B6.block<3, 1>(3, 0) = Rz.col(2) / q.mass;
  Mat3<double> E = Mat3<double>::Zero();
  E(0, 1) = -1 / 0.12;
  E(1, 0) = 1 / 0.12;
  B6.block<3, 3>(3, 1) = Rz * E / q.mass;
  B6.block<3, 3>(9, 1) = q.inertia.cwiseInverse().asDiagonal();
  EXPECT_LT((l6.A - A6).norm(), 1e-12);
  EXPECT_LT((l6.B - B6).norm(), 1e-12);
}

void expect_value_decreases_and_settles(const std::string& yaml) {
  const app::Scenario s = app::load_scenario_text(yaml, "<lqr>");
  const app::RunResult r = app::run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  const std::size_t v = r.series.column("lqr_value");
  for (std::size_t i = 1; i < r.series.rows(); ++i) EXPECT_LE(r.series.at(i, v), r.series.at(i - 1, v) * (1 + 1e-9)) << i;
  EXPECT_LT(r.series.at(r.series.rows() - 1, v), 1e-6 * r.series.at(0, v));
  EXPECT_LT(r.metric_or_nan("final_error_cg"), 1e-3);
}

TEST(LqrHover, ValueDecreasesNearHoverAndTheSetPointIsReached) {
  expect_value_decreases_and_settles(
      "model: {type: pvtol, epsilon: 0.2}\ncontroller: {type: lqr-hover, target: {x: 0.05, y: -0.03}}\n"
      "initial_state: {theta: 0.02}\nsimulation: {duration: 20, sample_period: 0.05}\n");
  expect_value_decreases_and_settles(
      "model: {type: vtol6}\ncontroller: {type: lqr-hover, target: {x: 0.05, y: -0.03, z: 0.02, yaw: 0.3}}\n"
      "initial_state: {roll: 0.02, yaw: 0.31}\nsimulation: {duration: 20, sample_period: 0.05}\n");
}

}  // namespace
