// A C2, monotonicity-preserving interpolating spline: piecewise quintic Hermite with knot slopes
// from Steffen's limiter and knot second derivatives that are reduced until every piece is
// certified monotone. Used for the tabulated cross-flow CN(Re) of the first-order aero model
// (thesis section 2.4.5: "a cubic spline fit to the data plotted in Figure 2.11").
//
// Why not a cubic spline: the interpolating C2 cubic spline overshoots around the drag crisis of a
// cylinder (CD falls from 1.15 to 0.28 between Re = 2e5 and 5e5) and creates extrema the data do
// not have; the monotone cubic Hermite schemes (Fritsch-Carlson, Steffen, PCHIP, Akima) are only C1,
// and the Chapter 6-7 controllers need second derivatives of the drag. No Debian library offers a C2
// shape-preserving interpolant (GSL's steffen/akima and Boost.Math's pchip/makima are C1; Boost's
// quintic_hermite takes user-given derivatives and checks nothing), so it is written here.
//
// Construction, for knots x_0 < ... < x_{n-1}, values y_i, secants D_i = (y_{i+1} - y_i)/h_i:
//  1. slopes d_i by Steffen (1990), A&A 239, 443: d_i = (sign D_{i-1} + sign D_i) *
//     min(|D_{i-1}|, |D_i|, |p_i|/2), p_i the slope of the parabola through three knots; one-sided
//     parabola at the ends, limited to [0, 2 D]. So d_i / D in [0, 2] on each adjacent piece and
//     d_i = 0 at a local extremum of the data.
//  2. second derivatives c_i = 2 (D_i - D_{i-1}) / (h_{i-1} + h_i) (the parabola's), c = 0 at the
//     two end knots (so that the linear extrapolation below is C2).
//  3. each piece is the quintic Hermite interpolant of (y, d, c) at its ends: value, slope and
//     second derivative agree at every knot, so the spline is C2 by construction.
//  4. monotonicity certificate: on a piece with D > 0 (< 0) the derivative, a quartic in
//     t = (x - x_i)/h_i, must be >= 0 (<= 0) on [0, 1]. It is checked exactly up to rounding
//     with its Bernstein coefficients (all >= 0 certifies; recursive de Casteljau subdivision
//     decides the rest; an undecided piece counts as failing). The c at both ends of a failing
//     piece are halved and all pieces are checked again. With c = 0 and slope ratios in [0, 2] a
//     quintic Hermite piece is always monotone (its derivative is affine in the two ratios and is
//     >= 0 at the four corners of [0, 2]^2), so the reduction terminates; after 60 passes any c
//     still needed is set to 0.
// Result: C2 everywhere, monotone on every interval where the data are monotone, extrema only at
// data extrema (no overshoot: every piece stays between its end values), hence positive data give a
// positive spline. Outside [x_0, x_{n-1}] it continues linearly with the end slope (C2, since c = 0
// at the end knots).
#pragma once

#include <array>
#include <cmath>
#include <limits>

namespace vtolkit::aero {

/// Value and first three derivatives of a spline at a point.
template <class S>
struct SplineJet {
  S value{0}, d1{0}, d2{0}, d3{0};
};

template <class S, int MaxKnots = 64>
class MonotoneQuinticSpline {
  static_assert(MaxKnots >= 2);

 public:
  enum class Status { ok, too_few_knots, too_many_knots, not_increasing, not_finite };
  static constexpr int max_knots = MaxKnots;

  /// Interpolate (x[i], y[i]), i < n, x strictly increasing. On failure the spline is left empty
  /// (size() == 0) and the status says why.
  Status fit(const S* x, const S* y, int n) noexcept {
    n_ = 0;
    reductions_ = 0;
    if (n < 2) return Status::too_few_knots;
    if (n > MaxKnots) return Status::too_many_knots;
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(x[i]) || !std::isfinite(y[i])) return Status::not_finite;
    for (int i = 0; i + 1 < n; ++i)
      if (!(x[i] < x[i + 1])) return Status::not_increasing;
    for (int i = 0; i < n; ++i) {
      x_[i] = x[i];
      y_[i] = y[i];
    }
    n_ = n;
    steffen_slopes();
    parabola_curvatures();
    for (int pass = 0; pass <= kMaxPasses; ++pass) {
      bool all_monotone = true;
      std::array<bool, MaxKnots> reduce{};
      for (int i = 0; i + 1 < n_; ++i) {
        set_piece(i);
        if (!piece_monotone(i)) {
          all_monotone = false;
          reduce[i] = reduce[i + 1] = true;
        }
      }
      if (all_monotone) break;
      for (int i = 0; i < n_; ++i)
        if (reduce[i]) {
          c_[i] = pass == kMaxPasses - 1 ? S(0) : c_[i] / S(2);
          ++reductions_;
        }
      if (pass == kMaxPasses) {  // unreachable in exact arithmetic (see the header)
        for (int i = 0; i < n_; ++i) c_[i] = S(0);
        for (int i = 0; i + 1 < n_; ++i) set_piece(i);
      }
    }
    return Status::ok;
  }

  int size() const noexcept { return n_; }
  S knot(int i) const noexcept { return x_[i]; }
  S knot_value(int i) const noexcept { return y_[i]; }
  S knot_slope(int i) const noexcept { return d_[i]; }
  S knot_second_derivative(int i) const noexcept { return c_[i]; }
  /// How many knot second derivatives were halved to certify monotonicity (diagnostic).
  int curvature_reductions() const noexcept { return reductions_; }

  /// Spline value at x, for any scalar type with the arithmetic operators and a comparison with
  /// T (double, float, Eigen::AutoDiffScalar, nested). Requires size() >= 2.
  template <class T>
  T operator()(const T& x) const noexcept {
    if (x < T(x_[0])) return T(y_[0]) + T(d_[0]) * (x - T(x_[0]));
    if (T(x_[n_ - 1]) < x) return T(y_[n_ - 1]) + T(d_[n_ - 1]) * (x - T(x_[n_ - 1]));
    const int i = piece_index(x);
    const auto& a = a_[i];
    const T t = (x - T(x_[i])) / T(x_[i + 1] - x_[i]);
    return T(a[0]) + t * (T(a[1]) + t * (T(a[2]) + t * (T(a[3]) + t * (T(a[4]) + t * T(a[5])))));
  }

  /// Value and first three derivatives of the polynomial of piece i (0 <= i <= size() - 2) at any
  /// x, also outside the piece (tests use it to compare the two pieces meeting at a knot).
  SplineJet<S> piece_jet(int i, S x) const noexcept {
    SplineJet<S> j;
    const auto& a = a_[i];
    const S h = x_[i + 1] - x_[i];
    const S t = (x - x_[i]) / h;
    j.value = a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * (a[4] + t * a[5]))));
    j.d1 = (a[1] + t * (S(2) * a[2] + t * (S(3) * a[3] + t * (S(4) * a[4] + t * S(5) * a[5])))) / h;
    j.d2 = (S(2) * a[2] + t * (S(6) * a[3] + t * (S(12) * a[4] + t * S(20) * a[5]))) / (h * h);
    j.d3 = (S(6) * a[3] + t * (S(24) * a[4] + t * S(60) * a[5])) / (h * h * h);
    return j;
  }

  /// Value and first three derivatives with respect to x.
  SplineJet<S> jet(S x) const noexcept {
    SplineJet<S> j;
    if (x < x_[0] || x > x_[n_ - 1]) {
      const int e = x < x_[0] ? 0 : n_ - 1;
      j.value = y_[e] + d_[e] * (x - x_[e]);
      j.d1 = d_[e];
      return j;
    }
    return piece_jet(piece_index(x), x);
  }

 private:
  static constexpr int kMaxPasses = 60;

  static S sign(S v) noexcept { return v > S(0) ? S(1) : (v < S(0) ? S(-1) : S(0)); }
  S secant(int i) const noexcept { return (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]); }

  /// The piece containing x (x_0 <= x <= x_{n-1}): largest i <= n - 2 with x_i <= x.
  template <class T>
  int piece_index(const T& x) const noexcept {
    int lo = 0, hi = n_ - 1;  // invariant: x_lo <= x, and x < x_hi or hi == n - 1
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      if (x < T(x_[mid])) hi = mid;
      else lo = mid;
    }
    return lo;
  }

  /// Limited end slope from the one-sided parabola p (Steffen's boundary rule).
  static S end_slope(S p, S secant0) noexcept {
    if (p * secant0 <= S(0)) return S(0);
    if (std::abs(p) > S(2) * std::abs(secant0)) return S(2) * secant0;
    return p;
  }

  void steffen_slopes() noexcept {
    if (n_ == 2) {
      d_[0] = d_[1] = secant(0);
      return;
    }
    for (int i = 1; i + 1 < n_; ++i) {
      const S hl = x_[i] - x_[i - 1], hr = x_[i + 1] - x_[i];
      const S dl = secant(i - 1), dr = secant(i);
      const S p = (dl * hr + dr * hl) / (hl + hr);
      using std::abs;
      using std::min;
      d_[i] = (sign(dl) + sign(dr)) * min(min(abs(dl), abs(dr)), abs(p) / S(2));
    }
    {
      const S h0 = x_[1] - x_[0], h1 = x_[2] - x_[1];
      const S p = secant(0) * (S(1) + h0 / (h0 + h1)) - secant(1) * h0 / (h0 + h1);
      d_[0] = end_slope(p, secant(0));
    }
    {
      const int m = n_ - 1;
      const S h0 = x_[m] - x_[m - 1], h1 = x_[m - 1] - x_[m - 2];
      const S p = secant(m - 1) * (S(1) + h0 / (h0 + h1)) - secant(m - 2) * h0 / (h0 + h1);
      d_[m] = end_slope(p, secant(m - 1));
    }
  }

  void parabola_curvatures() noexcept {
    c_[0] = c_[n_ - 1] = S(0);
    for (int i = 1; i + 1 < n_; ++i)
      c_[i] = S(2) * (secant(i) - secant(i - 1)) / (x_[i + 1] - x_[i - 1]);
    for (int i = 0; i + 1 < n_; ++i)
      if (y_[i + 1] == y_[i]) c_[i] = c_[i + 1] = S(0);  // a flat piece must stay flat
  }

  /// Monomial coefficients in t of the quintic Hermite piece i.
  void set_piece(int i) noexcept {
    const S h = x_[i + 1] - x_[i];
    const S dy = y_[i + 1] - y_[i];
    const S m0 = h * d_[i], m1 = h * d_[i + 1];
    const S s0 = h * h * c_[i], s1 = h * h * c_[i + 1];
    auto& a = a_[i];
    a[0] = y_[i];
    a[1] = m0;
    a[2] = s0 / S(2);
    a[3] = S(10) * dy - S(6) * m0 - S(4) * m1 - S(1.5) * s0 + S(0.5) * s1;
    a[4] = S(-15) * dy + S(8) * m0 + S(7) * m1 + S(1.5) * s0 - s1;
    a[5] = S(6) * dy - S(3) * m0 - S(3) * m1 - S(0.5) * s0 + S(0.5) * s1;
  }

  /// Whether piece i is monotone in the direction of its secant (see the header, step 4).
  bool piece_monotone(int i) const noexcept {
    const auto& a = a_[i];
    const S dy = y_[i + 1] - y_[i];
    if (dy == S(0)) return a[1] == S(0) && a[2] == S(0) && a[3] == S(0) && a[4] == S(0) && a[5] == S(0);
    const S sg = sign(dy);
    // derivative dp/dt = q0 + q1 t + ... + q4 t^4, times the sign of the secant
    const S q[5] = {sg * a[1], sg * S(2) * a[2], sg * S(3) * a[3], sg * S(4) * a[4], sg * S(5) * a[5]};
    std::array<S, 5> b;  // Bernstein coefficients (degree 4) on [0, 1]
    b[0] = q[0];
    b[1] = q[0] + q[1] / S(4);
    b[2] = q[0] + q[1] / S(2) + q[2] / S(6);
    b[3] = q[0] + S(3) * q[1] / S(4) + q[2] / S(2) + q[3] / S(4);
    b[4] = q[0] + q[1] + q[2] + q[3] + q[4];
    using std::abs;
    const S scale = abs(dy) + abs(a[1]) + abs(a[2]) + abs(a[3]) + abs(a[4]) + abs(a[5]);
    const S tol = S(64) * std::numeric_limits<S>::epsilon() * scale;
    return bernstein_nonnegative(b, tol, 14);
  }

  static bool bernstein_nonnegative(const std::array<S, 5>& b, S tol, int depth) noexcept {
    bool all = true;
    for (S v : b) all = all && v >= -tol;
    if (all) return true;
    if (b[0] < -tol || b[4] < -tol || depth == 0) return false;  // b[0], b[4] are actual values
    // de Casteljau split at t = 1/2
    std::array<S, 5> w = b, left, right;
    left[0] = w[0];
    right[4] = w[4];
    for (int r = 1; r < 5; ++r) {
      for (int k = 0; k < 5 - r; ++k) w[k] = (w[k] + w[k + 1]) / S(2);
      left[r] = w[0];
      right[4 - r] = w[4 - r];
    }
    return bernstein_nonnegative(left, tol, depth - 1) && bernstein_nonnegative(right, tol, depth - 1);
  }

  int n_ = 0;
  int reductions_ = 0;
  std::array<S, MaxKnots> x_{}, y_{}, d_{}, c_{};
  std::array<std::array<S, 6>, MaxKnots> a_{};
};

}  // namespace vtolkit::aero
