// The continuous Lyapunov equation A^T P + P A = -Q for a fixed-size Hurwitz A, templated on the
// scalar (double, float, autodiff), allocation-free: vec(P) solves the N^2 x N^2 Kronecker system
// (I (x) A^T + A^T (x) I) vec(P) = -vec(Q) with Eigen's partial-pivoting LU (fixed-size, no heap).
// Hand-written because Eigen has no Lyapunov solver and SLICOT/LAPACK's (sb03md) is double only and
// heap-allocating; N is small here (4: docs/chapter7_filter.md section 3), where the Kronecker form is
// cheap (16 x 16) and exact to rounding.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

namespace vtolkit {

template <class S, int N>
Eigen::Matrix<S, N, N> solve_lyapunov(const Eigen::Matrix<S, N, N>& A, const Eigen::Matrix<S, N, N>& Q) noexcept {
  constexpr int M = N * N;
  Eigen::Matrix<S, M, M> K = Eigen::Matrix<S, M, M>::Zero();
  // column-major vec: vec(A^T P) = (I (x) A^T) vec(P), vec(P A) = (A^T (x) I) vec(P)
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i)
      for (int k = 0; k < N; ++k) {
        K(j * N + i, j * N + k) += A(k, i);  // (A^T P)_{ij} = sum_k A_{ki} P_{kj}
        K(j * N + i, k * N + i) += A(k, j);  // (P A)_{ij} = sum_k P_{ik} A_{kj}
      }
  Eigen::Matrix<S, M, 1> q;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) q(j * N + i) = -Q(i, j);
  const Eigen::Matrix<S, M, 1> p = K.partialPivLu().solve(q);
  Eigen::Matrix<S, N, N> P;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) P(i, j) = p(j * N + i);
  return S(0.5) * (P + P.transpose());  // symmetric to rounding; symmetrise
}

}  // namespace vtolkit
