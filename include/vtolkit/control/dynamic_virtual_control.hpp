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
//  - the switching surface s = (a_d_bar - g_vec) . J v = 0, i.e. a_d_bar moving straight towards
//    or away from g_vec. sign(0) = 0 there, so h2 = 0 and only the radial h1 acts; h1 alone
//    still keeps a_d_bar off g_vec (Prop. 4.3.1).
//    While a_d_bar *approaches* g_vec (e . v < 0) the surface repels: h2 turns the motion further
//    to the side it is already on, so the surface is crossed only at isolated instants. The
//    simulator locates those crossings (and the c0 g circle) as events, because F jumps there.
//    While a_d_bar *recedes* (e . v > 0) the surface attracts from both sides: the literal
//    sign() then chatters (a sliding mode), and an explicit integrator resolves every switch -
//    millions of steps (measured: 10^7 steps without finishing a 20 s run of the weighted law).
//    DeflectionProfile::thesis therefore replaces sign() on the receding side by its Filippov
//    value: with q = d/dt s computed without h2, the equivalent value s_eq = q / (K f e.v_hat)
//    keeps s' = 0, and  sign -> clamp(s_eq + k_s s |v| / (K f e.v_hat), -1, 1)  makes
//    s' = -k_s s inside the band where the clamp is inactive; outside the band it saturates at
//    +-1, the sign of s_eq + k_s s |v| / (K f e.v_hat), which is NOT always sign(s) of (4.45):
//    where the free motion already approaches the surface faster than k_s |s|, the clamp takes
//    -sign(s) and brakes the approach (VirtualControlForce.FilippovValueOnTheRecedingSide
//    reports these cases; the previous session counted 1349 of 6238 random out-of-band ones).
//    Either value keeps h2 normal to a_d_bar' with |h2| <= K f, so Prop. 4.3.1 is unaffected.
//    Below |v| = v_eps the deflection is scaled by |v|/v_eps (next item) while the sliding value
//    is not rescaled, so s' = -k_s s holds only approximately there (measured in chapter4_test).
//    The motion then slides along the surface (as the Filippov solution of (4.45) does) instead
//    of chattering.
//  - a_d_bar' -> 0 inside the region: the direction v of (4.45) turns arbitrarily fast, h2 flips
//    with it and a_d_bar chatters about a point (measured: 10^7 steps stuck at t = 8.09 s for a
//    weighted-law run from the set (3.64)). The thesis profile scales h2 by min(1, |v|/v_eps), which
//    makes h2 continuous at v = 0 (where the raw law is undefined) and leaves it unchanged for
//    |a_d_bar'| >= v_eps; h2 . a_d_bar' = 0 still holds, so the proof of Prop. 4.3.1 is untouched.
//  `thesis-raw` keeps the literal sign() and unit direction of (4.45), for comparison.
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
  thesis,      ///< (4.45) with gain K; Filippov sliding where the switching surface attracts
  thesis_raw,  ///< (4.45) literally (sign() everywhere; chatters where the surface attracts)
  none,        ///< h2 = 0: purely radial repulsion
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
  S sliding_rate = S(1000);  ///< k_s [1/s]: convergence to the sliding surface (thesis profile)
  S v_eps = S(0.01);         ///< |a_d_bar'| below which h2 is scaled down [m/s^3] (thesis profile)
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
    const Vec2<S> plain = gains.apply(a, a_dot);  // a_d'' (4.10)
    return plain + delta_ddot(plain, value, rate, m);
  }
  Memory memory_rate(const Vec2<S>& a, const Vec2<S>& a_dot, const Vec2<S>& value,
                     const Vec2<S>& rate, const Memory& m) const noexcept {
    Memory r;
    r.delta = m.delta_dot;
    r.delta_dot = delta_ddot(gains.apply(a, a_dot), value, rate, m);
    return r;
  }

  /// delta'' of (4.22); `plain_accel` is a_d'' of (4.10) (needed by the sliding value of h2).
  Vec2<S> delta_ddot(const Vec2<S>& plain_accel, const Vec2<S>& value, const Vec2<S>& rate,
                     const Memory& m) const noexcept {
    const Vec2<S> linear = -D1 * m.delta - D2 * m.delta_dot;
    return linear + force(value, rate, plain_accel + linear);  // (4.22)
  }

  /// f of (4.23): (4.44) or the inverse profile.
  S magnitude(S s) const noexcept {
    const S r = c0 * gravity;
    if (repulsion == RepulsionProfile::inverse) return S(1) / s - S(1) / r;
    return S(1) / s + s / (r * r) - S(2) / r;  // (4.44)
  }

  /// F of (4.23). `smooth_accel` = a_d'' - D1 delta - D2 delta' (the part of a_d_bar'' without F),
  /// used only for the Filippov value of the deflection sign on the receding side.
  Vec2<S> force(const Vec2<S>& value, const Vec2<S>& rate,
                const Vec2<S>& smooth_accel = Vec2<S>::Zero()) const noexcept {
    using std::sqrt;
    const Vec2<S> e(value.x(), value.y() + gravity);  // a_d_bar - g_vec
    const S n = sqrt(e.x() * e.x() + e.y() * e.y());
    if (!(n < c0 * gravity)) return Vec2<S>::Zero();  // (4.23), outside the region
    const S f = magnitude(n);
    const Vec2<S> h1 = e / n;
    Vec2<S> h = h1;
    if (deflection != DeflectionProfile::none) {
      const S vn = sqrt(rate.x() * rate.x() + rate.y() * rate.y());
      if (vn > S(0)) {
        const Vec2<S> v_hat = rate / vn;
        const Vec2<S> jv(v_hat.y(), -v_hat.x());  // J v_hat, unit
        const S side = e.dot(jv);                 // switching function s
        S sgn = side > S(0) ? S(1) : (side < S(0) ? S(-1) : S(0));  // (4.45)
        const S radial = e.dot(v_hat);
        const S kf = K * f;
        if (deflection == DeflectionProfile::thesis && radial > S(0) && kf > S(0)) {
          // receding: the surface attracts; Filippov value plus convergence (see the header)
          const Vec2<S> w = smooth_accel + f * h1;
          const Vec2<S> w_perp = w - v_hat * v_hat.dot(w);
          const S q = e.x() * w_perp.y() - e.y() * w_perp.x();  // e . J w_perp
          const S den = radial * kf;
          S s_cont = q / den + sliding_rate * side * vn / den;
          if (s_cont > S(1)) s_cont = S(1);
          if (s_cont < S(-1)) s_cont = S(-1);
          sgn = s_cont;
        }
        const S scale = (deflection == DeflectionProfile::thesis && vn < v_eps) ? vn / v_eps : S(1);
        h += (K * sgn * scale) * jv;  // (4.45)
      }
    }
    return h * f;  // (4.23)
  }

  /// Switching functions whose sign changes are discontinuities of F (for event location):
  /// the c0 g circle and the h2 sign surface (where it is a discontinuity: always for the raw
  /// profile, only while approaching for the thesis profile; +1 where it is not).
  std::array<S, 2> switching(const Vec2<S>& value, const Vec2<S>& rate) const noexcept {
    using std::sqrt;
    const Vec2<S> e(value.x(), value.y() + gravity);
    const S n = sqrt(e.x() * e.x() + e.y() * e.y());
    S side = e.x() * rate.y() - e.y() * rate.x();  // e . (J a_d_bar')
    if (deflection == DeflectionProfile::none) side = S(1);
    if (deflection == DeflectionProfile::thesis && e.dot(rate) > S(0)) side = S(1);
    return {n - c0 * gravity, side};
  }
};

}  // namespace vtolkit
