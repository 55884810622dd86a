// Virtual control with added dynamics (controller C, the thesis's contribution, section 4.3.2):
//   a_d_bar = a_d + delta                                             (4.18)
//   delta'' = -D1 delta - D2 delta' + F(a_d_bar, a_d_bar')            (4.22)
//   F = 0                                  if |a_d_bar - g_vec| >= c0 g
//   F = (h1 + h2) f(|a_d_bar - g_vec|)     otherwise                  (4.23)
//   h1 = (a_d_bar - g_vec) / |a_d_bar - g_vec|       (pushes away from the singular point)
//   h2 = K J v sign((a_d_bar - g_vec) . J v),  J = [0 1; -1 0],  v = a_d_bar'/|a_d_bar'|   (4.45)
//        (perpendicular to the motion of a_d_bar, towards the side a_d_bar already passes on,
//         so that it slides around the singular point; h2 . a_d_bar' = 0 as (4.27) needs)
//   f(s) = 1/s + s/(c0 g)^2 - 2/(c0 g) = (1/s)(1 - s/(c0 g))^2        (4.44)
// delta and delta' are controller memory integrated with the plant. The derivatives needed by
// the backstepping are a_d_bar' = a_d' + delta' and a_d_bar'' = a_d'' + delta'', where delta'' is
// algebraic from (4.22): no third derivative of delta is needed, and F only has to be continuous
// in time for k2'' to exist (it enters a_d_bar'', not a_d_bar').
//
// Degenerate points, decided deliberately:
//  - a_d_bar' = 0: the direction v is undefined; h2 = 0 there (the storage-function argument
//    (4.25)-(4.28) only needs h2 . a_d_bar' = 0, which then holds trivially).
//  - the switching surface (a_d_bar - g_vec) . J a_d_bar' = 0 (a head-on approach): sign(0) = 0,
//    so h2 = 0 and only the radial h1 acts; h1 alone still keeps a_d_bar off g_vec (Prop. 4.3.1).
//    Off the surface h2 pushes a_d_bar further to the side it is on, so the surface repels and is
//    crossed only at isolated instants: no sliding motion. The simulator locates these crossings
//    (and the c0 g circle) as events, because F jumps there and so does u2.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/control/translational_gains.hpp"

namespace vtolkit {

/// Force magnitude f of (4.23).
enum class RepulsionProfile {
  thesis,   ///< (4.44): 1/s + s/(c0 g)^2 - 2/(c0 g)
  inverse,  ///< 1/s - 1/(c0 g): also f(c0 g) = 0 and int f -> infinity as s -> 0
};
/// Direction term h2 of (4.23).
enum class DeflectionProfile {
  thesis,  ///< (4.45) with gain K
  none,    ///< h2 = 0: purely radial repulsion
};

template <class S>
struct DynamicMemory {
  Vec2<S> delta{Vec2<S>::Zero()};
  Vec2<S> delta_dot{Vec2<S>::Zero()};
  static constexpr int size = 4;
  template <class It>
  void write(It it) const noexcept {
    it[0] = delta.x();
    it[1] = delta.y();
    it[2] = delta_dot.x();
    it[3] = delta_dot.y();
  }
  template <class It>
  static DynamicMemory read(It it) noexcept {
    DynamicMemory m;
    m.delta = Vec2<S>(it[0], it[1]);
    m.delta_dot = Vec2<S>(it[2], it[3]);
    return m;
  }
  /// Sampled-data step (semi-implicit Euler: delta' first, then delta with the new delta').
  /// `rate` holds (delta', delta'') in the (delta, delta_dot) slots.
  DynamicMemory advanced(const DynamicMemory& rate, S dt) const noexcept {
    DynamicMemory m;
    m.delta_dot = delta_dot + dt * rate.delta_dot;
    m.delta = delta + dt * m.delta_dot;
    return m;
  }
};

template <class S>
struct DynamicVirtualControl {
  using Memory = DynamicMemory<S>;
  TranslationalGains<S> gains;
  S gravity = S(1);  ///< g [m/s^2] (the singular point is (0, -g))
  S c0 = S(0.8);     ///< radius of the active region, in units of g, 0 < c0 < 1
  S D1 = S(100);     ///< [1/s^2]
  S D2 = S(20);      ///< [1/s]
  S K = S(50);       ///< deflection gain of (4.45)
  RepulsionProfile repulsion = RepulsionProfile::thesis;
  DeflectionProfile deflection = DeflectionProfile::thesis;

  Vec2<S> value(const Vec2<S>& lambda, const Vec2<S>& sigma, const Memory& m) const noexcept {
    return gains.apply(lambda, sigma) + m.delta;  // (4.18)
  }
  Vec2<S> rate(const Vec2<S>&, const Vec2<S>& sigma, const Vec2<S>& a, const Vec2<S>&,
               const Memory& m) const noexcept {
    return gains.apply(sigma, a) + m.delta_dot;
  }
  Vec2<S> accel(const Vec2<S>&, const Vec2<S>&, const Vec2<S>& a, const Vec2<S>& a_dot,
                const Vec2<S>& value, const Vec2<S>& rate, const Memory& m) const noexcept {
    return gains.apply(a, a_dot) + delta_ddot(value, rate, m);
  }
  Memory memory_rate(const Vec2<S>& value, const Vec2<S>& rate, const Memory& m) const noexcept {
    Memory r;
    r.delta = m.delta_dot;
    r.delta_dot = delta_ddot(value, rate, m);
    return r;
  }

  /// delta'' of (4.22).
  Vec2<S> delta_ddot(const Vec2<S>& value, const Vec2<S>& rate, const Memory& m) const noexcept {
    return -D1 * m.delta - D2 * m.delta_dot + force(value, rate);  // (4.22)
  }

  /// f of (4.23): (4.44) or the inverse profile.
  S magnitude(S s) const noexcept {
    const S r = c0 * gravity;
    if (repulsion == RepulsionProfile::inverse) return S(1) / s - S(1) / r;
    return S(1) / s + s / (r * r) - S(2) / r;  // (4.44)
  }

  /// F of (4.23).
  Vec2<S> force(const Vec2<S>& value, const Vec2<S>& rate) const noexcept {
    using std::sqrt;
    const Vec2<S> e(value.x(), value.y() + gravity);  // a_d_bar - g_vec
    const S n = sqrt(e.x() * e.x() + e.y() * e.y());
    if (!(n < c0 * gravity)) return Vec2<S>::Zero();  // (4.23), outside the region
    Vec2<S> h = e / n;                                 // h1
    if (deflection == DeflectionProfile::thesis) {
      const S vn = sqrt(rate.x() * rate.x() + rate.y() * rate.y());
      if (vn > S(0)) {
        const Vec2<S> jv(rate.y() / vn, -rate.x() / vn);  // J v, unit
        const S side = e.dot(jv);
        if (side > S(0)) h += K * jv;                     // (4.45), sign = +1
        else if (side < S(0)) h -= K * jv;                // sign = -1; sign(0) = 0
      }
    }
    return h * magnitude(n);  // (4.23)
  }

  /// Switching functions whose sign changes are discontinuities of F (for event location):
  /// the c0 g circle and the h2 sign surface.
  std::array<S, 2> switching(const Vec2<S>& value, const Vec2<S>& rate) const noexcept {
    using std::sqrt;
    const Vec2<S> e(value.x(), value.y() + gravity);
    const S n = sqrt(e.x() * e.x() + e.y() * e.y());
    return {n - c0 * gravity, e.x() * rate.y() - e.y() * rate.x()};  // e . (J a_d_bar')
  }
};

}  // namespace vtolkit
