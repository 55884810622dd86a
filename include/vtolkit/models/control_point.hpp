// The PVTOL control point: the change of coordinates that removes the input coupling
// (thesis section 2.3.2, eqs. 2.25-2.26), with the sign trap of the printed (2.25) corrected.
//
// Derivation (re-done here because the printed transform does not decouple (2.24)):
// take lambda = (x, y) + eps * (-sin theta, cos theta). Then
//   lambda_x'' = x'' - eps u2 cos theta + eps omega^2 sin theta = -(u1 - eps omega^2) sin theta
//   lambda_y'' = y'' - eps u2 sin theta - eps omega^2 cos theta =  (u1 - eps omega^2) cos theta - g
// so the control point is eps *ahead* of the CG along the thrust axis, and with the
// augmented thrust  u1_bar = u1 - eps omega^2  the translational dynamics (2.26) do not
// contain u2. (The thesis text writes u1_bar = u1 + eps omega^2; that is the inverse map.)
#pragma once

#include <cmath>

#include "vtolkit/models/pvtol.hpp"

namespace vtolkit {

/// State at the control point (centre of percussion): mu = (lambda_x, sigma_x, lambda_y, sigma_y)
/// and the roll states.
template <class S>
struct ControlPointState {
  S lambda_x{0}, sigma_x{0}, lambda_y{0}, sigma_y{0}, theta{0}, omega{0};
  static constexpr int size = 6;
};

/// CG coordinates -> control point, eq. (2.25) corrected; c, sn = cos, sin of s.theta.
template <class S>
ControlPointState<S> to_control_point(const PvtolState<S>& s, S eps, S c, S sn) noexcept {
  ControlPointState<S> p;
  p.lambda_x = s.x - eps * sn;               // (2.25)
  p.sigma_x = s.vx - eps * s.omega * c;      // (2.25)
  p.lambda_y = s.y + eps * c;                // (2.25)
  p.sigma_y = s.vy - eps * s.omega * sn;     // (2.25)
  p.theta = s.theta;
  p.omega = s.omega;
  return p;
}

/// CG coordinates -> control point, eq. (2.25) corrected.
template <class S>
ControlPointState<S> to_control_point(const PvtolState<S>& s, S eps) noexcept {
  using std::cos;
  using std::sin;
  return to_control_point(s, eps, S(cos(s.theta)), S(sin(s.theta)));
}

/// Control point -> CG coordinates (inverse of to_control_point).
template <class S>
PvtolState<S> to_centre_of_gravity(const ControlPointState<S>& p, S eps) noexcept {
  using std::cos;
  using std::sin;
  const S c = cos(p.theta), sn = sin(p.theta);
  PvtolState<S> s;
  s.x = p.lambda_x + eps * sn;
  s.vx = p.sigma_x + eps * p.omega * c;
  s.y = p.lambda_y - eps * c;
  s.vy = p.sigma_y + eps * p.omega * sn;
  s.theta = p.theta;
  s.omega = p.omega;
  return s;
}

/// Augmented thrust seen at the control point, u1_bar = u1 - eps omega^2 (section 2.3.2).
template <class S>
S control_point_thrust(S u1, S omega, S eps) noexcept {
  return u1 - eps * omega * omega;
}

/// Physical thrust that realises a control-point thrust u1_bar: u1 = u1_bar + eps omega^2.
template <class S>
S physical_thrust(S u1_bar, S omega, S eps) noexcept {
  return u1_bar + eps * omega * omega;
}

/// The decoupled model (2.26): derivative of the control-point state for control-point thrust
/// u1_bar and roll control u2.
template <class S>
ControlPointState<S> decoupled_derivative(const ControlPointState<S>& p, S u1_bar, S u2,
                                          S gravity) noexcept {
  using std::cos;
  using std::sin;
  ControlPointState<S> d;
  d.lambda_x = p.sigma_x;
  d.sigma_x = -sin(p.theta) * u1_bar;           // (2.26)
  d.lambda_y = p.sigma_y;
  d.sigma_y = cos(p.theta) * u1_bar - gravity;  // (2.26)
  d.theta = p.omega;
  d.omega = u2;
  return d;
}

}  // namespace vtolkit
