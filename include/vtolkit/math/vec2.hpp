// Fixed-size planar vectors used across the PVTOL core.
#pragma once

#include <Eigen/Core>

namespace vtolkit {

template <class S>
using Vec2 = Eigen::Matrix<S, 2, 1>;

/// Primary-thrust direction of the PVTOL at roll theta, r(theta) = (-sin theta, cos theta) (4.1),
/// given cos and sin of theta.
template <class S>
Vec2<S> thrust_direction(S c, S s) noexcept {
  return Vec2<S>(-s, c);
}

/// d r / d theta = (-cos theta, -sin theta).
template <class S>
Vec2<S> thrust_direction_derivative(S c, S s) noexcept {
  return Vec2<S>(-c, -s);
}

}  // namespace vtolkit
