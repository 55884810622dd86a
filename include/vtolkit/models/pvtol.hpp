// PVTOL rigid-body model in centre-of-gravity coordinates (thesis section 2.3.1, eq. 2.24).
//
//   x'' = -u1 sin(theta) + eps u2 cos(theta)
//   y'' =  u1 cos(theta) + eps u2 sin(theta) - g
//   theta'' = u2
//
// Units are normalised: u1 is thrust per unit mass [m/s^2], u2 roll acceleration [rad/s^2],
// eps the input coupling [m]. With g = 1 every quantity is scaled against gravity as in the
// thesis's simulations.
#pragma once

#include <cmath>

namespace vtolkit {

template <class S>
struct PvtolParams {
  S gravity = S(1);  ///< g [m/s^2]
  S epsilon = S(0);  ///< input coupling eps >= 0 [m]
};

/// State at the centre of gravity: position (x, y), velocity (vx, vy), roll theta, rate omega.
template <class S>
struct PvtolState {
  S x{0}, vx{0}, y{0}, vy{0}, theta{0}, omega{0};
  static constexpr int size = 6;
};

/// Physical inputs: primary thrust u1 and roll control u2.
template <class S>
struct PvtolInput {
  S u1{0}, u2{0};
};

/// The state with the shared subexpressions every consumer of it needs: c = cos(theta),
/// s = sin(theta). The closed loop computes it once per right-hand side for the controller, the
/// plant and the metrics.
template <class S>
struct PvtolKinematics {
  PvtolState<S> cg;
  S c{1}, s{0};
};
template <class S>
PvtolKinematics<S> pvtol_kinematics(const PvtolState<S>& x) noexcept {
  using std::cos;
  using std::sin;
  return {x, S(cos(x.theta)), S(sin(x.theta))};
}

/// A point reference in the vertical plane (position and velocity [m], [m/s]): what the plant's
/// metrics measure the vehicle against. The PVTOL cascade regulates to the origin (all zero).
template <class S>
struct PlanarReference {
  S x{0}, y{0}, vx{0}, vy{0};
};

template <class S>
struct Pvtol {
  using Scalar = S;
  using Params = PvtolParams<S>;
  using State = PvtolState<S>;
  using Input = PvtolInput<S>;

  Params params;

  /// Time derivative of the state, eq. (2.24).
  State derivative(const State& s, const Input& u) const noexcept {
    using std::cos;
    using std::sin;
    return derivative(s, u, S(cos(s.theta)), S(sin(s.theta)));
  }
  /// The same with cos(theta), sin(theta) supplied by a caller that already has them.
  State derivative(const State& s, const Input& u, S c, S sn) const noexcept {
    const S eps = params.epsilon;
    State d;
    d.x = s.vx;
    d.vx = -u.u1 * sn + eps * u.u2 * c;               // (2.24)
    d.y = s.vy;
    d.vy = u.u1 * c + eps * u.u2 * sn - params.gravity;  // (2.24)
    d.theta = s.omega;
    d.omega = u.u2;
    return d;
  }
};

}  // namespace vtolkit
