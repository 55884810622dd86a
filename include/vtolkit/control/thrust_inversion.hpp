// Inversion of the desired specific force to desired thrust k1 and desired roll k2
// (3.19)-(3.20) / (4.4)-(4.5), with the analytic time derivatives of k2 (3.26)-(3.27) and k1 (3.36).
//
// Write F = a_d - g_vec = (X, Y) with X = a_dx, Y = a_dy + g. Then
//   k1 = |F|,  k2 = atan2(-X, Y),
//   k2'  = (X Y' - X' Y) / k1^2                                   (3.26, in the printed order)
//   k2'' = (X Y'' - X'' Y) / k1^2 - 2 (X Y' - X' Y)(X X' + Y Y') / k1^4   (3.27)
//   k1'  = (X X' + Y Y') / k1                                      (3.36)
// (the X'Y' terms cancel in d/dt (X Y' - X' Y)). Singular where F = 0, i.e. a_d = g_vec
// (section 4.2.2); `singular` is then set and the derivatives are not finite.
#pragma once

#include <cmath>

#include "vtolkit/math/angle.hpp"
#include "vtolkit/math/inline.hpp"
#include "vtolkit/math/vec2.hpp"

namespace vtolkit {

template <class S>
struct DesiredThrustAttitude {
  S k1{0};        ///< desired thrust (control point) [m/s^2]
  S k1_dot{0};    ///< its time derivative
  S k2{0};        ///< desired roll, continuously unwrapped [rad]
  S k2_dot{0};    ///< [rad/s]
  S k2_ddot{0};   ///< [rad/s^2]
  bool singular{false};
};

/// Smallest |F| (relative to g) treated as regular; below it the inversion reports singular.
/// (`const`, not `constexpr`: S may be a non-literal class type such as Eigen::AutoDiffScalar.)
template <class S>
inline const S kSingularForce = S(1e-12);

/// Desired thrust and roll from F = a_d - g_vec and its first two derivatives. The branch of k2
/// is the one nearest `k2_reference` (continuous unwrapping, footnote to section 3.3.2).
/// kWithThrust = false skips k1 and k1' (a square root and a division), which the roll law does
/// not need: the closed-loop right-hand side uses that form.
template <class S, bool kWithThrust = true>
VTOLKIT_ALWAYS_INLINE DesiredThrustAttitude<S> invert_thrust_attitude(const Vec2<S>& F, const Vec2<S>& F_dot,
                                                const Vec2<S>& F_ddot, S k2_reference,
                                                S gravity) noexcept {
  using std::atan2;
  using std::sqrt;
  DesiredThrustAttitude<S> r;
  const S X = F.x(), Y = F.y();
  const S k1_sq = X * X + Y * Y;
  if constexpr (kWithThrust) r.k1 = sqrt(k1_sq);                  // (3.19)
  r.singular = !(k1_sq > (kSingularForce<S> * gravity) * (kSingularForce<S> * gravity));
  r.k2 = unwrap_near(S(atan2(-X, Y)), k2_reference);               // (3.20)
  const S n = X * F_dot.y() - F_dot.x() * Y;
  const S n_dot = X * F_ddot.y() - F_ddot.x() * Y;
  const S m = X * F_dot.x() + Y * F_dot.y();
  const S inv_k1_sq = S(1) / k1_sq;
  r.k2_dot = n * inv_k1_sq;                                        // (3.26)
  r.k2_ddot = (n_dot - S(2) * n * m * inv_k1_sq) * inv_k1_sq;      // (3.27)
  if constexpr (kWithThrust) r.k1_dot = m / r.k1;                 // (3.36)
  return r;
}

}  // namespace vtolkit
