// Geometric tracking control on SE(3) (T. Lee, M. Leok, N. H. McClamroch, "Geometric tracking
// control of a quadrotor UAV on SE(3)", CDC 2010): a baseline from outside the thesis, written in
// vtolkit's frames. docs/baselines.md#se3 derives the z-up form from the paper's and lists what is
// proven there and what the tests check.
//
// Paper (inertial e3 and body b3 pointing down, thrust -f R e3, weight +m g e3):
//   m x'' = m g e3 - f R e3,   R' = R hat(Omega),   J Omega' + Omega x J Omega = M
//   ex = x - xd, ev = v - vd,  eR = 1/2 vee(Rd^T R - R^T Rd),  eOmega = Omega - R^T Rd Omega_d
//   f = -(-kx ex - kv ev - m g e3 + m xd'') . R e3
//   M = -kR eR - kOmega eOmega + Omega x J Omega - J (hat(Omega) R^T Rd Omega_d - R^T Rd Omega_d')
//   b3d = -(-kx ex - kv ev - m g e3 + m xd'') / |...|,  b2d = b3d x b1d / |b3d x b1d|,
//   Rd = [b2d x b3d, b2d, b3d]
// vtolkit (2.30): z up, m x'' = Tz R ez - m g Ez (+ R E tau, which this law does not model).
// With F = diag(1, -1, -1) (a half turn about x, F = F^T = F^-1, det F = 1) the paper's
// quantities are x_L = F x, R_L = F R F, Omega_L = F Omega, M_L = F M, J_L = F J F (= J for a
// principal J), and then f = Tz, eR_L = F eR, eOmega_L = F eOmega. Substituting, the law keeps
// its form except for the force it aligns the thrust axis with:
//   Fd = -kx ex - kv ev + m g Ez + m xd''                 (the paper's -(...), mapped by F)
//   Tz = Fd . R ez,  rd3 = Fd / |Fd|,  rd2 = rd3 x b1d / |rd3 x b1d|,  rd1 = rd2 x rd3
//   tau = -kR eR - kOmega eOmega + Omega x J Omega - J (hat(Omega) R^T Rd Omega_d - R^T Rd Omega_d')
// with eR, eOmega, Psi = 1/2 tr(I - Rd^T R) as printed. b1d = (cos yaw_d, sin yaw_d, 0).
//
// Omega_d, Omega_d' (hat(Omega_d) = Rd^T Rd'): `DesiredRates::compute` differentiates Rd along the
// closed loop of the model the law assumes (no E tau, no drag): Fd' needs x'' = (Tz/m) R ez - g Ez
// and the reference's jerk, Fd'' the derivative of that and the reference's snap (ReferenceJet).
// Then J eOmega' = -kR eR - kOmega eOmega exactly on that model, and V = 1/2 eOmega.J eOmega +
// kR Psi has V' = -kOmega |eOmega|^2 (the paper's attitude analysis, tested). `neglect` sets both
// to zero, as simple implementations do; that is exact only when Rd is constant.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/control/reference_trajectory.hpp"
#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec3.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

enum class DesiredRates {
  compute,  ///< Omega_d, Omega_d' from the reference's jerk and snap along the model
  neglect   ///< Omega_d = Omega_d' = 0
};

/// The inverse of skew on the antisymmetric part: vee(m) = a for m = skew(a); for any m it returns
/// the a of (m - m^T)/2, so a product that is antisymmetric only up to rounding reads consistently.
template <class S>
Vec3<S> vee(const Mat3<S>& m) noexcept {
  return Vec3<S>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * S(0.5);
}

/// The gains of the paper, in its units: kx [N/m], kv [N s/m], kR [N m], kOmega [N m s].
template <class S>
struct GeometricSe3Gains {
  S kx = S(16), kv = S(5.6), kR = S(8.81), kOmega = S(2.54);  ///< the paper's example (m = 4.34 kg)
};

/// u / |u| and its first two time derivatives for u(t) with derivatives du, ddu.
template <class S>
struct UnitJet {
  Vec3<S> u = Vec3<S>::Zero(), du = Vec3<S>::Zero(), ddu = Vec3<S>::Zero();
};
template <class S>
UnitJet<S> unit_jet(const Vec3<S>& v, const Vec3<S>& dv, const Vec3<S>& ddv) noexcept {
  using std::sqrt;
  UnitJet<S> j;
  const S n = sqrt(v.squaredNorm());
  j.u = v / n;
  const S dn = j.u.dot(dv);                          // |v|' = u . v'
  j.du = (dv - j.u * dn) / n;                        // u' = (v' - u |v|') / |v|
  const S ddn = j.du.dot(dv) + j.u.dot(ddv);         // |v|''
  j.ddu = (ddv - j.du * (S(2) * dn) - j.u * ddn) / n;
  return j;
}

/// The attitude errors of the paper at R, Rd, Omega, Omega_d.
template <class S>
struct Se3AttitudeErrors {
  Vec3<S> e_R = Vec3<S>::Zero();      ///< 1/2 vee(Rd^T R - R^T Rd)
  Vec3<S> e_Omega = Vec3<S>::Zero();  ///< Omega - R^T Rd Omega_d [rad/s]
  S psi{0};                           ///< Psi = 1/2 tr(I - Rd^T R) in [0, 2]
};
template <class S>
Se3AttitudeErrors<S> se3_attitude_errors(const Mat3<S>& R, const Mat3<S>& Rd, const Vec3<S>& omega,
                                         const Vec3<S>& omega_d) noexcept {
  Se3AttitudeErrors<S> e;
  const Mat3<S> RdtR = Rd.transpose() * R;
  e.e_R = vee(Mat3<S>(RdtR - RdtR.transpose())) * S(0.5);
  e.e_Omega = omega - RdtR.transpose() * omega_d;
  e.psi = S(0.5) * (S(3) - RdtR.trace());
  return e;
}

template <class S>
struct GeometricSe3Output {
  Vtol6Input<S> input;                  ///< Tz = f [N], tau = M [N m]
  Mat3<S> Rd = Mat3<S>::Identity();     ///< desired attitude
  Vec3<S> omega_d = Vec3<S>::Zero();    ///< [rad/s]
  Vec3<S> omega_d_dot = Vec3<S>::Zero();  ///< [rad/s^2]
  Vec3<S> force_d = Vec3<S>::Zero();    ///< Fd [N]
  Se3AttitudeErrors<S> errors;
  NoMemory<S> memory_rate{};
  bool singular{false};  ///< Fd = 0 or rd3 parallel to b1d: Rd undefined
  Vtol6Input<S> plant_input() const noexcept { return input; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(input.thrust) && isfinite(input.torque.x()) && isfinite(input.torque.y()) &&
           isfinite(input.torque.z());
  }
};

template <class S>
struct GeometricSe3Controller {
  using Scalar = S;
  using Memory = NoMemory<S>;
  using Output = GeometricSe3Output<S>;

  S mass{1};                                           ///< m [kg] assumed
  S gravity = S(9.81);                                 ///< g [m/s^2]
  Vec3<S> inertia = Vec3<S>(S(1), S(1), S(1));         ///< principal J [kg m^2]
  GeometricSe3Gains<S> gains;
  ReferenceTrajectory<S> reference;                    ///< xd(t) of the CG
  S yaw{0};                                            ///< b1d = (cos yaw, sin yaw, 0) [rad]
  DesiredRates desired_rates = DesiredRates::compute;

  // the Controller interface (sim/concepts.hpp) on the rigid-body plants
  Memory initial_memory(S /*t*/, const RigidBodyKinematics<S>&) const noexcept { return {}; }
  Output compute(S t, const RigidBodyKinematics<S>& k, const Memory&) const noexcept { return compute(t, k.state, k.R); }
  PointReference<S> reference_point(S t) const noexcept {
    const ReferenceJet<S> j = reference.jet(t);
    return {j.p, j.v};
  }
  std::array<S, 1> switching(S t, const RigidBodyKinematics<S>&, const Memory&) const noexcept {
    return {reference.switching(t)};
  }

  Output compute(S t, const RigidBodyState<S>& s, const Mat3<S>& R) const noexcept {
    using std::cos;
    using std::sin;
    using std::sqrt;
    Output out;
    const ReferenceJet<S> ref = reference.jet(t);
    const Vec3<S> ex = s.position - ref.p, ev = s.velocity - ref.v;
    const Vec3<S> ez = unit_z<S>();
    const Vec3<S> r3 = R.col(2);
    const Vec3<S>& w = s.body_rate;
    Vec3<S> Fd = -gains.kx * ex - gains.kv * ev + ref.a * mass;  // z-up form of the paper's -(...)
    Fd.z() += mass * gravity;
    out.force_d = Fd;
    const S f = Fd.dot(r3);  // f = -(...) . R e3 (paper), mapped
    out.input.thrust = f;
    const Vec3<S> b1d(cos(yaw), sin(yaw), S(0));
    const S nF = sqrt(Fd.squaredNorm());
    const Vec3<S> c0 = cross(Vec3<S>(Fd / nF), b1d);
    if (!(nF > S(1e-6) * mass * gravity) || !(sqrt(c0.squaredNorm()) > S(1e-6))) {
      out.singular = true;  // Rd undefined; hold the attitude (finite, flagged)
      out.Rd = R;
      out.input.torque = -gains.kOmega * w + cross(w, Vec3<S>(inertia.cwiseProduct(w)));
      return out;
    }
    Vec3<S> dFd = Vec3<S>::Zero(), ddFd = Vec3<S>::Zero();
    const Vec3<S> dr3 = R * cross(w, ez);  // R hat(Omega) e_z
    if (desired_rates == DesiredRates::compute) {
      Vec3<S> acc = r3 * (f / mass);  // x'' of the model the law assumes
      acc.z() -= gravity;
      const Vec3<S> dev = acc - ref.a;
      dFd = -gains.kx * ev - gains.kv * dev + ref.j * mass;
      const S df = dFd.dot(r3) + Fd.dot(dr3);
      const Vec3<S> jerk = (r3 * df + dr3 * f) / mass;
      const Vec3<S> ddev = jerk - ref.j;
      ddFd = -gains.kx * dev - gains.kv * ddev + ref.s * mass;
    }
    const UnitJet<S> b3 = unit_jet(Fd, dFd, ddFd);
    const UnitJet<S> b2 = unit_jet(cross(b3.u, b1d), cross(b3.du, b1d), cross(b3.ddu, b1d));  // b1d constant
    const Vec3<S> b1 = cross(b2.u, b3.u);
    const Vec3<S> db1 = cross(b2.du, b3.u) + cross(b2.u, b3.du);
    const Vec3<S> ddb1 = cross(b2.ddu, b3.u) + cross(b2.du, b3.du) * S(2) + cross(b2.u, b3.ddu);
    Mat3<S> Rd, dRd, ddRd;
    Rd << b1, b2.u, b3.u;
    dRd << db1, b2.du, b3.du;
    ddRd << ddb1, b2.ddu, b3.ddu;
    out.Rd = Rd;
    if (desired_rates == DesiredRates::compute) {
      out.omega_d = vee(Mat3<S>(Rd.transpose() * dRd));       // hat(Omega_d) = Rd^T Rd'
      out.omega_d_dot = vee(Mat3<S>(Rd.transpose() * ddRd));  // Rd'^T Rd' is symmetric: vee drops it
    }
    out.errors = se3_attitude_errors(R, Rd, w, out.omega_d);
    const Mat3<S> RtRd = R.transpose() * Rd;
    const Vec3<S> Jw = inertia.cwiseProduct(w);
    const Vec3<S> inner = cross(w, Vec3<S>(RtRd * out.omega_d)) - RtRd * out.omega_d_dot;
    out.input.torque = -gains.kR * out.errors.e_R - gains.kOmega * out.errors.e_Omega + cross(w, Jw) -
                       inertia.cwiseProduct(inner);  // M of the paper
    return out;
  }
};

}  // namespace vtolkit
