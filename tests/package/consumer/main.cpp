// One evaluation of the Chapter 3 cascade from an installed vtolkit::core (Eigen only), and its
// derivative through the public AutoDiffScalar support. At lambda = (0, -1), sigma = 0, with the
// thesis gains (all poles at -1) and g = 1: a_d = -C1 lambda - C2 sigma = (0, 1), so k1 = |a_d + g Ey|
// = 2 and k2 = 0 (3.19); the modified law (3.55) commands u1 = k1 cos(theta - k2) = 2 cos(theta),
// du1/dtheta = -2 sin(theta). Prints the numbers; exit status 1 when one is off.
#include <cmath>
#include <cstdio>

#include <vtolkit/control/cascade_controller.hpp>
#include <vtolkit/control/plain_virtual_control.hpp>
#include <vtolkit/control/thrust_law.hpp>
#include <vtolkit/math/autodiff.hpp>

template <class S>
using Modified = vtolkit::CascadeController<S, vtolkit::PlainVirtualControl<S>, vtolkit::ModifiedThrustLaw<S>>;

int main() {
  const double theta = 0.3;
  vtolkit::ControlPointState<double> p;
  p.lambda_y = -1.0;
  p.theta = theta;
  const Modified<double> k{};
  const auto out = k.compute(p, k.initial_memory(p));

  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  vtolkit::ControlPointState<AD> q;
  q.lambda_y = AD(-1.0, Eigen::Matrix<double, 1, 1>(0.0));
  q.theta = AD(theta, Eigen::Matrix<double, 1, 1>(1.0));
  const Modified<AD> kad{};
  const auto dout = kad.compute(q, kad.initial_memory(q));

  const double u1 = out.u1, du1 = dout.u1.derivatives()[0];
  std::printf("u1 = %.15g (expected %.15g), du1/dtheta = %.15g (expected %.15g)\n", u1,
              2 * std::cos(theta), du1, -2 * std::sin(theta));
  const bool ok = !out.singular && std::abs(u1 - 2 * std::cos(theta)) < 1e-12 &&
                  std::abs(du1 + 2 * std::sin(theta)) < 1e-12;
  return ok ? 0 : 1;
}
