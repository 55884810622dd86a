// The continuous-time algebraic Riccati equation A^T P + P A - P B R^-1 B^T P + Q = 0, its
// stabilising solution P, for the LQR baselines (control/lqr_hover.hpp; docs/baselines.md#lqr).
//
// Method: the matrix sign function of the Hamiltonian H = [A, -G; -Q, -A^T], G = B R^-1 B^T
// (Roberts 1971; Gardiner and Laub 1986), by Newton's iteration Z <- (Z / c + c Z^-1) / 2 with
// Byers' determinant scaling c = |det Z|^(1/2n). H [I; P] = [I; P] (A - G P) with A - G P
// Hurwitz, so sign(H) [I; P] = -[I; P]: with W = sign(H),
//   [W12; W22 + I] P = -[W11 + I; W21]      (solved in the least-squares sense by QR)
// Why this and not the ordered Schur form: Eigen has a real Schur decomposition but no reordering
// of it, which the Schur method needs; the sign iteration needs only LU factorisations, is
// backward stable enough for the small, well-conditioned hover designs here, and converges
// quadratically whenever H has no imaginary-axis eigenvalues, i.e. whenever a stabilising solution
// exists ((A, B) stabilisable, (A, Q) detectable). The residual is returned and checked; the
// tests compare P with SciPy's solve_continuous_are. Written by hand because no packaged C++
// library of the toolchain solves it (SLICOT is Fortran and not packaged here).
// Fixed-size Eigen matrices throughout: no heap; a design-time computation in double.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>

namespace vtolkit {

template <int N>
struct CareSolution {
  Eigen::Matrix<double, N, N> P = Eigen::Matrix<double, N, N>::Zero();
  double residual = 0;  ///< |A^T P + P A - P G P + Q|_F / max(1, |Q|_F)
  int iterations = 0;   ///< sign-function iterations
  bool converged = false;  ///< iteration converged, P finite, residual < 1e-8, A - G P Hurwitz
};

template <int N, int M>
CareSolution<N> solve_continuous_are(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, M>& B,
                                     const Eigen::Matrix<double, N, N>& Q, const Eigen::Matrix<double, M, M>& R,
                                     int max_iterations = 100) noexcept {
  using std::abs;
  using std::exp;
  using std::log;
  using MatN = Eigen::Matrix<double, N, N>;
  using Mat2N = Eigen::Matrix<double, 2 * N, 2 * N>;
  CareSolution<N> out;
  const MatN G = B * R.llt().solve(B.transpose());
  Mat2N Z;
  Z << A, -G, -Q, -A.transpose();
  bool converged = false;
  for (int k = 0; k < max_iterations; ++k) {
    const Eigen::PartialPivLU<Mat2N> lu(Z);
    double logdet = 0;
    for (int i = 0; i < 2 * N; ++i) logdet += log(abs(lu.matrixLU()(i, i)));
    const double c = converged ? 1.0 : exp(logdet / (2 * N));
    const Mat2N next = (Z / c + c * lu.inverse()) * 0.5;
    const double change = (next - Z).template lpNorm<1>(), size = next.template lpNorm<1>();
    Z = next;
    out.iterations = k + 1;
    if (!std::isfinite(change)) return out;
    if (converged) break;  // one unscaled step after convergence
    if (change <= 1e-12 * size) converged = true;
  }
  if (!converged) return out;
  Eigen::Matrix<double, 2 * N, N> lhs, rhs;
  lhs << Z.template topRightCorner<N, N>(), Z.template bottomRightCorner<N, N>() + MatN::Identity();
  rhs << -(Z.template topLeftCorner<N, N>() + MatN::Identity()), -Z.template bottomLeftCorner<N, N>();
  const MatN P = lhs.colPivHouseholderQr().solve(rhs);
  out.P = (P + P.transpose()) * 0.5;
  const MatN res = A.transpose() * out.P + out.P * A - out.P * G * out.P + Q;
  out.residual = res.norm() / std::max(1.0, Q.norm());
  const auto eig = (A - G * out.P).eigenvalues();
  bool hurwitz = true;
  for (int i = 0; i < N; ++i) hurwitz = hurwitz && eig[i].real() < 0;
  out.converged = out.P.allFinite() && out.residual < 1e-8 && hurwitz;
  return out;
}

/// The LQR gain K = R^-1 B^T P of u = -K x.
template <int N, int M>
Eigen::Matrix<double, M, N> lqr_gain(const Eigen::Matrix<double, N, M>& B, const Eigen::Matrix<double, M, M>& R,
                                     const Eigen::Matrix<double, N, N>& P) noexcept {
  return R.llt().solve(B.transpose() * P);
}

}  // namespace vtolkit
