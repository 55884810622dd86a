// The hover PD controller's own structural test (include/vtolkit/control/hover_pd.hpp): its
// closed loop linearised at hover has the characteristic polynomials the header derives,
//   y: s^2 + kd s + kp,   x: s^4 + k_omega s^3 + k_theta s^2 + k_theta kd s + k_theta kp,
// and they are Hurwitz for the defaults. The Jacobian comes from central differences of the
// closed-loop right-hand side (the code under test); the polynomials are written out here.
#include <gtest/gtest.h>

#include <complex>

#include <Eigen/Eigenvalues>

#include "vtolkit/control/hover_pd.hpp"
#include "vtolkit/sim/closed_loop.hpp"

namespace {

using namespace vtolkit;
using Loop = PvtolClosedLoop<HoverPdController<double>>;

TEST(HoverPd, LinearisationAtHoverHasTheDerivedPolynomials) {
  Loop loop;
  loop.plant.params.gravity = 9.81;
  loop.controller.gravity = 9.81;
  loop.controller.kp = 1.5;
  loop.controller.kd = 2.5;
  loop.controller.k_theta = 20;
  loop.controller.k_omega = 9;
  const auto& k = loop.controller;
  const Loop::State x0 = loop.initial_state(PvtolState<double>{});
  Eigen::Matrix<double, 6, 6> J;
  const double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    Loop::State xp = x0, xm = x0, dp{}, dm{};
    xp[j] += h;
    xm[j] -= h;
    loop(xp, dp, 0.0);
    loop(xm, dm, 0.0);
    for (int i = 0; i < 6; ++i) J(i, j) = (dp[i] - dm[i]) / (2 * h);
  }
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(J);
  ASSERT_EQ(es.info(), Eigen::Success);
  const double g = 9.81;
  (void)g;
  int quartic = 0, quadratic = 0;
  for (int i = 0; i < 6; ++i) {
    const std::complex<double> s = es.eigenvalues()[i];
    const std::complex<double> p4 =
        s * s * s * s + k.k_omega * s * s * s + k.k_theta * s * s + k.k_theta * k.kd * s + k.k_theta * k.kp;
    const std::complex<double> p2 = s * s + k.kd * s + k.kp;
    const double scale = 1 + std::pow(std::abs(s), 4);
    if (std::abs(p4) < 1e-6 * scale) ++quartic;
    else if (std::abs(p2) < 1e-6 * (1 + std::norm(s))) ++quadratic;
    else ADD_FAILURE() << "eigenvalue " << s << " is a root of neither polynomial";
    EXPECT_LT(s.real(), 0.0) << s;  // Hurwitz: locally exponentially stable
  }
  EXPECT_EQ(quartic, 4);
  EXPECT_EQ(quadratic, 2);
}

TEST(HoverPd, TheDefaultsAreHurwitzAndTheTiltIsBounded) {
  HoverPdController<double> k;  // kp 1, kd 2, k_theta 16, k_omega 8
  // Routh array of s^4 + 8 s^3 + 16 s^2 + 32 s + 16: first column 1, 8, 12, 21.33, 16
  const double a1 = k.k_omega, a2 = k.k_theta, a3 = k.k_theta * k.kd, a4 = k.k_theta * k.kp;
  const double b1 = (a1 * a2 - a3) / a1, c1 = (b1 * a3 - a1 * a4) / b1;
  EXPECT_GT(a1, 0);
  EXPECT_NEAR(b1, 12.0, 1e-12);
  EXPECT_NEAR(c1, 64.0 / 3.0, 1e-12);
  EXPECT_GT(a4, 0);
  // a huge horizontal error asks for at most max_tilt
  const auto out = k.compute(0.0, pvtol_kinematics(PvtolState<double>{1e6, 0, 0, 0, 0, 0}), {});
  EXPECT_DOUBLE_EQ(out.theta_d, k.max_tilt);
  EXPECT_TRUE(out.finite());
}

}  // namespace
