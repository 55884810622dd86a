// Saturated virtual control (controller B of section 4.3.3; Olfati-Saber's design reviewed in
// section 4.3.1):
//   a_d_bar = [a_dx, b0 phi(a_dy)]                                   (4.14)
// with 0 < b0 < g and phi a smooth saturation, so |a_d_bar_y| < b0 < g and a_d_bar never reaches
// g_vec = (0, -g): the inversion (4.16)-(4.17) is never singular. Its derivatives for the
// backstepping feed-forward follow by the chain rule:
//   a_d_bar_y'  = b0 phi'(a_dy) a_dy'
//   a_d_bar_y'' = b0 (phi''(a_dy) a_dy'^2 + phi'(a_dy) a_dy'')
// where a_d, a_d', a_d'' are those of the plain virtual control (4.2), (4.9), (4.10).
#pragma once

#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/math/saturation.hpp"

namespace vtolkit {

template <class S>
struct SaturatedVirtualControl {
  using Memory = NoMemory<S>;
  TranslationalGains<S> gains;
  S b0 = S(0.5);                                 ///< vertical bound, 0 < b0 < g [m/s^2]
  SaturationKind saturation = SaturationKind::tanh;

  Vec2<S> value(const Vec2<S>& lambda, const Vec2<S>& sigma, const Memory&) const noexcept {
    const Vec2<S> a = gains.apply(lambda, sigma);                       // (4.2)
    return Vec2<S>(a.x(), b0 * saturation_jet(saturation, a.y()).value);  // (4.14)
  }
  Vec2<S> rate(const Vec2<S>& lambda, const Vec2<S>& sigma, const Vec2<S>& a,
               const Vec2<S>&, const Memory&) const noexcept {
    const Vec2<S> v = gains.apply(lambda, sigma);
    const Vec2<S> v_dot = gains.apply(sigma, a);  // (4.9)
    const SaturationJet<S> j = saturation_jet(saturation, v.y());
    return Vec2<S>(v_dot.x(), b0 * j.d1 * v_dot.y());
  }
  /// Needs the plain a_d and a_d' again: recovered from (lambda, sigma) by the caller's state.
  Vec2<S> accel(const Vec2<S>& lambda, const Vec2<S>& sigma, const Vec2<S>& a,
                const Vec2<S>& a_dot, const Vec2<S>&, const Vec2<S>&, const Memory&) const noexcept {
    const Vec2<S> v = gains.apply(lambda, sigma);
    const Vec2<S> v_dot = gains.apply(sigma, a);
    const Vec2<S> v_ddot = gains.apply(a, a_dot);  // (4.10)
    const SaturationJet<S> j = saturation_jet(saturation, v.y());
    return Vec2<S>(v_ddot.x(), b0 * (j.d2 * v_dot.y() * v_dot.y() + j.d1 * v_ddot.y()));
  }
  Memory memory_rate(const Vec2<S>&, const Vec2<S>&, const Vec2<S>&, const Vec2<S>&,
                     const Memory&) const noexcept {
    return {};
  }
};

}  // namespace vtolkit
