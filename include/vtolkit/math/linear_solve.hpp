// Small dense linear systems A x = b (N <= 4 in the core) by Gaussian elimination with partial
// pivoting: fixed size, no heap, any scalar type with abs and comparison (double, float,
// Eigen::AutoDiffScalar), noexcept. Failure (a pivot below `tol` times the largest entry of A) is
// the return value.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace vtolkit {

/// Solve A x = b in place of a copy of A; returns false (x unspecified) if A is singular to `tol`.
template <class S, int N>
bool solve_linear(Eigen::Matrix<S, N, N> a, Eigen::Matrix<S, N, 1> b, Eigen::Matrix<S, N, 1>& x,
                  double tol = 1e-12) noexcept {
  using std::abs;
  S scale = S(0);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      if (abs(a(i, j)) > scale) scale = abs(a(i, j));
  if (!(scale > S(0))) return false;
  const S limit = scale * S(tol);
  for (int k = 0; k < N; ++k) {
    int p = k;
    for (int i = k + 1; i < N; ++i)
      if (abs(a(i, k)) > abs(a(p, k))) p = i;
    if (!(abs(a(p, k)) > limit)) return false;
    if (p != k) {
      a.row(k).swap(a.row(p));
      const S t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
    for (int i = k + 1; i < N; ++i) {
      const S f = a(i, k) / a(k, k);
      for (int j = k; j < N; ++j) a(i, j) -= f * a(k, j);
      b[i] -= f * b[k];
    }
  }
  for (int i = N - 1; i >= 0; --i) {
    S v = b[i];
    for (int j = i + 1; j < N; ++j) v -= a(i, j) * x[j];
    x[i] = v / a(i, i);
  }
  return true;
}

}  // namespace vtolkit
