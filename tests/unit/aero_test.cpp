// The aero/ room (thesis section 2.4.4-2.4.5): the C2 monotone spline, the cylinder CN(Re) table,
// the first-order model (2.55), the RBF network (2.61)-(2.65) and the normal drag (2.49)-(2.57).
//
//   * spline: interpolation, C2 continuity at knots, monotone on every monotone stretch of the
//     data and no overshoot at extrema (cylinder fits A and B, adversarial data), linear C2
//     extrapolation; a natural cubic spline on the same data overshoots (why the spline exists);
//   * the compiled-in table equals data/aero/cylinder_cross_flow_cd.csv;
//   * coefficient jets (first-order, RBF with both bases) against finite differences and AutoDiff;
//   * drag symmetry: frame invariance, independent of heading, in the plane of v and the axis,
//     normal to the axis, opposing the normal velocity, zero for v parallel to the axis and v = 0;
//     eps -> 0 limit is the thesis formula;
//   * drag Jacobian and Hessian against central finite differences and against nested AutoDiff of
//     the scalar-generic drag; continuity of value, Jacobian and Hessian at the degenerate points;
//     without smoothing the Hessian at w = 0 depends on the direction of approach;
//   * float and AutoDiff instantiations.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "vtolkit/aero/coefficient_jet.hpp"
#include "vtolkit/aero/cylinder_cross_flow_data.hpp"
#include "vtolkit/aero/cylinder_vehicle.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/aero/monotone_quintic_spline.hpp"
#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/aero/rbf_network.hpp"

#ifndef VTOLKIT_SOURCE_DIR
#define VTOLKIT_SOURCE_DIR "."
#endif

namespace {

using namespace vtolkit::aero;
using V3 = Vec3<double>;
using Spline = MonotoneQuinticSpline<double, 64>;

// ---- AutoDiff types: one level (gradients) and nested (Hessians) over the 6 inputs (v, r3) ------
using AD6 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;
using AD66 = Eigen::AutoDiffScalar<Eigen::Matrix<AD6, 6, 1>>;

std::vector<double> cylinder_x() {
  std::vector<double> x;
  for (double re : CylinderCrossFlowTable::reynolds) x.push_back(std::log(re));
  return x;
}
std::vector<double> cylinder_y(CylinderCrossFlowFit fit) {
  const auto& t = CylinderCrossFlowTable::cd(fit);
  return {t.begin(), t.end()};
}

Spline fit_spline(const std::vector<double>& x, const std::vector<double>& y) {
  Spline s;
  EXPECT_EQ(s.fit(x.data(), y.data(), int(x.size())), Spline::Status::ok);
  return s;
}

/// Checks that the spline is monotone in the direction of the data on every interval and stays
/// between the interval's end values (dense sampling: 400 points per interval).
void expect_monotone_safe(const Spline& s, const std::vector<double>& x,
                          const std::vector<double>& y, const std::string& what) {
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double dy = y[i + 1] - y[i];
    const double lo = std::min(y[i], y[i + 1]), hi = std::max(y[i], y[i + 1]);
    const double tol = 1e-12 * (std::abs(y[i]) + std::abs(y[i + 1]) + 1);
    double prev = y[i];
    for (int k = 1; k <= 400; ++k) {
      const double xx = x[i] + (x[i + 1] - x[i]) * k / 400.0;
      const SplineJet<double> j = s.jet(xx);
      ASSERT_GE(j.value, lo - tol) << what << " interval " << i << " at " << xx;
      ASSERT_LE(j.value, hi + tol) << what << " interval " << i << " at " << xx;
      ASSERT_GE((j.value - prev) * (dy >= 0 ? 1 : -1), -tol) << what << " interval " << i;
      ASSERT_GE(j.d1 * (dy >= 0 ? 1 : -1), -1e-9 * (std::abs(dy) / (x[i + 1] - x[i]) + 1))
          << what << " interval " << i << " at " << xx;
      prev = j.value;
    }
  }
}

/// C2: the two polynomial pieces meeting at each interior knot agree there in value, first and
/// second derivative (to rounding), and the linear extensions continue the end pieces likewise.
void expect_c2(const Spline& s, const std::string& what) {
  auto close = [](double a, double b, double scale) { return std::abs(a - b) <= 1e-9 * scale; };
  for (int i = 0; i < s.size(); ++i) {
    const double x = s.knot(i);
    // at the end knots one side is the linear extension (evaluated just outside)
    const SplineJet<double> l = i > 0 ? s.piece_jet(i - 1, x) : s.jet(std::nextafter(x, -1e300));
    const SplineJet<double> r = i + 1 < s.size() ? s.piece_jet(i, x) : s.jet(std::nextafter(x, 1e300));
    const double hl = i > 0 ? s.knot(i) - s.knot(i - 1) : 1, hr = i + 1 < s.size() ? s.knot(i + 1) - s.knot(i) : 1;
    const double h = std::min(hl, hr);
    const double scale = std::abs(l.value) + std::abs(r.value) + 1;
    EXPECT_TRUE(close(l.value, r.value, scale)) << what << " knot " << i << ": " << l.value << " vs " << r.value;
    EXPECT_TRUE(close(l.d1, r.d1, scale / h)) << what << " knot " << i << ": " << l.d1 << " vs " << r.d1;
    EXPECT_TRUE(close(l.d2, r.d2, scale / (h * h))) << what << " knot " << i << ": " << l.d2 << " vs " << r.d2;
    EXPECT_NEAR(s.jet(x).value, s.knot_value(i), 1e-12 * scale);
  }
  // the end knots have zero second derivative, so the linear extrapolation is C2
  EXPECT_EQ(s.knot_second_derivative(0), 0.0);
  EXPECT_EQ(s.knot_second_derivative(s.size() - 1), 0.0);
}

// ------------------------------------------------------------------------------------------------
TEST(MonotoneQuinticSpline, InterpolatesIsC2AndMonotoneSafeOnBothCylinderFits) {
  for (auto fit : {CylinderCrossFlowFit::fit_a, CylinderCrossFlowFit::fit_b}) {
    const std::string what = fit == CylinderCrossFlowFit::fit_a ? "fit A" : "fit B";
    const auto x = cylinder_x(), y = cylinder_y(fit);
    const Spline s = fit_spline(x, y);
    expect_c2(s, what);
    expect_monotone_safe(s, x, y, what);
    // positive data -> positive spline, and the drag-crisis minimum is the data's
    double lowest = 1e300;
    for (int k = 0; k <= 20000; ++k) lowest = std::min(lowest, s(x.front() + (x.back() - x.front()) * k / 20000.0));
    EXPECT_GE(lowest, *std::min_element(y.begin(), y.end()) - 1e-12) << what;
  }
}

// A natural cubic spline (C2, not shape preserving) through the same data overshoots: below the
// crisis minimum and above the pre-crisis maximum. This is why the quintic scheme exists.
TEST(MonotoneQuinticSpline, NaturalCubicSplineOnTheSameDataOvershoots) {
  const auto x = cylinder_x(), y = cylinder_y(CylinderCrossFlowFit::fit_a);
  const int n = int(x.size());
  std::vector<double> h(n - 1), m(n, 0.0), cp(n, 0.0), dp(n, 0.0);
  for (int i = 0; i + 1 < n; ++i) h[i] = x[i + 1] - x[i];
  // tridiagonal system for the second derivatives m (natural: m_0 = m_{n-1} = 0), Thomas algorithm
  for (int i = 1; i + 1 < n; ++i) {
    const double a = h[i - 1], b = 2 * (h[i - 1] + h[i]), c = h[i];
    const double r = 6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
    const double den = b - a * cp[i - 1];
    cp[i] = c / den;
    dp[i] = (r - a * dp[i - 1]) / den;
  }
  for (int i = n - 2; i >= 1; --i) m[i] = dp[i] - cp[i] * m[i + 1];
  double lowest = 1e300, highest_pre = -1e300;
  for (int i = 0; i + 1 < n; ++i)
    for (int k = 0; k <= 200; ++k) {
      const double t = k / 200.0, xx = x[i] + t * h[i];
      const double A = 1 - t, B = t;
      const double v = A * y[i] + B * y[i + 1] +
                       ((A * A * A - A) * m[i] + (B * B * B - B) * m[i + 1]) * h[i] * h[i] / 6;
      lowest = std::min(lowest, v);
      if (std::exp(xx) > 1e4 && std::exp(xx) < 3e5) highest_pre = std::max(highest_pre, v);
    }
  EXPECT_LT(lowest, 0.280 - 2e-3);       // dips below the crisis minimum
  EXPECT_GT(highest_pre, 1.152 + 0.005);  // and bulges above the pre-crisis maximum
  const Spline s = fit_spline(x, y);
  double qlow = 1e300, qhigh = -1e300;
  for (int k = 0; k <= 20000; ++k) {
    const double xx = x.front() + (x.back() - x.front()) * k / 20000.0;
    qlow = std::min(qlow, s(xx));
    if (std::exp(xx) > 1e4 && std::exp(xx) < 3e5) qhigh = std::max(qhigh, s(xx));
  }
  EXPECT_GE(qlow, 0.280 - 1e-12);
  EXPECT_LE(qhigh, 1.152 + 1e-12);
}

TEST(MonotoneQuinticSpline, AdversarialDataStayMonotoneSafe) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int reductions = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + trial % 30;
    std::vector<double> x(n), y(n);
    double xx = -2;
    for (int i = 0; i < n; ++i) {
      xx += 0.01 + (trial % 3 == 0 ? 5 * u(rng) * u(rng) : u(rng));  // very uneven spacing too
      x[i] = xx;
      // steps, plateaus, spikes and smooth stretches
      const double r = u(rng);
      y[i] = trial % 4 == 0 ? (r < 0.3 ? 0.0 : r < 0.6 ? 1.0 : 10 * r)
             : trial % 4 == 1 ? double(i > n / 2) + 1e-3 * i
             : trial % 4 == 2 ? std::exp(3 * u(rng))
                              : i * i * 0.1 - (i == n / 2 ? 5.0 : 0.0);
    }
    Spline s;
    ASSERT_EQ(s.fit(x.data(), y.data(), n), Spline::Status::ok);
    expect_c2(s, "trial " + std::to_string(trial));
    expect_monotone_safe(s, x, y, "trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
    reductions += s.curvature_reductions();
  }
  EXPECT_GT(reductions, 0);  // the certificate-and-halve step was exercised
}

TEST(MonotoneQuinticSpline, AccurateOnSmoothMonotoneDataAndLinearBeyondTheEnds) {
  std::vector<double> x, y;
  for (int i = 0; i <= 40; ++i) {
    x.push_back(i * 0.1);
    y.push_back(std::tanh(x.back() - 2));
  }
  const Spline s = fit_spline(x, y);
  double err = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double xx = 4.0 * k / 4000;
    err = std::max(err, std::abs(s(xx) - std::tanh(xx - 2)));
  }
  EXPECT_LT(err, 2e-4);
  // linear extrapolation with the end slope, C2 at the end knots (second derivative 0)
  const SplineJet<double> e = s.jet(4.0), b = s.jet(4.5);
  EXPECT_NEAR(b.value, e.value + 0.5 * e.d1, 1e-12);
  EXPECT_NEAR(e.d2, 0.0, 1e-12);
  EXPECT_EQ(b.d2, 0.0);
}

TEST(MonotoneQuinticSpline, RejectsBadKnots) {
  Spline s;
  const double x2[] = {0, 0}, y2[] = {1, 2}, x1[] = {0}, xn[] = {0, NAN}, xd[] = {1, 0};
  EXPECT_EQ(s.fit(x1, y2, 1), Spline::Status::too_few_knots);
  EXPECT_EQ(s.fit(x2, y2, 2), Spline::Status::not_increasing);
  EXPECT_EQ(s.fit(xd, y2, 2), Spline::Status::not_increasing);
  EXPECT_EQ(s.fit(xn, y2, 2), Spline::Status::not_finite);
  std::vector<double> big(65, 0.0);
  for (int i = 0; i < 65; ++i) big[i] = i;
  EXPECT_EQ(s.fit(big.data(), big.data(), 65), Spline::Status::too_many_knots);
  EXPECT_EQ(s.size(), 0);
}

TEST(MonotoneQuinticSpline, GenericValueAndAutoDiffMatchTheJet) {
  const auto x = cylinder_x(), y = cylinder_y(CylinderCrossFlowFit::fit_a);
  const Spline s = fit_spline(x, y);
  using AD1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  for (int k = 0; k <= 300; ++k) {
    const double xx = -1 + 19.0 * k / 300;
    const SplineJet<double> j = s.jet(xx);
    AD1 a(xx, Eigen::Matrix<double, 1, 1>(1.0));
    const AD1 r = s(a);
    EXPECT_NEAR(r.value(), j.value, 1e-13 * (1 + std::abs(j.value)));
    EXPECT_NEAR(r.derivatives()[0], j.d1, 1e-11 * (1 + std::abs(j.d1)));
    const float f = s.operator()<float>(float(xx));
    EXPECT_NEAR(f, j.value, 1e-5 * (1 + std::abs(j.value)));
  }
}

// ------------------------------------------------------------------------------------------------
TEST(CylinderCrossFlowTable, CompiledTableEqualsTheShippedCsv) {
  const std::string path = std::string(VTOLKIT_SOURCE_DIR) + "/data/aero/cylinder_cross_flow_cd.csv";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::string line;
  bool header = false;
  int row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "Re,CD_fit_A,CD_fit_B");
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string a, b, c;
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    std::getline(ss, c, ',');
    ASSERT_LT(row, CylinderCrossFlowTable::size);
    EXPECT_EQ(std::stod(a), CylinderCrossFlowTable::reynolds[row]) << "row " << row;
    EXPECT_EQ(std::stod(b), CylinderCrossFlowTable::cd_fit_a[row]) << "row " << row;
    EXPECT_EQ(std::stod(c), CylinderCrossFlowTable::cd_fit_b[row]) << "row " << row;
    ++row;
  }
  EXPECT_EQ(row, CylinderCrossFlowTable::size);
}

// ------------------------------------------------------------------------------------------------
// Coefficient jets: partials against central finite differences of the jet's own value, and the
// generic (any scalar) evaluation against the jet.
template <class Model>
void expect_coefficient_jet(const Model& m, double re, double s, const std::string& what) {
  const CoefficientJet<double> j = m.normal_jet(re, s, JetOrder::second);
  EXPECT_NEAR(m.template normal<double>(re, s), j.value, 1e-13 * (1 + std::abs(j.value))) << what;
  const double hr = 1e-5 * re, hs = 1e-5;
  auto f = [&](double r, double t) { return m.normal_jet(r, t, JetOrder::value).value; };
  auto g = [&](double r, double t) { return m.normal_jet(r, t, JetOrder::first); };
  const double dre = (f(re + hr, s) - f(re - hr, s)) / (2 * hr);
  const double ds = (f(re, s + hs) - f(re, s - hs)) / (2 * hs);
  const double drr = (g(re + hr, s).d_re - g(re - hr, s).d_re) / (2 * hr);
  const double drs = (g(re, s + hs).d_re - g(re, s - hs).d_re) / (2 * hs);
  const double dsr = (g(re + hr, s).d_s - g(re - hr, s).d_s) / (2 * hr);
  const double dss = (g(re, s + hs).d_s - g(re, s - hs).d_s) / (2 * hs);
  const double sc = std::abs(j.value) + 1;
  EXPECT_NEAR(j.d_re * re, dre * re, 1e-6 * sc) << what;
  EXPECT_NEAR(j.d_s, ds, 1e-6 * sc) << what;
  EXPECT_NEAR(j.d_re_re * re * re, drr * re * re, 1e-5 * sc) << what;
  EXPECT_NEAR(j.d_re_s * re, drs * re, 1e-5 * sc) << what;
  EXPECT_NEAR(j.d_re_s * re, dsr * re, 1e-5 * sc) << what;
  EXPECT_NEAR(j.d_s_s, dss, 1e-5 * sc) << what;
  // lower orders leave the higher entries zero and agree on the rest
  const CoefficientJet<double> j1 = m.normal_jet(re, s, JetOrder::first);
  EXPECT_DOUBLE_EQ(j1.d_re, j.d_re);
  EXPECT_DOUBLE_EQ(j1.d_s, j.d_s);
  EXPECT_EQ(j1.d_re_re, 0.0);
  EXPECT_EQ(j1.d_s_s, 0.0);
  EXPECT_EQ(j1.d_re_s, 0.0);
}

/// An RBF network with deterministic pseudo-random weights.
RbfNetwork<double> test_network(RbfBasis basis, ReynoldsScale scale, int ns = 7, int nr = 9) {
  auto n = make_rbf_grid<double>(ns, nr, scale == ReynoldsScale::log ? 1e3 : 0.0, 1e7, basis, scale);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < n.centres(); ++i) n.weights[i] = u(rng);
  return n;
}

TEST(CoefficientModels, FirstOrderIsCrossFlowTimesCosSquaredWithCorrectPartials) {
  const auto m = cylinder_first_order_model<double>();
  for (int i = 0; i < CylinderCrossFlowTable::size; ++i)  // (2.53): CN(Re, 0) is the table
    EXPECT_NEAR(m.normal(CylinderCrossFlowTable::reynolds[i], 0.0), CylinderCrossFlowTable::cd_fit_a[i], 1e-12);
  for (double re : {3.0, 150.0, 2.5e3, 1.5e5, 3.3e5, 4.4e5, 8e5, 4e6, 2e7}) {
    for (double s : {-0.95, -0.4, 0.0, 0.3, 0.99}) {
      EXPECT_NEAR(m.normal(re, s), m.cross_flow(re) * (1 - s * s), 1e-14);  // (2.55)
      expect_coefficient_jet(m, re, s, "first-order Re " + std::to_string(re));
    }
    EXPECT_EQ(m.normal(re, 1.0), 0.0);
  }
}

TEST(CoefficientModels, RbfJetsMatchFiniteDifferencesForBothBasesAndScales) {
  for (auto basis : {RbfBasis::cross_flow, RbfBasis::thesis})
    for (auto scale : {ReynoldsScale::log, ReynoldsScale::linear}) {
      const auto n = test_network(basis, scale);
      ASSERT_TRUE(n.valid());
      for (double re : {2e3, 5e4, 7e5, 3e6, 9e6})
        for (double s : {-0.9, -0.2, 0.5, 0.97})
          expect_coefficient_jet(n, re, s, std::string(basis == RbfBasis::thesis ? "thesis" : "cross-flow") +
                                               (scale == ReynoldsScale::log ? " log" : " linear"));
      // G row . w equals the network (2.63), (2.67)
      std::vector<double> row(n.centres());
      n.basis_row(4e5, 0.3, row.data());
      double dot = 0;
      for (int i = 0; i < n.centres(); ++i) dot += row[i] * n.weights[i];
      EXPECT_NEAR(dot, n.normal(4e5, 0.3), 1e-13);
      if (basis == RbfBasis::cross_flow) {
        EXPECT_EQ(n.normal(4e5, 1.0), 0.0);
        EXPECT_EQ(n.normal(4e5, -1.0), 0.0);
      }
    }
}

TEST(CoefficientModels, RbfGridGeometry) {
  const auto n = make_rbf_grid<double>(5, 11, 1e2, 1e7);
  EXPECT_DOUBLE_EQ(n.centre_sin(0), -1.0);
  EXPECT_DOUBLE_EQ(n.centre_sin(4), 1.0);
  EXPECT_NEAR(n.centre_re(0), 1e2, 1e-9);
  EXPECT_NEAR(n.centre_re(10), 1e7, 1e-3);
  EXPECT_NEAR(n.centre_re(2), 1e3, 1e-9);  // log spacing: half a decade per centre
  EXPECT_DOUBLE_EQ(n.width_sin, 0.25);      // kappa = spacing
  EXPECT_DOUBLE_EQ(n.width_re, 0.1);
  // a single Gaussian: value 1 at its centre, exp(-1/2) one kappa away along either axis (2.62)
  auto one = make_rbf_grid<double>(5, 11, 1e2, 1e7, RbfBasis::thesis);
  one.weights[2 * 11 + 4] = 1.0;
  EXPECT_NEAR(one.normal(one.centre_re(4), one.centre_sin(2)), 1.0, 1e-12);
  EXPECT_NEAR(one.normal(one.centre_re(5), one.centre_sin(2)), std::exp(-0.5), 1e-12);
  EXPECT_NEAR(one.normal(one.centre_re(4), one.centre_sin(3)), std::exp(-0.5), 1e-12);
}

// ------------------------------------------------------------------------------------------------
// Drag.
const FirstOrderAeroModel<double>& first_order() {
  static const auto m = cylinder_first_order_model<double>();
  return m;
}

V3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  V3 u(g(rng), g(rng), g(rng));
  return u.normalized();
}

/// Rotation about unit axis u by angle b (Rodrigues).
Eigen::Matrix3d rotation(const V3& u, double b) {
  Eigen::Matrix3d K;
  K << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  return Eigen::Matrix3d::Identity() + std::sin(b) * K + (1 - std::cos(b)) * K * K;
}

TEST(NormalDrag, SymmetryProperties) {
  const auto p = cylinder_drag_params<double>();
  const auto rbf = test_network(RbfBasis::cross_flow, ReynoldsScale::log);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> speed(0.1, 60.0), ang(-3.14159, 3.14159);
  for (int k = 0; k < 300; ++k) {
    const V3 r3 = random_unit(rng), v = speed(rng) * random_unit(rng);
    for (int which = 0; which < 2; ++which) {
      auto drag = [&](const V3& vv, const V3& rr) {
        return which == 0 ? normal_drag(p, first_order(), vv, rr) : normal_drag(p, rbf, vv, rr);
      };
      const V3 A = drag(v, r3);
      const double scale = A.norm() + 1e-300;
      // normal to the body axis (only the normal component is modelled)
      EXPECT_NEAR(A.dot(r3), 0.0, 1e-12 * scale);
      // in the plane of v and the body axis (Fig. 2.9)
      EXPECT_NEAR(A.dot(v.cross(r3).normalized()), 0.0, 1e-12 * scale);
      // opposes the normal velocity
      const V3 w = v - v.dot(r3) * r3;
      if (which == 0) {
        EXPECT_LE(A.dot(w), 0.0);
      }
      EXPECT_NEAR(std::abs(A.dot(w)), A.norm() * w.norm(), 1e-9 * scale * w.norm());
      // heading beta: rotating v about the body axis rotates A with it, |A| unchanged
      const Eigen::Matrix3d Rb = rotation(r3, ang(rng));
      const V3 Ab = drag(Rb * v, r3);
      EXPECT_NEAR((Ab - Rb * A).norm(), 0.0, 1e-11 * scale);
      // frame invariance: rotating both v and r3 rotates A
      const Eigen::Matrix3d Q = rotation(random_unit(rng), ang(rng));
      EXPECT_NEAR((drag(Q * v, Q * r3) - Q * A).norm(), 0.0, 1e-11 * scale);
    }
  }
}

TEST(NormalDrag, ZeroInAxialFlowAndAtRestAndTheThesisFormulaAwayFromThem) {
  const auto p = cylinder_drag_params<double>();
  std::mt19937 rng(5);
  for (int k = 0; k < 50; ++k) {
    const V3 r3 = random_unit(rng);
    // zero up to the rounding of w = v - (v.r3) r3 (|A| would be ~20 N broadside at 17 m/s)
    EXPECT_LT(normal_drag(p, first_order(), V3(17.0 * r3), r3).norm(), 1e-15);
    EXPECT_LT(normal_drag(p, first_order(), V3(-3.0 * r3), r3).norm(), 1e-15);
    EXPECT_EQ(normal_drag(p, first_order(), V3::Zero().eval(), r3).norm(), 0.0);
  }
  // eps -> 0: (2.49)-(2.52), (2.56), (2.57) literally, and the cross-flow closed form
  NormalDragParams<double> p0 = p;
  p0.smoothing_speed = 1e-9;
  for (int k = 0; k < 100; ++k) {
    const V3 r3 = random_unit(rng), v = 30.0 * random_unit(rng);
    const V3 w = v - v.dot(r3) * r3;
    const double speed = v.norm();
    const double sin_alpha = v.dot(r3) / speed;                        // (2.56)
    const double re = p.density * speed * p.reference_length / p.viscosity;  // (2.57)
    const double cn = first_order().cross_flow(re) * (1 - sin_alpha * sin_alpha);  // (2.55)
    const double pd = p.reference_area * 0.5 * p.density * speed * speed;         // (2.52)
    const V3 thesis = cn * pd * (-w / w.norm());                                  // (2.49)-(2.51)
    EXPECT_NEAR((normal_drag(p0, first_order(), v, r3) - thesis).norm(), 0.0, 1e-12 * thesis.norm());
    const V3 crossflow = -p.pressure_factor() * first_order().cross_flow(re) * w.norm() * w;
    EXPECT_NEAR((thesis - crossflow).norm(), 0.0, 1e-12 * thesis.norm());
    // the default smoothing changes the force by about eps^2/(2|w|^2) relative
    const V3 smoothed = normal_drag(p, first_order(), v, r3);
    const double rel = (smoothed - thesis).norm() / thesis.norm();
    const double bound = 3 * std::pow(p.smoothing_speed / w.norm(), 2) + 1e-8;
    EXPECT_LE(rel, bound) << "|w| = " << w.norm();
  }
}

// ---- derivatives ---------------------------------------------------------------------------------
struct DragCase {
  V3 v, r3;
};

template <class Model>
void expect_jet_matches_finite_differences(const NormalDragParams<double>& p, const Model& m,
                                           const DragCase& c, double rel_tol,
                                           const std::string& what) {
  const NormalDragJet<double> j = normal_drag_jet(p, m, c.v, c.r3, JetOrder::second);
  EXPECT_NEAR((j.force - normal_drag(p, m, c.v, c.r3)).norm(), 0.0, 1e-13 * (1 + j.force.norm())) << what;
  Eigen::Matrix<double, 3, 6> J;
  J << j.d_v, j.d_r3;
  const double hstep = 1e-6 * (1 + c.v.norm());
  auto at = [&](const Eigen::Matrix<double, 6, 1>& z) {
    return normal_drag_jet(p, m, V3(z.head<3>()), V3(z.tail<3>()), JetOrder::first);
  };
  Eigen::Matrix<double, 6, 1> z;
  z << c.v, c.r3;
  const double jscale = J.norm() + 1;
  double hscale = 1;
  for (int i = 0; i < 3; ++i) hscale += j.hessian[i].norm();
  for (int k = 0; k < 6; ++k) {
    const double h = k < 3 ? hstep : 1e-6;
    Eigen::Matrix<double, 6, 1> zp = z, zm = z;
    zp[k] += h;
    zm[k] -= h;
    const NormalDragJet<double> jp = at(zp), jm = at(zm);
    const V3 dA = (jp.force - jm.force) / (2 * h);
    EXPECT_NEAR((dA - J.col(k)).norm(), 0.0, rel_tol * jscale) << what << " dA/dz" << k;
    Eigen::Matrix<double, 3, 6> Jp, Jm;
    Jp << jp.d_v, jp.d_r3;
    Jm << jm.d_v, jm.d_r3;
    const Eigen::Matrix<double, 3, 6> dJ = (Jp - Jm) / (2 * h);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR((dJ.row(i).transpose() - j.hessian[i].col(k)).norm(), 0.0, rel_tol * hscale)
          << what << " d2A" << i << "/dz" << k;
  }
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR((j.hessian[i] - j.hessian[i].transpose()).norm(), 0.0, 1e-12 * hscale) << what;
}

std::vector<DragCase> drag_cases(std::mt19937& rng) {
  std::vector<DragCase> cases;
  std::uniform_real_distribution<double> speed(0.05, 50.0);
  for (int k = 0; k < 40; ++k) cases.push_back({speed(rng) * random_unit(rng), random_unit(rng)});
  // near the degenerate points: nearly axial flow, slow flight, through the drag crisis
  const V3 e(0, 0, 1);
  cases.push_back({V3(1e-3, 0, 10), e});
  cases.push_back({V3(0, 2e-3, -5), e});
  cases.push_back({V3(3e-3, -1e-3, 2e-3), e});
  cases.push_back({V3(20, 0, 5), e});   // Re ~ 3.5e5: in the crisis
  cases.push_back({V3(0, 25, 0), e});
  return cases;
}

TEST(NormalDragDerivatives, JacobianAndHessianMatchFiniteDifferences) {
  std::mt19937 rng(2024);
  const auto cases = drag_cases(rng);
  const auto rbf_c = test_network(RbfBasis::cross_flow, ReynoldsScale::log);
  const auto rbf_t = test_network(RbfBasis::thesis, ReynoldsScale::log);
  for (auto rv : {ReynoldsVelocity::speed, ReynoldsVelocity::normal}) {
    auto p = cylinder_drag_params<double>();
    p.reynolds = rv;
    const std::string tag = rv == ReynoldsVelocity::speed ? " Re(speed)" : " Re(normal)";
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const std::string what = "case " + std::to_string(i) + tag;
      expect_jet_matches_finite_differences(p, first_order(), cases[i], 2e-5, "first-order " + what);
      expect_jet_matches_finite_differences(p, rbf_c, cases[i], 2e-5, "rbf cross-flow " + what);
      expect_jet_matches_finite_differences(p, rbf_t, cases[i], 2e-5, "rbf thesis " + what);
      // r3 off the unit sphere: the extension is differentiated as written
      DragCase off = cases[i];
      off.r3 *= 1.1;
      expect_jet_matches_finite_differences(p, first_order(), off, 2e-5, "first-order |r3|=1.1 " + what);
    }
  }
}

/// The same derivatives by forward-over-forward AutoDiff of the scalar-generic normal_drag():
/// independent of the analytic chain rule, exact to rounding.
TEST(NormalDragDerivatives, JacobianAndHessianMatchNestedAutoDiff) {
  std::mt19937 rng(99);
  const auto cases = drag_cases(rng);
  const auto rbf = test_network(RbfBasis::cross_flow, ReynoldsScale::log, 5, 6);
  const auto p = cylinder_drag_params<double>();
  for (std::size_t c = 0; c < cases.size(); c += 3) {
    Vec3<AD66> v, r3;
    for (int k = 0; k < 6; ++k) {
      AD66& x = k < 3 ? v[k] : r3[k - 3];
      const double val = k < 3 ? cases[c].v[k] : cases[c].r3[k - 3];
      x.value() = AD6(val, Eigen::Matrix<double, 6, 1>::Unit(k));
      x.derivatives().resize(6);
      for (int l = 0; l < 6; ++l) x.derivatives()[l] = AD6(l == k ? 1.0 : 0.0, Eigen::Matrix<double, 6, 1>::Zero());
    }
    for (int which = 0; which < 2; ++which) {
      const Vec3<AD66> A = which == 0 ? normal_drag(p, first_order(), v, r3) : normal_drag(p, rbf, v, r3);
      const NormalDragJet<double> j = which == 0
                                          ? normal_drag_jet(p, first_order(), cases[c].v, cases[c].r3)
                                          : normal_drag_jet(p, rbf, cases[c].v, cases[c].r3);
      Eigen::Matrix<double, 3, 6> J;
      J << j.d_v, j.d_r3;
      const double js = J.norm() + 1;
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(A[i].value().value(), j.force[i], 1e-12 * (1 + j.force.norm()));
        const double hs = j.hessian[i].norm() + 1;
        for (int k = 0; k < 6; ++k) {
          EXPECT_NEAR(A[i].value().derivatives()[k], J(i, k), 1e-11 * js) << "case " << c;
          for (int l = 0; l < 6; ++l)
            EXPECT_NEAR(A[i].derivatives()[k].derivatives()[l], j.hessian[i](k, l), 1e-10 * hs)
                << "case " << c << " model " << which << " i " << i << " (" << k << "," << l << ")";
        }
      }
    }
  }
}

// Value, Jacobian and Hessian are continuous at the degenerate points: approaching w = 0 (v along
// the axis) or v = 0 from any direction, they converge to their values there.
TEST(NormalDragDerivatives, ContinuousAtAxialFlowAndAtRest) {
  const auto p = cylinder_drag_params<double>();
  const auto rbf = test_network(RbfBasis::cross_flow, ReynoldsScale::log);
  std::mt19937 rng(8);
  const V3 r3(0, 0, 1);
  for (const V3& base : {V3(0, 0, 12), V3(0, 0, -0.7), V3(0, 0, 0)}) {
    for (int which = 0; which < 2; ++which) {
      auto jet = [&](const V3& v) {
        return which == 0 ? normal_drag_jet(p, first_order(), v, r3) : normal_drag_jet(p, rbf, v, r3);
      };
      const NormalDragJet<double> j0 = jet(base);
      EXPECT_TRUE(j0.force.allFinite() && j0.d_v.allFinite() && j0.d_r3.allFinite());
      EXPECT_EQ(j0.force.norm(), 0.0);
      double prev_err = 1e300;
      for (double delta : {1e-3, 1e-5, 1e-7}) {
        double err = 0;
        for (int d = 0; d < 8; ++d) {
          const NormalDragJet<double> j = jet(base + delta * random_unit(rng));
          err = std::max(err, (j.d_v - j0.d_v).norm() + (j.d_r3 - j0.d_r3).norm());
          for (int i = 0; i < 3; ++i) err = std::max(err, (j.hessian[i] - j0.hessian[i]).norm());
        }
        EXPECT_LT(err, prev_err) << "delta " << delta;
        prev_err = err;
      }
      double hscale = 1;
      for (int i = 0; i < 3; ++i) hscale += j0.hessian[i].norm();
      EXPECT_LT(prev_err, 1e-3 * hscale);
    }
  }
}

// Without the smoothing, A = -q CN0 |w| w is C1 but not C2 at w = 0: the Hessian just off the axis
// depends on the direction of approach (here with eps = 1e-12 m/s, at |w| = 1e-6 m/s).
TEST(NormalDragDerivatives, UnsmoothedHessianDependsOnTheDirectionAtAxialFlow) {
  auto p = cylinder_drag_params<double>();
  p.smoothing_speed = 1e-12;
  const V3 r3(0, 0, 1);
  const NormalDragJet<double> jx = normal_drag_jet(p, first_order(), V3(1e-6, 0, 10), r3);
  const NormalDragJet<double> jy = normal_drag_jet(p, first_order(), V3(0, 1e-6, 10), r3);
  const double q = p.pressure_factor() * first_order().cross_flow(reynolds_number(p, 10.0));
  // A_x = -q |w| w_x: d2 A_x / dw_x^2 = -q (3 w_x/|w| - w_x^3/|w|^3): -2q along x, 0 along y
  EXPECT_NEAR(jx.hessian[0](0, 0), -2 * q, 1e-3 * q);
  EXPECT_NEAR(jy.hessian[0](0, 0), 0.0, 1e-3 * q);
  // with the default smoothing both approach the same (-q CN0 / eps ... ) value: continuous
  const auto ps = cylinder_drag_params<double>();
  const NormalDragJet<double> sx = normal_drag_jet(ps, first_order(), V3(1e-6, 0, 10), r3);
  const NormalDragJet<double> sy = normal_drag_jet(ps, first_order(), V3(0, 1e-6, 10), r3);
  EXPECT_NEAR(sx.hessian[0](0, 0), sy.hessian[0](0, 0), 1e-3 * q);
}

TEST(NormalDrag, FloatAndDoubleAgree) {
  const auto pd = cylinder_drag_params<double>();
  const auto pf = cylinder_drag_params<float>();
  const auto mf = cylinder_first_order_model<float>();
  std::mt19937 rng(4);
  for (int k = 0; k < 50; ++k) {
    const V3 r3 = random_unit(rng), v = 40.0 * random_unit(rng);
    const V3 a = normal_drag(pd, first_order(), v, r3);
    const Vec3<float> af = normal_drag(pf, mf, Vec3<float>(v.cast<float>()), Vec3<float>(r3.cast<float>()));
    EXPECT_NEAR((af.cast<double>() - a).norm(), 0.0, 1e-4 * (a.norm() + 1e-3));
    const NormalDragJet<float> jf = normal_drag_jet(pf, mf, Vec3<float>(v.cast<float>()), Vec3<float>(r3.cast<float>()));
    EXPECT_NEAR((jf.force.cast<double>() - a).norm(), 0.0, 1e-4 * (a.norm() + 1e-3));
  }
}

TEST(CylinderVehicle, DocumentedGeometry) {
  constexpr CylinderVehicle c;
  static_assert(c.reference_area() == 0.125);
  static_assert(c.reference_length() == 0.25);
  const auto p = cylinder_drag_params<double>();
  EXPECT_NEAR(reynolds_number(p, 1.0), 1.225 * 0.25 / 1.7894e-5, 1e-9);  // Re per m/s (2.57)
  EXPECT_NEAR(dynamic_pressure(p, 10.0), 0.125 * 0.5 * 1.225 * 100, 1e-12);  // (2.52)
  // 20 m/s broadside: the drag crisis region, CD well below its subcritical ~1.1
  const V3 A = normal_drag(p, first_order(), V3(20, 0, 0), V3(0, 0, 1));
  EXPECT_LT(-A.x() / dynamic_pressure(p, 20.0), 1.0);
  EXPECT_GT(-A.x() / dynamic_pressure(p, 20.0), 0.28);
}

}  // namespace
