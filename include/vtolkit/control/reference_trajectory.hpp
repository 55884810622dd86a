// Reference trajectories lambda_r(t) of the 6DOF control point for the tracking virtual control
// (docs/chapter5.md#sec-2.1):
//   a_d = lambda_r'' - C1 (lambda - lambda_r) - C2 (sigma - lambda_r')
// whose derivatives along the closed loop need lambda_r up to its fourth derivative:
//   a_d'  = lambda_r''' - C1 (sigma - lambda_r') - C2 (a - lambda_r'')
//   a_d'' = lambda_r'''' - C1 (a - lambda_r'') - C2 (a' - lambda_r''')
// Kinds:
//   constant  lambda_r = p0 (stabilisation of a set-point; p0 = 0 is the thesis's a_d = -C1 lambda - C2 sigma)
//   step      lambda_r = p0 for t < t_step, p1 after (a jump: the closed loop locates t_step as an event)
//   helix     lambda_r = centre + radius (cos(w t + phase), sin(w t + phase), 0) + (0, 0, climb t);
//             climb = 0 is a horizontal circle
#pragma once

#include <cmath>

#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

/// lambda_r and its first four time derivatives at one instant.
template <class S>
struct ReferenceJet {
  Vec3<S> p = Vec3<S>::Zero();   ///< lambda_r [m]
  Vec3<S> v = Vec3<S>::Zero();   ///< lambda_r' [m/s]
  Vec3<S> a = Vec3<S>::Zero();   ///< lambda_r'' [m/s^2]
  Vec3<S> j = Vec3<S>::Zero();   ///< lambda_r''' [m/s^3]
  Vec3<S> s = Vec3<S>::Zero();   ///< lambda_r'''' [m/s^4]
};

enum class ReferenceKind { constant, step, helix };

template <class S>
struct ReferenceTrajectory {
  ReferenceKind kind = ReferenceKind::constant;
  Vec3<S> p0 = Vec3<S>::Zero();      ///< constant value; the step's value before t_step [m]
  Vec3<S> p1 = Vec3<S>::Zero();      ///< the step's value from t_step on [m]
  S t_step = S(1);                   ///< [s]
  Vec3<S> centre = Vec3<S>::Zero();  ///< helix centre at t = 0 [m]
  S radius = S(1);                   ///< [m]
  S rate = S(0.5);                   ///< angular rate w [rad/s]
  S phase = S(0);                    ///< [rad]
  S climb = S(0);                    ///< vertical speed [m/s]

  ReferenceJet<S> jet(S t) const noexcept {
    using std::cos;
    using std::sin;
    ReferenceJet<S> r;
    switch (kind) {
      case ReferenceKind::constant: r.p = p0; break;
      case ReferenceKind::step: r.p = t < t_step ? p0 : p1; break;
      case ReferenceKind::helix: {
        const S th = rate * t + phase, c = cos(th), s = sin(th);
        const S w = rate, w2 = w * w, w3 = w2 * w, w4 = w2 * w2;
        r.p = centre + Vec3<S>(radius * c, radius * s, climb * t);
        r.v = Vec3<S>(-radius * w * s, radius * w * c, climb);
        r.a = Vec3<S>(-radius * w2 * c, -radius * w2 * s, S(0));
        r.j = Vec3<S>(radius * w3 * s, -radius * w3 * c, S(0));
        r.s = Vec3<S>(radius * w4 * c, radius * w4 * s, S(0));
        break;
      }
    }
    return r;
  }

  /// Sign change where the reference jumps (the step); +1 for smooth references.
  S switching(S t) const noexcept { return kind == ReferenceKind::step ? t - t_step : S(1); }
};

}  // namespace vtolkit
