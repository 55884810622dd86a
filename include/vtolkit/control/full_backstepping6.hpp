// Full backstepping with dynamic extension for the symmetric VTOL vehicle with the normal drag
// (Chapter 7, the design the thesis calls "unmanageably large"; derived in docs/chapter7.md).
//
// Model (the control point lambda = x + c r3, c = Ixx/(m l), (2.46)-(2.48), wz = 0, the drag
// evaluated with the control point's airspeed sigma - w_air, docs/chapter7.md section 1):
//   m lambda'' = T r3 - m g Ez + A(sigma - w_air, r3),   T = T_bar the control-point thrust   (7.11)
// Dynamic extension: T and T' are the controller's states, T'' its input. With the angular
// accelerations u = (wx', wy') (realised exactly by the lateral thrusts, (2.43)),
//   r3'' = r3''_0 + uy r1 - ux r2,   r3''_0 = wz (wx r1 + wy r2) - (wx^2 + wy^2) r3              (7.12)
//   m lambda'''' = M [T'', uy, ux]^T + b                                                        (7.13)
//   M = [r3 | (T I + A_r3) r1 | -(T I + A_r3) r2],  b = 2 T' r3' + T r3''_0 + A''|_{r3'' = r3''_0}
// (A_r3 r_i = dA.(0, r_i), the Jacobian's action, aero/normal_drag_time_jet.hpp). M is the decoupling
// matrix; det M = det K with K the tangential 2x2 block of T I + A_r3 (the K of (6.13)-(6.15)), so it
// is singular at T = 0 when the drag's r3-derivative is small, the classic singularity of the
// extension. With e_j = lambda^(j) - lambda_r^(j), the four-step backstepping
//   z1 = e0,  z_{i+1} = z_i' + z_{i-1} + k_i z_i  (z0 = 0),   nu = lambda_r'''' + e4,
//   e4 chosen so that z4' = -z3 - k4 z4                                                        (7.14)
// gives z_i' = z_{i+1} - z_{i-1} - k_i z_i (z5 = 0) and, for V = sum 1/2 |z_i|^2,
//   V' = -sum k_i |z_i|^2                                                                       (7.15)
// exactly, along the model (7.11) while M is invertible. The inputs then follow from
// M [T'', uy, ux]^T = m nu - b, and Tz = T + m c (wx^2 + wy^2) (2.47), Ty, Tx from (2.43).
//
// `singular` (never a NaN): the Frobenius condition number of M (columns 2, 3 scaled by 1/(m g), so 3
// at hover without drag) above max_condition, or T below min_thrust, or a non-finite evaluation.
// Allocation-free (fixed-size Eigen), no exceptions; templated on the scalar.
#pragma once

#include <Eigen/LU>
#include <array>
#include <cmath>

#include "vtolkit/aero/normal_drag_time_jet.hpp"
#include "vtolkit/control/aero_thrust_inversion.hpp"
#include "vtolkit/control/reference_trajectory.hpp"
#include "vtolkit/math/vec3.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

/// The dynamic extension's states: the control-point thrust T = T_bar [N] and its rate [N/s].
template <class S>
struct FullBacksteppingMemory {
  static constexpr int size = 2;
  S thrust{0};
  S thrust_rate{0};
  template <class It>
  void write(It it) const noexcept {
    it[0] = thrust;
    it[1] = thrust_rate;
  }
  template <class It>
  static FullBacksteppingMemory read(It it) noexcept {
    return {S(it[0]), S(it[1])};
  }
  FullBacksteppingMemory advanced(const FullBacksteppingMemory& rate, S dt) const noexcept {
    return {thrust + rate.thrust * dt, thrust_rate + rate.thrust_rate * dt};
  }
};

/// The four step gains k1..k4 [1/s] of (7.14).
template <class S>
struct FullBacksteppingGains {
  std::array<S, 4> k{S(2), S(2), S(2), S(2)};
};

template <class S>
struct FullBacksteppingDiagnostics {
  std::array<Vec3<S>, 4> z{};       ///< z1..z4 [m, m/s, m/s^2, m/s^3 up to the gains' units]
  std::array<S, 4> z_norm{};
  S lyapunov{0};                    ///< V = sum 1/2 |z_i|^2 (7.15)
  S lyapunov_rate{0};               ///< the law's own -sum k_i |z_i|^2 (the tests do not use it)
  S thrust{0}, thrust_rate{0};      ///< T, T' (the extension's states)
  S thrust_accel{0};                ///< the input T''
  Vec3<S> angular_accel = Vec3<S>::Zero();  ///< (wx', wy', 0) commanded
  S condition{3};                   ///< cond_F(M), scaled (3 at hover without drag)
  Vec3<S> drag = Vec3<S>::Zero();   ///< the model's A(sigma - w_air, r3) [N]
  ReferenceJet<S> reference{};
};

template <class S>
struct FullBacksteppingOutput {
  using Memory = FullBacksteppingMemory<S>;
  Vtol6Input<S> input;   ///< Tz [N], tau = (l Ty, -l Tx, tau_z) [N m] (2.44)
  S Tx{0}, Ty{0};        ///< lateral thrusts [N]
  S mu_norm{0};          ///< |[lambda - lambda_r; sigma - lambda_r']|
  FullBacksteppingDiagnostics<S> diag;
  Memory memory_rate{};
  bool singular{false};
  Vtol6Input<S> plant_input() const noexcept { return input; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(input.thrust) && isfinite(input.torque.x()) && isfinite(input.torque.y()) &&
           isfinite(input.torque.z());
  }
};

template <class S, class Coefficient>
struct FullBackstepping6Controller {
  using Scalar = S;
  using Memory = FullBacksteppingMemory<S>;
  using Output = FullBacksteppingOutput<S>;

  SymmetricVtolParams<S> vehicle;
  FullBacksteppingGains<S> gains{};
  S yaw_damping = S(0.02);                       ///< tau_z = -k wz (2.45)
  ReferenceTrajectory<S> reference;
  AeroInversionModel<S, Coefficient> aero{};     ///< the drag model (enabled, drag, coefficient)
  Vec3<S> wind = Vec3<S>::Zero();                ///< w_air assumed [m/s]
  S max_condition = S(3e3);                      ///< cond_F(M) above this: singular
  S min_thrust = S(1e-3);                        ///< T below this [N]: singular

  S offset() const noexcept { return control_point_offset(vehicle); }

  /// T(0) = m |lambda_r''(0) + g Ez| (the thrust the reference needs without drag, > 0 for any
  /// reference with |lambda_r''| < g), T'(0) = 0.
  Memory initial_memory(S t, const RigidBodyKinematics<S>&) const noexcept {
    using std::sqrt;
    ReferenceJet<S> r = reference.jet(t);
    r.a.z() += vehicle.gravity;
    return {vehicle.mass * sqrt(r.a.squaredNorm()), S(0)};
  }
  Output compute(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate(k.state, k.R, mem, t);
  }
  Output compute_inputs(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate(k.state, k.R, mem, t);
  }
  PointReference<S> reference_point(S t) const noexcept {
    const ReferenceJet<S> r = reference.jet(t);
    return {r.p, r.v};
  }
  static constexpr int switch_count = 1;
  std::array<S, switch_count> switching(S t, const RigidBodyKinematics<S>&, const Memory&) const noexcept {
    return {reference.switching(t)};
  }

  /// The coefficients c[i][j] of z_{i+1} = sum_j c[i][j] e_j (7.14), j = 0..4 (row 3 has c[3][4] = 0).
  std::array<std::array<S, 5>, 4> z_coefficients() const noexcept {
    std::array<std::array<S, 5>, 4> c{};
    c[0][0] = S(1);
    for (int i = 0; i < 3; ++i)  // z_{i+2} = z_{i+1}' + z_i + k_{i+1} z_{i+1}
      for (int j = 0; j < 5; ++j) {
        S x = gains.k[i] * c[i][j];
        if (j > 0) x += c[i][j - 1];      // the derivative shifts e_j -> e_{j+1}
        if (i > 0) x += c[i - 1][j];
        c[i + 1][j] = x;
      }
    return c;
  }

  Output evaluate(const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem, S t) const noexcept {
    using std::isfinite;
    using std::sqrt;
    Output out;
    const S m = vehicle.mass, g = vehicle.gravity, c = offset();
    const Vec3<S>& w = s.body_rate;
    const ReferenceJet<S> ref = reference.jet(t);
    const ControlPoint6<S> p = to_control_point(s, c, R);  // (2.46)
    const Vec3<S> r1 = R.col(0), r2 = R.col(1), r3 = R.col(2);
    const Vec3<S> r3_dot = thrust_axis_rate(R, w);                                           // wy r1 - wx r2
    const Vec3<S> r3_ddot0 = (r1 * w.x() + r2 * w.y()) * w.z() - r3 * (w.x() * w.x() + w.y() * w.y());  // (7.12)
    const S T = mem.thrust, T_dot = mem.thrust_rate;

    // lambda'', lambda''' and the drift of lambda'''' along (7.11), the drag at the control point
    aero::NormalDragMotion<S> drag{};
    if (aero.enabled) drag = aero::normal_drag_motion(aero.drag, aero.coefficient, Vec3<S>(p.sigma - wind), r3);
    Vec3<S> l2 = (r3 * T + drag.force) / m;  // (7.11)
    l2.z() -= g;
    Vec3<S> A1 = Vec3<S>::Zero(), A2 = Vec3<S>::Zero(), D1 = Vec3<S>::Zero(), D2 = Vec3<S>::Zero();
    if (aero.enabled) A1 = drag.rate(l2, r3_dot);                          // (7.10), v' = lambda''
    const Vec3<S> l3 = (r3 * T_dot + r3_dot * T + A1) / m;
    if (aero.enabled) {
      A2 = drag.accel(l3, r3_ddot0);                                       // (7.10), v'' = lambda'''
      D1 = drag.directional(Vec3<S>::Zero(), r1);                          // A_r3 r1
      D2 = drag.directional(Vec3<S>::Zero(), r2);                          // A_r3 r2
    }
    const Vec3<S> b = r3_dot * (S(2) * T_dot) + r3_ddot0 * T + A2;       // (7.13)
    Mat3<S> M;
    M.col(0) = r3;
    M.col(1) = r1 * T + D1;
    M.col(2) = -(r2 * T + D2);

    // the backstepping errors (7.14)
    const std::array<Vec3<S>, 4> e = {Vec3<S>(p.lambda - ref.p), Vec3<S>(p.sigma - ref.v), Vec3<S>(l2 - ref.a),
                                      Vec3<S>(l3 - ref.j)};
    const auto cz = z_coefficients();
    FullBacksteppingDiagnostics<S>& dg = out.diag;
    for (int i = 0; i < 4; ++i) {
      Vec3<S> z = Vec3<S>::Zero();
      for (int j = 0; j < 4; ++j) z += e[j] * cz[i][j];
      dg.z[i] = z;
      dg.z_norm[i] = sqrt(z.squaredNorm());
      dg.lyapunov += S(0.5) * z.squaredNorm();                               // (7.15)
      dg.lyapunov_rate -= gains.k[i] * z.squaredNorm();
    }
    // z4' = sum_j c4j e_{j+1} = -z3 - k4 z4, with c44 = 1 (7.14)
    Vec3<S> e4 = -dg.z[2] - dg.z[3] * gains.k[3];
    for (int j = 0; j < 3; ++j) e4 -= e[j + 1] * cz[3][j];
    const Vec3<S> nu = ref.s + e4;

    // the decoupling (7.13): M [T'', uy, ux] = m nu - b, on the scaled matrix Ms = M diag(1, 1/(m g),
    // 1/(m g)); its Frobenius condition number |Ms|_F |Ms^-1|_F (3 for an orthogonal matrix, within a
    // factor 3 of the 2-norm one) from the cofactor inverse
    Mat3<S> Ms = M;
    Ms.col(1) /= m * g;
    Ms.col(2) /= m * g;
    const S det = Ms.determinant();
    const Mat3<S> Ms_inv = Ms.inverse();
    const S cond = det != S(0) ? sqrt(Ms.squaredNorm() * Ms_inv.squaredNorm()) : S(INFINITY);
    dg.condition = cond;
    Vec3<S> x = Ms_inv * Vec3<S>(nu * m - b);
    x[1] /= m * g;
    x[2] /= m * g;
    const bool ok = isfinite(cond) && cond <= max_condition && T >= min_thrust && x.allFinite();
    if (!ok) x.setZero();  // singular: a finite command (the run stops on the status)
    out.singular = !ok;
    const S T_ddot = x[0], uy = x[1], ux = x[2];

    const S ixx = vehicle.Ixx, izz = vehicle.Izz, l = vehicle.eccentricity;
    out.Ty = (ixx * ux + (izz - ixx) * w.y() * w.z()) / l;   // (2.43)
    out.Tx = -(ixx * uy + (ixx - izz) * w.x() * w.z()) / l;  // (2.43)
    out.input.thrust = physical_thrust(T, w, m, c);            // (2.47)
    out.input.torque = Vec3<S>(l * out.Ty, -l * out.Tx, yaw_damping_torque(S(w.z()), yaw_damping));  // (2.44), (2.45)
    out.memory_rate = {T_dot, T_ddot};
    out.mu_norm = sqrt(e[0].squaredNorm() + e[1].squaredNorm());
    dg.thrust = T;
    dg.thrust_rate = T_dot;
    dg.thrust_accel = T_ddot;
    dg.angular_accel = Vec3<S>(ux, uy, S(0));
    dg.drag = drag.force;
    dg.reference = ref;
    return out;
  }
};

}  // namespace vtolkit
