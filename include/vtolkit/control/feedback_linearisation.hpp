// Input-output feedback linearisation at the centre of gravity (thesis section 2.4.2.2, eqs.
// 2.31-2.34): the textbook baseline the thesis argues against. It holds the outputs exactly on a
// linear response and leaves the attitude to the zero dynamics (2.39)-(2.42), which are unstable.
//
// 6DOF vehicle (2.30), outputs zeta = (x, y, z, psi), inputs u = (tau_x, tau_y, tau_z, Tz):
//   zeta'' = A(X) u + b(X)                                                           (2.32)
//   A = [ (1/m) R E          (1/m) R ez ]    b = [ -g Ez                                ]
//       [ T3(eta) I^-1       0          ]        [ T3'(eta) Omega - T3(eta) I^-1 (Omega x I Omega) ]
// with T3 the third row of T(eta) (2.29): T3 = (-cos psi tan theta, sin psi tan theta, 1), and
//   T3' Omega = theta' (tan theta psi' - (cos psi wx - sin psi wy) / cos^2 theta),
//   theta' = sin psi wx + cos psi wy,  psi' = T3 Omega.
//   u = A^-1 (v - b)                                                                  (2.33)
// gives zeta'' = v (2.34); here v = -kp (zeta - zeta_r) - kd zeta' (a set-point; the psi error is
// wrapped to (-pi, pi]). No dynamic extension is needed: every output has relative degree 2 and, for
// E of (2.38), det A = -1 / (m^3 l^2 Izz) != 0 wherever A is defined, i.e. away from pitch +-pi/2,
// where T(eta) and hence the psi row are undefined (reported as `singular`).
//
// Yaw channel `damp`: the yaw output is dropped and tau_z = -k wz (2.45), as in the thesis's Fig. 2.7
// ("we have set tau_z = 0", k = 0); then only (x, y, z) are linearised, by the first three rows of
// (2.32) with tau_z known, which are regular for every attitude (R is orthogonal, and E tau + Tz ez
// reaches every body force when E has the structure of (2.38)).
//
// PVTOL (2.24) with eps != 0, outputs (x, y) at the CG, inputs (u1, u2):
//   [x''; y''] = [-sin theta, eps cos theta; cos theta, eps sin theta] [u1; u2] - [0; g]
// The matrix has det = -eps, so for eps != 0 the law is static (no dynamic extension):
//   u1 = -sin theta ax + cos theta (ay + g),  u2 = (cos theta ax + sin theta (ay + g)) / eps,
// with (ax, ay) = -kp (p - p_r) - kd p'. Its zero dynamics (p = p_r, p' = 0) are
//   theta'' = (g / eps) sin theta: upright is a saddle, inverted a centre (the lateral force
// eps u2 acts below the CG, as in (2.43)). eps = 0 would need a dynamic extension of u1; it is
// reported as `singular`.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/math/angle.hpp"
#include "vtolkit/math/linear_solve.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec2.hpp"
#include "vtolkit/math/vec3.hpp"
#include "vtolkit/models/control_point.hpp"
#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

enum class YawChannel {
  linearise,  ///< psi is the fourth output (2.32)
  damp        ///< tau_z = -k wz (2.45); outputs (x, y, z) only
};

/// The normal form (2.32) at a state: zeta'' = A u + b, u = (tau_x, tau_y, tau_z, Tz).
template <class S>
struct NormalForm6 {
  Eigen::Matrix<S, 4, 4> A = Eigen::Matrix<S, 4, 4>::Zero();
  Eigen::Matrix<S, 4, 1> b = Eigen::Matrix<S, 4, 1>::Zero();
  S yaw{0}, yaw_rate{0};  ///< psi and psi' = T3 Omega
  bool singular{false};   ///< pitch at +-pi/2: T(eta), hence the psi row, undefined
};

/// (2.32) for the vehicle `model` at state s with R = R(q) (inertial frame, as printed).
template <class S>
NormalForm6<S> normal_form(const Vtol6Params<S>& model, const RigidBodyState<S>& s, const Mat3<S>& r,
                           S pitch_tol = default_pitch_tolerance<S>()) noexcept {
  using std::atan2;
  using std::sqrt;
  NormalForm6<S> nf;
  const S inv_m = S(1) / model.mass;
  const Mat3<S> re = r * model.coupling * inv_m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) nf.A(i, j) = re(i, j);  // (1/m) R E       (2.32)
    nf.A(i, 3) = r(i, 2) * inv_m;                        // (1/m) R ez      (2.32)
  }
  nf.b[2] = -model.gravity;                              // -g Ez           (2.32)
  // psi row, from the angles of R (2.27): cos theta = sqrt(R11^2 + R12^2) >= 0, sin theta = R13,
  // cos psi = R11 / cos theta, sin psi = -R12 / cos theta.
  const S ct = sqrt(r(0, 0) * r(0, 0) + r(0, 1) * r(0, 1));
  nf.yaw = atan2(S(-r(0, 1)), r(0, 0));
  if (!(ct > pitch_tol)) {
    nf.singular = true;
    return nf;
  }
  const S st = r(0, 2), cp = r(0, 0) / ct, sp = -r(0, 1) / ct, tt = st / ct;
  const Vec3<S>& w = s.body_rate;
  const Vec3<S>& in = model.inertia;
  const Vec3<S> t3(-cp * tt, sp * tt, S(1));                       // third row of T(eta) (2.29)
  const S roll_part = cp * w.x() - sp * w.y();
  nf.yaw_rate = w.z() - tt * roll_part;                             // psi' = T3 Omega (2.28)
  const S pitch_rate = sp * w.x() + cp * w.y();                     // theta' (2.28)
  const S t3_dot_omega = pitch_rate * (tt * nf.yaw_rate - roll_part / (ct * ct));
  const Vec3<S> gyro((in.z() - in.y()) * w.y() * w.z() / in.x(),    // I^-1 (Omega x I Omega)
                     (in.x() - in.z()) * w.z() * w.x() / in.y(),
                     (in.y() - in.x()) * w.x() * w.y() / in.z());
  for (int j = 0; j < 3; ++j) nf.A(3, j) = t3[j] / in[j];          // T3 I^-1         (2.32)
  nf.b[3] = t3_dot_omega - t3.dot(gyro);                            //                 (2.32)
  return nf;
}

template <class S>
struct Vtol6FeedbackDiagnostics {
  Vec3<S> position_error = Vec3<S>::Zero();  ///< x - x_r [m]
  Vec3<S> acceleration = Vec3<S>::Zero();    ///< commanded x'' = v_{1..3} (2.34) [m/s^2]
  S yaw{0}, yaw_rate{0}, yaw_error{0};       ///< psi, psi', wrap(psi - psi_r) (linearise only)
  S yaw_acceleration{0};                     ///< commanded psi'' (linearise) [rad/s^2]
};

template <class S>
struct Vtol6FeedbackOutput {
  Vtol6Input<S> input;  ///< Tz [N], tau [N m]
  Vtol6FeedbackDiagnostics<S> diag;
  NoMemory<S> memory_rate{};
  bool singular{false};
  Vtol6Input<S> plant_input() const noexcept { return input; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(input.thrust) && isfinite(input.torque.x()) && isfinite(input.torque.y()) &&
           isfinite(input.torque.z());
  }
};

/// Feedback linearisation (2.33) of (x, y, z[, psi]) for the general vehicle (2.30).
template <class S>
struct Vtol6FeedbackLinearisation {
  using Scalar = S;
  using Memory = NoMemory<S>;
  using Output = Vtol6FeedbackOutput<S>;

  Vtol6Params<S> model;                              ///< the vehicle it inverts (m, g, I, E)
  Vec3<S> target_position = Vec3<S>::Zero();         ///< x_r [m]
  S target_yaw{0};                                   ///< psi_r [rad]
  S kp{1};                                           ///< position gain [1/s^2]
  S kd{2};                                           ///< velocity gain [1/s]
  S yaw_kp{1};                                       ///< [1/s^2]
  S yaw_kd{2};                                       ///< [1/s]
  YawChannel yaw_channel = YawChannel::linearise;
  S yaw_damping{0};                                  ///< k of tau_z = -k wz [N m s] (damp)
  S pitch_tolerance = default_pitch_tolerance<S>();
  double solve_tolerance = 1e-12;

  // the Controller interface (sim/concepts.hpp) on the rigid-body plants
  Memory initial_memory(S /*t*/, const RigidBodyKinematics<S>&) const noexcept { return {}; }
  Output compute(S /*t*/, const RigidBodyKinematics<S>& k, const Memory&) const noexcept { return compute(k.state, k.R); }
  /// The set-point at rest, which the plant's metrics measure against.
  PointReference<S> reference_point(S /*t*/) const noexcept { return {target_position, Vec3<S>::Zero()}; }

  Output compute(const RigidBodyState<S>& s) const noexcept { return compute(s, rotation_matrix(s.attitude)); }

  /// The law at state s with R = R(q) supplied.
  Output compute(const RigidBodyState<S>& s, const Mat3<S>& r) const noexcept {
    Output out;
    auto& d = out.diag;
    d.position_error = s.position - target_position;
    d.acceleration = d.position_error * (-kp) - s.velocity * kd;  // (2.34): x'' = v
    if (yaw_channel == YawChannel::damp) {
      // rows 1-3 of (2.32) with tau_z = -k wz known: (1/m) R (E tau + Tz ez) = v + g Ez
      const S tau_z = -yaw_damping * s.body_rate.z();  // (2.45)
      Vec3<S> f = r.transpose() * (d.acceleration + unit_z<S>() * model.gravity) * model.mass;
      f -= model.coupling.col(2) * tau_z;
      Eigen::Matrix<S, 3, 3> a;
      a.col(0) = model.coupling.col(0);
      a.col(1) = model.coupling.col(1);
      a.col(2) = unit_z<S>();
      Vec3<S> u;
      out.singular = !solve_linear<S, 3>(a, f, u, solve_tolerance);  // (2.33), first three rows
      out.input.torque = Vec3<S>(u[0], u[1], tau_z);
      out.input.thrust = u[2];
      return out;  // the yaw diagnostics are left at 0: yaw is not an output here
    }
    const NormalForm6<S> nf = normal_form(model, s, r, pitch_tolerance);
    d.yaw = nf.yaw;
    d.yaw_rate = nf.yaw_rate;
    d.yaw_error = wrap_to_pi(S(nf.yaw - target_yaw));
    if (nf.singular) {
      out.singular = true;
      return out;
    }
    d.yaw_acceleration = -yaw_kp * d.yaw_error - yaw_kd * nf.yaw_rate;  // (2.34): psi'' = v4
    Eigen::Matrix<S, 4, 1> v;
    v << d.acceleration.x(), d.acceleration.y(), d.acceleration.z(), d.yaw_acceleration;
    Eigen::Matrix<S, 4, 1> u;
    out.singular = !solve_linear<S, 4>(nf.A, Eigen::Matrix<S, 4, 1>(v - nf.b), u, solve_tolerance);  // (2.33)
    out.input.torque = Vec3<S>(u[0], u[1], u[2]);
    out.input.thrust = u[3];
    return out;
  }
};

// ---- zero dynamics (2.39)-(2.42) ----------------------------------------------------------------

/// The zero dynamics of the linearising law for the vehicle (2.30) with E of (2.38) (lateral force
/// a distance l below the CG; l < 0: above), re-derived (docs/thesis-errata.md#2.40). On x = x_r, v = 0, psi = psi' = 0
/// (2.28) gives wx = cos theta phi', wy = theta', wz = sin theta phi', and holding x'' = 0, psi'' = 0:
///   Tz = m g cos theta cos phi,  tau_x = l m g sin phi,  tau_y = l m g sin theta cos phi      (2.40)
///   tau_z = l m g (Izz/Ixx) tan theta sin phi
///           + phi' theta' (Izz sec theta + Izz (Iyy - Izz)/Ixx sin theta tan theta + (Iyy - Ixx) cos theta)
///   (2.40) prints -(Iyy - Ixx) cos theta: a sign slip, harmless for Ixx = Iyy)
///   phi''   = (l m g / Ixx) sec theta sin phi + (1 - (Izz - Iyy)/Ixx) tan theta phi' theta'  (2.41)
///   theta'' = (l m g / Iyy) sin theta cos phi - ((Ixx - Izz)/Iyy) cos theta sin theta phi'^2 (2.41)
/// ((2.41) prints sin theta for the first tan theta and Ixx^2, Iyy^2 for Ixx, Iyy.)
template <class S>
struct ZeroDynamics6 {
  S mass{1}, gravity = S(9.81), eccentricity{1};  ///< m [kg], g [m/s^2], l [m]
  Vec3<S> inertia = Vec3<S>(S(1), S(1), S(1));    ///< (Ixx, Iyy, Izz) [kg m^2]

  /// (phi'', theta'') at (phi, theta, phi', theta') (2.41, corrected).
  Vec2<S> acceleration(S phi, S theta, S phi_dot, S theta_dot) const noexcept {
    using std::cos;
    using std::sin;
    const S k = eccentricity * mass * gravity, ixx = inertia.x(), iyy = inertia.y(), izz = inertia.z();
    const S ct = cos(theta), st = sin(theta), cf = cos(phi), sf = sin(phi), tt = st / ct;
    return Vec2<S>(k / ixx * sf / ct + (S(1) - (izz - iyy) / ixx) * tt * phi_dot * theta_dot,  // (2.41)
                   k / iyy * st * cf - (ixx - izz) / iyy * ct * st * phi_dot * phi_dot);      // (2.41)
  }

  /// The inputs that hold the outputs, (tau_x, tau_y, tau_z, Tz) (2.40, corrected).
  Eigen::Matrix<S, 4, 1> inputs(S phi, S theta, S phi_dot, S theta_dot) const noexcept {
    using std::cos;
    using std::sin;
    const S k = eccentricity * mass * gravity, ixx = inertia.x(), iyy = inertia.y(), izz = inertia.z();
    const S ct = cos(theta), st = sin(theta), cf = cos(phi), sf = sin(phi), tt = st / ct;
    Eigen::Matrix<S, 4, 1> u;
    u << k * sf, k * st * cf,                                                                   // (2.40)
        k * izz / ixx * tt * sf +
            phi_dot * theta_dot * (izz / ct + izz * (iyy - izz) / ixx * st * tt + (iyy - ixx) * ct),  // (2.40)
        mass * gravity * ct * cf;                                                               // (2.40)
    return u;
  }

  /// Squared eigenvalues of the linearisation (2.42) at phi = k_phi pi, theta = k_theta pi:
  /// (l m g / Ixx) (-1)^(k_phi + k_theta) and (l m g / Iyy) (-1)^(k_phi + k_theta). Positive (a
  /// saddle: two real pairs) where the vehicle is upright (k_phi + k_theta even) for l > 0.
  Vec2<S> squared_eigenvalues(int k_phi, int k_theta) const noexcept {
    const S sign = ((k_phi + k_theta) % 2 == 0) ? S(1) : S(-1);
    const S k = eccentricity * mass * gravity;
    return Vec2<S>(sign * k / inertia.x(), sign * k / inertia.y());  // (2.42)
  }
};

// ---- PVTOL ----------------------------------------------------------------------------------

template <class S>
struct PvtolFeedbackDiagnostics {
  Vec2<S> position_error = Vec2<S>::Zero();  ///< (x - x_r, y - y_r) at the CG
  Vec2<S> acceleration = Vec2<S>::Zero();    ///< commanded (x'', y'')
};

template <class S>
struct PvtolFeedbackOutput {
  S u1{0}, u2{0};
  PvtolFeedbackDiagnostics<S> diag;
  NoMemory<S> memory_rate{};
  bool singular{false};
  PvtolInput<S> plant_input() const noexcept { return {u1, u2}; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(u1) && isfinite(u2);
  }
};

/// Feedback linearisation of the PVTOL's CG position (x, y) with eps != 0 (static law; see the
/// file comment). Fits PvtolClosedLoop: it receives the control-point state of its own eps and
/// converts back to the CG.
template <class S>
struct PvtolFeedbackLinearisation {
  using Scalar = S;
  using Memory = NoMemory<S>;
  using Output = PvtolFeedbackOutput<S>;

  S gravity = S(1);   ///< g assumed [m/s^2]
  S epsilon = S(0);   ///< eps assumed [m]; 0 is singular (needs a dynamic extension)
  Vec2<S> target = Vec2<S>::Zero();  ///< (x_r, y_r) [m]
  S kp{1}, kd{2};     ///< [1/s^2], [1/s]
  S min_epsilon = S(1e-12);

  Memory initial_memory(const ControlPointState<S>&) const noexcept { return {}; }

  // the Controller interface (sim/concepts.hpp) on the PVTOL plant
  Memory initial_memory(S /*t*/, const PvtolKinematics<S>&) const noexcept { return {}; }
  Output compute(S /*t*/, const PvtolKinematics<S>& k, const Memory&) const noexcept {
    return compute_cg(k.cg, k.c, k.s);
  }
  /// The set-point at rest, which the plant's metrics measure against.
  PlanarReference<S> reference_point(S /*t*/) const noexcept { return {target.x(), target.y(), S(0), S(0)}; }

  Output compute(const PvtolState<S>& cg, const Memory&) const noexcept {
    using std::cos;
    using std::sin;
    return compute_cg(cg, S(cos(cg.theta)), S(sin(cg.theta)));
  }
  Output compute(const ControlPointState<S>& p, const Memory& m) const noexcept {
    return compute(to_centre_of_gravity(p, epsilon), m);
  }
  Output compute(const ControlPointState<S>& p, const Memory&, S c, S sn) const noexcept {
    PvtolState<S> cg;  // inverse of (2.25), corrected
    cg.x = p.lambda_x + epsilon * sn;
    cg.vx = p.sigma_x + epsilon * p.omega * c;
    cg.y = p.lambda_y - epsilon * c;
    cg.vy = p.sigma_y + epsilon * p.omega * sn;
    cg.theta = p.theta;
    cg.omega = p.omega;
    return compute_cg(cg, c, sn);
  }

  static constexpr int switch_count = 0;
  std::array<S, 0> switching(const ControlPointState<S>&, const Memory&) const noexcept { return {}; }

 private:
  Output compute_cg(const PvtolState<S>& cg, S c, S sn) const noexcept {
    using std::abs;
    Output out;
    auto& d = out.diag;
    d.position_error = Vec2<S>(cg.x - target.x(), cg.y - target.y());
    d.acceleration = Vec2<S>(-kp * d.position_error.x() - kd * cg.vx, -kp * d.position_error.y() - kd * cg.vy);
    const S ax = d.acceleration.x(), ay = d.acceleration.y() + gravity;
    out.u1 = -sn * ax + c * ay;  // inverse of (2.24)'s input matrix
    if (!(abs(epsilon) > min_epsilon)) {
      out.singular = true;
      return out;
    }
    out.u2 = (c * ax + sn * ay) / epsilon;
    return out;
  }
};

}  // namespace vtolkit
