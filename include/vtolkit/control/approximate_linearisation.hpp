// Approximate input-output linearisation of the PVTOL (J. Hauser, S. Sastry, G. Meyer, Automatica
// 28(4), 1992; reference [26] of the thesis): a baseline, docs/baselines.md#hsm.
//
// The PVTOL (2.24) with input coupling eps:
//   x'' = -sin(theta) u1 + eps cos(theta) u2,  y'' = cos(theta) u1 + eps sin(theta) u2 - g,  theta'' = u2.
// The approximate model drops eps. Then (x, y) has no relative degree until u1 is extended by two
// integrators (xi1 = u1, xi2 = u1', xi2' = w, the controller's memory):
//   x'' = -s xi1,                      y'' = c xi1 - g
//   x''' = -c w_th xi1 - s xi2,        y''' = -s w_th xi1 + c xi2          (w_th = theta')
//   [x''''; y''''] = D [w; u2] + b,  D = [-s, -c xi1; c, -s xi1],  det D = xi1,
//   b = (s w_th^2 xi1 - 2 c w_th xi2, -c w_th^2 xi1 - 2 s w_th xi2)
// and w, u2 = D^-1 (v - b) gives x'''' = v_x, y'''' = v_y on the approximate model, with
//   v = p_r'''' - k4 (p''' - p_r''') - k3 (p'' - p_r'') - k2 (p' - p_r') - k1 (p - p_r)
// (here a set-point: p_r' = ... = 0), p'' and p''' from the formulas above (the approximate model's),
// p, p' from the state. Applied to the true plant (eps != 0) the law ignores eps; HSM show the
// resulting tracking error is O(eps) for small eps (their Theorem), which is what makes the method
// "approximate". Singular where xi1 = 0 (no thrust: the thrust direction cannot be steered).
#pragma once

#include <cmath>

#include "vtolkit/math/vec2.hpp"
#include "vtolkit/models/pvtol.hpp"

namespace vtolkit {

/// The extended thrust state (xi1, xi2) = (u1, u1') of the dynamic extension.
template <class S>
struct ThrustExtensionMemory {
  S xi1{0}, xi2{0};
  static constexpr int size = 2;
  template <class It>
  void write(It it) const noexcept {
    it[0] = xi1;
    it[1] = xi2;
  }
  template <class It>
  static ThrustExtensionMemory read(It it) noexcept {
    return {S(it[0]), S(it[1])};
  }
  ThrustExtensionMemory advanced(const ThrustExtensionMemory& rate, S dt) const noexcept {
    return {xi1 + rate.xi1 * dt, xi2 + rate.xi2 * dt};
  }
};

template <class S>
struct ApproximateLinearisationOutput {
  S u1{0}, u2{0};
  S w{0};                                  ///< xi2' [m/s^4]
  Vec2<S> v = Vec2<S>::Zero();             ///< commanded (x'''', y'''') [m/s^4]
  Vec2<S> accel = Vec2<S>::Zero();         ///< the approximate model's (x'', y'')
  Vec2<S> jerk = Vec2<S>::Zero();          ///< the approximate model's (x''', y''')
  ThrustExtensionMemory<S> memory_rate{};
  bool singular{false};                    ///< xi1 = 0
  PvtolInput<S> plant_input() const noexcept { return {u1, u2}; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(u1) && isfinite(u2) && isfinite(w);
  }
};

template <class S>
struct ApproximateLinearisation {
  using Scalar = S;
  using Memory = ThrustExtensionMemory<S>;
  using Output = ApproximateLinearisationOutput<S>;

  S gravity{1};                       ///< g [m/s^2]
  Vec2<S> target = Vec2<S>::Zero();   ///< (x_r, y_r) [m]
  S k1{1}, k2{4}, k3{6}, k4{4};       ///< s^4 + k4 s^3 + k3 s^2 + k2 s + k1; default (s + 1)^4

  /// xi1 = g, xi2 = 0: the hover thrust at rest.
  Memory initial_memory(S /*t*/, const PvtolKinematics<S>&) const noexcept { return {gravity, S(0)}; }

  Output compute(S /*t*/, const PvtolKinematics<S>& k, const Memory& m) const noexcept {
    using std::abs;
    const PvtolState<S>& x = k.cg;
    const S c = k.c, s = k.s, wt = x.omega;
    Output out;
    out.u1 = m.xi1;
    out.memory_rate.xi1 = m.xi2;
    out.accel = Vec2<S>(-s * m.xi1, c * m.xi1 - gravity);
    out.jerk = Vec2<S>(-c * wt * m.xi1 - s * m.xi2, -s * wt * m.xi1 + c * m.xi2);
    const Vec2<S> e(x.x - target.x(), x.y - target.y()), de(x.vx, x.vy);
    out.v = -k4 * out.jerk - k3 * out.accel - k2 * de - k1 * e;
    const Vec2<S> b(s * wt * wt * m.xi1 - S(2) * c * wt * m.xi2, -c * wt * wt * m.xi1 - S(2) * s * wt * m.xi2);
    const Vec2<S> r = out.v - b;
    if (!(abs(m.xi1) > S(1e-9) * gravity)) {
      out.singular = true;
      return out;
    }
    // D^-1 = (1/xi1) [-s xi1, c xi1; -c, -s]
    out.w = -s * r.x() + c * r.y();
    out.u2 = (-c * r.x() - s * r.y()) / m.xi1;
    out.memory_rate.xi2 = out.w;
    return out;
  }
  PlanarReference<S> reference_point(S /*t*/) const noexcept { return {target.x(), target.y(), S(0), S(0)}; }
};

}  // namespace vtolkit
