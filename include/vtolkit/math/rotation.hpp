// Attitude of the 6DOF vehicle (thesis section 2.4.1): the roll-pitch-yaw angle set applied in the
// order roll phi, pitch theta, yaw psi (2.27), its velocity Jacobian T(eta) (2.29), and the unit
// quaternion the plant integrates instead (no singularity).
//
// Frames: E inertial (Ex, Ey, Ez; Ez up, gravity -g Ez), B body (ex, ey, ez; ez the primary thrust
// axis). R : B -> E maps body components to inertial ones; its columns r1, r2, r3 are ex, ey, ez in
// E. Omega = (wx, wy, wz) is the angular velocity of B in E expressed in B, so R' = R skew(Omega).
//
//   R(eta) = Rx(phi) Ry(theta) Rz(psi)                                             (2.27)
//          = [ ct cp            -ct sp             st     ]
//            [ st sf cp + cf sp  cf cp - st sf sp  -ct sf ]     (c = cos, s = sin; f = phi,
//            [ -st cf cp + sf sp cp sf + st cf sp   ct cf ]      t = theta, p = psi)
//   eta' = T(eta) Omega,  T = (1/ct) [ cp  -sp  0 ; sp ct  cp ct  0 ; -cp st  sp st  ct ]   (2.28)-(2.29)
//
// Derivation of (2.29) (checked correct: docs/thesis-errata.md#2.29): Omega = phi' (RyRz)^T ex +
// theta' Rz^T ey + psi' ez = W(eta) eta' with W = [cp ct, sp, 0; -sp ct, cp, 0; st, 0, 1]; T = W^-1,
// det W = ct. Rows 1-2 of T have a zero third column: phi' and theta' do not depend on wz, and
// r3 = R ez = (st, -ct sf, ct cf) does not depend on psi (the reason for this angle set).
//
// Singularity: T(eta) is undefined at pitch theta = +-pi/2 (cos theta = 0), where roll and yaw
// rotate about the same axis (gimbal lock). `euler_rates` reports it; `euler_from_rotation` returns
// yaw = 0 and the combined angle as roll there. The plant never uses T: it integrates a quaternion.
#pragma once

#include <cmath>
#include <type_traits>

#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

/// Roll-pitch-yaw angles eta = (phi, theta, psi) of (2.27) [rad].
template <class S>
struct EulerAngles {
  S roll{0};   ///< phi, about the x axis (applied first)
  S pitch{0};  ///< theta, about the y axis; T(eta) is singular at +-pi/2
  S yaw{0};    ///< psi, about the z axis (applied last)
};

/// |cos theta| below which T(eta) (2.29) is treated as singular.
template <class S>
S default_pitch_tolerance() noexcept {
  if constexpr (std::is_same_v<S, float>) return S(1e-5f);
  else return S(1e-9);
}

template <class S>
Mat3<S> rotation_x(S a) noexcept {  // Rx of (2.27)
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> m;
  m << S(1), S(0), S(0), S(0), c, -s, S(0), s, c;
  return m;
}
template <class S>
Mat3<S> rotation_y(S a) noexcept {  // Ry of (2.27)
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> m;
  m << c, S(0), s, S(0), S(1), S(0), -s, S(0), c;
  return m;
}
template <class S>
Mat3<S> rotation_z(S a) noexcept {  // Rz of (2.27)
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> m;
  m << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
  return m;
}

/// R(eta) = Rx(phi) Ry(theta) Rz(psi), in closed form (2.27).
template <class S>
Mat3<S> rotation_from_euler(const EulerAngles<S>& e) noexcept {
  using std::cos;
  using std::sin;
  const S cf = cos(e.roll), sf = sin(e.roll), ct = cos(e.pitch), st = sin(e.pitch);
  const S cp = cos(e.yaw), sp = sin(e.yaw);
  Mat3<S> r;
  r << ct * cp, -ct * sp, st,                                  // (2.27)
      st * sf * cp + cf * sp, cf * cp - st * sf * sp, -ct * sf,  // (2.27)
      -st * cf * cp + sf * sp, cp * sf + st * cf * sp, ct * cf;  // (2.27)
  return r;
}

/// The thrust axis r3 = R(eta) ez = (sin theta, -cos theta sin phi, cos theta cos phi): third
/// column of (2.27), independent of yaw.
template <class S>
Vec3<S> thrust_axis(const EulerAngles<S>& e) noexcept {
  using std::cos;
  using std::sin;
  const S ct = cos(e.pitch);
  return Vec3<S>(sin(e.pitch), -ct * sin(e.roll), ct * cos(e.roll));  // (2.27)
}

/// Angles of a rotation matrix, inverting (2.27): phi = atan2(-R23, R33), theta = atan2(R13,
/// sqrt(R23^2 + R33^2)) in [-pi/2, pi/2], psi = atan2(-R12, R11). At the pitch singularity
/// (|cos theta| <= tol) only phi +- psi is defined: psi = 0 and phi = atan2(R32, R22) are returned.
template <class S>
EulerAngles<S> euler_from_rotation(const Mat3<S>& r, S tol = default_pitch_tolerance<S>()) noexcept {
  using std::atan2;
  using std::sqrt;
  EulerAngles<S> e;
  const S ct = sqrt(r(1, 2) * r(1, 2) + r(2, 2) * r(2, 2));  // |cos theta|
  e.pitch = atan2(r(0, 2), ct);
  if (ct > tol) {
    e.roll = atan2(S(-r(1, 2)), r(2, 2));
    e.yaw = atan2(S(-r(0, 1)), r(0, 0));
  } else {
    e.roll = atan2(r(2, 1), r(1, 1));
    e.yaw = S(0);
  }
  return e;
}

/// The velocity Jacobian T(eta) of (2.29), eta' = T(eta) Omega. Not finite at cos theta = 0: check
/// `pitch_singular` (or use `euler_rates`) first.
template <class S>
Mat3<S> velocity_jacobian(const EulerAngles<S>& e) noexcept {
  using std::cos;
  using std::sin;
  const S ct = cos(e.pitch), st = sin(e.pitch), cp = cos(e.yaw), sp = sin(e.yaw);
  const S k = S(1) / ct;
  Mat3<S> t;
  t << k * cp, -k * sp, S(0),         // (2.29)
      sp, cp, S(0),                   // (2.29): (1/ct) sp ct, (1/ct) cp ct
      -k * cp * st, k * sp * st, S(1);  // (2.29): (1/ct)(-cp st), (1/ct) sp st, (1/ct) ct
  return t;
}

/// Inverse of (2.29): Omega = W(eta) eta', defined for every eta.
template <class S>
Mat3<S> velocity_jacobian_inverse(const EulerAngles<S>& e) noexcept {
  using std::cos;
  using std::sin;
  const S ct = cos(e.pitch), st = sin(e.pitch), cp = cos(e.yaw), sp = sin(e.yaw);
  Mat3<S> w;
  w << cp * ct, sp, S(0), -sp * ct, cp, S(0), st, S(0), S(1);
  return w;
}

/// Whether T(eta) (2.29) is singular (|cos theta| <= tol): the pitch +-pi/2 gimbal lock.
template <class S>
bool pitch_singular(const EulerAngles<S>& e, S tol = default_pitch_tolerance<S>()) noexcept {
  using std::abs;
  using std::cos;
  return !(abs(cos(e.pitch)) > tol);
}

template <class S>
struct EulerRates {
  EulerAngles<S> rates;   ///< (phi', theta', psi') [rad/s]
  bool singular{false};   ///< pitch at +-pi/2: rates not finite
};

/// eta' = T(eta) Omega (2.28), with the pitch singularity reported.
template <class S>
EulerRates<S> euler_rates(const EulerAngles<S>& e, const Vec3<S>& omega,
                          S tol = default_pitch_tolerance<S>()) noexcept {
  EulerRates<S> out;
  out.singular = pitch_singular(e, tol);
  const Vec3<S> d = velocity_jacobian(e) * omega;  // (2.28)
  out.rates = {d.x(), d.y(), d.z()};
  return out;
}

// ---- unit quaternion ---------------------------------------------------------------------------

/// Attitude quaternion q = (w, x, y, z) (Hamilton convention, active rotation B -> E).
template <class S>
struct Quaternion {
  S w{1}, x{0}, y{0}, z{0};
  S squared_norm() const noexcept { return w * w + x * x + y * y + z * z; }
};

/// Hamilton product a (x) b.
template <class S>
Quaternion<S> operator*(const Quaternion<S>& a, const Quaternion<S>& b) noexcept {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

/// The conjugate (w, -x, -y, -z): the inverse of a unit quaternion.
template <class S>
Quaternion<S> conjugate(const Quaternion<S>& q) noexcept {
  return {q.w, -q.x, -q.y, -q.z};
}

/// q / |q| (re-normalisation).
template <class S>
Quaternion<S> normalised(const Quaternion<S>& q) noexcept {
  using std::sqrt;
  const S k = S(1) / sqrt(q.squared_norm());
  return {q.w * k, q.x * k, q.y * k, q.z * k};
}

/// Rotation by `angle` about a unit `axis`.
template <class S>
Quaternion<S> quaternion_from_axis_angle(const Vec3<S>& axis, S angle) noexcept {
  using std::cos;
  using std::sin;
  const S h = angle / S(2), s = sin(h);
  return {cos(h), axis.x() * s, axis.y() * s, axis.z() * s};
}

/// The quaternion of R(eta) = Rx(phi) Ry(theta) Rz(psi) (2.27): q = qx(phi) qy(theta) qz(psi).
template <class S>
Quaternion<S> quaternion_from_euler(const EulerAngles<S>& e) noexcept {
  using std::cos;
  using std::sin;
  const Quaternion<S> qx{cos(e.roll / S(2)), sin(e.roll / S(2)), S(0), S(0)};
  const Quaternion<S> qy{cos(e.pitch / S(2)), S(0), sin(e.pitch / S(2)), S(0)};
  const Quaternion<S> qz{cos(e.yaw / S(2)), S(0), S(0), sin(e.yaw / S(2))};
  return qx * qy * qz;  // (2.27)
}

/// R : B -> E of q, normalising on the fly (R(q) = R(q/|q|) for any q != 0), so that a drift of
/// |q| in integration never reaches the dynamics.
template <class S>
Mat3<S> rotation_matrix(const Quaternion<S>& q) noexcept {
  const S s = S(2) / q.squared_norm();
  const S xx = q.x * q.x * s, yy = q.y * q.y * s, zz = q.z * q.z * s;
  const S xy = q.x * q.y * s, xz = q.x * q.z * s, yz = q.y * q.z * s;
  const S wx = q.w * q.x * s, wy = q.w * q.y * s, wz = q.w * q.z * s;
  Mat3<S> r;
  r << S(1) - yy - zz, xy - wz, xz + wy,  //
      xy + wz, S(1) - xx - zz, yz - wx,   //
      xz - wy, yz + wx, S(1) - xx - yy;
  return r;
}

/// Angles (2.27) of a quaternion.
template <class S>
EulerAngles<S> euler_from_quaternion(const Quaternion<S>& q, S tol = default_pitch_tolerance<S>()) noexcept {
  return euler_from_rotation(rotation_matrix(q), tol);
}

/// Quaternion kinematics q' = 1/2 q (x) (0, Omega) (Omega in the body frame, matching
/// R' = R skew(Omega) of section 2.4.1), plus the re-normalisation term k (1 - |q|^2) q, which
/// leaves the unit sphere invariant and pulls an integrated q back onto it at rate 2k [1/s]
/// (k = 0: the plain kinematics, whose exact flow conserves |q|).
template <class S>
Quaternion<S> quaternion_derivative(const Quaternion<S>& q, const Vec3<S>& omega,
                                    S k = S(0)) noexcept {
  const S h = S(1) / S(2);
  const S wx = omega.x(), wy = omega.y(), wz = omega.z();
  const S c = k * (S(1) - q.squared_norm());
  return {-h * (q.x * wx + q.y * wy + q.z * wz) + c * q.w, h * (q.w * wx + q.y * wz - q.z * wy) + c * q.x,
          h * (q.w * wy + q.z * wx - q.x * wz) + c * q.y, h * (q.w * wz + q.x * wy - q.y * wx) + c * q.z};
}

}  // namespace vtolkit
