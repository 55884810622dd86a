// A PX4-style multicopter cascade (a baseline from outside the thesis; docs/baselines.md#px4): the
// structure and default gains of the PX4 autopilot's multicopter position, attitude and rate
// controllers, written here from their published description in vtolkit's z-up frames (this is
// not PX4's code). docs/baselines.md#px4 lists the equations, the defaults and what differs.
//
//   position P      v_sp = Kp_pos (p_r - p) + v_r, |v_sp,xy| <= v_max,xy, -v_max,dn <= v_sp,z <= v_max,up
//   velocity PID    a_sp = Kp_vel e_v + i_v - Kd_vel v_f' + a_r,  e_v = v_sp - v,  v_f the velocity
//                   low-passed at f_vel (v_f' its derivative), i_v' = Ki_vel e_v with anti-windup
//   thrust vector   b = (a_x, a_y, g)/|.|, tilted back to theta_max if further from Ez; collective
//                   c = max(h (1 + a_z/g) / b_z, T_min) (h the normalised hover thrust); T = c b;
//                   thrust priority: T_z clamped to [T_min, T_max] first, then |T_xy| <= sqrt(T_max^2 - T_z^2)
//   anti-windup     vertical: i_v,z stops while the unclamped T_z is beyond a limit and e_v,z pushes
//                   further (|i_v,z| <= g); horizontal: tracking, e_v,xy -= (2/Kp_vel,xy) (a_xy - a_xy,produced),
//                   a_xy,produced = T_xy g / h, applied when |a_xy| > |a_xy,produced|
//   attitude P      Rd = [y_c x b_d / |.|, b_d x (..), b_d] with b_d = T/|T|, y_c = (-sin yaw, cos yaw, 0);
//                   reduced attitude q_red = q_rot(R ez -> b_d) (x) q, yaw mixed in by the weight w:
//                   q_mix = conj(q_red) (x) q_d = (cos a, 0, 0, sin a) -> (cos w a, 0, 0, sin w a), a = beta/2;
//                   q_cmd = q_red (x) q_mix'; e_q = 2 sgn(q_e,w) vec(q_e), q_e = conj(q) (x) q_cmd;
//                   Omega_sp = (K_roll, K_pitch, K_yaw / w) e_q, clamped per axis (Brescianini et al. 2013)
//   rate PID        u = Kp_rate e_w + i_w - Kd_rate Omega_f', e_w = Omega_sp - Omega, u clamped to [-1, 1];
//                   i_w' = Ki_rate e_w max(0, 1 - (e_w/400 deg/s)^2), stopped in the direction of a
//                   saturated u, |i_w| <= i_max
//   to the plant    Tz = |T| T_full [N] (T_full: the thrust at normalised 1), tau_i = J_i A_i u_i [N m]
//                   (A_i: the angular acceleration at normalised torque 1; vtolkit's mapping, not PX4's
//                   mixer, so that the gains give the same loop on every vehicle)
//
// One rate: every loop runs at the simulation's control rate (sampled-data mode) or continuously;
// PX4 runs them at different rates. Memory: the two integrators and the two derivative filters.
// Float-capable, no heap, no exceptions.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cmath>

#include "vtolkit/control/reference_trajectory.hpp"
#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec3.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

/// The gains and limits, PX4's parameter defaults (names in brackets; docs/baselines.md#px4).
template <class S>
struct Px4CascadeGains {
  Vec3<S> position_p = Vec3<S>(S(0.95), S(0.95), S(1.0));  ///< [1/s] (MPC_XY_P, MPC_Z_P)
  S velocity_max_xy = S(12), velocity_max_up = S(3), velocity_max_down = S(1.5);  ///< [m/s] (MPC_XY_VEL_MAX, MPC_Z_VEL_MAX_UP/DN)
  Vec3<S> velocity_p = Vec3<S>(S(1.8), S(1.8), S(4.0));  ///< [1/s] (MPC_XY_VEL_P_ACC, MPC_Z_VEL_P_ACC)
  Vec3<S> velocity_i = Vec3<S>(S(0.4), S(0.4), S(2.0));  ///< [1/s^2] (MPC_XY_VEL_I_ACC, MPC_Z_VEL_I_ACC)
  Vec3<S> velocity_d = Vec3<S>(S(0.2), S(0.2), S(0.0));  ///< [-] (MPC_XY_VEL_D_ACC, MPC_Z_VEL_D_ACC)
  S velocity_d_cutoff = S(5);                              ///< [Hz] low-pass of the velocity derivative (MPC_VELD_LP)
  S tilt_max = S(0.7853981633974483);                      ///< [rad] 45 deg (MPC_TILTMAX_AIR)
  S thrust_min = S(0.12), thrust_max = S(1.0);             ///< normalised (MPC_THR_MIN, MPC_THR_MAX)
  S hover_thrust = S(0.5);                                 ///< normalised thrust that holds m g (MPC_THR_HOVER)
  Vec3<S> attitude_p = Vec3<S>(S(6.5), S(6.5), S(2.8));   ///< [1/s] (MC_ROLL_P, MC_PITCH_P, MC_YAW_P)
  S yaw_weight = S(0.4);                                   ///< [0, 1] (MC_YAW_WEIGHT)
  Vec3<S> rate_max = Vec3<S>(S(3.839724354387525), S(3.839724354387525), S(3.490658503988659));  ///< [rad/s] 220, 220, 200 deg/s
  Vec3<S> rate_p = Vec3<S>(S(0.15), S(0.15), S(0.2));      ///< [s] (MC_*RATE_P)
  Vec3<S> rate_i = Vec3<S>(S(0.2), S(0.2), S(0.1));        ///< [-] (MC_*RATE_I)
  Vec3<S> rate_d = Vec3<S>(S(0.003), S(0.003), S(0.0));    ///< [s^2] (MC_*RATE_D)
  Vec3<S> rate_i_limit = Vec3<S>(S(0.3), S(0.3), S(0.3));  ///< normalised (MC_*R_INT_LIM)
  S rate_d_cutoff = S(30);                                 ///< [Hz] low-pass of the rate derivative (IMU_DGYRO_CUTOFF)
};

/// The controller's memory: integrators and the states of the two derivative filters.
template <class S>
struct Px4CascadeMemory {
  Vec3<S> velocity_integral = Vec3<S>::Zero();  ///< i_v [m/s^2]
  Vec3<S> velocity_filter = Vec3<S>::Zero();    ///< v_f [m/s]
  Vec3<S> rate_integral = Vec3<S>::Zero();      ///< i_w, normalised torque
  Vec3<S> rate_filter = Vec3<S>::Zero();        ///< Omega_f [rad/s]
  static constexpr int size = 12;
  template <class It>
  void write(It it) const noexcept {
    for (int i = 0; i < 3; ++i) {
      it[i] = velocity_integral[i];
      it[3 + i] = velocity_filter[i];
      it[6 + i] = rate_integral[i];
      it[9 + i] = rate_filter[i];
    }
  }
  template <class It>
  static Px4CascadeMemory read(It it) noexcept {
    Px4CascadeMemory m;
    for (int i = 0; i < 3; ++i) {
      m.velocity_integral[i] = static_cast<S>(it[i]);
      m.velocity_filter[i] = static_cast<S>(it[3 + i]);
      m.rate_integral[i] = static_cast<S>(it[6 + i]);
      m.rate_filter[i] = static_cast<S>(it[9 + i]);
    }
    return m;
  }
  /// One explicit Euler step (the controller's advanced_memory adds the clamps and the exact filter step).
  Px4CascadeMemory advanced(const Px4CascadeMemory& rate, S dt) const noexcept {
    Px4CascadeMemory m;
    m.velocity_integral = velocity_integral + rate.velocity_integral * dt;
    m.velocity_filter = velocity_filter + rate.velocity_filter * dt;
    m.rate_integral = rate_integral + rate.rate_integral * dt;
    m.rate_filter = rate_filter + rate.rate_filter * dt;
    return m;
  }
};

/// The normalised thrust vector of an acceleration setpoint, with what limited it.
template <class S>
struct Px4ThrustSetpoint {
  Vec3<S> thrust = Vec3<S>::Zero();  ///< T, normalised (|T| = 1 is the full thrust)
  S vertical_desired{0};             ///< T_z before its clamp
  int vertical_saturation = 0;       ///< +1: T_z clamped to T_max, -1: to T_min (or the collective to T_min), 0: inside
  bool horizontal_saturated = false; ///< |T_xy| cut to sqrt(T_max^2 - T_z^2)
  bool tilt_limited = false;         ///< the direction was tilted back to tilt_max
};

/// Unit vector `b` tilted back towards Ez to the angle `tilt_max` if it lies further from it
/// (in the plane of b and Ez). Returns whether it was.
template <class S>
bool px4_limit_tilt(Vec3<S>& b, S tilt_max) noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S c = b.z();
  if (c >= cos(tilt_max)) return false;
  Vec3<S> h(b.x(), b.y(), S(0));
  const S n = sqrt(h.squaredNorm());
  if (!(n > S(0))) h = Vec3<S>(S(1), S(0), S(0));  // straight down: any horizontal direction
  else h = h / n;
  b = h * sin(tilt_max);
  b.z() = cos(tilt_max);
  return true;
}

/// The thrust vector of acceleration setpoint `a` [m/s^2] (z up): direction against gravity from
/// the horizontal part, tilt limit, collective from the vertical part, then thrust priority.
template <class S>
Px4ThrustSetpoint<S> px4_thrust_setpoint(const Vec3<S>& a, S gravity, const Px4CascadeGains<S>& g) noexcept {
  using std::sqrt;
  Px4ThrustSetpoint<S> out;
  Vec3<S> b(a.x(), a.y(), gravity);
  b = b / sqrt(b.squaredNorm());
  out.tilt_limited = px4_limit_tilt(b, g.tilt_max);
  S c = g.hover_thrust * (S(1) + a.z() / gravity) / b.z();  // so that T_z = h (1 + a_z/g)
  if (c < g.thrust_min) c = g.thrust_min, out.vertical_saturation = -1;  // the collective's floor
  Vec3<S> T = b * c;
  out.vertical_desired = T.z();
  if (T.z() > g.thrust_max) T.z() = g.thrust_max, out.vertical_saturation = 1;
  else if (T.z() < g.thrust_min) T.z() = g.thrust_min, out.vertical_saturation = -1;
  const S room = g.thrust_max * g.thrust_max - T.z() * T.z();
  const S xy_max = room > S(0) ? sqrt(room) : S(0);
  const S xy2 = T.x() * T.x() + T.y() * T.y();
  if (xy2 > xy_max * xy_max) {
    const S k = xy_max / sqrt(xy2);
    T.x() *= k, T.y() *= k;
    out.horizontal_saturated = true;
  }
  out.thrust = T;
  return out;
}

/// The attitude stage of Brescianini, Hehn and D'Andrea (2013) as PX4 uses it.
template <class S>
struct Px4AttitudeError {
  Quaternion<S> desired;  ///< q_d: the full desired attitude
  Quaternion<S> reduced;  ///< q_red: q turned by the shortest rotation of R ez onto q_d's z axis
  Quaternion<S> command;  ///< q_cmd: q_red with the yaw of q_d mixed in by the weight
  Vec3<S> error = Vec3<S>::Zero();  ///< e_q = 2 sgn(w) vec(conj(q) (x) q_cmd) (body frame)
};

/// q or -q, whichever has w >= 0 (the same rotation).
template <class S>
Quaternion<S> canonical_quaternion(const Quaternion<S>& q) noexcept {
  return q.w < S(0) ? Quaternion<S>{-q.w, -q.x, -q.y, -q.z} : q;
}

/// The unit quaternion (w >= 0) of a rotation matrix (Eigen's conversion).
template <class S>
Quaternion<S> quaternion_from_rotation(const Mat3<S>& r) noexcept {
  const Eigen::Quaternion<S> e(r);
  return canonical_quaternion(normalised(Quaternion<S>{e.w(), e.x(), e.y(), e.z()}));
}

/// Desired attitude of thrust direction `bd` (unit, bd_z > 0) and heading `yaw`:
/// Rd = [bx, by, bd], bx = y_c x bd / |.|, by = bd x bx, y_c = (-sin yaw, cos yaw, 0).
template <class S>
Mat3<S> px4_desired_rotation(const Vec3<S>& bd, S yaw) noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Vec3<S> yc(-sin(yaw), cos(yaw), S(0));
  Vec3<S> bx = cross(yc, bd);
  const S n = sqrt(bx.squaredNorm());
  bx = n > S(0) ? Vec3<S>(bx / n) : Vec3<S>(cos(yaw), sin(yaw), S(0));
  const Vec3<S> by = cross(bd, bx);
  Mat3<S> Rd;
  Rd << bx, by, bd;
  return Rd;
}

/// Attitude error of attitude q against desired q_d with yaw weight w in [0, 1] (w = 1: the full
/// attitude error; w = 0: the reduced one, yaw left free).
template <class S>
Px4AttitudeError<S> px4_attitude_error(const Quaternion<S>& q_in, const Quaternion<S>& qd_in, S w) noexcept {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  Px4AttitudeError<S> e;
  const Quaternion<S> q = normalised(q_in), qd = normalised(qd_in);
  e.desired = qd;
  const Vec3<S> z = rotation_matrix(q).col(2), zd = rotation_matrix(qd).col(2);
  // shortest rotation z -> zd (inertial frame): the half-way quaternion (1 + z.zd, z x zd)/|.|
  const S c = S(1) + z.dot(zd);
  const Vec3<S> k = cross(z, zd);
  const S n2 = c * c + k.squaredNorm();
  if (c > S(1e-4)) {
    const S inv = S(1) / sqrt(n2);
    e.reduced = normalised(Quaternion<S>{c * inv, k.x() * inv, k.y() * inv, k.z() * inv} * q);
  } else {
    e.reduced = qd;  // z and zd (nearly) opposite: the shortest rotation is ill-defined; the full attitude
  }
  // q_mix = conj(q_red) (x) q_d turns about the body z axis only, by beta with q_mix = (cos beta/2,
  // 0, 0, sin beta/2), |beta| <= pi (w >= 0); scale beta by w. atan2 rather than acos(w) and
  // asin(z): the same angle, well conditioned near beta = 0 (in float too).
  const Quaternion<S> mix = canonical_quaternion(conjugate(e.reduced) * qd);
  const S half = atan2(mix.z, mix.w);
  e.command = e.reduced * Quaternion<S>{cos(w * half), S(0), S(0), sin(w * half)};
  const Quaternion<S> qe = canonical_quaternion(conjugate(q) * e.command);
  e.error = Vec3<S>(qe.x, qe.y, qe.z) * S(2);
  return e;
}

template <class S>
struct Px4CascadeOutput {
  Vtol6Input<S> input;                       ///< Tz [N], tau [N m]
  Px4ThrustSetpoint<S> thrust;               ///< the normalised thrust vector and its limits
  Vec3<S> velocity_setpoint = Vec3<S>::Zero();      ///< v_sp [m/s]
  Vec3<S> acceleration_setpoint = Vec3<S>::Zero();  ///< a_sp [m/s^2]
  Px4AttitudeError<S> attitude;
  Vec3<S> rate_setpoint = Vec3<S>::Zero();   ///< Omega_sp [rad/s]
  Vec3<S> torque_setpoint = Vec3<S>::Zero(); ///< u, normalised, after the clamp
  Vec3<S> torque_unclamped = Vec3<S>::Zero();
  Px4CascadeMemory<S> memory_rate{};
  bool singular{false};
  Vtol6Input<S> plant_input() const noexcept { return input; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(input.thrust) && isfinite(input.torque.x()) && isfinite(input.torque.y()) &&
           isfinite(input.torque.z());
  }
};

template <class S>
struct Px4CascadeController {
  using Scalar = S;
  using Memory = Px4CascadeMemory<S>;
  using Output = Px4CascadeOutput<S>;

  S gravity = S(9.81);                                       ///< g [m/s^2]
  S thrust_full = S(2 * 9.81);                               ///< T_full [N]: thrust at normalised 1
  Vec3<S> torque_full = Vec3<S>(S(2.8), S(2.8), S(0.3));     ///< J_i A_i [N m]: torque at normalised 1
  Px4CascadeGains<S> gains;
  ReferenceTrajectory<S> reference;                          ///< p_r(t) of the CG
  S yaw{0};                                                  ///< heading setpoint [rad]

  static constexpr S two_pi() noexcept { return S(6.283185307179586); }
  static S rate_integral_factor(S e) noexcept {  // 1 - (e / 400 deg/s)^2, not below 0
    const S r = e / S(6.981317007977318);
    const S f = S(1) - r * r;
    return f > S(0) ? f : S(0);
  }

  Memory initial_memory(S /*t*/, const RigidBodyKinematics<S>& k) const noexcept {
    Memory m;
    m.velocity_filter = k.state.velocity;  // the derivative terms start at zero
    m.rate_filter = k.state.body_rate;
    return m;
  }
  PointReference<S> reference_point(S t) const noexcept {
    const ReferenceJet<S> j = reference.jet(t);
    return {j.p, j.v};
  }
  std::array<S, 1> switching(S t, const RigidBodyKinematics<S>&, const Memory&) const noexcept {
    return {reference.switching(t)};
  }

  /// The sampled-data memory rule: integrators by Euler with their clamps, the filters exactly.
  Memory advanced_memory(const Memory& m, const Output& out, S dt) const noexcept {
    using std::exp;
    using std::max;
    using std::min;
    Memory n = m.advanced(out.memory_rate, dt);
    n.velocity_integral.z() = min(max(n.velocity_integral.z(), -gravity), gravity);
    for (int i = 0; i < 3; ++i)
      n.rate_integral[i] = min(max(n.rate_integral[i], -gains.rate_i_limit[i]), gains.rate_i_limit[i]);
    const S wv = two_pi() * gains.velocity_d_cutoff, ww = two_pi() * gains.rate_d_cutoff;
    // v_f' = wv (v - v_f) with v held: v_f(dt) = v_f + (v - v_f)(1 - exp(-wv dt)), (v - v_f) = rate / wv
    n.velocity_filter = m.velocity_filter + out.memory_rate.velocity_filter * ((S(1) - exp(-wv * dt)) / wv);
    n.rate_filter = m.rate_filter + out.memory_rate.rate_filter * ((S(1) - exp(-ww * dt)) / ww);
    return n;
  }

  Output compute(S t, const RigidBodyKinematics<S>& k, const Memory& m) const noexcept {
    using std::max;
    using std::min;
    using std::sqrt;
    Output out;
    const ReferenceJet<S> ref = reference.jet(t);
    const RigidBodyState<S>& s = k.state;
    const Px4CascadeGains<S>& g = gains;
    // position P with the velocity feedforward, then the velocity limits
    Vec3<S> vsp = g.position_p.cwiseProduct(Vec3<S>(ref.p - s.position)) + ref.v;
    const S vxy = sqrt(vsp.x() * vsp.x() + vsp.y() * vsp.y());
    if (vxy > g.velocity_max_xy) vsp.x() *= g.velocity_max_xy / vxy, vsp.y() *= g.velocity_max_xy / vxy;
    vsp.z() = min(max(vsp.z(), -g.velocity_max_down), g.velocity_max_up);
    out.velocity_setpoint = vsp;
    // velocity PID (derivative of the low-passed velocity) with the acceleration feedforward
    Vec3<S> ev = vsp - s.velocity;
    const S wv = two_pi() * g.velocity_d_cutoff;
    const Vec3<S> vdot = (s.velocity - m.velocity_filter) * wv;
    const Vec3<S> a = g.velocity_p.cwiseProduct(ev) + m.velocity_integral - g.velocity_d.cwiseProduct(vdot) + ref.a;
    out.acceleration_setpoint = a;
    out.thrust = px4_thrust_setpoint(a, gravity, g);
    const Vec3<S>& T = out.thrust.thrust;
    // anti-windup: vertical by stopping, horizontal by tracking the produced acceleration
    const S Tzd = out.thrust.vertical_desired;
    if ((Tzd >= g.thrust_max && ev.z() >= S(0)) || (Tzd <= g.thrust_min && ev.z() <= S(0))) ev.z() = S(0);
    const S ax = T.x() * gravity / g.hover_thrust, ay = T.y() * gravity / g.hover_thrust;
    if (a.x() * a.x() + a.y() * a.y() > ax * ax + ay * ay) {
      ev.x() -= S(2) / g.velocity_p.x() * (a.x() - ax);
      ev.y() -= S(2) / g.velocity_p.y() * (a.y() - ay);
    }
    out.memory_rate.velocity_integral = g.velocity_i.cwiseProduct(ev);
    const S iz = m.velocity_integral.z(), diz = out.memory_rate.velocity_integral.z();
    if ((iz >= gravity && diz > S(0)) || (iz <= -gravity && diz < S(0))) out.memory_rate.velocity_integral.z() = S(0);
    out.memory_rate.velocity_filter = vdot;
    // attitude setpoint from the thrust direction and the heading
    const S nT = sqrt(T.squaredNorm());
    const Vec3<S> bd = nT > S(0) ? Vec3<S>(T / nT) : unit_z<S>();
    const Quaternion<S> qd = quaternion_from_rotation(px4_desired_rotation(bd, yaw));
    out.attitude = px4_attitude_error(s.attitude, qd, g.yaw_weight);
    // attitude P: the yaw gain divided by the weight (the weight already scaled the yaw error)
    Vec3<S> kp = g.attitude_p;
    if (g.yaw_weight > S(1e-4)) kp.z() /= g.yaw_weight;
    Vec3<S> wsp = kp.cwiseProduct(out.attitude.error);
    for (int i = 0; i < 3; ++i) wsp[i] = min(max(wsp[i], -g.rate_max[i]), g.rate_max[i]);
    out.rate_setpoint = wsp;
    // rate PID
    const Vec3<S> ew = wsp - s.body_rate;
    const S ww = two_pi() * g.rate_d_cutoff;
    const Vec3<S> wdot = (s.body_rate - m.rate_filter) * ww;
    const Vec3<S> u = g.rate_p.cwiseProduct(ew) + m.rate_integral - g.rate_d.cwiseProduct(wdot);
    out.torque_unclamped = u;
    for (int i = 0; i < 3; ++i) {
      out.torque_setpoint[i] = min(max(u[i], S(-1)), S(1));
      S di = g.rate_i[i] * ew[i] * rate_integral_factor(ew[i]);
      if ((u[i] > S(1) && ew[i] > S(0)) || (u[i] < S(-1) && ew[i] < S(0))) di = S(0);  // saturated that way
      const S ri = m.rate_integral[i];
      if ((ri >= g.rate_i_limit[i] && di > S(0)) || (ri <= -g.rate_i_limit[i] && di < S(0))) di = S(0);
      out.memory_rate.rate_integral[i] = di;
    }
    out.memory_rate.rate_filter = wdot;
    out.input.thrust = nT * thrust_full;
    out.input.torque = torque_full.cwiseProduct(out.torque_setpoint);
    return out;
  }
};

}  // namespace vtolkit
