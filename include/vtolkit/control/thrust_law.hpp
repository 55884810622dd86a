// Thrust laws of Chapter 3: the primary-thrust feedback u1 (at the control point).
//
// Each law is a value type with
//   S value(F, c, s)                 u1 for desired specific force F = a_d - g_vec at roll theta
//   S rate(F, F_dot, c, s, omega)    its time derivative u1' (needed by the backstepping
//                                    feed-forward: the derivatives of a_d must use the thrust the
//                                    law actually commands, docs/thesis-errata.md#3.32)
// where c = cos theta, s = sin theta. Expressing every law through F and r(theta) avoids any
// trigonometric call: k1 cos(zeta1) = F . r(theta) exactly, because sin k2 = -X/k1, cos k2 = Y/k1.
//
// The same laws serve the 6DOF cascade of Chapter 5 (docs/chapter5.md#sec-2.3) through the
// overloads on Vec3: the thrust direction is r3 = R e_z in place of r(theta), and the thrust is
// per unit mass (the controller multiplies by m):
//   S value(F, r3)                  T/m for desired specific force F = a_d + g Ez
//   S rate(F, F_dot, r3, r3_dot)    (T/m)'
#pragma once

#include <cmath>

#include "vtolkit/math/vec2.hpp"
#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

/// Conventional cascade (3.23): u1 = k1 = |F|.
template <class S>
struct ConventionalThrustLaw {
  S value(const Vec2<S>& F, S, S) const noexcept { return F.norm(); }  // (3.23)
  S rate(const Vec2<S>& F, const Vec2<S>& F_dot, S, S, S) const noexcept {
    return F.dot(F_dot) / F.norm();  // (3.36)
  }
  S value(const Vec3<S>& F, const Vec3<S>&) const noexcept { return F.norm(); }  // T = k1
  S rate(const Vec3<S>& F, const Vec3<S>& F_dot, const Vec3<S>&, const Vec3<S>&) const noexcept {
    return F.dot(F_dot) / F.norm();
  }
};

/// Modified cascade (3.55)-(3.56): u1 = k1 cos(zeta1) = F . r(theta), the thrust that minimises
/// the interconnection term |psi| (3.53)-(3.54).
template <class S>
struct ModifiedThrustLaw {
  S value(const Vec2<S>& F, S c, S s) const noexcept {
    return F.dot(thrust_direction(c, s));  // (3.56)
  }
  S rate(const Vec2<S>& F, const Vec2<S>& F_dot, S c, S s, S omega) const noexcept {
    return F_dot.dot(thrust_direction(c, s)) +
           omega * F.dot(thrust_direction_derivative(c, s));
  }
  /// 6DOF: T/m = F . r3 = (k1/m) cos angle(r3, r3d), the minimiser of |(T/m) r3 - F| (docs/chapter5.md#sec-2.3).
  S value(const Vec3<S>& F, const Vec3<S>& r3) const noexcept { return F.dot(r3); }
  S rate(const Vec3<S>& F, const Vec3<S>& F_dot, const Vec3<S>& r3, const Vec3<S>& r3_dot) const noexcept {
    return F_dot.dot(r3) + F.dot(r3_dot);
  }
};

/// Weighted modified cascade (3.66)-(3.69): u1 minimises |W psi| with W = diag(wx I, wy I).
/// With rho = wx^2/wy^2:  u1 = (Y cos theta - rho X sin theta) / (rho sin^2 theta + cos^2 theta).
/// rho = 1 gives the modified law; rho = 0 gives vertical feedback linearisation
/// u1 = (a_dy + g)/cos theta (3.70), singular at theta = +-pi/2.
template <class S>
struct WeightedThrustLaw {
  S weight_ratio = S(1);  ///< rho = wx^2 / wy^2 >= 0 [-]

  S value(const Vec2<S>& F, S c, S s) const noexcept {
    const S rho = weight_ratio;
    return (F.y() * c - rho * F.x() * s) / (rho * s * s + c * c);  // (3.69)
  }
  S rate(const Vec2<S>& F, const Vec2<S>& F_dot, S c, S s, S omega) const noexcept {
    const S rho = weight_ratio;
    const S num = F.y() * c - rho * F.x() * s;
    const S num_dot = F_dot.y() * c - rho * F_dot.x() * s - omega * (F.y() * s + rho * F.x() * c);
    const S den = rho * s * s + c * c;
    const S den_dot = S(2) * (rho - S(1)) * s * c * omega;
    return (num_dot * den - num * den_dot) / (den * den);
  }
  /// 6DOF (docs/chapter5.md#sec-2.3): W = diag(sqrt(rho), sqrt(rho), 1),
  /// T/m = (W r3).(W F) / |W r3|^2 = (rho r3h.Fh + r3z Fz) / (rho |r3h|^2 + r3z^2);
  /// rho = 0 gives vertical feedback linearisation T/m = (a_dz + g) / (cos theta cos phi).
  S value(const Vec3<S>& F, const Vec3<S>& r) const noexcept {
    const S rho = weight_ratio;
    return (rho * (r.x() * F.x() + r.y() * F.y()) + r.z() * F.z()) /
           (rho * (r.x() * r.x() + r.y() * r.y()) + r.z() * r.z());
  }
  S rate(const Vec3<S>& F, const Vec3<S>& F_dot, const Vec3<S>& r, const Vec3<S>& r_dot) const noexcept {
    const S rho = weight_ratio;
    const S num = rho * (r.x() * F.x() + r.y() * F.y()) + r.z() * F.z();
    const S num_dot = rho * (r_dot.x() * F.x() + r_dot.y() * F.y() + r.x() * F_dot.x() + r.y() * F_dot.y()) +
                      r_dot.z() * F.z() + r.z() * F_dot.z();
    const S den = rho * (r.x() * r.x() + r.y() * r.y()) + r.z() * r.z();
    const S den_dot = S(2) * (rho * (r.x() * r_dot.x() + r.y() * r_dot.y()) + r.z() * r_dot.z());
    return (num_dot * den - num * den_dot) / (den * den);
  }
};

/// Non-negative thrust (3.62) for any law: u1 = max(0, law). The minimiser of |psi| subject to
/// u1 >= 0 is the clamped unconstrained minimiser because |psi|^2 is convex in u1. The result is
/// continuous but not smooth; its rate is taken piecewise (0 where the clamp is active).
template <class S, class Law>
struct NonNegativeThrustLaw {
  Law law;
  S value(const Vec2<S>& F, S c, S s) const noexcept {
    const S u = law.value(F, c, s);
    return u > S(0) ? u : S(0);  // (3.62)
  }
  S rate(const Vec2<S>& F, const Vec2<S>& F_dot, S c, S s, S omega) const noexcept {
    const S u = law.value(F, c, s);
    if (u < S(0)) return S(0);
    const S r = law.rate(F, F_dot, c, s, omega);
    // On the switching surface (u == 0, e.g. Fig. 3.5 at t = 0) the rate the trajectory follows is
    // the right derivative of max(0, u): the law's own where it switches the thrust on ((3.62)
    // keeps zeta1 = +-pi/2 on the k1 cos zeta1 branch), 0 where it would go negative.
    return (u > S(0) || r > S(0)) ? r : S(0);
  }
  /// Switching function: the clamp engages where the unconstrained law crosses 0 (u1' jumps).
  S switching(const Vec2<S>& F, S c, S s) const noexcept { return law.value(F, c, s); }

  // 6DOF: T = max(0, law), the same right derivative on the switching surface.
  S value(const Vec3<S>& F, const Vec3<S>& r3) const noexcept {
    const S u = law.value(F, r3);
    return u > S(0) ? u : S(0);
  }
  S rate(const Vec3<S>& F, const Vec3<S>& F_dot, const Vec3<S>& r3, const Vec3<S>& r3_dot) const noexcept {
    const S u = law.value(F, r3);
    if (u < S(0)) return S(0);
    const S r = law.rate(F, F_dot, r3, r3_dot);
    return (u > S(0) || r > S(0)) ? r : S(0);
  }
  S switching(const Vec3<S>& F, const Vec3<S>& r3) const noexcept { return law.value(F, r3); }
};

}  // namespace vtolkit
