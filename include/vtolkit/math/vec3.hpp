// Fixed-size spatial vectors and matrices used by the 6DOF core (thesis section 2.4).
// Header-only, templated on the scalar (double, float, Eigen::AutoDiffScalar), no heap.
#pragma once

#include <Eigen/Core>

namespace vtolkit {

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

/// Unit vectors of a frame: e_x, e_y, e_z (body ex, ey, ez or inertial Ex, Ey, Ez).
template <class S>
Vec3<S> unit_x() noexcept {
  return Vec3<S>(S(1), S(0), S(0));
}
template <class S>
Vec3<S> unit_y() noexcept {
  return Vec3<S>(S(0), S(1), S(0));
}
template <class S>
Vec3<S> unit_z() noexcept {
  return Vec3<S>(S(0), S(0), S(1));
}

/// a x b (kept here so that the core needs only Eigen/Core).
template <class S>
Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) noexcept {
  return Vec3<S>(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
                 a.x() * b.y() - a.y() * b.x());
}

/// The cross-product matrix: skew(a) b = a x b.
template <class S>
Mat3<S> skew(const Vec3<S>& a) noexcept {
  Mat3<S> m;
  m << S(0), -a.z(), a.y(),  //
      a.z(), S(0), -a.x(),   //
      -a.y(), a.x(), S(0);
  return m;
}

}  // namespace vtolkit
