// The 6DOF references of include/vtolkit/control/reference_trajectory.hpp: each analytic derivative
// (lambda_r' ... lambda_r'''') equals the forward-mode autodiff derivative of the level below it
// (math/autodiff.hpp), at random times; the speed step is C^4 across its two joins (values from both
// sides agree) and reaches v1 with the displacement ramp (v0 + v1)/2; the figure eight is the
// lemniscate of Gerono (x^4 = radius^2 (x^2 - y^2) about the centre, eliminating the angle).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vtolkit/control/reference_trajectory.hpp"
#include "vtolkit/math/autodiff.hpp"

namespace {

using namespace vtolkit;
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

template <class S>
ReferenceTrajectory<S> make(ReferenceKind kind) {
  ReferenceTrajectory<S> r;
  r.kind = kind;
  r.p0 = Vec3<S>(S(1), S(-2), S(3));
  r.centre = Vec3<S>(S(0.5), S(1), S(-1));
  r.radius = S(20);
  r.rate = S(0.35);
  r.phase = S(0.4);
  r.climb = S(0.3);
  r.v0 = Vec3<S>(S(2), S(-1), S(0.5));
  r.v1 = Vec3<S>(S(12), S(3), S(-0.5));
  r.t_step = S(3);
  r.ramp = S(4);
  return r;
}

const ReferenceKind kSmooth[] = {ReferenceKind::helix, ReferenceKind::figure_eight, ReferenceKind::velocity,
                                 ReferenceKind::speed_step};

TEST(ReferenceTrajectory, EachDerivativeIsTheAutodiffDerivativeOfTheLevelBelow) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> time(0.0, 12.0);
  for (ReferenceKind kind : kSmooth) {
    const auto ref_d = make<double>(kind);
    const auto ref_a = make<AD>(kind);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
      const double t = time(rng);
      const ReferenceJet<double> r = ref_d.jet(t);
      const ReferenceJet<AD> a = ref_a.jet(AD(t, 1, 0));
      const Vec3<double>* level[] = {&r.p, &r.v, &r.a, &r.j, &r.s};
      const Vec3<AD>* ad[] = {&a.p, &a.v, &a.a, &a.j};
      for (int n = 0; n < 4; ++n)
        for (int k = 0; k < 3; ++k) {
          EXPECT_DOUBLE_EQ((*ad[n])[k].value(), (*level[n])[k]);  // the same formula in both scalars
          const double d = (*ad[n])[k].derivatives()[0], want = (*level[n + 1])[k];
          const double err = std::abs(d - want) / (1 + std::abs(want));
          worst = std::max(worst, err);
          EXPECT_LT(err, 1e-12) << "kind " << int(kind) << " level " << n << " axis " << k << " t " << t;
        }
    }
    std::printf("[ reference ] kind %d: derivatives vs autodiff of the level below, worst %.1e relative\n", int(kind),
                worst);
  }
}

TEST(ReferenceTrajectory, SpeedStepIsC4AcrossItsJoinsAndEndsAtTheSecondVelocity) {
  const auto r = make<double>(ReferenceKind::speed_step);
  for (double t_join : {r.t_step, r.t_step + r.ramp}) {
    const ReferenceJet<double> lo = r.jet(std::nextafter(t_join, -1e9)), hi = r.jet(std::nextafter(t_join, 1e9));
    EXPECT_LT((lo.p - hi.p).norm(), 1e-12);
    EXPECT_LT((lo.v - hi.v).norm(), 1e-12);
    EXPECT_LT((lo.a - hi.a).norm(), 1e-10);
    EXPECT_LT((lo.j - hi.j).norm(), 1e-9);
    EXPECT_LT((lo.s - hi.s).norm(), 1e-8);  // lambda_r'''' = (v1 - v0) sigma'''(u)/ramp^3, sigma''' = 0 at both ends
  }
  // independent: the displacement over the ramp is the trapezoid (v0 + v1)/2 ramp (Sigma(1) = 1/2)
  const ReferenceJet<double> a = r.jet(r.t_step), b = r.jet(r.t_step + r.ramp), c = r.jet(r.t_step + r.ramp + 5);
  EXPECT_LT(((b.p - a.p) - (r.v0 + r.v1) * (r.ramp / 2)).norm(), 1e-12);
  EXPECT_LT((b.v - r.v1).norm(), 1e-12);
  EXPECT_LT((c.p - b.p - r.v1 * 5).norm(), 1e-12);
  EXPECT_LT((c.a).norm() + (c.s).norm(), 1e-15);
  // the velocity passes half way at mid-ramp (sigma(1/2) = 1/2 by symmetry) and is monotone along v1 - v0
  EXPECT_LT((r.jet(r.t_step + r.ramp / 2).v - (r.v0 + r.v1) / 2).norm(), 1e-12);
  const Vec3<double> dv = r.v1 - r.v0;
  double last = -1;
  for (int i = 0; i <= 100; ++i) {
    const double s = (r.jet(r.t_step + r.ramp * i / 100.0).v - r.v0).dot(dv) / dv.squaredNorm();
    EXPECT_GE(s, last - 1e-15);
    last = s;
  }
}

TEST(ReferenceTrajectory, FigureEightIsTheLemniscateOfGerono) {
  const auto r = make<double>(ReferenceKind::figure_eight);
  const double a = r.radius;
  for (int i = 0; i < 200; ++i) {
    const double t = 0.1 * i;
    const ReferenceJet<double> j = r.jet(t);
    const double x = j.p.x() - r.centre.x(), y = j.p.y() - r.centre.y();
    EXPECT_NEAR(x * x * x * x, a * a * (x * x - y * y), 1e-9 * a * a * a * a);  // Gerono: y = x cos(th)
    EXPECT_NEAR(j.p.z() - r.centre.z(), r.climb * t, 1e-12);
  }
  // speed at the crossing (th = 0 mod pi) sqrt(2) a w, at the ends (th = pi/2) a w
  ReferenceTrajectory<double> c = r;
  c.phase = 0;
  EXPECT_NEAR(std::hypot(c.jet(0).v.x(), c.jet(0).v.y()), std::sqrt(2.0) * a * c.rate, 1e-12);
  EXPECT_NEAR(std::hypot(c.jet(0.5 * M_PI / c.rate).v.x(), c.jet(0.5 * M_PI / c.rate).v.y()), a * c.rate, 1e-12);
}

}  // namespace
