// The public AutoDiffScalar support (vtolkit/math/autodiff.hpp), from a translation unit that sees
// only include/ (this executable links vtolkit::core alone: no src/, no tests/ helpers).
//
// Each function is checked against an independent reference (closed-form derivative, central finite
// differences, std:: on the value), and the core is instantiated on AutoDiffScalar where it needs
// exactly these functions: the arctan saturation (atan), angle wrapping (floor) and the cascade
// controller's k2 unwrapping (floor), whose derivative is checked against the analytic one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/plain_virtual_control.hpp"
#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/math/angle.hpp"
#include "vtolkit/math/autodiff.hpp"
#include "vtolkit/math/saturation.hpp"

namespace {

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD, 1, 1>>;

AD seed(double x) { return AD(x, Eigen::Matrix<double, 1, 1>(1.0)); }
/// x as a second-order jet along dx = 1: value x, first derivative 1, second derivative 0.
AD2 seed2(double x) {
  AD2 r;
  r.value() = seed(x);
  Eigen::Matrix<AD, 1, 1> d;
  d[0] = AD(1.0, Eigen::Matrix<double, 1, 1>(0.0));
  r.derivatives() = d;
  return r;
}

TEST(AutoDiffHeader, AtanMatchesTheClosedFormAndFiniteDifferences) {
  for (double x : {-30.0, -2.0, -0.5, 0.0, 0.1, 1.0, 7.0}) {
    const AD a = atan(seed(x));
    EXPECT_DOUBLE_EQ(a.value(), std::atan(x));
    EXPECT_NEAR(a.derivatives()[0], 1 / (1 + x * x), 1e-15);
    const double h = 1e-6;
    EXPECT_NEAR(a.derivatives()[0], (std::atan(x + h) - std::atan(x - h)) / (2 * h), 1e-8);
    // Nested: atan'' = -2x / (1 + x^2)^2.
    const AD2 b = atan(seed2(x));
    EXPECT_NEAR(b.derivatives()[0].derivatives()[0], -2 * x / ((1 + x * x) * (1 + x * x)), 1e-14);
  }
}

TEST(AutoDiffHeader, FloorHasTheValueOfStdFloorAndZeroDerivative) {
  for (double x : {-2.5, -1.0, -0.1, 0.0, 0.9, 3.0, 1e6 + 0.5}) {
    const AD f = floor(seed(x));
    EXPECT_EQ(f.value(), std::floor(x));
    EXPECT_EQ(f.derivatives()[0], 0.0);
    const AD2 g = floor(seed2(x));
    EXPECT_EQ(g.value().value(), std::floor(x));
    EXPECT_EQ(g.derivatives()[0].value(), 0.0);
  }
}

TEST(AutoDiffHeader, IsfiniteLooksAtTheValueAndEveryDerivative) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(isfinite(seed(1.0)));
  EXPECT_FALSE(isfinite(seed(inf)));
  EXPECT_FALSE(isfinite(AD(1.0, Eigen::Matrix<double, 1, 1>(nan))));
  EXPECT_TRUE(isfinite(seed2(2.0)));
  AD2 bad = seed2(2.0);
  bad.derivatives()[0] = AD(1.0, Eigen::Matrix<double, 1, 1>(inf));  // a second derivative
  EXPECT_FALSE(isfinite(bad));
}

TEST(AutoDiffHeader, CoreInstantiatesOnAutoDiff) {
  // Angle wrapping (floor): the wrapped angle moves with the angle, derivative 1.
  for (double a : {-20.0, -3.0, 0.5, 3.5, 100.0}) {
    const AD w = vtolkit::wrap_to_pi(seed(a));
    EXPECT_NEAR(w.value(), vtolkit::wrap_to_pi(a), 1e-12);
    EXPECT_EQ(w.derivatives()[0], 1.0);
  }
  // Arctan saturation (atan): AutoDiff of phi equals the analytic phi' and, nested, phi''.
  for (double s : {-3.0, -0.4, 0.0, 0.7, 5.0}) {
    const auto jet = vtolkit::saturation_jet(vtolkit::SaturationKind::arctan, s);
    const auto ad = vtolkit::saturation_jet(vtolkit::SaturationKind::arctan, seed2(s));
    EXPECT_NEAR(ad.value.value().value(), jet.value, 1e-15);
    EXPECT_NEAR(ad.value.value().derivatives()[0], jet.d1, 1e-14);
    EXPECT_NEAR(ad.value.derivatives()[0].derivatives()[0], jet.d2, 1e-13);
  }
}

TEST(AutoDiffHeader, ModifiedThrustDerivativeMatchesTheAnalyticOne) {
  // Modified law u1 = k1 cos(theta - k2) (3.55). At lambda = (0, -1), sigma = 0 with the thesis
  // gains and g = 1: a_d = (0, 1), so k1 = 2 and k2 = 0 whatever theta is, and
  // du1/dtheta = -k1 sin(theta - k2) = -2 sin(theta).
  using K = vtolkit::CascadeController<AD, vtolkit::PlainVirtualControl<AD>, vtolkit::ModifiedThrustLaw<AD>>;
  const K k{};
  for (double theta : {-2.0, -0.3, 0.0, 0.4, 1.2}) {
    vtolkit::ControlPointState<AD> p;
    p.lambda_y = AD(-1.0, Eigen::Matrix<double, 1, 1>(0.0));
    p.theta = seed(theta);
    const auto out = k.compute(p, k.initial_memory(p));
    ASSERT_FALSE(out.singular);
    EXPECT_NEAR(out.u1.value(), 2 * std::cos(theta), 1e-14);
    EXPECT_NEAR(out.u1.derivatives()[0], -2 * std::sin(theta), 1e-14);
  }
}

}  // namespace
