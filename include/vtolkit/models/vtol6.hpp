// General 6DOF VTOL rigid body (thesis section 2.4.2, eq. 2.30), with principal inertia (2.35)
// and the input-coupling matrix E (2.36)-(2.38).
//
//   x' = v
//   m v' = Tz R ez - m g Ez + R E tau          (2.30; the printed text drops the m of the weight)
//   R'   = R skew(Omega)                       (integrated as a unit quaternion; eta' = T(eta) Omega)
//   I Omega' = tau - Omega x I Omega           (2.30), I = diag(Ixx, Iyy, Izz) (2.35)
//
// Inputs: primary thrust Tz [N] along the body z axis and the control torque tau [N m] (body frame).
// E [1/m] maps the torque to the body force it brings with it (the "body force" E tau, Fig. 2.4).
//
// Coupling matrix. A torque made by a lateral force Fc = (Fcx, Fcy, 0) (body frame) applied at a
// point a distance l from the CG on the body z axis is tau = p x Fc. The symmetric vehicle (2.43)
// has tau_x = l Ty, tau_y = -l Tx, which is p = -l ez: the force acts *below* the CG, so
// tau = -l ez x Fc. (The printed (2.36) tau = l ez x Fc, a force above the CG, contradicts (2.38)
// and (2.43); docs/thesis-errata.md#2.36.) Solving Fc = E tau (2.37) gives
//   E = [0 -1/l 0; 1/l 0 0; 0 0 0]             (2.38), consistent with (2.43)
// `coupling_matrix(l)` returns it; l < 0 models the force above the CG (the convention of (2.36)).
#pragma once

#include <cmath>

#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

/// E of (2.38) for a lateral control force applied a distance l *below* the CG (l > 0, the
/// convention of (2.43)); l = 0 means no coupling (E = 0).
template <class S>
Mat3<S> coupling_matrix(S l) noexcept {
  Mat3<S> e = Mat3<S>::Zero();
  if (l != S(0)) {
    e(0, 1) = S(-1) / l;  // (2.38)
    e(1, 0) = S(1) / l;   // (2.38)
  }
  return e;
}

template <class S>
struct Vtol6Params {
  S mass{1};                                          ///< m [kg]
  S gravity = S(9.81);                                  ///< g [m/s^2]
  Vec3<S> inertia = Vec3<S>(S(1), S(1), S(1));        ///< (Ixx, Iyy, Izz) [kg m^2], principal (2.35)
  Mat3<S> coupling = Mat3<S>::Zero();                 ///< E [1/m]: body force E tau (2.37)
  S quaternion_gain{1};  ///< k [1/s] of the re-normalisation term of the attitude kinematics
};

/// Plant state at the centre of gravity: x, v (inertial frame), attitude q (B -> E), Omega (body).
template <class S>
struct RigidBodyState {
  Vec3<S> position = Vec3<S>::Zero();   ///< x [m]
  Vec3<S> velocity = Vec3<S>::Zero();   ///< v = x' [m/s]
  Quaternion<S> attitude{};             ///< q, |q| = 1
  Vec3<S> body_rate = Vec3<S>::Zero();  ///< Omega = (wx, wy, wz) [rad/s]
  static constexpr int size = 13;

  /// Layout: x(3), v(3), q = (w, x, y, z), Omega(3).
  template <class It>
  void write(It it) const noexcept {
    for (int i = 0; i < 3; ++i) it[i] = position[i];
    for (int i = 0; i < 3; ++i) it[3 + i] = velocity[i];
    it[6] = attitude.w;
    it[7] = attitude.x;
    it[8] = attitude.y;
    it[9] = attitude.z;
    for (int i = 0; i < 3; ++i) it[10 + i] = body_rate[i];
  }
  template <class It>
  static RigidBodyState read(It it) noexcept {
    RigidBodyState s;
    s.position = Vec3<S>(it[0], it[1], it[2]);
    s.velocity = Vec3<S>(it[3], it[4], it[5]);
    s.attitude = {it[6], it[7], it[8], it[9]};
    s.body_rate = Vec3<S>(it[10], it[11], it[12]);
    return s;
  }
};

/// The state with its rotation matrix R(q), computed once per right-hand side for the controller,
/// the plant and the metrics.
template <class S>
struct RigidBodyKinematics {
  RigidBodyState<S> state;
  Mat3<S> R = Mat3<S>::Identity();
};
template <class S>
RigidBodyKinematics<S> rigid_body_kinematics(const RigidBodyState<S>& x) noexcept {
  return {x, rotation_matrix(x.attitude)};
}

/// A point reference in space (position and velocity, inertial frame [m], [m/s]): what the plant's
/// metrics measure the vehicle against.
template <class S>
struct PointReference {
  Vec3<S> p = Vec3<S>::Zero();
  Vec3<S> v = Vec3<S>::Zero();
};

/// The same with the attitude as the angle set of (2.27): the state X of (2.30) as printed.
template <class S>
struct EulerRigidBodyState {
  Vec3<S> position = Vec3<S>::Zero();
  Vec3<S> velocity = Vec3<S>::Zero();
  EulerAngles<S> attitude{};
  Vec3<S> body_rate = Vec3<S>::Zero();
};

/// Inputs of (2.30): primary thrust Tz [N] and control torque tau [N m] (body frame).
template <class S>
struct Vtol6Input {
  S thrust{0};
  Vec3<S> torque = Vec3<S>::Zero();
};

template <class S>
struct Vtol6 {
  using Scalar = S;
  using Params = Vtol6Params<S>;
  using State = RigidBodyState<S>;
  using Input = Vtol6Input<S>;

  Params params;

  /// Translational acceleration v' of (2.30) at attitude R:
  /// (Tz R ez + R E tau) / m - g Ez (the weight is m g Ez).
  Vec3<S> acceleration(const Mat3<S>& r, const Input& u) const noexcept {
    const Vec3<S> body_force = params.coupling * u.torque + unit_z<S>() * u.thrust;  // Tz ez + E tau
    Vec3<S> a = r * body_force / params.mass;                                        // (2.30)
    a.z() -= params.gravity;                                                         // (2.30)
    return a;
  }

  /// Angular acceleration Omega' = I^-1 (tau - Omega x I Omega) (2.30), I diagonal (2.35).
  Vec3<S> angular_acceleration(const Vec3<S>& w, const Vec3<S>& tau) const noexcept {
    const Vec3<S>& i = params.inertia;
    return Vec3<S>((tau.x() - (i.z() - i.y()) * w.y() * w.z()) / i.x(),   // (2.30)
                   (tau.y() - (i.x() - i.z()) * w.z() * w.x()) / i.y(),   // (2.30)
                   (tau.z() - (i.y() - i.x()) * w.x() * w.y()) / i.z());  // (2.30)
  }

  /// Time derivative of the state, eq. (2.30), with the attitude as a quaternion.
  State derivative(const State& s, const Input& u) const noexcept {
    return derivative(s, u, rotation_matrix(s.attitude));
  }
  /// The same with R(q) supplied by a caller that already has it.
  State derivative(const State& s, const Input& u, const Mat3<S>& r) const noexcept {
    State d;
    d.position = s.velocity;                                                          // (2.30)
    d.velocity = acceleration(r, u);                                                  // (2.30)
    d.attitude = quaternion_derivative(s.attitude, s.body_rate, params.quaternion_gain);
    d.body_rate = angular_acceleration(s.body_rate, u.torque);                        // (2.30)
    return d;
  }

  /// (2.30) as printed, with eta' = T(eta) Omega (2.28): not defined at pitch +-pi/2.
  EulerRigidBodyState<S> euler_derivative(const EulerRigidBodyState<S>& s, const Input& u) const noexcept {
    EulerRigidBodyState<S> d;
    d.position = s.velocity;
    d.velocity = acceleration(rotation_from_euler(s.attitude), u);
    const Vec3<S> eta_dot = velocity_jacobian(s.attitude) * s.body_rate;  // (2.28)
    d.attitude = {eta_dot.x(), eta_dot.y(), eta_dot.z()};
    d.body_rate = angular_acceleration(s.body_rate, u.torque);
    return d;
  }

  /// Mechanical energy 1/2 m |v|^2 + 1/2 Omega^T I Omega + m g z [J]: constant for zero input.
  S energy(const State& s) const noexcept {
    const Vec3<S>& i = params.inertia;
    const Vec3<S>& w = s.body_rate;
    return S(0.5) * params.mass * s.velocity.squaredNorm() +
           S(0.5) * (i.x() * w.x() * w.x() + i.y() * w.y() * w.y() + i.z() * w.z() * w.z()) +
           params.mass * params.gravity * s.position.z();
  }

  /// Angular momentum about the CG in the inertial frame, R I Omega [kg m^2/s]: constant for zero
  /// input (gravity acts at the CG).
  Vec3<S> angular_momentum(const State& s) const noexcept {
    return rotation_matrix(s.attitude) * params.inertia.cwiseProduct(s.body_rate);
  }
};

/// Quaternion state of an angle-set state.
template <class S>
RigidBodyState<S> to_quaternion_state(const EulerRigidBodyState<S>& e) noexcept {
  RigidBodyState<S> s;
  s.position = e.position;
  s.velocity = e.velocity;
  s.attitude = quaternion_from_euler(e.attitude);
  s.body_rate = e.body_rate;
  return s;
}

}  // namespace vtolkit
