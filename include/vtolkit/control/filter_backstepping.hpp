// Filter-based backstepping for the 6DOF symmetric vehicle with the normal drag (Chapter 7's second
// design; derivation and what is proven: docs/chapter7_filter.md). Only the drag model itself (order
// zero) is evaluated: no derivative of A, no inversion of the thrust direction.
//
// Control point (2.46)-(2.48) with the drag at the CG airspeed, thrust vector f = T_bar r3:
//   m lambda'' = f - m g Ez + A(v - w, r3)                                               (7f.2)
// 1. desired thrust vector from the ACTUAL axis r3 (no implicit inverse):
//   u_d = m (lambda_r'' - C1 e - C2 e' + g Ez) - A_model(v - w, r3)                      (7f.3)
// 2. command filter (second order, bandwidth wn, damping zeta), its outputs replace u_d, u_d', u_d'':
//   q'' = -2 zeta wn q' - wn^2 (q - u_d)                                                  (7f.4)
// 3. inner backstep on f, with T_bar and T_bar' controller states (dynamic extension) and
//   f'' = T'' r3 + 2 T' r3' + T R (W x (W x e3)) + T R (W' x e3),  W the body rate          (7f.5)
//   imposing z'' = -K1 z - K2 z' for z = f - q, i.e. f''_d = q'' - K1 z - K2 z'; solved for
//   (T'', W'x, W'y) in the body frame (singular at T_bar = 0), then the torques by (2.43)    (7f.6)
// 4. compensating filter, driven by the filter error q - u_d:
//   xi1' = xi2,  xi2' = -C1 xi1 - C2 xi2 + (q - u_d)/m                                     (7f.7)
// Compensated errors e~ = e - xi1, e~' = e' - xi2 then obey, with the exact model,
//   e~'' = -C1 e~ - C2 e~' + z/m,  z'' = -K1 z - K2 z'                                      (7f.8)
// a linear time-invariant cascade per axis, x_i = (e~_i, e~'_i, z_i/m, z'_i/m); its Lyapunov function
//   V = sum_i x_i^T P_i x_i,  A_i^T P_i + P_i A_i = -I,  V' = -|x|^2                        (7f.9)
// The true error is e = e~ + xi1 with xi1 the output of a stable linear filter of (q - u_d)/m (7f.7).
// Assumes wz = 0 (yaw damped from rest: the (2.48) yaw term then vanishes). Allocation-free, no exceptions.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Geometry>

#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/control/reference_trajectory.hpp"
#include "vtolkit/control/virtual_control6.hpp"
#include "vtolkit/math/lyapunov.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec3.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

/// The controller's states: the command filter (q, q'), the compensating filter (xi1, xi2) and the
/// dynamic extension (T_bar, T_bar').
template <class S>
struct FilterBacksteppingMemory {
  Vec3<S> q = Vec3<S>::Zero();       ///< filtered desired thrust vector [N] (7f.4)
  Vec3<S> q_dot = Vec3<S>::Zero();   ///< its rate [N/s]
  Vec3<S> xi1 = Vec3<S>::Zero();     ///< compensating filter, position part [m] (7f.7)
  Vec3<S> xi2 = Vec3<S>::Zero();     ///< velocity part [m/s]
  S thrust{0};                       ///< T_bar [N] (dynamic extension)
  S thrust_dot{0};                   ///< T_bar' [N/s]
  static constexpr int size = 14;
  template <class It>
  void write(It it) const noexcept {
    for (int i = 0; i < 3; ++i) {
      it[i] = q[i];
      it[3 + i] = q_dot[i];
      it[6 + i] = xi1[i];
      it[9 + i] = xi2[i];
    }
    it[12] = thrust;
    it[13] = thrust_dot;
  }
  template <class It>
  static FilterBacksteppingMemory read(It it) noexcept {
    FilterBacksteppingMemory m;
    for (int i = 0; i < 3; ++i) {
      m.q[i] = it[i];
      m.q_dot[i] = it[3 + i];
      m.xi1[i] = it[6 + i];
      m.xi2[i] = it[9 + i];
    }
    m.thrust = it[12];
    m.thrust_dot = it[13];
    return m;
  }
  /// Sampled-data step (semi-implicit Euler of each second-order pair); `rate` holds the derivatives.
  FilterBacksteppingMemory advanced(const FilterBacksteppingMemory& rate, S dt) const noexcept {
    FilterBacksteppingMemory m;
    m.q_dot = q_dot + dt * rate.q_dot;
    m.q = q + dt * m.q_dot;
    m.xi2 = xi2 + dt * rate.xi2;
    m.xi1 = xi1 + dt * m.xi2;
    m.thrust_dot = thrust_dot + dt * rate.thrust_dot;
    m.thrust = thrust + dt * m.thrust_dot;
    return m;
  }
};

template <class S>
struct FilterBacksteppingDiagnostics {
  Vec3<S> u_d = Vec3<S>::Zero();          ///< desired thrust vector (7f.3) [N]
  Vec3<S> drag = Vec3<S>::Zero();         ///< the model's A(v - w, r3) [N]
  S lyapunov{0};                          ///< V of (7f.9)
  S filter_error{0};                      ///< |q - u_d| [N]
  S compensated_error{0};                 ///< |(e~, e~')|
  S xi_norm{0};                           ///< |(xi1, xi2)|
  S z_norm{0};                            ///< |(z, z')|/m
};

template <class S>
struct FilterBacksteppingOutput {
  Vtol6Input<S> input;  ///< Tz [N], tau = (l Ty, -l Tx, tau_z) [N m] (2.44)
  S Tx{0}, Ty{0};       ///< lateral thrusts [N]
  S mu_norm{0};         ///< |(e, e')|
  FilterBacksteppingDiagnostics<S> diag;
  FilterBacksteppingMemory<S> memory_rate{};
  bool singular{false};  ///< |T_bar| below min_thrust: (7f.6) cannot be solved
  Vtol6Input<S> plant_input() const noexcept { return input; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(input.thrust) && isfinite(input.torque.x()) && isfinite(input.torque.y()) &&
           isfinite(input.torque.z());
  }
};

/// Coefficient: any model with `normal<T>(Re, sin alpha)` (the controller's own CN).
template <class S, class Coefficient>
struct FilterBacksteppingController {
  using Scalar = S;
  using Memory = FilterBacksteppingMemory<S>;
  using Output = FilterBacksteppingOutput<S>;
  using Mat4 = Eigen::Matrix<S, 4, 4>;

  SymmetricVtolParams<S> vehicle;  ///< m, g, Ixx, Izz, l assumed by the controller
  TranslationalGains6<S> gains;    ///< C1, C2 (horizontal, vertical) of (7f.3)
  S k1 = S(16), k2 = S(8);         ///< inner loop z'' = -K1 z - K2 z' (7f.6) [1/s^2], [1/s]
  S omega_n = S(20);               ///< command filter bandwidth [rad/s] (7f.4)
  S zeta = S(1);                   ///< command filter damping (7f.4)
  S yaw_damping = S(0.02);         ///< tau_z = -k wz (2.45)
  S min_thrust = S(1e-3);          ///< |T_bar| below this: singular [N]
  ReferenceTrajectory<S> reference;
  bool aero_enabled = false;       ///< the controller's drag model (false: none)
  aero::NormalDragParams<S> drag{};
  Coefficient coefficient{};
  Vec3<S> wind = Vec3<S>::Zero();  ///< the wind the controller assumes [m/s]

  S offset() const noexcept { return control_point_offset(vehicle); }

  /// The model drag at the actual axis (order zero only) [N].
  Vec3<S> model_drag(const RigidBodyState<S>& s, const Vec3<S>& r3) const noexcept {
    if (!aero_enabled) return Vec3<S>::Zero();
    return aero::normal_drag(drag, coefficient, Vec3<S>(s.velocity - wind), r3);  // (2.49)
  }

  TrackingError6<S> tracking_error(const RigidBodyState<S>& s, const Mat3<S>& R, const ReferenceJet<S>& ref) const noexcept {
    const ControlPoint6<S> p = to_control_point(s, offset(), R);  // (2.46)
    TrackingError6<S> x;
    x.e = p.lambda - ref.p;
    x.e_dot = p.sigma - ref.v;
    x.ref = ref;
    return x;
  }

  /// u_d of (7f.3) at time t.
  Vec3<S> desired_thrust_vector(S t, const RigidBodyKinematics<S>& k) const noexcept {
    const TrackingError6<S> x = tracking_error(k.state, k.R, reference.jet(t));
    return desired_thrust_vector(x, k.state, Vec3<S>(k.R.col(2)));
  }

  /// The command filter starts at u_d (at rest), the compensating filter at zero, T_bar at u_d.r3.
  Memory initial_memory(S t, const RigidBodyKinematics<S>& k) const noexcept {
    Memory m;
    m.q = desired_thrust_vector(t, k);
    m.thrust = m.q.dot(Vec3<S>(k.R.col(2)));
    return m;
  }

  Output compute(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate(t, k.state, k.R, mem, true);
  }
  Output compute_inputs(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate(t, k.state, k.R, mem, false);
  }
  std::array<S, 1> switching(S t, const RigidBodyKinematics<S>&, const Memory&) const noexcept {
    return {reference.switching(t)};
  }
  PointReference<S> reference_point(S t) const noexcept {
    const ReferenceJet<S> r = reference.jet(t);
    return {r.p, r.v};
  }

  /// A_i of (7f.8) for one axis: x = (e~, e~', z/m, z'/m).
  static Mat4 axis_matrix(S c1, S c2, S kk1, S kk2) noexcept {
    Mat4 A = Mat4::Zero();
    A(0, 1) = S(1);
    A(1, 0) = -c1;
    A(1, 1) = -c2;
    A(1, 2) = S(1);
    A(2, 3) = S(1);
    A(3, 2) = -kk1;
    A(3, 3) = -kk2;
    return A;
  }
  /// P_h (horizontal axes) and P_v (vertical) of (7f.9).
  std::array<Mat4, 2> lyapunov_matrices() const noexcept {
    return {solve_lyapunov<S, 4>(axis_matrix(gains.c1h, gains.c2h, k1, k2), Mat4::Identity()),
            solve_lyapunov<S, 4>(axis_matrix(gains.c1v, gains.c2v, k1, k2), Mat4::Identity())};  // (7f.9)
  }

 private:
  Vec3<S> desired_thrust_vector(const TrackingError6<S>& x, const RigidBodyState<S>& s, const Vec3<S>& r3) const noexcept {
    Vec3<S> u = x.ref.a + gains.apply(x.e, x.e_dot);  // lambda_r'' - C1 e - C2 e'
    u.z() += vehicle.gravity;
    return vehicle.mass * u - model_drag(s, r3);  // (7f.3)
  }

  Output evaluate(S t, const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem, bool diagnostics) const noexcept {
    using std::abs;
    using std::sqrt;
    Output out;
    const S m = vehicle.mass;
    const Vec3<S>& W = s.body_rate;
    const ReferenceJet<S> ref = reference.jet(t);
    const TrackingError6<S> x = tracking_error(s, R, ref);
    const Vec3<S> r3 = R.col(2);
    const Vec3<S> r3_dot = thrust_axis_rate(R, W);            // R (W x e3)
    const Vec3<S> A = model_drag(s, r3);
    Vec3<S> u_d = x.ref.a + gains.apply(x.e, x.e_dot);
    u_d.z() += vehicle.gravity;
    u_d = m * u_d - A;                                          // (7f.3)
    const Vec3<S> filter_error = mem.q - u_d;
    const S wn = omega_n;
    const Vec3<S> q_ddot = -S(2) * zeta * wn * mem.q_dot - wn * wn * filter_error;  // (7f.4)
    // inner loop on f = T_bar r3 (7f.5)-(7f.6)
    const S T = mem.thrust, T_dot = mem.thrust_dot;
    const Vec3<S> z = T * r3 - mem.q;
    const Vec3<S> z_dot = T_dot * r3 + T * r3_dot - mem.q_dot;
    const Vec3<S> f_ddot = q_ddot - k1 * z - k2 * z_dot;
    const Vec3<S> e3(S(0), S(0), S(1));
    const Vec3<S> centripetal = R * Vec3<S>(W.cross(Vec3<S>(W.cross(e3))));  // R (W x (W x e3))
    // f'' - 2 T' r3' - T R (W x (W x e3)) = R [T W'y, -T W'x, T'']  (7f.5)
    const Vec3<S> b = R.transpose() * Vec3<S>(f_ddot - S(2) * T_dot * r3_dot - T * centripetal);
    const bool singular = !(abs(T) >= min_thrust);
    S wx_dot(0), wy_dot(0);
    if (!singular) {
      wy_dot = b.x() / T;   // (7f.6)
      wx_dot = -b.y() / T;
    }
    const S ixx = vehicle.Ixx, izz = vehicle.Izz, l = vehicle.eccentricity;
    out.Ty = (ixx * wx_dot + (izz - ixx) * W.y() * W.z()) / l;   // (2.43)
    out.Tx = -(ixx * wy_dot + (ixx - izz) * W.x() * W.z()) / l;  // (2.43)
    out.input.thrust = physical_thrust(T, W, m, offset());     // (2.47)
    out.input.torque = Vec3<S>(l * out.Ty, -l * out.Tx, yaw_damping_torque(S(W.z()), yaw_damping));  // (2.44), (2.45)
    out.singular = singular;
    // memory rates (7f.4), (7f.7), extension
    Memory& r = out.memory_rate;
    r.q = mem.q_dot;
    r.q_dot = q_ddot;
    r.xi1 = mem.xi2;
    r.xi2 = gains.apply(mem.xi1, mem.xi2) + filter_error / m;  // (7f.7)
    r.thrust = T_dot;
    r.thrust_dot = b.z();                                       // T'' (7f.6)
    out.mu_norm = sqrt(x.e.squaredNorm() + x.e_dot.squaredNorm());
    if (!diagnostics) return out;
    FilterBacksteppingDiagnostics<S>& d = out.diag;
    d.u_d = u_d;
    d.drag = A;
    d.filter_error = sqrt(filter_error.squaredNorm());
    const Vec3<S> ec = x.e - mem.xi1, ec_dot = x.e_dot - mem.xi2;
    d.compensated_error = sqrt(ec.squaredNorm() + ec_dot.squaredNorm());
    d.xi_norm = sqrt(mem.xi1.squaredNorm() + mem.xi2.squaredNorm());
    d.z_norm = sqrt(z.squaredNorm() + z_dot.squaredNorm()) / m;
    const std::array<Mat4, 2> P = lyapunov_matrices();
    S V(0);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Matrix<S, 4, 1> xi(ec[i], ec_dot[i], z[i] / m, z_dot[i] / m);
      V += xi.dot(P[i == 2 ? 1 : 0] * xi);  // (7f.9)
    }
    d.lyapunov = V;
    return out;
  }
};

}  // namespace vtolkit
