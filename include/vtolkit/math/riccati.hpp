// The continuous-time algebraic Riccati equation A^T P + P A - P B R^-1 B^T P + Q = 0, its
// stabilising solution P, for the LQR baselines (control/lqr_hover.hpp; docs/baselines.md#lqr).
//
// Method: the matrix sign function of the Hamiltonian H = [A, -G; -Q, -A^T], G = B R^-1 B^T
// (Roberts 1971; Gardiner and Laub 1986), by Newton's iteration Z <- (Z / c + c Z^-1) / 2 with
// Byers' determinant scaling c = |det Z|^(1/2n). H [I; P] = [I; P] (A - G P) with A - G P
// Hurwitz, so sign(H) [I; P] = -[I; P]: with W = sign(H),
//   [W12; W22 + I] P = -[W11 + I; W21]      (its first block row solved by LU, Roberts' formula)
// Why this and not the ordered Schur form: Eigen has a real Schur decomposition but no reordering
// of it, which the Schur method needs; the sign iteration needs only LU factorisations, is
// backward stable enough for the small, well-conditioned hover designs here, and converges
// quadratically whenever H has no imaginary-axis eigenvalues, i.e. whenever a stabilising solution
// exists ((A, B) stabilisable, (A, Q) detectable). Solving only the first block row needs W12
// invertible, which holds for a controllable (A, B) (every hover design here); a stabilisable but
// uncontrollable pair makes it singular and the design is refused, never given a wrong gain. The
// residual is returned and checked; the
// tests compare P with SciPy's solve_continuous_are. Written by hand because no packaged C++
// library of the toolchain solves it (SLICOT is Fortran and not packaged here).
// A design-time computation in double (dynamic-size Eigen inside, so it allocates); the laws
// that use its gain (control/lqr_hover.hpp) do not.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace vtolkit {

template <int N>
struct CareSolution {
  Eigen::Matrix<double, N, N> P = Eigen::Matrix<double, N, N>::Zero();
  double residual = 0;  ///< |A^T P + P A - P G P + Q|_F / max(1, |Q|_F)
  int iterations = 0;   ///< sign-function iterations
  bool converged = false;  ///< iteration converged, P finite, residual < 1e-8, P > 0 (Hurwitz for Q > 0)
};

/// The sign-function solution on dynamic-size matrices (one instantiation for every size: the
/// fixed-size 2n x 2n factorisations cost minutes of compile time at -O3 and buy nothing here).
/// Allocates: a design-time computation, never on the control path.
inline bool solve_continuous_are_dynamic(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                         const Eigen::MatrixXd& R, int max_iterations, Eigen::MatrixXd& P,
                                         double& residual, int& iterations) {
  using std::abs;
  using std::exp;
  using std::log;
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd G = B * R.llt().solve(B.transpose());
  Eigen::MatrixXd Z(2 * n, 2 * n);
  Z << A, -G, -Q, -A.transpose();
  bool converged = false;
  for (int k = 0; k < max_iterations; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Z);
    double logdet = 0;
    for (Eigen::Index i = 0; i < 2 * n; ++i) logdet += log(abs(lu.matrixLU()(i, i)));
    const double c = converged ? 1.0 : exp(logdet / double(2 * n));
    const Eigen::MatrixXd next = (Z / c + c * lu.inverse()) * 0.5;
    const double change = (next - Z).lpNorm<1>(), size = next.lpNorm<1>();
    Z = next;
    iterations = k + 1;
    if (!std::isfinite(change)) return false;
    if (converged) break;  // one unscaled step after convergence
    if (change <= 1e-12 * size) converged = true;
  }
  if (!converged) return false;
  // W11 + I + W12 P = 0 (the first block row; Roberts' formula), by the LU type already used
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd X = Eigen::PartialPivLU<Eigen::MatrixXd>(Z.topRightCorner(n, n)).solve(
      Eigen::MatrixXd(-(Z.topLeftCorner(n, n) + I)));
  P = (X + X.transpose()) * 0.5;
  const Eigen::MatrixXd res = A.transpose() * P + P * A - P * G * P + Q;
  residual = res.norm() / std::max(1.0, Q.norm());
  // P > 0 (Cholesky) with the residual small: (A - G P)^T P + P (A - G P) = -(Q + P G P) < 0 for
  // Q > 0, so V = x^T P x proves A - G P Hurwitz (Lyapunov) without an eigenvalue solver
  const bool positive = Eigen::LLT<Eigen::MatrixXd>(P).info() == Eigen::Success;
  return P.allFinite() && residual < 1e-8 && positive;
}

template <int N, int M>
CareSolution<N> solve_continuous_are(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, M>& B,
                                     const Eigen::Matrix<double, N, N>& Q, const Eigen::Matrix<double, M, M>& R,
                                     int max_iterations = 100) {
  CareSolution<N> out;
  Eigen::MatrixXd P;
  out.converged = solve_continuous_are_dynamic(A, B, Q, R, max_iterations, P, out.residual, out.iterations);
  if (P.rows() == N && P.cols() == N) out.P = P;
  return out;
}

/// The LQR gain K = R^-1 B^T P of u = -K x.
template <int N, int M>
Eigen::Matrix<double, M, N> lqr_gain(const Eigen::Matrix<double, N, M>& B, const Eigen::Matrix<double, M, M>& R,
                                     const Eigen::Matrix<double, N, N>& P) {
  return Eigen::MatrixXd(Eigen::MatrixXd(R).llt().solve(Eigen::MatrixXd(B.transpose() * P)));
}

}  // namespace vtolkit
