// The 6DOF cascade of Chapter 5 with the normal drag in the outer loop (Chapter 6;
// docs/chapter6.md): the same four stages as Cascade6Controller, with
//   * the closed-loop acceleration of the model, a = (T_bar/m) r3 - g Ez + A(v - w_wind, r3)/m, the drag
//     at the CG airspeed the plant (aero::AeroVtol6) uses -- exact at the value level (section 2);
//   * its rate a' = (T_bar'/m) r3 + (T_bar/m) r3' + (A_v v' + A_r3 r3')/m with v' ~ sigma' = a, the
//     thesis's approximation (2.71) in derivative form (section 2);
//   * the inversion stage replaced by the aero-aware inverse of aero_thrust_inversion.hpp, (a)
//     approximate (fixed-point passes, frozen-gain rates) or (b) numerical (Newton, implicit-function
//     rates), fed F = a_d + g Ez, F' = a_d', F'' = a_d'', v = v_CG - w_wind, v' = a, v'' = a'.
// The thrust law is unchanged: T_bar = m F.r3 minimises |psi| with psi = a - a_d (section 2). With the
// attitude converged (r3 = r3d) psi = 0 exactly, so the translational error obeys its designed dynamics
// and a constant wind leaves no standing offset. With the model disabled the law is Cascade6Controller's.
// Allocation-free, no exceptions.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/control/aero_thrust_inversion.hpp"
#include "vtolkit/control/cascade6_controller.hpp"
#include "vtolkit/control/memory_tuple.hpp"

namespace vtolkit {

enum class AeroInversionMethod { approximate, numerical };

template <class S, class Memory>
struct AeroCascade6Output : Cascade6Output<S, Memory> {
  AeroInversionStatus inversion_status{AeroInversionStatus::converged};
  int inversion_iterations{0};  ///< Newton iterations or fixed-point passes
  S inversion_residual{0};      ///< |k r3d + A(v, r3d)/m - F| [m/s^2]
  Vec3<S> drag = Vec3<S>::Zero();  ///< the model's A(v - w_wind, r3) [N]
};

template <class S, class VirtualControl, class ThrustLaw, class Attitude, class Coefficient>
struct AeroCascade6Controller {
  using Scalar = S;
  /// The parts' memories, as Cascade6Controller: the virtual control's, then the attitude stage's.
  using Memory = MemoryTuple<typename VirtualControl::Memory, typename Attitude::Memory>;
  using Output = AeroCascade6Output<S, Memory>;

  VirtualControl virtual_control;
  ThrustLaw thrust_law;
  Attitude attitude;
  SymmetricVtolParams<S> vehicle;
  S yaw_damping = S(0.02);
  ReferenceTrajectory<S> reference;
  AeroInversionModel<S, Coefficient> aero{};  ///< the controller's drag model (mass: vehicle.mass)
  Vec3<S> wind = Vec3<S>::Zero();             ///< the wind the controller assumes [m/s]
  AeroInversionMethod method = AeroInversionMethod::numerical;
  int passes = 2;                             ///< (a): fixed-point passes
  AeroNewtonSettings<S> newton{};             ///< (b)

  S offset() const noexcept { return control_point_offset(vehicle); }
  Memory initial_memory() const noexcept { return Memory{}; }

  // ---- the Controller interface (sim/concepts.hpp) on the rigid-body plants, as Cascade6Controller
  Memory initial_memory(S /*t*/, const RigidBodyKinematics<S>&) const noexcept { return Memory{}; }
  Output compute(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate(k.state, k.R, mem, t);
  }
  /// The same output (the inversion's status and the diagnostics cost little against the root).
  Output compute_inputs(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate(k.state, k.R, mem, t);
  }
  std::array<S, 3> switching(S t, const RigidBodyKinematics<S>& k, const Memory& mem) const noexcept {
    return switching(k.state, k.R, mem, t);
  }
  /// The reference of the control point at time t, which the plant's metrics measure against.
  PointReference<S> reference_point(S t) const noexcept {
    const ReferenceJet<S> r = reference.jet(t);
    return {r.p, r.v};
  }

  Output compute(const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem, S t) const noexcept {
    return evaluate(s, R, mem, t);
  }
  Output compute(const RigidBodyState<S>& s, const Memory& mem, S t) const noexcept {
    return evaluate(s, rotation_matrix(s.attitude), mem, t);
  }
  Output compute_inputs(const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem, S t) const noexcept {
    return evaluate(s, R, mem, t);
  }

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
  Output evaluate(const RigidBodyState<S>& s, const Mat3<S>& R, const Memory& mem, S t) const noexcept {
    Output out;
    const S m = vehicle.mass, g = vehicle.gravity, c = offset();
    const Vec3<S>& w = s.body_rate;
    const ReferenceJet<S> ref = reference.jet(t);
    const TrackingError6<S> x = tracking_error(s, R, ref);
    const Vec3<S> r3 = R.col(2);
    const Vec3<S> r3_dot = thrust_axis_rate(R, w);
    const Vec3<S> v_air = s.velocity - wind;  // the CG airspeed (docs/chapter6.md section 2)

    // 1. virtual control, F = a_d + g Ez
    const auto& vm = mem.template get<0>();
    const Vec3<S> a_d = virtual_control.value(x, vm);
    Vec3<S> F = a_d;
    F.z() += g;
    // 3. thrust law, the model's acceleration with the drag, and the derivatives of a_d
    const S Tm = thrust_law.value(F, r3);
    aero::NormalDragJet<S> drag{};
    if (aero.enabled) drag = aero::normal_drag_jet(aero.drag, aero.coefficient, v_air, r3, aero::JetOrder::first);
    Vec3<S> a = r3 * Tm + drag.force / m;
    a.z() -= g;                                                           // (2.48) + A/m
    const Vec3<S> a_d_dot = virtual_control.rate(x, a, a_d, vm);
    const S Tm_dot = thrust_law.rate(F, a_d_dot, r3, r3_dot);
    const Vec3<S> A_dot = drag.d_v * a + drag.d_r3 * r3_dot;            // v' ~ sigma' = a (2.71)
    const Vec3<S> a_dot = r3 * Tm_dot + r3_dot * Tm + A_dot / m;
    const Vec3<S> a_d_ddot = virtual_control.accel(x, a, a_dot, a_d, a_d_dot, vm);
    // 2. inversion with the drag model (docs/chapter6.md sections 4-6)
    const AeroInversionRatesInput<S> rates{a_d_dot, a_d_ddot, a, a_dot};
    const AeroThrustInversion<S> inv =
        method == AeroInversionMethod::approximate
            ? approximate_aero_inversion(aero, F, v_air, rates, passes, g)
            : numerical_aero_inversion(aero, F, v_air, rates, r3, newton);  // warm start: the current axis
    const DesiredThrustDirection<S>& d = inv.direction;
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
    out.mu_norm = sqrt(x.e.squaredNorm() + x.e_dot.squaredNorm());
    out.inversion_status = inv.status;
    out.inversion_iterations = inv.iterations;
    out.inversion_residual = inv.residual;
    out.drag = drag.force;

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
