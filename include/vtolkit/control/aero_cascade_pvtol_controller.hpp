// The PVTOL cascade of Chapters 3-4 with the normal drag in the outer loop (Chapter 6, the planar
// cylindrical vehicle; docs/chapter6.md sections 11-12): the four stages of CascadeController with
//   * the model's control-point acceleration a = r(theta) u1_bar + g_vec + A(v - w, r)/m, the drag
//     at the CG airspeed the plant (aero::AeroPvtol) uses -- exact at the value level;
//   * its rate a' = r' omega u1_bar + r u1_bar' + (A_v v' + A_r r')/m with v' ~ sigma' = a ((2.71) in
//     derivative form; exact for eps = 0, where the control point is the CG);
//   * the inversion stage: the aero-aware inverse of aero_thrust_inversion.hpp on the plane embedded in
//     space ((x, y) -> (x, 0, y)): F, v and the thrust axis lie in that plane, so the inverse's plane
//     of F and v is the vehicle's plane (or the root is r = F/|F|) and its one angle is the roll. The
//     desired roll is k2 = atan2(-r3d_x, r3d_z), unwrapped near the k2 branch in memory, with
//     k2' = t.r3d', k2'' = t.r3d'' for t = dr/dk2 (r'' = t k2'' - r k2'^2);
//   * a reference: position tracking of lambda_r(t) = int_0^t v_r (the virtual control on the errors
//     plus the feed-forward lambda_r''), or velocity tracking (the outer state sigma only, one order
//     lower): a_d = v_r' - K (sigma - v_r), a_d' = v_r'' - K (a - v_r'), a_d'' = v_r''' - K (a' - v_r''),
//     K = diag(c12, c22).
// The thrust law is unchanged: u1_bar = F.r minimises |psi|, psi = a - a_d, because A is normal to r.
// With the aero model off, position tracking and a zero reference it is CascadeController bit for bit.
// Allocation-free, no exceptions.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/aero/aero_pvtol.hpp"
#include "vtolkit/control/aero_cascade6_controller.hpp"
#include "vtolkit/control/aero_thrust_inversion.hpp"
#include "vtolkit/control/cascade_controller.hpp"

namespace vtolkit {

enum class PlanarTracking { position, velocity };

/// The reference velocity v_r(t) [m/s] in the plane: `from` until `start`, then a C3 blend to `to`
/// over `duration` > 0, v_r = from + (to - from) h((t - start)/duration) with the septic smoothstep
/// h = 35 s^4 - 84 s^5 + 70 s^6 - 20 s^7 (h', h'', h''' vanish at both ends, so a_d'' and u2 stay
/// continuous). jet(t) returns its integral from 0 (the position reference) and three derivatives.
template <class S>
struct PlanarVelocityReference {
  Vec2<S> from = Vec2<S>::Zero(), to = Vec2<S>::Zero();
  S start{0}, duration{1};

  struct Jet {
    Vec2<S> p, v, a, j, s;  ///< int_0^t v_r, v_r, v_r', v_r'', v_r'''
  };
  bool zero() const noexcept { return from == Vec2<S>::Zero() && to == Vec2<S>::Zero(); }
  Jet jet(S t) const noexcept {
    const Vec2<S> dv = to - from;
    S tau = (t - start) / duration;
    const bool inside = tau > S(0) && tau < S(1);
    if (!(tau > S(0))) tau = S(0);
    if (!(tau < S(1))) tau = S(1);
    const S t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau;
    const S h = t4 * (S(35) - S(84) * tau + S(70) * t2 - S(20) * t3);
    const S H = t4 * tau * (S(7) - S(14) * tau + S(10) * t2 - S(2.5) * t3);  // int_0^tau h, H(1) = 1/2
    const S late = t - start - duration;
    Jet r;
    r.p = from * t + dv * (duration * H + (late > S(0) ? late : S(0)));
    r.v = from + dv * h;
    if (inside) {
      const S T = duration, u = S(1) - tau;
      r.a = dv * (S(140) * t3 * u * u * u / T);
      r.j = dv * (S(420) * t2 * u * u * (S(1) - S(2) * tau) / (T * T));
      r.s = dv * (S(840) * tau * u * (S(1) - S(5) * tau + S(5) * t2) / (T * T * T));
    } else {
      r.a = r.j = r.s = Vec2<S>::Zero();
    }
    return r;
  }
};

template <class S, class Memory>
struct AeroCascadePvtolOutput : CascadeOutput<S, Memory> {
  AeroInversionStatus inversion_status{AeroInversionStatus::converged};
  int inversion_iterations{0};     ///< Newton iterations or fixed-point passes
  S inversion_residual{0};         ///< |k1 r(k2) + A(v, r(k2))/m - F| [m/s^2]
  Vec2<S> drag = Vec2<S>::Zero();  ///< the model's A(v - w, r(theta)) [N]
  Vec2<S> velocity_error = Vec2<S>::Zero();  ///< sigma - v_r [m/s]
  Vec2<S> a = Vec2<S>::Zero(), a_dot = Vec2<S>::Zero();  ///< the model's sigma', sigma'' (feed-forward)
  Vec2<S> a_d_ddot = Vec2<S>::Zero();
};

template <class S, class VirtualControl, class ThrustLaw, class Coefficient>
struct AeroCascadePvtolController {
  using Scalar = S;
  using Memory = CascadeMemory<S, typename VirtualControl::Memory>;
  using Output = AeroCascadePvtolOutput<S, Memory>;

  VirtualControl virtual_control;  ///< position tracking; in velocity tracking only gains.c12, c22
  ThrustLaw thrust_law;
  RollBackstepping<S> attitude;
  S gravity = S(1);
  S epsilon = S(0);
  AeroInversionModel<S, Coefficient> aero{};  ///< the controller's drag model and mass
  Vec2<S> wind = Vec2<S>::Zero();             ///< the wind it assumes [m/s]
  AeroInversionMethod method = AeroInversionMethod::numerical;
  int passes = 2;                             ///< (a): fixed-point passes
  AeroNewtonSettings<S> newton{};             ///< (b)
  PlanarTracking tracking = PlanarTracking::position;
  PlanarVelocityReference<S> reference{};

  // ---- the Controller interface (sim/concepts.hpp) on the PVTOL plants --------------------------
  Memory initial_memory(S t, const PvtolKinematics<S>& k) const noexcept {
    using std::atan2;
    Memory m;
    const ControlPointState<S> p = to_control_point(k.cg, epsilon, k.c, k.s);
    const typename VirtualControl::Memory vm{};
    m.virtual_control = vm;
    const Vec2<S> a_d = desired(p, reference.jet(t), vm);
    if (!aero.enabled) {
      m.k2_ref = atan2(-a_d.x(), a_d.y() + gravity);  // as CascadeController (the principal branch)
      return m;
    }
    const Vec3<S> F3(a_d.x(), S(0), a_d.y() + gravity);
    const AeroThrustInversion<S> inv =
        solve_aero_thrust_axis(aero, F3, aero::plane_to_space(air_velocity(k.cg)), aero::planar_thrust_axis(k.c, k.s), newton);
    m.k2_ref = atan2(-inv.direction.r3d.x(), inv.direction.r3d.z());
    return m;
  }
  Output compute(S t, const PvtolKinematics<S>& k, const Memory& mem) const noexcept { return evaluate(t, k, mem); }
  Output compute_inputs(S t, const PvtolKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate(t, k, mem);
  }
  Memory advanced_memory(const Memory& mem, const Output& out, S dt) const noexcept {
    return mem.advanced(out.memory_rate, dt, out.diag.k2);
  }
  /// The reference the plant's metrics measure against: (int v_r, v_r) at the control point.
  PlanarReference<S> reference_point(S t) const noexcept {
    const auto r = reference.jet(t);
    return {r.p.x(), r.p.y(), r.v.x(), r.v.y()};
  }

  static constexpr int switch_count = 3;
  std::array<S, switch_count> switching(S t, const PvtolKinematics<S>& k, const Memory& mem) const noexcept {
    std::array<S, switch_count> out{S(1), S(1), S(1)};
    const ControlPointState<S> p = to_control_point(k.cg, epsilon, k.c, k.s);
    const auto ref = reference.jet(t);
    const auto& vm = mem.virtual_control;
    const Vec2<S> a_d = desired(p, ref, vm);
    const Vec2<S> F(a_d.x(), a_d.y() + gravity);
    if constexpr (requires { thrust_law.switching(F, k.c, k.s); }) out[0] = thrust_law.switching(F, k.c, k.s);
    if constexpr (requires { virtual_control.switching(a_d, a_d); }) {
      if (tracking == PlanarTracking::position) {
        const Vec2<S> e(p.lambda_x - ref.p.x(), p.lambda_y - ref.p.y()), e_dot(p.sigma_x - ref.v.x(), p.sigma_y - ref.v.y());
        const Vec2<S> a = model_acceleration(k, thrust_law.value(F, k.c, k.s));
        const Vec2<S> vc = a_d - ref.a;
        const Vec2<S> vc_dot = virtual_control.rate(e, e_dot, a - ref.a, vc, vm);
        const auto sw = virtual_control.switching(vc, vc_dot);
        out[1] = sw[0];
        out[2] = sw[0] < S(0) ? sw[1] : S(1);
      }
    }
    return out;
  }

  /// The CG airspeed the drag model sees, v - w.
  Vec2<S> air_velocity(const PvtolState<S>& cg) const noexcept { return Vec2<S>(cg.vx - wind.x(), cg.vy - wind.y()); }

 private:
  /// a_d of the tracking mode at the control point (value only).
  Vec2<S> desired(const ControlPointState<S>& p, const typename PlanarVelocityReference<S>::Jet& ref,
                  const typename VirtualControl::Memory& vm) const noexcept {
    const Vec2<S> sigma(p.sigma_x, p.sigma_y);
    if (tracking == PlanarTracking::velocity) return ref.a + velocity_gain(sigma - ref.v);
    const Vec2<S> e(p.lambda_x - ref.p.x(), p.lambda_y - ref.p.y());
    return ref.a + virtual_control.value(e, sigma - ref.v, vm);
  }
  /// -K x, K = diag(c12, c22): the velocity-tracking feedback.
  Vec2<S> velocity_gain(const Vec2<S>& x) const noexcept {
    return Vec2<S>(-virtual_control.gains.c12 * x.x(), -virtual_control.gains.c22 * x.y());
  }
  Vec2<S> model_acceleration(const PvtolKinematics<S>& k, S u_bar) const noexcept {
    Vec2<S> a = thrust_direction(k.c, k.s) * u_bar + Vec2<S>(S(0), -gravity);
    if (aero.enabled)
      a += aero::space_to_plane(Vec3<S>(aero::normal_drag(aero.drag, aero.coefficient,
                                                            aero::plane_to_space(air_velocity(k.cg)),
                                                            aero::planar_thrust_axis(k.c, k.s)))) / aero.mass;
    return a;
  }

  Output evaluate(S t, const PvtolKinematics<S>& k, const Memory& mem) const noexcept {
    using std::atan2;
    Output out;
    CascadeDiagnostics<S>& d = out.diag;
    const S c = k.c, s = k.s;
    const ControlPointState<S> p = to_control_point(k.cg, epsilon, c, s);
    const Vec2<S> lambda(p.lambda_x, p.lambda_y), sigma(p.sigma_x, p.sigma_y);
    const Vec2<S> g_vec(S(0), -gravity);
    const Vec2<S> r = thrust_direction(c, s);
    const Vec2<S> r_prime = thrust_direction_derivative(c, s);
    const auto& vm = mem.virtual_control;
    const auto ref = reference.jet(t);
    const Vec2<S> e = lambda - ref.p, e_dot = sigma - ref.v;
    const bool velocity = tracking == PlanarTracking::velocity;

    // 1. virtual control and the thrust it calls for
    const Vec2<S> a_d = velocity ? Vec2<S>(ref.a + velocity_gain(e_dot)) : Vec2<S>(ref.a + virtual_control.value(e, e_dot, vm));
    const Vec2<S> F = a_d - g_vec;
    // 3. thrust law, the model's acceleration with the drag and the derivatives of a_d
    const S u_bar = thrust_law.value(F, c, s);
    const Vec3<S> v3 = aero::plane_to_space(air_velocity(k.cg));
    const Vec3<S> r3 = aero::planar_thrust_axis(c, s);
    aero::NormalDragJet<S> drag{};
    if (aero.enabled) drag = aero::normal_drag_jet(aero.drag, aero.coefficient, v3, r3, aero::JetOrder::first);
    const Vec2<S> A = aero::space_to_plane(drag.force);
    const Vec2<S> a = aero.enabled ? Vec2<S>(r * u_bar + g_vec + A / aero.mass) : Vec2<S>(r * u_bar + g_vec);  // (4.1) + A/m
    const Vec2<S> a_d_dot = velocity ? Vec2<S>(ref.j + velocity_gain(a - ref.a))
                                     : Vec2<S>(ref.j + virtual_control.rate(e, e_dot, a - ref.a, a_d - ref.a, vm));
    const S u_bar_dot = thrust_law.rate(F, a_d_dot, c, s, p.omega);
    Vec2<S> a_dot = r_prime * (p.omega * u_bar) + r * u_bar_dot;  // (4.11)
    const Vec3<S> a3 = aero::plane_to_space(a);
    if (aero.enabled) {
      const Vec3<S> r3_dot(-c * p.omega, S(0), -s * p.omega);  // r' = omega dr/dtheta
      a_dot += aero::space_to_plane(Vec3<S>(drag.d_v * a3 + drag.d_r3 * r3_dot)) / aero.mass;  // v' ~ sigma' = a (2.71)
    }
    const Vec2<S> a_d_ddot =
        velocity ? Vec2<S>(ref.s + velocity_gain(a_dot - ref.j))
                 : Vec2<S>(ref.s + virtual_control.accel(e, e_dot, a - ref.a, a_dot - ref.j, a_d - ref.a, a_d_dot - ref.j, vm));
    // 2. inversion
    DesiredThrustAttitude<S> kd;
    if (!aero.enabled) {
      kd = invert_thrust_attitude<S, true>(F, a_d_dot, a_d_ddot, mem.k2_ref, gravity);
    } else {
      const Vec3<S> F3 = aero::plane_to_space(F);
      const AeroInversionRatesInput<S> rates{aero::plane_to_space(a_d_dot), aero::plane_to_space(a_d_ddot), a3,
                                             aero::plane_to_space(a_dot)};
      const AeroThrustInversion<S> inv = method == AeroInversionMethod::approximate
                                             ? approximate_aero_inversion(aero, F3, v3, rates, passes, gravity)
                                             : numerical_aero_inversion(aero, F3, v3, rates, r3, newton);
      const DesiredThrustDirection<S>& dd = inv.direction;
      kd.k1 = dd.k1;
      kd.k1_dot = dd.k1_dot;
      kd.k2 = unwrap_near(S(atan2(-dd.r3d.x(), dd.r3d.z())), mem.k2_ref);
      using std::cos;
      using std::sin;
      const Vec3<S> tk = aero::planar_thrust_axis(S(-sin(kd.k2)), S(cos(kd.k2)));  // dr/dk2 = (-cos, -sin)
      kd.k2_dot = tk.dot(dd.r3d_dot);
      kd.k2_ddot = tk.dot(dd.r3d_ddot);
      kd.singular = dd.singular || inv.status == AeroInversionStatus::singular;
      out.inversion_status = inv.status;
      out.inversion_iterations = inv.iterations;
      out.inversion_residual = inv.residual;
      out.drag = A;
    }
    // 4. attitude backstepping
    const RollBacksteppingResult<S> roll = attitude.compute(p.theta, p.omega, kd.k2, kd.k2_dot, kd.k2_ddot);

    out.u1 = physical_thrust(u_bar, p.omega, epsilon);
    out.u2 = roll.u2;
    out.singular = kd.singular;
    out.memory_rate.k2_ref = kd.k2_dot;
    if (!velocity)
      out.memory_rate.virtual_control = virtual_control.memory_rate(a - ref.a, a_dot - ref.j, a_d - ref.a, a_d_dot - ref.j, vm);
    out.velocity_error = e_dot;
    out.a = a;
    out.a_dot = a_dot;
    out.a_d_ddot = a_d_ddot;
    d.k1 = kd.k1;
    d.k1_dot = kd.k1_dot;
    d.k2 = kd.k2;
    d.k2_dot = kd.k2_dot;
    d.k2_ddot = kd.k2_ddot;
    d.zeta1 = roll.zeta1;
    d.zeta2 = roll.zeta2;
    d.a_d = a_d;
    d.a_d_dot = a_d_dot;
    d.psi = a - a_d;
    d.psi_norm = d.psi.norm();
    d.u1_bar = u_bar;
    d.u1_bar_dot = u_bar_dot;
    return out;
  }
};

}  // namespace vtolkit
