// The symmetric VTOL vehicle (thesis section 2.4.3, eqs. 2.43-2.48): a ducted-fan vehicle with an
// axis of symmetry along the primary thrust (Ixx = Iyy), lateral control thrusts Tx, Ty acting a
// distance l below the CG, and a yaw torque tau_z.
//
//   x' = v
//   m v' = R (Tz ez + Tx ex + Ty ey) - m g Ez                                        (2.43)
//   I Omega' = -Omega x I Omega + l Ty ex - l Tx ey + tau_z ez,  I = diag(Ixx, Ixx, Izz)  (2.43)
//
// As a general vehicle (2.30): tau = (l Ty, -l Tx, tau_z), Fc = E tau = (Tx, Ty, 0) with E of (2.38).
// (2.44) prints E with the wrong sign in its first row and tau_x for tau_z; docs/thesis-errata.md#2.44.
//
// Control point (2.46): lambda = x + c r3, sigma = v + R (Omega x c ez), r3 = R ez, the point a
// distance c ahead of the CG on the thrust axis. With r3'' = R(Omega' x ez + Omega x (Omega x ez)):
//   m lambda'' = R [ (Tx + m c wy') ex + (Ty - m c wx') ey ] + (Tz - m c (wx^2 + wy^2)) r3 - m g Ez
//                + m c wz R (wx ex + wy ey)
// and Ixx wy' = -l Tx + (Izz - Ixx) wx wz, Ixx wx' = l Ty - (Izz - Ixx) wy wz, so with
//   c = Ixx / (m l)                                                                     (2.47)
// the lateral thrusts drop out and
//   m sigma' = T_bar r3 - m g Ez + m c (Izz/Ixx) wz (wx r1 + wy r2),
//   T_bar = Tz - m c (wx^2 + wy^2)                      (2.47)-(2.48); the printed text drops the m
// The last term vanishes for wz = 0, which the yaw decoupling (2.45) keeps: wz' = tau_z / Izz, with
// tau_z = -k wz. Then m sigma' = T_bar r3 - m g Ez (2.48): a pure-feedback (triangular) form.
#pragma once

#include <cmath>

#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec3.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

template <class S>
struct SymmetricVtolParams {
  S mass{1};           ///< m [kg]
  S gravity = S(9.81);   ///< g [m/s^2]
  S Ixx{1};            ///< Ixx = Iyy [kg m^2]
  S Izz{1};            ///< [kg m^2]
  S eccentricity{1};   ///< l [m]: Tx, Ty act a distance l below the CG (l > 0)
  S quaternion_gain{1};  ///< [1/s] re-normalisation of the attitude kinematics
};

/// Inputs of (2.43): lateral thrusts Tx, Ty [N], primary thrust Tz [N], yaw torque tau_z [N m].
template <class S>
struct SymmetricVtolInput {
  S Tx{0}, Ty{0}, Tz{0}, tau_z{0};
};

template <class S>
struct SymmetricVtol {
  using Scalar = S;
  using Params = SymmetricVtolParams<S>;
  using State = RigidBodyState<S>;
  using Input = SymmetricVtolInput<S>;

  Params params;

  /// Time derivative of the state, eq. (2.43) as printed (quaternion attitude).
  State derivative(const State& s, const Input& u) const noexcept {
    const Mat3<S> r = rotation_matrix(s.attitude);
    const S m = params.mass, l = params.eccentricity, ixx = params.Ixx, izz = params.Izz;
    const Vec3<S>& w = s.body_rate;
    State d;
    d.position = s.velocity;                                                   // (2.43)
    d.velocity = r * Vec3<S>(u.Tx, u.Ty, u.Tz) / m;                            // (2.43)
    d.velocity.z() -= params.gravity;                                          // (2.43)
    d.attitude = quaternion_derivative(s.attitude, w, params.quaternion_gain);
    // Omega x I Omega = ((Izz - Ixx) wy wz, (Ixx - Izz) wx wz, 0)                (2.45)
    d.body_rate = Vec3<S>((l * u.Ty - (izz - ixx) * w.y() * w.z()) / ixx,      // (2.43)
                          (-l * u.Tx - (ixx - izz) * w.x() * w.z()) / ixx,     // (2.43)
                          u.tau_z / izz);                                      // (2.43), (2.45)
    return d;
  }
};

/// The general-vehicle parameters (2.30) of a symmetric vehicle: I = diag(Ixx, Ixx, Izz) and
/// E = coupling_matrix(l) of (2.38) (2.44, corrected).
template <class S>
Vtol6Params<S> general_params(const SymmetricVtolParams<S>& p) noexcept {
  Vtol6Params<S> g;
  g.mass = p.mass;
  g.gravity = p.gravity;
  g.inertia = Vec3<S>(p.Ixx, p.Ixx, p.Izz);             // (2.44)
  g.coupling = coupling_matrix(p.eccentricity);          // (2.44) corrected = (2.38)
  g.quaternion_gain = p.quaternion_gain;
  return g;
}

/// General inputs of symmetric ones: tau = (l Ty, -l Tx, tau_z) (2.44, corrected), Tz unchanged.
template <class S>
Vtol6Input<S> general_input(const SymmetricVtolInput<S>& u, S l) noexcept {
  Vtol6Input<S> g;
  g.thrust = u.Tz;
  g.torque = Vec3<S>(l * u.Ty, -l * u.Tx, u.tau_z);  // (2.44)
  return g;
}

/// The inverse: Tx = -tau_y / l, Ty = tau_x / l (so that (Tx, Ty, 0) = E tau, (2.37)).
template <class S>
SymmetricVtolInput<S> symmetric_input(const Vtol6Input<S>& u, S l) noexcept {
  return {-u.torque.y() / l, u.torque.x() / l, u.thrust, u.torque.z()};
}

// ---- control point (2.46)-(2.48) ----------------------------------------------------------------

/// Offset of the control point along the thrust axis, c = Ixx / (m l) (2.47).
template <class S>
S control_point_offset(const SymmetricVtolParams<S>& p) noexcept {
  return p.Ixx / (p.mass * p.eccentricity);
}

/// Position and velocity of the control point (inertial frame).
template <class S>
struct ControlPoint6 {
  Vec3<S> lambda = Vec3<S>::Zero();  ///< lambda = x + c r3 [m]
  Vec3<S> sigma = Vec3<S>::Zero();   ///< sigma = lambda' [m/s]
};

/// R (Omega x ez) = wy r1 - wx r2: the velocity of the tip of r3.
template <class S>
Vec3<S> thrust_axis_rate(const Mat3<S>& r, const Vec3<S>& w) noexcept {
  return r.col(0) * w.y() - r.col(1) * w.x();
}

/// CG state -> control point (2.46), given R(q).
template <class S>
ControlPoint6<S> to_control_point(const RigidBodyState<S>& s, S c, const Mat3<S>& r) noexcept {
  ControlPoint6<S> p;
  p.lambda = s.position + r.col(2) * c;                         // (2.46)
  p.sigma = s.velocity + thrust_axis_rate(r, s.body_rate) * c;  // (2.46)
  return p;
}
template <class S>
ControlPoint6<S> to_control_point(const RigidBodyState<S>& s, S c) noexcept {
  return to_control_point(s, c, rotation_matrix(s.attitude));
}

/// The CG state of a vehicle whose control point is `p`, with attitude q and body rate Omega
/// (inverse of (2.46)).
template <class S>
RigidBodyState<S> cg_from_control_point(const ControlPoint6<S>& p, const Quaternion<S>& q,
                                        const Vec3<S>& w, S c) noexcept {
  const Mat3<S> r = rotation_matrix(q);
  RigidBodyState<S> s;
  s.position = p.lambda - r.col(2) * c;
  s.velocity = p.sigma - thrust_axis_rate(r, w) * c;
  s.attitude = q;
  s.body_rate = w;
  return s;
}

/// Control-point thrust T_bar = Tz - m c (wx^2 + wy^2) (2.47, with the m the text drops).
template <class S>
S control_point_thrust(S Tz, const Vec3<S>& w, S mass, S c) noexcept {
  return Tz - mass * c * (w.x() * w.x() + w.y() * w.y());  // (2.47) corrected
}

/// The physical thrust that realises a control-point thrust: Tz = T_bar + m c (wx^2 + wy^2).
template <class S>
S physical_thrust(S T_bar, const Vec3<S>& w, S mass, S c) noexcept {
  return T_bar + mass * c * (w.x() * w.x() + w.y() * w.y());
}

/// Control-point acceleration of the decoupled dynamics (2.48) with the yaw-rate term it assumes
/// away: sigma' = (T_bar/m) r3 - g Ez + c (Izz/Ixx) wz (wx r1 + wy r2). Tx, Ty do not appear.
template <class S>
Vec3<S> decoupled_acceleration(const SymmetricVtolParams<S>& p, const Mat3<S>& r, const Vec3<S>& w,
                               S T_bar) noexcept {
  const S c = control_point_offset(p);
  Vec3<S> a = r.col(2) * (T_bar / p.mass);                                        // (2.48)
  a.z() -= p.gravity;                                                              // (2.48)
  a += (r.col(0) * w.x() + r.col(1) * w.y()) * (c * (p.Izz / p.Ixx) * w.z());      // wz != 0
  return a;
}

/// Control-point acceleration of any 6DOF plant, straight from its derivative:
/// lambda'' = v' + c R (Omega' x ez + Omega x (Omega x ez)). Used to check (2.48).
template <class Plant, class S>
Vec3<S> control_point_acceleration(const Plant& plant, const RigidBodyState<S>& s,
                                   const typename Plant::Input& u, S c) noexcept {
  const Mat3<S> r = rotation_matrix(s.attitude);
  const RigidBodyState<S> d = plant.derivative(s, u);
  const Vec3<S>& w = s.body_rate;
  const Vec3<S> ez = unit_z<S>();
  const Vec3<S> body = cross(d.body_rate, ez) + cross(w, cross(w, ez));
  return d.velocity + r * body * c;
}

/// Yaw decoupling (2.45): tau_z = -k wz rejects any yaw rate, so that Omega x I Omega loses its wz
/// terms and the control point decouples.
template <class S>
S yaw_damping_torque(S wz, S k) noexcept {
  return -k * wz;  // section 2.4.3.3
}

}  // namespace vtolkit
