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
//   figure_eight  the lemniscate of Gerono, lambda_r = centre + radius (sin th, sin(2 th)/2, 0)
//             + (0, 0, climb t), th = w t + phase: a figure eight of width 2 radius and height radius,
//             crossing itself at the centre with speed sqrt(2) radius w (the ends of the eight pass
//             at radius w)
//   velocity  lambda_r = p0 + v0 t (constant velocity)
//   speed_step  velocity v0 before t_step and v1 from t_step + ramp on, with the septic smoothstep
//             sigma(u) = 35 u^4 - 84 u^5 + 70 u^6 - 20 u^7 (u = (t - t_step)/ramp) in between:
//             lambda_r' = v0 + (v1 - v0) sigma(u), lambda_r = p0 + v0 t + (v1 - v0) ramp Sigma(u) with
//             Sigma(u) = 7 u^5 - 14 u^6 + 10 u^7 - 5 u^8 / 2 (Sigma(1) = 1/2). sigma is C^3 (its first
//             three derivatives vanish at u = 0 and 1), so lambda_r is C^4, the order the cascade
//             needs (the fourth derivative (v1 - v0) sigma'''(u) / ramp^3 is continuous): no event,
//             unlike the step.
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

enum class ReferenceKind { constant, step, helix, figure_eight, velocity, speed_step };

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
  Vec3<S> v0 = Vec3<S>::Zero();      ///< velocity; the speed step's velocity before t_step [m/s]
  Vec3<S> v1 = Vec3<S>::Zero();      ///< the speed step's velocity from t_step + ramp on [m/s]
  S ramp = S(2);                     ///< the speed step's duration [s], > 0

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
      case ReferenceKind::figure_eight: {
        const S th = rate * t + phase, c = cos(th), s = sin(th), c2 = cos(S(2) * th), s2 = sin(S(2) * th);
        const S w = rate, w2 = w * w, w3 = w2 * w, w4 = w2 * w2, h = radius / S(2);
        r.p = centre + Vec3<S>(radius * s, h * s2, climb * t);
        r.v = Vec3<S>(radius * w * c, h * S(2) * w * c2, climb);
        r.a = Vec3<S>(-radius * w2 * s, -h * S(4) * w2 * s2, S(0));
        r.j = Vec3<S>(-radius * w3 * c, -h * S(8) * w3 * c2, S(0));
        r.s = Vec3<S>(radius * w4 * s, h * S(16) * w4 * s2, S(0));
        break;
      }
      case ReferenceKind::velocity:
        r.p = p0 + v0 * t;
        r.v = v0;
        break;
      case ReferenceKind::speed_step: {
        const Vec3<S> dv = v1 - v0;
        r.p = p0 + v0 * t;
        r.v = v0;
        if (t > t_step) {
          const S tau = t - t_step;
          if (tau >= ramp) {
            r.p += dv * (ramp / S(2) + (tau - ramp));
            r.v = v1;
          } else {
            const S u = tau / ramp, u2 = u * u, u3 = u2 * u, u4 = u2 * u2;
            const S Sig = u4 * u * (S(7) - S(14) * u + S(10) * u2 - S(2.5) * u3);
            const S sig = u4 * (S(35) - S(84) * u + S(70) * u2 - S(20) * u3);
            const S sig1 = u3 * (S(140) - S(420) * u + S(420) * u2 - S(140) * u3);
            const S sig2 = u2 * (S(420) - S(1680) * u + S(2100) * u2 - S(840) * u3);
            const S sig3 = u * (S(840) - S(5040) * u + S(8400) * u2 - S(4200) * u3);
            r.p += dv * (ramp * Sig);
            r.v += dv * sig;
            r.a = dv * (sig1 / ramp);
            r.j = dv * (sig2 / (ramp * ramp));
            r.s = dv * (sig3 / (ramp * ramp * ramp));
          }
        }
        break;
      }
    }
    return r;
  }

  /// Sign change where the reference jumps (the step); +1 for smooth references.
  S switching(S t) const noexcept { return kind == ReferenceKind::step ? t - t_step : S(1); }
};

}  // namespace vtolkit
