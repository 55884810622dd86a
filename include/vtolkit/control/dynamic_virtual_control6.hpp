// Virtual control with added dynamics in 3D (Chapter 5's extension of controller C, section 4.3.2;
// docs/chapter5.md#sec-5, DERIVED from (4.18)-(4.32)):
//   a_d_bar = a_d + delta,  delta in R^3                                 (4.18) in 3D
//   delta'' = -D1 delta - D2 delta' + F(a_d_bar, a_d_bar')                (4.22)
//   s = a_d_bar + g Ez  (the singular point of the inversion is s = 0)
//   F = 0 if |s| >= c0 g,  else F = (h1 + h2) f(|s|)                      (4.23)
//   h1 = s / |s|,   f(s) = 1/s + s/(c0 g)^2 - 2/(c0 g)                    (4.44)
//   h2 = K P_v h1 / |P_v h1|,   v = a_d_bar', P_v = I - v v^T / |v|^2     (docs/chapter5.md#sec-5)
// h2 is the unit normal to the motion v in the plane of (v, h1), on the side away from the
// singular point; h2 . a_d_bar' = 0 is all the storage-function argument (4.25)-(4.28) needs, so
// Prop. 4.3.1 (s != 0 for all t) carries over. In a plane, outside the p_eps band below, h2 is
// (4.45) on its approaching side (inside the band it acts as a saturated sign, not the 2D law's
// Filippov profile).
//
// Degenerate points, decided deliberately (an arbitrary unit normal at h1 || v, the obvious fallback,
// that makes F discontinuous, and the 2D law chattered at its discontinuities, see
// dynamic_virtual_control.hpp). Here h2 is continuous everywhere:
//   h2 = K min(1, |v|/v_eps) P_v h1 / max(|P_v h1|, p_eps)
// so h2 -> 0 as v -> 0 (direction undefined) and as h1 becomes parallel to v (head-on approach or
// retreat), and is unchanged elsewhere. h2 . v = 0 still holds, so the proof is untouched; where
// h2 vanishes the radial h1 alone keeps s off 0. Caution (docs/chapter5.md, section 5): the set
// where s recedes head-on (h1 || v, h1 . v > 0) attracts - h2 alone drives the angle beta between
// h1 and v by d/dt cos beta = sin beta (K f/|v| + |v| sin beta/|s|) - so the raw law has a sliding
// mode on that codimension-2 set; the continuous version turns it into a stiff boundary layer
// (rates ~ K f / (|v| p_eps)), resolved by step-size control, with no switching surface to locate.
// F itself is continuous on |s| = c0 g because f(c0 g) = 0.
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/control/dynamic_virtual_control.hpp"
#include "vtolkit/control/virtual_control6.hpp"

namespace vtolkit {

template <class S>
struct DynamicMemory6 {
  Vec3<S> delta = Vec3<S>::Zero();
  Vec3<S> delta_dot = Vec3<S>::Zero();
  static constexpr int size = 6;
  template <class It>
  void write(It it) const noexcept {
    for (int i = 0; i < 3; ++i) {
      it[i] = delta[i];
      it[3 + i] = delta_dot[i];
    }
  }
  template <class It>
  static DynamicMemory6 read(It it) noexcept {
    DynamicMemory6 m;
    for (int i = 0; i < 3; ++i) {
      m.delta[i] = it[i];
      m.delta_dot[i] = it[3 + i];
    }
    return m;
  }
  /// Sampled-data step (semi-implicit Euler); `rate` holds (delta', delta'').
  DynamicMemory6 advanced(const DynamicMemory6& rate, S dt) const noexcept {
    DynamicMemory6 m;
    m.delta_dot = delta_dot + dt * rate.delta_dot;
    m.delta = delta + dt * m.delta_dot;
    return m;
  }
};

template <class S>
struct DynamicVirtualControl6 {
  using Memory = DynamicMemory6<S>;
  TranslationalGains6<S> gains;
  S gravity = S(9.81);  ///< g [m/s^2]: the singular point is a_d_bar = -g Ez
  S c0 = S(0.8);        ///< radius of the active region in units of g, 0 < c0 < 1
  S D1 = S(100);        ///< [1/s^2]
  S D2 = S(20);         ///< [1/s]
  S K = S(50);          ///< deflection gain
  S v_eps = S(0.01);    ///< |a_d_bar'| below which h2 is scaled down [m/s^3]
  S p_eps = S(1e-3);    ///< |P_v h1| below which h2 is scaled down [-]
  RepulsionProfile repulsion = RepulsionProfile::thesis;
  bool deflect = true;  ///< false: h2 = 0 (purely radial repulsion)

  Vec3<S> value(const TrackingError6<S>& x, const Memory& m) const noexcept {
    return PlainJet6<S>::value(gains, x) + m.delta;  // (4.18)
  }
  Vec3<S> rate(const TrackingError6<S>& x, const Vec3<S>& a, const Vec3<S>&, const Memory& m) const noexcept {
    return PlainJet6<S>::rate(gains, x, a) + m.delta_dot;
  }
  Vec3<S> accel(const TrackingError6<S>& x, const Vec3<S>& a, const Vec3<S>& a_dot, const Vec3<S>& value,
                const Vec3<S>& rate, const Memory& m) const noexcept {
    return PlainJet6<S>::accel(gains, x, a, a_dot) + delta_ddot(value, rate, m);
  }
  Memory memory_rate(const TrackingError6<S>&, const Vec3<S>&, const Vec3<S>&, const Vec3<S>& value,
                     const Vec3<S>& rate, const Memory& m) const noexcept {
    Memory r;
    r.delta = m.delta_dot;
    r.delta_dot = delta_ddot(value, rate, m);
    return r;
  }

  /// delta'' of (4.22).
  Vec3<S> delta_ddot(const Vec3<S>& value, const Vec3<S>& rate, const Memory& m) const noexcept {
    return -D1 * m.delta - D2 * m.delta_dot + force(value, rate);
  }

  /// f of (4.23): (4.44) or the inverse profile.
  S magnitude(S s) const noexcept {
    const S r = c0 * gravity;
    if (repulsion == RepulsionProfile::inverse) return S(1) / s - S(1) / r;
    return S(1) / s + s / (r * r) - S(2) / r;  // (4.44)
  }

  /// F of (4.23) with the 3D h2.
  Vec3<S> force(const Vec3<S>& value, const Vec3<S>& rate) const noexcept {
    using std::sqrt;
    Vec3<S> s = value;
    s.z() += gravity;  // a_d_bar + g Ez
    const S n = sqrt(s.squaredNorm());
    if (!(n < c0 * gravity)) return Vec3<S>::Zero();  // (4.23), outside the region
    const S f = magnitude(n);
    const Vec3<S> h1 = s / n;
    Vec3<S> h = h1;
    const S vn = sqrt(rate.squaredNorm());
    if (deflect && vn > S(0)) {
      const Vec3<S> v_hat = rate / vn;
      const Vec3<S> normal = h1 - v_hat * v_hat.dot(h1);  // P_v h1
      const S pn = sqrt(normal.squaredNorm());
      const S scale_v = vn < v_eps ? vn / v_eps : S(1);
      const S den = pn > p_eps ? pn : p_eps;
      h += normal * (K * scale_v / den);  // h2 (docs/chapter5.md#sec-5), made continuous
    }
    return h * f;  // (4.23)
  }

  /// |s| - c0 g: F switches on through its (continuous) boundary; located as an event because
  /// its derivative jumps there (the same switching function as the 2D law's first).
  S switching(const Vec3<S>& value) const noexcept {
    using std::sqrt;
    Vec3<S> s = value;
    s.z() += gravity;
    return sqrt(s.squaredNorm()) - c0 * gravity;
  }
};

}  // namespace vtolkit
