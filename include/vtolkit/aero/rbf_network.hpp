// The radial basis function network of thesis section 2.4.4.3, eqs. (2.58)-(2.65): CN as a sum of
// Gaussians over the input x = [sin alpha, Re] (2.58),
//   CN(x) = sum_i w_i g_i(x) = g(x)^T w,   g_i(x) = exp(-|x - x_Ci|^2 / (2 kappa^2))   (2.61)-(2.63)
// with the centres x_Ci on a uniform grid over the normalised inputs (the thesis: "most easily as a
// uniform grid over x"). The weights come from a linear least-squares fit (2.66)-(2.69), done off
// line by src/aero/rbf_fit.cpp (QR/SVD, not the normal equations).
//
// Normalisation: xi = (sin alpha + 1)/2 in [0, 1]; eta in [0, 1] over [re_min, re_max], linear in
// ln Re by default (the cylinder's CD(Re) varies over decades of Re: on a linear Re axis a uniform
// grid would put all of Re < 1e4 inside the first cell), or linear in Re. Along each axis the n
// centres are uniform with spacing h = 1/(n - 1 - 2 pad): the first `pad` and the last `pad` lie
// outside [0, 1], the others span it (pad = 0: centres at i/(n - 1), the thesis's grid "over x").
// Padding is ours: a Gaussian sum fitted only with centres inside the data range is poor near its
// edges whatever the spacing (a least-squares fit of 0.8 + 0.3 sin 3u on [0, 1] with kappa = h
// has max error 2.7e-2 with pad 0, 1.2e-3 with pad 1, 2e-5 with pad 2, for 12 or 24 centres).
// The padding centres are only held by the data near the edges, so they need data denser than the
// centres there (else the fit can swing between the last data points); `vtolkit aero fit` uses
// pad 1 by default and warns when cond(G) > 1e8 (the cylinder samples of Fig. 2.12 fitted with
// 6 x 40 centres: pad 1 gives cond 2e5 and max error 0.034 between the samples; pad 2 gives
// cond 6e10, fits the samples to 0.006 and swings to 37 between them).
// Widths: one kappa per axis, kappa_xi = f h_xi and kappa_eta = f h_eta with f = 1 by default
// ("roughly equal to the average spacing"); for a square grid this is (2.62) exactly, and on a
// rectangular grid it keeps the overlap of neighbouring Gaussians the same along both axes.
//
// Basis (a choice the thesis does not make, documented in docs/equations.md):
//   thesis      CN = g(x)^T w, as (2.61). CN at |sin alpha| = 1 (axial flow) is whatever the fit
//               gives, so the normal drag need not vanish there (a symmetric body has none).
//   cross-flow  CN = (1 - sin^2 alpha) g(x)^T w: each basis function carries the cos^2 alpha of
//               (2.55), so CN is exactly 0 in axial flow and the network only has to learn the
//               cross-flow part. Still linear in w, so (2.66)-(2.69) apply with these g_i. Default.
//
// Evaluation uses the grid: g_ij = e_i(xi) f_j(eta) (the Gaussian of a sum of squares is the
// product of the Gaussians), so one evaluation costs n_sin + n_re exponentials and
// n_sin * n_re multiply-adds (three times that with the Hessian), and the network stores only its
// n_sin * n_re weights. No heap: fixed capacity MaxCentres weights, MaxAxis centres per axis.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/aero/coefficient_jet.hpp"

namespace vtolkit::aero {

enum class RbfBasis { cross_flow, thesis };
enum class ReynoldsScale { log, linear };

template <class S, int MaxCentres = 1024, int MaxAxis = 64>
struct RbfNetwork {
  static constexpr int max_centres = MaxCentres;
  static constexpr int max_axis = MaxAxis;

  RbfBasis basis = RbfBasis::cross_flow;
  ReynoldsScale re_scale = ReynoldsScale::log;
  S re_min{1}, re_max{10};  ///< Re of the first and last centre column (eta = 0 and 1)
  int n_sin = 0, n_re = 0;  ///< centres along sin alpha and along Re (each >= 2 + 2 pad)
  int pad_sin = 0, pad_re = 0;  ///< centres beyond each end of [0, 1] along each axis
  S width_sin{1}, width_re{1};  ///< kappa along xi and eta (normalised units)
  std::array<S, MaxCentres> weights{};  ///< w[i * n_re + j] of centre (i, j)  (2.64)

  int centres() const noexcept { return n_sin * n_re; }
  /// Whether the grid and ranges are usable (sizes within capacity, positive widths, range).
  bool valid() const noexcept {
    return pad_sin >= 0 && pad_re >= 0 && n_sin >= 2 + 2 * pad_sin && n_re >= 2 + 2 * pad_re &&
           n_sin <= MaxAxis && n_re <= MaxAxis &&
           n_sin * n_re <= MaxCentres && width_sin > S(0) && width_re > S(0) && re_max > re_min &&
           (re_scale == ReynoldsScale::linear || re_min > S(0));
  }
  /// Normalised coordinate of centre i along sin alpha (xi) and of centre j along Re (eta).
  S node_sin(int i) const noexcept { return S(i - pad_sin) * step_sin(); }
  S node_re(int j) const noexcept { return S(j - pad_re) * step_re(); }
  S step_sin() const noexcept { return S(1) / S(n_sin - 1 - 2 * pad_sin); }  ///< spacing h_xi
  S step_re() const noexcept { return S(1) / S(n_re - 1 - 2 * pad_re); }     ///< spacing h_eta
  /// sin alpha of centre row i, Re of centre column j (outside the range for padding centres).
  S centre_sin(int i) const noexcept { return S(-1) + S(2) * node_sin(i); }
  S centre_re(int j) const noexcept {
    using std::exp;
    using std::log;
    const S eta = node_re(j);
    if (re_scale == ReynoldsScale::linear) return re_min + eta * (re_max - re_min);
    return exp(log(re_min) + eta * (log(re_max) - log(re_min)));
  }

  /// Normalised Reynolds coordinate eta(Re) (Re > 0 on the log scale).
  template <class T>
  T normalised_re(const T& re) const noexcept {
    using std::log;
    if (re_scale == ReynoldsScale::linear) return (re - T(re_min)) / T(re_max - re_min);
    return (T(log(re)) - T(log(re_min))) / T(log(re_max) - log(re_min));
  }

  /// CN(Re, s), s = sin alpha, for any scalar type (2.61)-(2.63).
  template <class T>
  T normal(const T& re, const T& s) const noexcept {
    using std::exp;
    const T xi = (s + T(1)) / T(2), eta = normalised_re(re);
    const S hs = step_sin(), hr = step_re();
    std::array<T, MaxAxis> f;
    for (int j = 0; j < n_re; ++j) {
      const T d = eta - T(S(j - pad_re) * hr);
      f[j] = exp(T(-0.5) * d * d / T(width_re * width_re));  // (2.62), Re factor
    }
    T sum(0);
    for (int i = 0; i < n_sin; ++i) {
      const T d = xi - T(S(i - pad_sin) * hs);
      const T e = exp(T(-0.5) * d * d / T(width_sin * width_sin));  // (2.62), sin alpha factor
      T row(0);
      for (int j = 0; j < n_re; ++j) row = row + T(weights[i * n_re + j]) * f[j];
      sum = sum + e * row;  // (2.61)
    }
    if (basis == RbfBasis::cross_flow) sum = sum * (T(1) - s * s);
    return sum;
  }

  /// CN and its partials in (Re, s).
  CoefficientJet<S> normal_jet(S re, S s, JetOrder order = JetOrder::second) const noexcept {
    using std::exp;
    using std::log;
    const S xi = (s + S(1)) / S(2), eta = normalised_re(re);
    const S ks = S(1) / (width_sin * width_sin), kr = S(1) / (width_re * width_re);
    const S hs = step_sin(), hr = step_re();
    std::array<S, MaxAxis> f, f1, f2;
    for (int j = 0; j < n_re; ++j) {
      const S d = eta - S(j - pad_re) * hr;
      f[j] = exp(S(-0.5) * d * d * kr);
      f1[j] = -d * kr * f[j];
      f2[j] = (d * d * kr - S(1)) * kr * f[j];
    }
    S n0 = 0, nx = 0, ne = 0, nxx = 0, nxe = 0, nee = 0;  // N and partials in (xi, eta)
    for (int i = 0; i < n_sin; ++i) {
      const S d = xi - S(i - pad_sin) * hs;
      const S e = exp(S(-0.5) * d * d * ks);
      const S* w = &weights[i * n_re];
      S F = 0, F1 = 0, F2 = 0;
      if (order == JetOrder::value) {
        for (int j = 0; j < n_re; ++j) F += w[j] * f[j];
      } else if (order == JetOrder::first) {
        for (int j = 0; j < n_re; ++j) {
          F += w[j] * f[j];
          F1 += w[j] * f1[j];
        }
      } else {
        for (int j = 0; j < n_re; ++j) {
          F += w[j] * f[j];
          F1 += w[j] * f1[j];
          F2 += w[j] * f2[j];
        }
      }
      const S e1 = -d * ks * e, e2 = (d * d * ks - S(1)) * ks * e;
      n0 += e * F;
      nx += e1 * F;
      ne += e * F1;
      nxx += e2 * F;
      nxe += e1 * F1;
      nee += e * F2;
    }
    // chain rule to (Re, s): dxi/ds = 1/2; eta' and eta'' in Re
    S eta1, eta2;
    if (re_scale == ReynoldsScale::linear) {
      eta1 = S(1) / (re_max - re_min);
      eta2 = S(0);
    } else {
      const S L = log(re_max) - log(re_min);
      eta1 = S(1) / (L * re);
      eta2 = -eta1 / re;
    }
    CoefficientJet<S> k;
    k.value = n0;
    if (order != JetOrder::value) {
      k.d_s = nx / S(2);
      k.d_re = ne * eta1;
    }
    if (order == JetOrder::second) {
      k.d_s_s = nxx / S(4);
      k.d_re_s = nxe * eta1 / S(2);
      k.d_re_re = nee * eta1 * eta1 + ne * eta2;
    }
    if (basis == RbfBasis::thesis) return k;
    CoefficientJet<S> cn = times_cos_squared(k, s);
    if (order == JetOrder::value) cn.d_s = S(0);
    if (order != JetOrder::second) cn.d_re_s = cn.d_s_s = S(0);
    return cn;
  }

  /// Row of the design matrix G (2.68) for one data point: row[i * n_re + j] = g_ij(x), times
  /// (1 - s^2) for the cross-flow basis. `row` has centres() entries.
  void basis_row(S re, S s, S* row) const noexcept {
    using std::exp;
    const S xi = (s + S(1)) / S(2), eta = normalised_re(re);
    const S factor = basis == RbfBasis::cross_flow ? S(1) - s * s : S(1);
    std::array<S, MaxAxis> f;
    for (int j = 0; j < n_re; ++j) {
      const S d = eta - node_re(j);
      f[j] = exp(S(-0.5) * d * d / (width_re * width_re));
    }
    for (int i = 0; i < n_sin; ++i) {
      const S d = xi - node_sin(i);
      const S e = factor * exp(S(-0.5) * d * d / (width_sin * width_sin));
      for (int j = 0; j < n_re; ++j) row[i * n_re + j] = e * f[j];
    }
  }
};

/// A network with an n_sin x n_re grid over [re_min, re_max] (pad centres beyond each end of
/// each axis), widths f times the grid spacing and zero weights (fill them with a fit).
template <class S, int MaxCentres = 1024, int MaxAxis = 64>
RbfNetwork<S, MaxCentres, MaxAxis> make_rbf_grid(int n_sin, int n_re, S re_min, S re_max,
                                                 RbfBasis basis = RbfBasis::cross_flow,
                                                 ReynoldsScale scale = ReynoldsScale::log,
                                                 S width_factor = S(1), int pad = 0) noexcept {
  RbfNetwork<S, MaxCentres, MaxAxis> n;
  n.basis = basis;
  n.re_scale = scale;
  n.re_min = re_min;
  n.re_max = re_max;
  n.n_sin = n_sin;
  n.n_re = n_re;
  n.pad_sin = n.pad_re = pad;
  n.width_sin = n_sin > 1 + 2 * pad ? width_factor / S(n_sin - 1 - 2 * pad) : S(1);
  n.width_re = n_re > 1 + 2 * pad ? width_factor / S(n_re - 1 - 2 * pad) : S(1);
  return n;
}

}  // namespace vtolkit::aero
