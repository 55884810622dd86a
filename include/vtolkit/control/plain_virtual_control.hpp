// Virtual control without singularity avoidance (controller A of section 4.3.3):
//   a_d = -C1 lambda - C2 sigma                    (4.2), equivalently (3.21)-(3.22)
//   a_d' = -C1 sigma - C2 a                         (4.9), (3.28)-(3.29)
//   a_d'' = -C1 a - C2 a'                           (4.10), (3.30)-(3.31)
// where a = sigma' is the control-point acceleration actually produced by the thrust law.
#pragma once

#include "vtolkit/control/translational_gains.hpp"

namespace vtolkit {

template <class S>
struct PlainVirtualControl {
  using Memory = NoMemory<S>;
  TranslationalGains<S> gains;

  Vec2<S> value(const Vec2<S>& lambda, const Vec2<S>& sigma, const Memory&) const noexcept {
    return gains.apply(lambda, sigma);  // (4.2)
  }
  Vec2<S> rate(const Vec2<S>&, const Vec2<S>& sigma, const Vec2<S>& a,
               const Vec2<S>& /*value*/, const Memory&) const noexcept {
    return gains.apply(sigma, a);  // (4.9)
  }
  Vec2<S> accel(const Vec2<S>& /*lambda*/, const Vec2<S>& /*sigma*/, const Vec2<S>& a,
                const Vec2<S>& a_dot, const Vec2<S>& /*value*/, const Vec2<S>& /*rate*/,
                const Memory&) const noexcept {
    return gains.apply(a, a_dot);  // (4.10)
  }
  Memory memory_rate(const Vec2<S>&, const Vec2<S>&, const Vec2<S>&, const Vec2<S>&,
                     const Memory&) const noexcept {
    return {};
  }
};

}  // namespace vtolkit
