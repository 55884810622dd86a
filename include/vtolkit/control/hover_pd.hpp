// A linear hover controller for the PVTOL: the textbook small-angle PD law, registered as the
// example of how a controller is added (docs/design.md, "Adding a controller"). Not global and not
// from the thesis: it is what the thesis's global laws are measured against near hover.
//
// With (ax, ay) = -kp (p - p_r) - kd p' at the CG, the small-angle model x'' = -g theta,
// y'' = u1 - g (2.24 with eps = 0, sin theta ~ theta, cos theta ~ 1) gives
//   u1 = g + ay,   theta_d = clamp(-ax / g, -max_tilt, max_tilt),
//   u2 = -k_theta wrap(theta - theta_d) - k_omega omega.
// Linearised at hover (eps = 0, no clamp) the closed loop is
//   y:  s^2 + kd s + kp                                         (exactly linear in y)
//   x:  s^4 + k_omega s^3 + k_theta s^2 + k_theta kd s + k_theta kp
// (theta = -x''/g, theta'' + k_omega theta' + k_theta theta = (k_theta/g)(kp x + kd x')). The
// defaults (kp 1, kd 2, k_theta 16, k_omega 8) make both Hurwitz (Routh: 8, 12, 21.3, 16 > 0).
// Only local exponential stability follows; tests check the linearisation and report the rest.
#pragma once

#include <algorithm>
#include <cmath>

#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/math/angle.hpp"
#include "vtolkit/math/vec2.hpp"
#include "vtolkit/models/pvtol.hpp"

namespace vtolkit {

template <class S>
struct HoverPdOutput {
  S u1{0}, u2{0};
  S theta_d{0};                       ///< desired roll [rad]
  Vec2<S> a_cmd = Vec2<S>::Zero();    ///< (ax, ay) [m/s^2]
  NoMemory<S> memory_rate{};
  bool singular{false};
  PvtolInput<S> plant_input() const noexcept { return {u1, u2}; }
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(u1) && isfinite(u2);
  }
};

template <class S>
struct HoverPdController {
  using Scalar = S;
  using Memory = NoMemory<S>;
  using Output = HoverPdOutput<S>;

  S gravity = S(1);                   ///< g assumed [m/s^2]
  Vec2<S> target = Vec2<S>::Zero();   ///< (x_r, y_r) [m]
  S kp{1}, kd{2};                     ///< position loop [1/s^2], [1/s]
  S k_theta{16}, k_omega{8};          ///< attitude loop [1/s^2], [1/s]
  S max_tilt = S(0.5);                ///< |theta_d| bound [rad]

  Memory initial_memory(S /*t*/, const PvtolKinematics<S>&) const noexcept { return {}; }

  Output compute(S /*t*/, const PvtolKinematics<S>& k, const Memory&) const noexcept {
    using std::clamp;
    Output out;
    const PvtolState<S>& x = k.cg;
    out.a_cmd = Vec2<S>(-kp * (x.x - target.x()) - kd * x.vx, -kp * (x.y - target.y()) - kd * x.vy);
    out.theta_d = clamp(S(-out.a_cmd.x() / gravity), S(-max_tilt), S(max_tilt));
    out.u1 = gravity + out.a_cmd.y();
    out.u2 = -k_theta * wrap_to_pi(S(x.theta - out.theta_d)) - k_omega * x.omega;
    return out;
  }

  /// The set-point at rest, which the plant's metrics measure against.
  PlanarReference<S> reference_point(S /*t*/) const noexcept { return {target.x(), target.y(), S(0), S(0)}; }
};

}  // namespace vtolkit
