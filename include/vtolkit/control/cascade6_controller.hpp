// The 6DOF cascade controller of Chapter 5 (approximate backstepping; docs/chapter5.md,
// docs/derivations.md#chapter5) for the symmetric VTOL vehicle (2.43) at its control point (2.46)-(2.48), as the
// same pipeline of four swappable parts as the PVTOL cascade (cascade_controller.hpp):
//   1. virtual control       a_d, a_d', a_d''  (plain / saturated / added dynamics, tracking a reference)
//   2. inversion             k1 = m |F|, r3d = F/|F| and two derivatives, F = a_d + g Ez
//   3. thrust law            T_bar = m * law(F, r3): conventional k1, modified m F.r3, weighted,
//                            non-negative max(0, .) (thrust_law.hpp, Vec3 overloads)
//   4. attitude backstepping (wx', wy') steering r3 onto r3d (angles or sphere error)
// and the yaw damping tau_z = -k wz (2.45).
//
// Why the modified law is "approximate backstepping" (docs/chapter5.md#sec-2.4): with W = (1/2) e^T C1 e + (1/2)|e'|^2
// (e = lambda - lambda_r), W' = -e'^T C2 e' + e'^T psi along the closed loop, where
// psi = a - a_d = (T_bar/m) r3 - F is the perturbation of the otherwise negative-definite CLF
// derivative; |e'^T psi| <= |e'| |psi|, and T_bar = m F.r3 minimises |psi| over the thrust:
// |psi_mod| = |F| sin(angle), |psi_conv| = 2 |F| sin(angle/2), exactly (3.41).
//
// The derivatives of a_d are taken along the closed loop with the thrust the law commands:
// a = (T_bar/m) r3 - g Ez (2.48), a' = (T_bar'/m) r3 + (T_bar/m) r3', r3' = wy r1 - wx r2 (no input
// appears), so the attitude error obeys its designed dynamics exactly for every thrust law.
// The yaw-rate term of sigma' (symmetric_vtol.hpp) is not modelled: it vanishes for wz = 0, which
// tau_z = -k wz keeps (or restores exponentially).
//
// Inputs to the vehicle: lateral thrusts from I wx' = l Ty - (Izz - Ixx) wy wz and
// I wy' = -l Tx - (Ixx - Izz) wx wz (2.43), primary thrust Tz = T_bar + m c (wx^2 + wy^2) (2.47).
// Allocation-free, no exceptions; templated on the scalar.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/control/attitude_backstepping6.hpp"
#include "vtolkit/control/memory_tuple.hpp"
#include "vtolkit/control/reference_trajectory.hpp"
#include "vtolkit/control/thrust_direction_inversion.hpp"
#include "vtolkit/control/virtual_control6.hpp"
#include "vtolkit/math/inline.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

template <class S>
struct Cascade6Diagnostics {
  S k1{0};                                 ///< desired thrust m |F| [N]
  S T_bar{0}, T_bar_dot{0};                ///< control-point thrust [N], [N/s]
  Vec3<S> a_d = Vec3<S>::Zero();           ///< virtual control in use [m/s^2]
  Vec3<S> a_d_dot = Vec3<S>::Zero();
  Vec3<S> r3d = Vec3<S>::UnitZ();          ///< desired thrust direction
  Vec3<S> psi = Vec3<S>::Zero();           ///< interconnection a - a_d [m/s^2]
  S psi_norm{0};
  S mu_norm{0};                            ///< |[lambda - lambda_r; sigma - lambda_r']|
  AttitudeCommand6<S> attitude{};          ///< error angle, zeta, Lyapunov value
  ReferenceJet<S> reference{};
};

template <class S, class Memory>
struct Cascade6Output {
  Vtol6Input<S> input;  ///< Tz [N], tau = (l Ty, -l Tx, tau_z) [N m] of the general model (2.44)
  S Tx{0}, Ty{0};       ///< lateral thrusts of the symmetric vehicle [N]
  S mu_norm{0};         ///< |[lambda - lambda_r; sigma - lambda_r']| (the cost integrand)
  Cascade6Diagnostics<S> diag;
  Memory memory_rate{};
  bool singular{false};
  Vtol6Input<S> plant_input() const noexcept { return input; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(input.thrust) && isfinite(input.torque.x()) && isfinite(input.torque.y()) &&
           isfinite(input.torque.z());
  }
};

template <class S, class VirtualControl, class ThrustLaw, class Attitude>
struct Cascade6Controller {
  using Scalar = S;
  /// The parts' memories: the virtual control's (delta, delta' of the added dynamics) and the
  /// attitude stage's (none for the angles and sphere errors; Chapter 7's filters would go here).
  using Memory = MemoryTuple<typename VirtualControl::Memory, typename Attitude::Memory>;
  using Output = Cascade6Output<S, Memory>;

  VirtualControl virtual_control;
  ThrustLaw thrust_law;
  Attitude attitude;
  SymmetricVtolParams<S> vehicle;  ///< m, g, Ixx, Izz, l assumed by the controller
  S yaw_damping = S(0.02);         ///< k of tau_z = -k wz [N m s] (2.45)
  ReferenceTrajectory<S> reference;

  S offset() const noexcept { return control_point_offset(vehicle); }  // c = Ixx/(m l) (2.47)

  Memory initial_memory() const noexcept { return Memory{}; }

  // ---- the Controller interface (sim/concepts.hpp) on the rigid-body plants ---------------------
  Memory initial_memory(S /*t*/, const RigidBodyKinematics<S>&) const noexcept { return Memory{}; }
  Output compute(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate<true>(k.state, k.R, mem, t);
  }
  Output compute_inputs(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate<false>(k.state, k.R, mem, t);
  }
  std::array<S, 3> switching(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return switching(k.state, k.R, mem, t);
  }
  /// The reference of the control point at time t, which the plant's metrics measure against.
  PointReference<S> reference_point(S t) const noexcept {
    const ReferenceJet<S> r = reference.jet(t);
    return {r.p, r.v};
  }

  /// The control law at time t for the CG state `s` with R = R(q) supplied.
  Output compute(const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem, S t) const noexcept {
    return evaluate<true>(s, R, mem, t);
  }
  Output compute(const RigidBodyState<S>& s, const Memory& mem, S t) const noexcept {
    return evaluate<true>(s, rotation_matrix(s.attitude), mem, t);
  }
  /// Only what the closed loop integrates (diagnostics left at their defaults).
  Output compute_inputs(const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem, S t) const noexcept {
    return evaluate<false>(s, R, mem, t);
  }

  /// Switching functions (sign changes are discontinuities of the law, located as events): the
  /// reference step, the non-negative clamp, the added-dynamics region.
  static constexpr int switch_count = 3;
  std::array<S, switch_count> switching(const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem,
                                        S t) const noexcept {
    std::array<S, switch_count> out{reference.switching(t), S(1), S(1)};
    const TrackingError6<S> x = tracking_error(s, R, reference.jet(t));
    const Vec3<S> a_d = virtual_control.value(x, mem.template get<0>());
    Vec3<S> F = a_d;
    F.z() += vehicle.gravity;
    if constexpr (requires { thrust_law.switching(F, F); }) out[1] = thrust_law.switching(F, Vec3<S>(R.col(2)));
    if constexpr (requires { virtual_control.switching(a_d); }) out[2] = virtual_control.switching(a_d);
    return out;
  }

  TrackingError6<S> tracking_error(const RigidBodyState<S>& s, const Mat3<S>& R, const ReferenceJet<S>& ref) const noexcept {
    const ControlPoint6<S> p = to_control_point(s, offset(), R);  // (2.46)
    TrackingError6<S> x;
    x.e = p.lambda - ref.p;
    x.e_dot = p.sigma - ref.v;
    x.ref = ref;
    return x;
  }

 private:
  template <bool kDiagnostics>
  VTOLKIT_ALWAYS_INLINE Output evaluate(const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem,
                                        S t) const noexcept {
    Output out;
    const S m = vehicle.mass, g = vehicle.gravity, c = offset();
    const Vec3<S>& w = s.body_rate;
    const ReferenceJet<S> ref = reference.jet(t);
    const TrackingError6<S> x = tracking_error(s, R, ref);
    const Vec3<S> r3 = R.col(2);
    const Vec3<S> r3_dot = thrust_axis_rate(R, w);  // wy r1 - wx r2

    // 1. virtual control, F = a_d + g Ez
    const auto& vm = mem.template get<0>();
    const Vec3<S> a_d = virtual_control.value(x, vm);
    Vec3<S> F = a_d;
    F.z() += g;
    // 3. thrust law (per unit mass), then the closed-loop acceleration and the derivatives of a_d
    const S Tm = thrust_law.value(F, r3);
    Vec3<S> a = r3 * Tm;
    a.z() -= g;                                                          // (2.48)
    const Vec3<S> a_d_dot = virtual_control.rate(x, a, a_d, vm);
    const S Tm_dot = thrust_law.rate(F, a_d_dot, r3, r3_dot);
    const Vec3<S> a_dot = r3 * Tm_dot + r3_dot * Tm;
    const Vec3<S> a_d_ddot = virtual_control.accel(x, a, a_dot, a_d, a_d_dot, vm);
    // 2. inversion
    const DesiredThrustDirection<S> d =
        invert_thrust_direction(F, a_d_dot, a_d_ddot, S(g * default_inversion_tolerance<S>()));
    // 4. attitude backstepping
    const AttitudeCommand6<S> att = attitude.compute(R, w, d);

    const S ixx = vehicle.Ixx, izz = vehicle.Izz, l = vehicle.eccentricity;
    out.Ty = (ixx * att.wx_dot + (izz - ixx) * w.y() * w.z()) / l;   // (2.43)
    out.Tx = -(ixx * att.wy_dot + (ixx - izz) * w.x() * w.z()) / l;  // (2.43)
    const S T_bar = m * Tm;
    out.input.thrust = physical_thrust(T_bar, w, m, c);                 // (2.47)
    out.input.torque = Vec3<S>(l * out.Ty, -l * out.Tx, yaw_damping_torque(S(w.z()), yaw_damping));  // (2.44), (2.45)
    out.singular = d.singular || att.singular;
    out.memory_rate.template get<0>() = virtual_control.memory_rate(x, a, a_dot, a_d, a_d_dot, vm);
    using std::sqrt;
    if constexpr (!kDiagnostics) return out;  // the closed loop's metrics are the plant's
    out.mu_norm = sqrt(x.e.squaredNorm() + x.e_dot.squaredNorm());

    Cascade6Diagnostics<S>& dg = out.diag;
    dg.k1 = m * d.k1;
    dg.T_bar = T_bar;
    dg.T_bar_dot = m * Tm_dot;
    dg.a_d = a_d;
    dg.a_d_dot = a_d_dot;
    dg.r3d = d.r3d;
    dg.psi = a - a_d;
    dg.psi_norm = sqrt(dg.psi.squaredNorm());
    dg.mu_norm = out.mu_norm;
    dg.attitude = att;
    dg.reference = ref;
    return out;
  }
};

}  // namespace vtolkit
