// Angle helpers: wrapping and continuous unwrapping against a reference.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "vtolkit/math/inline.hpp"

namespace vtolkit {

/// The number pi in the scalar type S. `const`, not `constexpr`: S may be a non-literal class type
/// such as Eigen::AutoDiffScalar.
template <class S>
inline const S kPi = S(3.141592653589793238462643383279502884);  // a double literal: AutoDiffScalar takes double

/// Wrap an angle to (-pi, pi].
template <class S>
VTOLKIT_ALWAYS_INLINE S wrap_to_pi(S a) noexcept {
  using std::floor;
  const S two_pi = S(2) * kPi<S>;
  if constexpr (std::is_floating_point_v<S>) {
    // Fast path (no libm call): round to the nearest multiple of 2 pi by integer conversion.
    // The integer is 32-bit for float: a 64-bit conversion is a soft-double library call on a
    // Cortex-M4F (docs/firmware.md), and |q| < 1e9 turns covers every float angle that still has
    // a fractional part.
    using Int = std::conditional_t<std::is_same_v<S, float>, std::int32_t, long long>;
    const S limit = std::is_same_v<S, float> ? S(1e9) : S(1e15);
    const S q = a * (S(1) / two_pi);
    if (q < limit && q > -limit) {
      const Int k = static_cast<Int>(q + (q >= S(0) ? S(0.5) : S(-0.5)));
      S w = a - two_pi * static_cast<S>(k);  // in [-pi, pi] up to rounding
      if (w <= -kPi<S>) w += two_pi;
      if (w > kPi<S>) w -= two_pi;
      return w;
    }
  }
  S w = a - two_pi * floor((a + kPi<S>) / two_pi);  // in [-pi, pi)
  if (w <= -kPi<S>) w += two_pi;
  return w;
}

/// The representative of `principal` + 2*pi*k that lies nearest to `reference`.
/// This is the continuous unwrapping of the footnote to section 3.3.2: the desired roll
/// k2 is not restricted to (-pi, pi], so the vehicle may complete a 2*pi roll. Within the
/// closed loop the reference is integrated controller memory (see CascadeController), which
/// makes the branch a function of state rather than of the integrator's step history.
template <class S>
VTOLKIT_ALWAYS_INLINE S unwrap_near(S principal, S reference) noexcept {
  return reference + wrap_to_pi(S(principal - reference));  // S(): no expression-template S
}

}  // namespace vtolkit
