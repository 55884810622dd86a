// Gains of the desired translational dynamics mu' = f(mu) (3.17) / a_d = -C1 lambda - C2 sigma (4.2).
#pragma once

#include "vtolkit/math/vec2.hpp"

namespace vtolkit {

template <class S>
struct TranslationalGains {
  S c11 = S(1);  ///< horizontal position gain [1/s^2]
  S c12 = S(2);  ///< horizontal velocity gain [1/s]
  S c21 = S(1);  ///< vertical position gain [1/s^2]
  S c22 = S(2);  ///< vertical velocity gain [1/s]

  /// -C1 p - C2 v, the linear map shared by a_d and its derivatives (4.2, 4.9, 4.10).
  Vec2<S> apply(const Vec2<S>& p, const Vec2<S>& v) const noexcept {
    return Vec2<S>(-c11 * p.x() - c12 * v.x(), -c21 * p.y() - c22 * v.y());
  }
};

/// Controller memory of a part that has none.
template <class S>
struct NoMemory {
  static constexpr int size = 0;
  template <class It>
  void write(It) const noexcept {}
  template <class It>
  static NoMemory read(It) noexcept {
    return {};
  }
  NoMemory advanced(const NoMemory&, S) const noexcept { return {}; }
};

}  // namespace vtolkit
