// Normal aerodynamic drag of a symmetric VTOL vehicle (thesis section 2.4.4.1, eqs. (2.49)-(2.52),
// (2.56)-(2.57)), with the degenerate points of (2.50) made smooth.
//
// Thesis form, for air-relative velocity v and body axis r3 = R e_z (both in the inertial frame):
//   A(v, eta) = |A| A_dir                                                              (2.49)
//   A_dir = -(v - (v.r3) r3) / |v - (v.r3) r3| = -R I2 R^T v / |I2 R^T v|               (2.50)
//   |A| = CN P_D,  P_D = S (1/2) rho |v|^2                                              (2.51)-(2.52)
//   sin alpha = v.r3 / |v|   (alpha = 0 when v is normal to the axis)                   (2.56)
//   Re = rho |v| D / mu                                                                 (2.57)
// i.e. A = -(1/2) rho S CN(Re, sin alpha) |v|^2 w / |w| with w = P v, P = I - r3 r3^T.
//
// Degenerate points. (2.50) is 0/0 when w = 0 (v parallel to the axis, including v = 0), and
// sin alpha (2.56) is 0/0 at v = 0. For the first-order model CN = CN0(Re) cos^2 alpha the force is
// A = -(1/2) rho S CN0(Re) |w| w: continuous and C1 at w = 0, but |w| w is not C2 there (its
// second derivative depends on the direction from which w -> 0), and CN0(rho |v| D / mu) is not
// differentiable at v = 0. So every norm is smoothed with one speed eps > 0:
//   V = sqrt(|v|^2 + eps^2),  n = sqrt(|w|^2 + eps^2),  s = (v.r3) / V,  Re = rho V D / mu
//   A = -(1/2) rho S CN(Re, s) V^2 w / n
// For eps -> 0 this is (2.49)-(2.52), (2.56)-(2.57) exactly wherever those are defined. With
// eps > 0 all of V, n, s, Re are C-infinity in (v, r3), so A is as smooth as CN (C2 for the spline
// and C-infinity for the RBF network) everywhere, including v = 0 and v parallel to r3, where A = 0.
// What it changes, for the first-order model (A = -(1/2) rho S CN0 n w on |r3| = 1):
//   * normal speeds |w| >> eps: relative force error (n - |w|)/|w| ~ eps^2 / (2 |w|^2)
//     (5e-5 at |w| = 1 m/s with the default eps = 0.01 m/s), plus Re read at V instead of |v|;
//   * |w| << eps: the quadratic drag becomes a linear damping -(1/2) rho S CN0 eps w, so the
//     Jacobian stays bounded (by about (1/2) rho S CN0 (2|w| + eps)) and the Hessian by about
//     (1/2) rho S CN0 * 3 (with the Re and sin alpha terms on top);
//   * |v| -> 0: Re -> rho eps D / mu > 0, so CN0 is never evaluated at Re = 0 (where a cylinder's
//     CD diverges).
// A CN that does not vanish at |sin alpha| = 1 (e.g. an RBF network with the "thesis" basis) still
// gives a C-infinity force that is 0 in axial flow, but its normal-velocity derivative there is
// about (1/2) rho S CN(Re, +-1) V^2 / eps: the smoothing replaces the thesis's jump by a steep ramp
// of width eps.
//
// The Reynolds number can instead be taken from the normal speed (ReynoldsVelocity::normal,
// Re = rho n D / mu, Hoerner's cross-flow reading); the thesis (2.57) uses the speed (default).
//
// r3 is an argument in R^3: the formulas above are used as written for any r3, so the r3
// derivatives below are those of this extension off the unit sphere; along the sphere (the only
// directions a rotating vehicle moves r3 in) they are intrinsic.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "vtolkit/aero/coefficient_jet.hpp"

namespace vtolkit::aero {

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

enum class ReynoldsVelocity { speed, normal };

/// Air and geometry for the normal drag. Defaults: ISA sea-level air and the cylinder vehicle of
/// section 2.4.5 (cylinder_vehicle.hpp: D = 0.25 m, L = 0.5 m, S = D L).
template <class S>
struct NormalDragParams {
  S density{S(1.225)};          ///< rho [kg/m^3]
  S viscosity{S(1.7894e-5)};    ///< mu [Pa s] (dynamic viscosity)
  S reference_area{S(0.125)};   ///< S [m^2] in P_D (2.52); cylinder: diameter x length
  S reference_length{S(0.25)};  ///< D [m] in Re (2.57); cylinder: diameter
  S smoothing_speed{S(0.01)};   ///< eps [m/s] > 0, the smoothing of |v| and |w| (see header)
  ReynoldsVelocity reynolds = ReynoldsVelocity::speed;

  /// rho S / 2: P_D = q V^2 (2.52).
  S pressure_factor() const noexcept { return S(0.5) * density * reference_area; }
  /// rho D / mu: Re = k V (2.57).
  S reynolds_per_speed() const noexcept { return density * reference_length / viscosity; }
};

/// Dynamic pressure times area, P_D = S (1/2) rho V^2 (2.52).
template <class S>
S dynamic_pressure(const NormalDragParams<S>& p, S speed) noexcept {
  return p.pressure_factor() * speed * speed;  // (2.52)
}

/// Reynolds number Re = rho V D / mu (2.57).
template <class S>
S reynolds_number(const NormalDragParams<S>& p, S speed) noexcept {
  return p.reynolds_per_speed() * speed;  // (2.57)
}

/// Smoothed sin alpha = (v.r3) / sqrt(|v|^2 + eps^2) (2.56); in (-1, 1) for |r3| = 1.
template <class T>
T sin_angle_of_attack(const Vec3<T>& v, const Vec3<T>& r3, const T& eps) noexcept {
  using std::sqrt;
  return v.dot(r3) / T(sqrt(v.dot(v) + eps * eps));  // (2.56)
}

/// Smoothed direction of the normal drag, -w / sqrt(|w|^2 + eps^2), w = v - (v.r3) r3 (2.50).
/// A unit vector for |w| >> eps; tends to 0 as w -> 0.
template <class T>
Vec3<T> normal_drag_direction(const Vec3<T>& v, const Vec3<T>& r3, const T& eps) noexcept {
  using std::sqrt;
  const Vec3<T> w = v - v.dot(r3) * r3;
  return -w / T(sqrt(w.dot(w) + eps * eps));  // (2.50)
}

/// The normal drag A(v, r3) [N] for any scalar type T (double, float, Eigen::AutoDiffScalar,
/// nested AutoDiffScalar for second derivatives). `model` provides `normal<T>(Re, sin alpha)`.
template <class S, class Model, class T>
Vec3<T> normal_drag(const NormalDragParams<S>& p, const Model& model, const Vec3<T>& v,
                    const Vec3<T>& r3) noexcept {
  using std::sqrt;
  const T eps2 = T(p.smoothing_speed * p.smoothing_speed);
  const T speed2 = v.dot(v) + eps2;
  const T speed = sqrt(speed2);
  const T axial = v.dot(r3);
  const T s = axial / speed;                       // (2.56)
  const Vec3<T> w = v - axial * r3;                // I2 R^T v, in the inertial frame
  const T n = sqrt(w.dot(w) + eps2);
  const T re = T(p.reynolds_per_speed()) * (p.reynolds == ReynoldsVelocity::speed ? speed : n);  // (2.57)
  const T cn = model.normal(re, s);
  const T pd = T(p.pressure_factor()) * speed2;    // (2.52)
  const T magnitude_over_n = cn * pd / n;          // |A| / n, |A| = CN P_D (2.51)
  return w * T(-magnitude_over_n);                 // (2.49)-(2.50)
}

/// The drag and its derivatives with respect to v and r3. The Hessian of component i is over
/// z = (v, r3) in R^6: hessian[i](j, k) = d2 A_i / dz_j dz_k.
template <class S>
struct NormalDragJet {
  Vec3<S> force = Vec3<S>::Zero();                                       ///< A [N]
  Eigen::Matrix<S, 3, 3> d_v = Eigen::Matrix<S, 3, 3>::Zero();           ///< dA/dv [N s/m]
  Eigen::Matrix<S, 3, 3> d_r3 = Eigen::Matrix<S, 3, 3>::Zero();          ///< dA/dr3 [N]
  std::array<Eigen::Matrix<S, 6, 6>, 3> hessian{};                        ///< zero below order 2
  // the intermediate quantities, for output and tests
  S speed{0};      ///< V = sqrt(|v|^2 + eps^2) [m/s]
  S reynolds{0};   ///< Re (2.57)
  S sin_alpha{0};  ///< s (2.56)
  S cn{0};         ///< CN(Re, s)
  S dynamic_pressure{0};  ///< P_D (2.52) [N]
};

/// A, dA/dv, dA/dr3 and (order = second) the Hessians, analytically. `model` provides
/// `normal_jet(Re, s, order)` (CoefficientJet).
template <class S, class Model>
NormalDragJet<S> normal_drag_jet(const NormalDragParams<S>& p, const Model& model,
                                 const Vec3<S>& v, const Vec3<S>& r3,
                                 JetOrder order = JetOrder::second) noexcept {
  using std::sqrt;
  using V6 = Eigen::Matrix<S, 6, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;
  using M6 = Eigen::Matrix<S, 6, 6>;
  using M36 = Eigen::Matrix<S, 3, 6>;
  NormalDragJet<S> j;
  const S eps2 = p.smoothing_speed * p.smoothing_speed;
  const S q = p.pressure_factor(), k = p.reynolds_per_speed();
  const bool re_from_speed = p.reynolds == ReynoldsVelocity::speed;

  const S E = v.dot(v) + eps2;  // V^2
  const S V = sqrt(E);
  const S a = v.dot(r3);
  const S s = a / V;  // (2.56)
  const Vec3<S> w = v - a * r3;
  const S n = sqrt(w.dot(w) + eps2);
  const S re = k * (re_from_speed ? V : n);  // (2.57)
  const CoefficientJet<S> c = model.normal_jet(re, s, order);
  const S P = E / n;
  const S phi = c.value * P;  // A = -q phi w
  j.force = -q * phi * w;     // (2.49)-(2.52)
  j.speed = V;
  j.reynolds = re;
  j.sin_alpha = s;
  j.cn = c.value;
  j.dynamic_pressure = q * E;
  if (order == JetOrder::value) return j;

  const M3 I = M3::Identity();
  V6 gE, gV, ga;
  gE << S(2) * v, Vec3<S>::Zero();
  gV << v / V, Vec3<S>::Zero();
  ga << r3, v;
  const V6 gs = (ga - s * gV) / V;
  M36 Jw;
  Jw << I - r3 * r3.transpose(), -(r3 * v.transpose() + a * I);
  const V6 gn = Jw.transpose() * w / n;
  const V6 gRe = k * (re_from_speed ? gV : gn);
  const V6 gC = c.d_re * gRe + c.d_s * gs;
  const V6 gP = gE / n - P * gn / n;
  const V6 gphi = P * gC + c.value * gP;
  const M36 JA = -q * (w * gphi.transpose() + phi * Jw);
  j.d_v = JA.template leftCols<3>();
  j.d_r3 = JA.template rightCols<3>();
  if (order == JetOrder::first) return j;

  M6 hE = M6::Zero();
  hE.template topLeftCorner<3, 3>() = S(2) * I;
  const M6 hV = hE / (S(2) * V) - gV * gV.transpose() / V;
  M6 ha = M6::Zero();
  ha.template topRightCorner<3, 3>() = I;
  ha.template bottomLeftCorner<3, 3>() = I;
  const M6 hs = (ha - s * hV) / V - (gs * gV.transpose() + gV * gs.transpose()) / V;
  // sum_i w_i d2 w_i: v-r3 block -((w.r3) I + r3 w^T), r3-r3 block -(v w^T + w v^T)
  M6 W2 = M6::Zero();
  const M3 vr = -(w.dot(r3) * I + r3 * w.transpose());
  W2.template topRightCorner<3, 3>() = vr;
  W2.template bottomLeftCorner<3, 3>() = vr.transpose();
  W2.template bottomRightCorner<3, 3>() = -(v * w.transpose() + w * v.transpose());
  const M6 hn = (Jw.transpose() * Jw + W2) / n - gn * gn.transpose() / n;
  const M6 hRe = k * (re_from_speed ? hV : hn);
  const M6 hC = c.d_re_re * gRe * gRe.transpose() +
                c.d_re_s * (gRe * gs.transpose() + gs * gRe.transpose()) +
                c.d_s_s * gs * gs.transpose() + c.d_re * hRe + c.d_s * hs;
  const M6 hP = hE / n - (gE * gn.transpose() + gn * gE.transpose()) / (n * n) +
                S(2) * E * gn * gn.transpose() / (n * n * n) - E * hn / (n * n);
  const M6 hphi = P * hC + gC * gP.transpose() + gP * gC.transpose() + c.value * hP;
  for (int i = 0; i < 3; ++i) {
    const V6 gw = Jw.row(i).transpose();
    M6 hw = M6::Zero();  // d2 w_i / dz2
    M3 b, cc;
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) {
        const S dr_col = r == col ? S(1) : S(0);
        const S di_col = i == col ? S(1) : S(0), di_r = i == r ? S(1) : S(0);
        b(r, col) = -(dr_col * r3[i] + r3[r] * di_col);   // d2 w_i / dv_r dr3_col
        cc(r, col) = -(v[r] * di_col + v[col] * di_r);      // d2 w_i / dr3_r dr3_col
      }
    hw.template topRightCorner<3, 3>() = b;
    hw.template bottomLeftCorner<3, 3>() = b.transpose();
    hw.template bottomRightCorner<3, 3>() = cc;
    j.hessian[i] = -q * (w[i] * hphi + gphi * gw.transpose() + gw * gphi.transpose() + phi * hw);
  }
  return j;
}

}  // namespace vtolkit::aero
