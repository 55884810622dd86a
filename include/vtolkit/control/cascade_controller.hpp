// The PVTOL cascade controller of Chapters 3-4 as a pipeline of four swappable parts:
//   1. virtual control      a_d and its first two derivatives   (4.2 / 4.14 / 4.18)
//   2. inversion            k1, k2, k2', k2''                    (3.19-3.20, 3.26-3.27)
//   3. thrust law           u1_bar and u1_bar'                   (3.23 / 3.56 / 3.62 / 3.69)
//   4. attitude backstepping u2                                  (3.25)
//
// The derivatives of a_d are taken along the closed loop, so they use the control-point
// acceleration a = r(theta) u1_bar + g_vec produced by the thrust law in use, and
// a' = r'(theta) omega u1_bar + r(theta) u1_bar'. That is what makes
// zeta1'' = -d1 zeta1 - d2 zeta1' hold exactly for every thrust law (for (3.32)-(3.36) as printed
// only the conventional law u1 = k1 is covered).
//
// Memory: the reference branch of k2 (integrated as k2_ref' = k2', so that the unwrapping is a
// function of integrated state) and the virtual control's own memory.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/control/attitude_backstepping.hpp"
#include "vtolkit/control/thrust_inversion.hpp"
#include "vtolkit/math/inline.hpp"
#include "vtolkit/models/control_point.hpp"

namespace vtolkit {

template <class S>
struct CascadeDiagnostics {
  S k1{0}, k1_dot{0}, k2{0}, k2_dot{0}, k2_ddot{0};
  S zeta1{0}, zeta2{0};
  Vec2<S> a_d{Vec2<S>::Zero()};      ///< virtual control actually used (a_d, or its cured form)
  Vec2<S> a_d_dot{Vec2<S>::Zero()};
  Vec2<S> psi{Vec2<S>::Zero()};      ///< interconnection term a - a_d (acceleration error)
  S psi_norm{0};
  S u1_bar{0};                       ///< thrust at the control point
  S u1_bar_dot{0};
};

template <class S, class VirtualMemory>
struct CascadeMemory {
  S k2_ref{0};
  VirtualMemory virtual_control{};
  static constexpr int size = 1 + VirtualMemory::size;
  template <class It>
  void write(It it) const noexcept {
    *it = k2_ref;
    virtual_control.write(it + 1);
  }
  template <class It>
  static CascadeMemory read(It it) noexcept {
    CascadeMemory m;
    m.k2_ref = *it;
    m.virtual_control = VirtualMemory::read(it + 1);
    return m;
  }
  /// Euler step of every entry (the ControllerMemory rule; the sampled-data loop uses the one below).
  CascadeMemory advanced(const CascadeMemory& rate, S dt) const noexcept {
    return advanced(rate, dt, k2_ref + rate.k2_ref * dt);
  }
  /// One sampled-data step: the k2 branch snaps to the k2 just used, the rest moves by Euler.
  CascadeMemory advanced(const CascadeMemory& rate, S dt, S k2_now) const noexcept {
    CascadeMemory m;
    m.k2_ref = k2_now;
    m.virtual_control = virtual_control.advanced(rate.virtual_control, dt);
    return m;
  }
};

template <class S, class Memory>
struct CascadeOutput {
  S u1{0};  ///< physical primary thrust (u1_bar + eps omega^2)
  S u2{0};  ///< roll control
  CascadeDiagnostics<S> diag;
  Memory memory_rate;
  bool singular{false};
  PvtolInput<S> plant_input() const noexcept { return {u1, u2}; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(u1) && isfinite(u2);
  }
};

template <class S, class VirtualControl, class ThrustLaw>
struct CascadeController {
  using Scalar = S;
  using Memory = CascadeMemory<S, typename VirtualControl::Memory>;
  using Output = CascadeOutput<S, Memory>;

  VirtualControl virtual_control;
  ThrustLaw thrust_law;
  RollBackstepping<S> attitude;
  S gravity = S(1);   ///< g assumed by the controller [m/s^2]
  S epsilon = S(0);   ///< input coupling assumed by the controller [m]

  /// Memory at t = 0 for a vehicle in state `p`: the principal branch of k2 (docs/thesis-errata.md#k2-branch: the branch
  /// that reproduces the thesis's Table 3.1) and the virtual control's initial memory.
  Memory initial_memory(const ControlPointState<S>& p) const noexcept {
    using std::atan2;
    Memory m;
    const typename VirtualControl::Memory vm{};
    m.virtual_control = vm;
    const Vec2<S> a_d = virtual_control.value(Vec2<S>(p.lambda_x, p.lambda_y),
                                              Vec2<S>(p.sigma_x, p.sigma_y), vm);
    m.k2_ref = atan2(-a_d.x(), a_d.y() + gravity);
    return m;
  }

  // ---- the Controller interface (sim/concepts.hpp) on the PVTOL plant ----------------------------
  /// Memory at t = 0 from the plant's kinematics (the control point with the controller's epsilon).
  Memory initial_memory(S /*t*/, const PvtolKinematics<S>& k) const noexcept {
    return initial_memory(to_control_point(k.cg, epsilon, k.c, k.s));
  }
  /// The law at a CG measurement (time-invariant: t is not used).
  Output compute(S /*t*/, const PvtolKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate<true>(to_control_point(k.cg, epsilon, k.c, k.s), mem, k.c, k.s);
  }
  Output compute_inputs(S /*t*/, const PvtolKinematics<S>& k, const Memory& mem) const noexcept {
    return evaluate<false>(to_control_point(k.cg, epsilon, k.c, k.s), mem, k.c, k.s);
  }
  std::array<S, 3> switching(S /*t*/, const PvtolKinematics<S>& k, const Memory& mem) const noexcept {
    return switching(to_control_point(k.cg, epsilon, k.c, k.s), mem, k.c, k.s);
  }
  /// Sampled-data rule: the k2 branch snaps to the k2 just used (section 3.3.2's "immediate past
  /// value"), the virtual control's memory moves by Euler.
  Memory advanced_memory(const Memory& mem, const Output& out, S dt) const noexcept {
    return mem.advanced(out.memory_rate, dt, out.diag.k2);
  }

  /// The control law at the control point: returns u1 (physical), u2, diagnostics and the
  /// memory's time derivative.
  Output compute(const ControlPointState<S>& p, const Memory& mem) const noexcept {
    using std::cos;
    using std::sin;
    return compute(p, mem, S(cos(p.theta)), S(sin(p.theta)));
  }

  /// The same with c = cos(theta), s = sin(theta) supplied by a caller that already has them.
  Output compute(const ControlPointState<S>& p, const Memory& mem, S c, S s) const noexcept {
    return evaluate<true>(p, mem, c, s);
  }

  /// Only what the closed loop integrates: u1, u2, the memory rate and the singular flag (the
  /// diagnostics are left at zero). Same arithmetic as compute() for those outputs.
  Output compute_inputs(const ControlPointState<S>& p, const Memory& mem, S c, S s) const noexcept {
    return evaluate<false>(p, mem, c, s);
  }

 private:
  template <bool kDiagnostics>
  VTOLKIT_ALWAYS_INLINE Output evaluate(const ControlPointState<S>& p, const Memory& mem, S c,
                                        S s) const noexcept {
    Output out;
    CascadeDiagnostics<S>& d = out.diag;
    const Vec2<S> lambda(p.lambda_x, p.lambda_y), sigma(p.sigma_x, p.sigma_y);
    const Vec2<S> g_vec(S(0), -gravity);
    const Vec2<S> r = thrust_direction(c, s);
    const Vec2<S> r_prime = thrust_direction_derivative(c, s);
    const auto& vm = mem.virtual_control;

    // 1. virtual control and the thrust it calls for
    const Vec2<S> a_d = virtual_control.value(lambda, sigma, vm);
    const Vec2<S> F = a_d - g_vec;
    // 3. thrust law (value first: the derivatives of a_d depend on the thrust applied)
    const S u_bar = thrust_law.value(F, c, s);
    const Vec2<S> a = r * u_bar + g_vec;                                   // (4.1)
    const Vec2<S> a_d_dot = virtual_control.rate(lambda, sigma, a, a_d, vm);
    const S u_bar_dot = thrust_law.rate(F, a_d_dot, c, s, p.omega);
    const Vec2<S> a_dot = r_prime * (p.omega * u_bar) + r * u_bar_dot;     // (4.11)
    const Vec2<S> a_d_ddot = virtual_control.accel(lambda, sigma, a, a_dot, a_d, a_d_dot, vm);
    // 2. inversion
    const DesiredThrustAttitude<S> k =
        invert_thrust_attitude<S, kDiagnostics>(F, a_d_dot, a_d_ddot, mem.k2_ref, gravity);
    // 4. attitude backstepping
    const RollBacksteppingResult<S> roll =
        attitude.compute(p.theta, p.omega, k.k2, k.k2_dot, k.k2_ddot);

    out.u1 = physical_thrust(u_bar, p.omega, epsilon);
    out.u2 = roll.u2;
    out.singular = k.singular;
    out.memory_rate.k2_ref = k.k2_dot;
    out.memory_rate.virtual_control = virtual_control.memory_rate(a, a_dot, a_d, a_d_dot, vm);
    if constexpr (!kDiagnostics) return out;

    d.k1 = k.k1;
    d.k1_dot = k.k1_dot;
    d.k2 = k.k2;
    d.k2_dot = k.k2_dot;
    d.k2_ddot = k.k2_ddot;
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

 public:

  /// Switching functions of the parts: a sign change between two accepted steps marks a
  /// discontinuity of the right-hand side (the non-negative clamp engaging, the added-dynamics
  /// force switching on at the c0 g circle or flipping its deflection). The simulator locates it
  /// as an event and restarts the integrator there. Parts without switches contribute +1.
  static constexpr int switch_count = 3;
  std::array<S, switch_count> switching(const ControlPointState<S>& p,
                                        const Memory& mem) const noexcept {
    using std::cos;
    using std::sin;
    return switching(p, mem, S(cos(p.theta)), S(sin(p.theta)));
  }
  /// The same with c = cos(theta), s = sin(theta) supplied by a caller that already has them (the
  /// closed loop's kinematics: one sincos fewer per accepted step).
  std::array<S, switch_count> switching(const ControlPointState<S>& p, const Memory& mem, S c,
                                        S s) const noexcept {
    std::array<S, switch_count> out{S(1), S(1), S(1)};
    const Vec2<S> lambda(p.lambda_x, p.lambda_y), sigma(p.sigma_x, p.sigma_y);
    const Vec2<S> g_vec(S(0), -gravity);
    const auto& vm = mem.virtual_control;
    const Vec2<S> a_d = virtual_control.value(lambda, sigma, vm);
    const Vec2<S> F = a_d - g_vec;
    if constexpr (requires { thrust_law.switching(F, c, s); }) out[0] = thrust_law.switching(F, c, s);
    if constexpr (requires { virtual_control.switching(a_d, a_d); }) {
      const Vec2<S> a = thrust_direction(c, s) * thrust_law.value(F, c, s) + g_vec;
      const Vec2<S> a_d_dot = virtual_control.rate(lambda, sigma, a, a_d, vm);
      const auto sw = virtual_control.switching(a_d, a_d_dot);
      out[1] = sw[0];
      out[2] = sw[0] < S(0) ? sw[1] : S(1);  // the deflection sign matters only inside the circle
    }
    return out;
  }

  /// The control law from a measurement at the centre of gravity (CG coordinates, eq. 2.24):
  /// converts to the control point with the controller's epsilon.
  Output compute(const PvtolState<S>& cg, const Memory& mem) const noexcept {
    using std::cos;
    using std::sin;
    const S c = cos(cg.theta), s = sin(cg.theta);
    return compute(to_control_point(cg, epsilon, c, s), mem, c, s);
  }
};

}  // namespace vtolkit
