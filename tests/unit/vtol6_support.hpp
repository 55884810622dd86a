// Test scaffolding for the 6DOF core (section 2.4): random rigid-body states, a plain RK4 on
// std::array, and conversions between scalar types. Independent of the code under test except for
// the state layout.
#pragma once

#include <array>
#include <cmath>
#include <random>

#include "vtolkit/math/rotation.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit::test6 {

constexpr double kPi6 = 3.14159265358979323846;

template <int N>
using Array = std::array<double, N>;

/// One classical RK4 step of x' = f(x).
template <int N, class F>
Array<N> rk4(const F& f, const Array<N>& x, double h) {
  auto axpy = [](const Array<N>& a, double k, const Array<N>& b) {
    Array<N> r;
    for (int i = 0; i < N; ++i) r[i] = a[i] + k * b[i];
    return r;
  };
  const Array<N> k1 = f(x), k2 = f(axpy(x, h / 2, k1)), k3 = f(axpy(x, h / 2, k2)),
                 k4 = f(axpy(x, h, k3));
  Array<N> r;
  for (int i = 0; i < N; ++i) r[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return r;
}

inline Array<13> to_array(const RigidBodyState<double>& s) {
  Array<13> a;
  s.write(a.begin());
  return a;
}
inline RigidBodyState<double> from_array(const Array<13>& a) {
  return RigidBodyState<double>::read(a.begin());
}

/// A random state: |x| <= 2 m, |v| <= 2 m/s, a uniformly random attitude, |Omega_i| <= 3 rad/s.
inline RigidBodyState<double> random_state(std::mt19937& rng, bool zero_yaw_rate = false) {
  std::uniform_real_distribution<double> pos(-2, 2), vel(-2, 2), rate(-3, 3), ang(-kPi6, kPi6),
      pitch(-1.4, 1.4);
  RigidBodyState<double> s;
  s.position = Vec3<double>(pos(rng), pos(rng), pos(rng));
  s.velocity = Vec3<double>(vel(rng), vel(rng), vel(rng));
  s.attitude = quaternion_from_euler(EulerAngles<double>{ang(rng), pitch(rng), ang(rng)});
  s.body_rate = Vec3<double>(rate(rng), rate(rng), zero_yaw_rate ? 0.0 : rate(rng));
  return s;
}

/// A ducted-fan-like symmetric vehicle with m != 1 so that a missing factor m shows.
inline SymmetricVtolParams<double> test_vehicle() {
  SymmetricVtolParams<double> p;
  p.mass = 2.3;
  p.gravity = 9.81;
  p.Ixx = 0.071;
  p.Izz = 0.043;
  p.eccentricity = 0.17;
  return p;
}

template <class S>
RigidBodyState<S> cast(const RigidBodyState<double>& s) {
  RigidBodyState<S> r;
  r.position = s.position.cast<S>();
  r.velocity = s.velocity.cast<S>();
  r.attitude = {S(s.attitude.w), S(s.attitude.x), S(s.attitude.y), S(s.attitude.z)};
  r.body_rate = s.body_rate.cast<S>();
  return r;
}

inline double max_abs_diff(const Vec3<double>& a, const Vec3<double>& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace vtolkit::test6
