// Inversion of the 6DOF control-point dynamics (2.48) sigma' = (T/m) r3 - g Ez (Chapter 5;
// docs/chapter5.md#sec-2.2): the desired thrust and thrust direction that realise a
// desired acceleration a_d, and the derivatives of the direction that the attitude backstepping
// feeds forward. The 3D analogue of k1, k2 (3.19)-(3.20), (3.26)-(3.27).
//
//   F = a_d + g Ez,  k1 = m |F|,  r3d = F / |F|                              (singular at F = 0)
//   r3d'  = P F' / |F|,   P = I - r3d r3d^T
//   r3d'' = P F'' / |F| - 2 (r3d . F' / |F|) r3d' - |r3d'|^2 r3d
// Derivation: with n = |F|, n' = r3d . F', r3d' = (F' - r3d n')/n; differentiating again and using
// n'' = r3d' . F' + r3d . F'' and r3d' . F' = n |r3d'|^2 (r3d' is normal to r3d) gives r3d''.
#pragma once

#include <cmath>
#include <type_traits>

#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

template <class S>
struct DesiredThrustDirection {
  S k1{0}, k1_dot{0};  ///< desired thrust per unit mass |F| and its rate (the controller scales by m)
  Vec3<S> r3d = Vec3<S>::UnitZ();
  Vec3<S> r3d_dot = Vec3<S>::Zero();
  Vec3<S> r3d_ddot = Vec3<S>::Zero();
  bool singular{false};  ///< |F| below the tolerance: the direction is undefined
};

/// |F| below which the inversion is singular, relative to g.
template <class S>
S default_inversion_tolerance() noexcept {
  if constexpr (std::is_same_v<S, float>) return S(1e-5f);
  else return S(1e-12);
}

/// F, F', F'' -> thrust magnitude and direction with two derivatives. `tolerance` is absolute [m/s^2].
template <class S>
DesiredThrustDirection<S> invert_thrust_direction(const Vec3<S>& F, const Vec3<S>& F_dot, const Vec3<S>& F_ddot,
                                                  S tolerance) noexcept {
  using std::sqrt;
  DesiredThrustDirection<S> d;
  const S n = sqrt(F.squaredNorm());
  if (!(n > tolerance)) {
    d.singular = true;
    return d;
  }
  const Vec3<S> r = F / n;
  const S n_dot = r.dot(F_dot);                                       // n'
  const Vec3<S> r_dot = (F_dot - r * n_dot) / n;                       // P F' / n
  const Vec3<S> P_Fdd = F_ddot - r * r.dot(F_ddot);                   // P F''
  d.k1 = n;
  d.k1_dot = n_dot;
  d.r3d = r;
  d.r3d_dot = r_dot;
  d.r3d_ddot = P_Fdd / n - r_dot * (S(2) * n_dot / n) - r * r_dot.squaredNorm();
  return d;
}

}  // namespace vtolkit
