// Attitude backstepping of the 6DOF cascade (Chapter 5; docs/chapter5.md#sec-3, #sec-4): the
// lateral angular accelerations (wx', wy') that steer the thrust axis r3 = R ez onto the desired
// direction r3d(t) of thrust_direction_inversion.hpp. Two orientation errors:
//
// (A) EulerAttitudeBackstepping, roll/pitch angles (thesis-consistent, exact linear error
//     dynamics). phi_d = atan2(-r3d_y, r3d_z), theta_d = asin(r3d_x) (r3 = (st, -ct sf, ct cf), (2.27));
//     psi is free. zeta = (wrap(phi - phi_d), theta - theta_d). Rows 1-2 of T(eta) (2.29):
//       (phi', theta') = M (wx, wy),  M = [cp/ct, -sp/ct; sp, cp],  det M = 1/ct,
//       M^-1 = [cp ct, sp; -sp ct, cp]
//     and imposing zeta'' = -d1 zeta - d2 zeta' exactly gives
//       (wx', wy') = M^-1 ((phi_d'', theta_d'') - d1 zeta - d2 zeta' - M' (wx, wy)).
//     Derivatives of the desired angles from r3d, r3d', r3d'' = (x, y, z) and dots:
//       theta_d' = x'/sqrt(D), theta_d'' = x''/sqrt(D) + x x'^2 / D^(3/2),  D = y^2 + z^2 = 1 - x^2
//       phi_d' = N/D, N = -z y' + y z',  phi_d'' = (N' D - N D')/D^2, N' = -z y'' + y z'', D' = 2(y y' + z z')
//     Singular where cos theta = 0 (T(eta)) or D = 0 (r3d = +-Ex, phi_d undefined).
//
// (B) SphereAttitudeBackstepping, a geometric error on S^2 with no angle singularity (DERIVED here;
//     docs/chapter5.md has the proof). q = r3, tangential angular velocity w = wx r1 + wy r2
//     (q' = w x q), q_d = r3d, w_d = q_d x q_d' (q_d' = w_d x q_d), theta_e = angle(q_d, q),
//       e   = theta_e n,   n = (q_d x q)/|q_d x q|   (the rotation vector of the error, tangent at q)
//       e_w = w - P_q w_d, P_q = I - q q^T
//     With V = d1 theta_e^2 / 2 + |e_w|^2 / 2, theta_e' = n . e_w, so choosing
//       w' = P_q w_d' - (q . w_d) q' - d1 e - d2 e_w         (w_d' = q_d x q_d'')
//     makes P_q e_w' = -d1 e - d2 e_w and V' = -d2 |e_w|^2. In a vertical plane e = zeta Ex,
//     e_w = zeta' Ex: zeta'' = -d1 zeta - d2 zeta', the PVTOL's roll loop (3.25), for |zeta| < pi.
//     Guaranteed: V non-increasing, so if V(0) < d1 pi^2 / 2 then theta_e < pi for all t. For a
//     constant r3d, (theta_e, e_w) -> 0 (LaSalle on the compact sublevel set) and locally
//     exponentially (poles of s^2 + d2 s + d1). For a moving r3d a cross-term Lyapunov function
//     gives exponential convergence at a rate that depends on sup |r3d'|, which grows with the
//     translational error: the growth-bound argument of the whole cascade is therefore not closed
//     for this error (docs/chapter5.md, section 4). Not guaranteed: from V(0) >= d1 pi^2 / 2 the error
//     may pass through the antipode q = -q_d, where n is undefined. No continuous feedback on S^2 is
//     globally asymptotically stable (Bhat and Bernstein's obstruction); this law is discontinuous
//     at the antipode only, where n is chosen as the body axis r1 (deterministic), so an exactly
//     inverted start at rest still turns (tested).
//
// Both return (wx', wy'); Cascade6Controller converts them to Tx, Ty with the gyroscopic terms.
// w' = wx' r1 + wy' r2 + wz (wx r2 - wy r1): the last term is subtracted in (B).
#pragma once

#include <cmath>

#include "vtolkit/control/thrust_direction_inversion.hpp"
#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/math/angle.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

template <class S>
struct AttitudeCommand6 {
  S wx_dot{0}, wy_dot{0};  ///< lateral body angular accelerations [rad/s^2]
  S error_angle{0};        ///< angle between r3 and r3d [rad]
  S zeta1{0}, zeta2{0};    ///< (A) roll and pitch errors [rad]; (B) components of e on r1, r2
  S zeta1_dot{0}, zeta2_dot{0};  ///< their rates ((B): e_w on r1, r2)
  S lyapunov{0};           ///< (B) V = d1 theta_e^2/2 + |e_w|^2/2; (A) the same in zeta
  bool singular{false};
};

template <class S>
struct EulerAttitudeBackstepping {
  using Memory = NoMemory<S>;  ///< no internal states
  S d1 = S(1), d2 = S(2);  ///< zeta'' = -d1 zeta - d2 zeta'  [1/s^2], [1/s]
  /// cos(theta) and cos(theta_d) = sqrt(D) below which the law reports `singular`: near the
  /// singularity the angle rates grow like 1/cos and an explicit integrator grinds to a halt.
  S tolerance = S(1e-3);

  AttitudeCommand6<S> compute(const Mat3<S>& R, const Vec3<S>& w, const DesiredThrustDirection<S>& d) const noexcept {
    using std::asin;
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    AttitudeCommand6<S> out;
    const Vec3<S>& q = d.r3d;
    const Vec3<S>& qd = d.r3d_dot;
    const Vec3<S>& qdd = d.r3d_ddot;
    const S D = q.y() * q.y() + q.z() * q.z();
    // current angles (2.27): third column (st, -ct sf, ct cf), first row (ct cp, -ct sp, st)
    const S st = R(0, 2);
    const S ct = sqrt(R(0, 0) * R(0, 0) + R(0, 1) * R(0, 1));
    if (!(ct > tolerance) || !(D > tolerance * tolerance)) {  // pitch +-pi/2 or r3d = +-Ex
      out.singular = true;
      return out;
    }
    const S phi = atan2(S(-R(1, 2)), S(R(2, 2)));
    const S psi = atan2(S(-R(0, 1)), S(R(0, 0)));
    const S theta = atan2(st, ct);
    const S cp = cos(psi), sp = sin(psi);
    // desired angles and their derivatives
    const S sD = sqrt(D);
    const S phi_d = atan2(S(-q.y()), S(q.z()));
    const S theta_d = asin(q.x() > S(1) ? S(1) : (q.x() < S(-1) ? S(-1) : q.x()));
    const S theta_d_dot = qd.x() / sD;
    const S theta_d_ddot = qdd.x() / sD + q.x() * qd.x() * qd.x() / (D * sD);
    const S N = -q.z() * qd.y() + q.y() * qd.z();
    const S N_dot = -q.z() * qdd.y() + q.y() * qdd.z();
    const S D_dot = S(2) * (q.y() * qd.y() + q.z() * qd.z());
    const S phi_d_dot = N / D;
    const S phi_d_ddot = (N_dot * D - N * D_dot) / (D * D);
    // current rates, rows 1-3 of T(eta) (2.29)
    const S wx = w.x(), wy = w.y();
    const S phi_dot = (cp * wx - sp * wy) / ct;
    const S theta_dot = sp * wx + cp * wy;
    const S psi_dot = (-cp * st * wx + sp * st * wy) / ct + w.z();
    // errors
    const S z1 = wrap_to_pi(S(phi - phi_d)), z2 = theta - theta_d;
    const S z1d = phi_dot - phi_d_dot, z2d = theta_dot - theta_d_dot;
    // desired angular accelerations of the angles and M' (wx, wy)
    const S ct2 = ct * ct;
    const S m11_dot = (-sp * psi_dot * ct + cp * st * theta_dot) / ct2;
    const S m12_dot = (-cp * psi_dot * ct - sp * st * theta_dot) / ct2;
    const S m21_dot = cp * psi_dot, m22_dot = -sp * psi_dot;
    const S r1 = phi_d_ddot - d1 * z1 - d2 * z1d - (m11_dot * wx + m12_dot * wy);
    const S r2 = theta_d_ddot - d1 * z2 - d2 * z2d - (m21_dot * wx + m22_dot * wy);
    out.wx_dot = cp * ct * r1 + sp * r2;   // M^-1
    out.wy_dot = -sp * ct * r1 + cp * r2;
    out.zeta1 = z1;
    out.zeta2 = z2;
    out.zeta1_dot = z1d;
    out.zeta2_dot = z2d;
    out.lyapunov = S(0.5) * (d1 * (z1 * z1 + z2 * z2) + z1d * z1d + z2d * z2d);
    const Vec3<S> r3 = R.col(2);
    out.error_angle = atan2(S(sqrt(cross(q, r3).squaredNorm())), S(q.dot(r3)));
    return out;
  }
};

template <class S>
struct SphereAttitudeBackstepping {
  using Memory = NoMemory<S>;  ///< no internal states
  S d1 = S(1), d2 = S(2);  ///< V = d1 theta_e^2/2 + |e_w|^2/2  [1/s^2], [1/s]

  AttitudeCommand6<S> compute(const Mat3<S>& R, const Vec3<S>& w_body, const DesiredThrustDirection<S>& d) const noexcept {
    using std::atan2;
    using std::sqrt;
    AttitudeCommand6<S> out;
    const Vec3<S> r1 = R.col(0), r2 = R.col(1), q = R.col(2);
    const Vec3<S>& qd = d.r3d;
    const Vec3<S> w = r1 * w_body.x() + r2 * w_body.y();  // tangential angular velocity
    const Vec3<S> q_dot = cross(w, q);
    const Vec3<S> wd = cross(qd, d.r3d_dot);               // w_d
    const Vec3<S> wd_dot = cross(qd, d.r3d_ddot);          // w_d' (q_d' x q_d' = 0)
    const Vec3<S> c = cross(qd, q);
    const S sn = sqrt(c.squaredNorm()), cs = qd.dot(q);
    const S theta_e = atan2(sn, cs);
    Vec3<S> e;
    if (sn > S(1e-12)) e = c * (theta_e / sn);
    else if (cs > S(0)) e = c;  // theta_e / sin theta_e -> 1
    else e = r1 * theta_e;      // antipode: n undefined, rotate about the body x axis
    const Vec3<S> Pq_wd = wd - q * q.dot(wd);
    const Vec3<S> e_w = w - Pq_wd;
    const Vec3<S> Pq_wdd = wd_dot - q * q.dot(wd_dot);
    const Vec3<S> w_dot = Pq_wdd - q_dot * q.dot(wd) - e * d1 - e_w * d2;
    // w' = wx' r1 + wy' r2 + wz (wx r2 - wy r1)
    out.wx_dot = r1.dot(w_dot) + w_body.z() * w_body.y();
    out.wy_dot = r2.dot(w_dot) - w_body.z() * w_body.x();
    out.error_angle = theta_e;
    out.zeta1 = r1.dot(e);
    out.zeta2 = r2.dot(e);
    out.zeta1_dot = r1.dot(e_w);
    out.zeta2_dot = r2.dot(e_w);
    out.lyapunov = S(0.5) * (d1 * theta_e * theta_e + e_w.squaredNorm());
    return out;
  }
};

}  // namespace vtolkit
