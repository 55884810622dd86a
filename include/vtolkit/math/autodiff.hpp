// Eigen::AutoDiffScalar as a scalar of the core: the three functions the core calls that Eigen's
// AutoDiff module (Eigen 3.3/3.4) does not define. Include this header (instead of, or after,
// <unsupported/Eigen/AutoDiff>) to instantiate vtolkit's models and controllers on AutoDiffScalar,
// e.g. to check an analytic derivative against forward-mode differentiation.
//
// The core calls them unqualified after `using std::...`, so they are found by argument-dependent
// lookup and therefore live in namespace Eigen, next to Eigen's own sin, cos, atan2, ...:
//   atan      (arctan saturation of Chapter 4, math/saturation.hpp): atan' = 1/(1 + x^2);
//   floor     (angle wrapping, math/angle.hpp): piecewise constant, so its derivative is zero
//             wherever it is differentiable (the value is floor of the value);
//   isfinite  (SampledController, the 6DOF cascade): true when the value and every derivative
//             are finite.
// All three work for nested AutoDiffScalar (second derivatives), recursing through the value and
// derivative types.
#pragma once

// Eigen/Core must come before the unsupported AutoDiff module.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>

namespace Eigen {

template <class D>
AutoDiffScalar<typename internal::remove_all<D>::type::PlainObject> atan(const AutoDiffScalar<D>& a) {
  using std::atan;
  using R = typename internal::remove_all<D>::type::PlainObject;
  const auto x = a.value();
  R d = a.derivatives();
  d *= 1 / (1 + x * x);
  return AutoDiffScalar<R>(atan(x), d);
}

template <class D>
AutoDiffScalar<typename internal::remove_all<D>::type::PlainObject> floor(const AutoDiffScalar<D>& a) {
  using std::floor;
  using R = typename internal::remove_all<D>::type::PlainObject;
  R zero = a.derivatives();
  for (Index i = 0; i < zero.size(); ++i) zero[i] = 0;
  return AutoDiffScalar<R>(floor(a.value()), zero);
}

template <class D>
bool isfinite(const AutoDiffScalar<D>& a) {
  using std::isfinite;
  if (!isfinite(a.value())) return false;
  for (Index i = 0; i < a.derivatives().size(); ++i)
    if (!isfinite(a.derivatives()[i])) return false;
  return true;
}

}  // namespace Eigen
