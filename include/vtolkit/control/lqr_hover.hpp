// LQR about hover (a baseline from outside the thesis; docs/baselines.md#lqr), for the PVTOL and
// the 6DOF rigid body. The design linearises the model's own right-hand side with forward-mode
// autodiff (math/autodiff.hpp) at the hover equilibrium and solves the Riccati equation
// (math/riccati.hpp); the law is u = u_hover - K e, a fixed gain, float-capable and heap-free.
//
// PVTOL (2.24), state e = (x - x_r, vx, y - y_r, vy, wrap(theta), omega), u = (u1, u2):
//   hover u = (g, 0); A, B = d(2.24)/d(state, input) there. For every eps the pair is
//   controllable (vx' = -g theta + eps u2, vy' = u1 - g, omega' = u2).
// 6DOF (2.30), state e = (x - x_r, v, phi, Omega) with the attitude error phi = 2 vec(q_e),
//   q_e = conj(q_r) (x) q (sign chosen with w >= 0), q_r = the yaw rotation Rz(yaw_r), u = (Tz, tau):
//   hover u = (m g, 0); A, B from (2.30) with q = q_r (x) (1, phi/2) and phi' = 2 vec(conj(q_r) (x) q'),
//   which is exact to first order at phi = 0. The coupling E of (2.38) is part of the model, so the
//   design accounts for the lateral force a torque brings with it (symmetric-vtol: Tx, Ty).
// V = e^T P e is the LQR value function of the linearisation (a diagnostic): along the linearised
// closed loop V' = -(e^T Q e + du^T R du). Only local exponential stability follows.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <type_traits>

#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/math/angle.hpp"
#include "vtolkit/math/autodiff.hpp"
#include "vtolkit/math/riccati.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec2.hpp"
#include "vtolkit/math/vec3.hpp"
#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

/// A linearisation x' = A x + B u about an equilibrium.
template <int N, int M>
struct Linearisation {
  Eigen::Matrix<double, N, N> A = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, M> B = Eigen::Matrix<double, N, M>::Zero();
};

/// A, B of f(x, u) at (x0, u0) by forward-mode autodiff, one direction (column) at a time: f is
/// called with vectors of a one-direction AutoDiffScalar (cheaper to compile than N + M at once).
template <int N, int M, class F>
Linearisation<N, M> autodiff_linearisation(const F& f, const Eigen::Matrix<double, N, 1>& x0,
                                           const Eigen::Matrix<double, M, 1>& u0) noexcept {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  Linearisation<N, M> l;
  for (int k = 0; k < N + M; ++k) {
    Eigen::Matrix<AD, N, 1> x;
    Eigen::Matrix<AD, M, 1> u;
    for (int i = 0; i < N; ++i) x[i] = AD(x0[i], Eigen::Matrix<double, 1, 1>(i == k ? 1.0 : 0.0));
    for (int j = 0; j < M; ++j) u[j] = AD(u0[j], Eigen::Matrix<double, 1, 1>(N + j == k ? 1.0 : 0.0));
    const Eigen::Matrix<AD, N, 1> dx = f(x, u);
    for (int i = 0; i < N; ++i) {
      const double d = dx[i].derivatives()[0];
      if (k < N) l.A(i, k) = d;
      else l.B(i, k - N) = d;
    }
  }
  return l;
}

/// The PVTOL (2.24) about hover at the origin (the model is translation invariant).
inline Linearisation<6, 2> pvtol_hover_linearisation(const PvtolParams<double>& p) noexcept {
  auto f = [&](const auto& x, const auto& u) {
    using AD = typename std::decay_t<decltype(x)>::Scalar;
    Pvtol<AD> m;
    m.params.gravity = AD(p.gravity);
    m.params.epsilon = AD(p.epsilon);
    const PvtolState<AD> d = m.derivative(PvtolState<AD>{x[0], x[1], x[2], x[3], x[4], x[5]}, PvtolInput<AD>{u[0], u[1]});
    Eigen::Matrix<AD, 6, 1> r;
    r << d.x, d.vx, d.y, d.vy, d.theta, d.omega;  // (2.24)
    return r;
  };
  return autodiff_linearisation<6, 2>(f, Eigen::Matrix<double, 6, 1>::Zero(), Eigen::Matrix<double, 2, 1>(p.gravity, 0));
}

/// The yaw quaternion q_r = Rz(yaw).
template <class S>
Quaternion<S> yaw_quaternion(S yaw) noexcept {
  using std::cos;
  using std::sin;
  return {cos(yaw / S(2)), S(0), S(0), sin(yaw / S(2))};
}

/// The rigid body (2.30) about hover with heading yaw, in the error coordinates (p, v, phi, Omega).
inline Linearisation<12, 4> vtol6_hover_linearisation(const Vtol6Params<double>& p, double yaw) noexcept {
  auto f = [&](const auto& x, const auto& u) {
    using AD = typename std::decay_t<decltype(x)>::Scalar;
    Vtol6<AD> m;
    m.params.mass = AD(p.mass);
    m.params.gravity = AD(p.gravity);
    m.params.inertia = p.inertia.cast<AD>();
    m.params.coupling = p.coupling.cast<AD>();
    m.params.quaternion_gain = AD(p.quaternion_gain);
    const Quaternion<AD> qr = yaw_quaternion(AD(yaw));
    RigidBodyState<AD> s;
    s.position = x.template segment<3>(0);
    s.velocity = x.template segment<3>(3);
    s.attitude = qr * Quaternion<AD>{AD(1), x[6] / AD(2), x[7] / AD(2), x[8] / AD(2)};
    s.body_rate = x.template segment<3>(9);
    Vtol6Input<AD> in;
    in.thrust = u[0];
    in.torque = u.template segment<3>(1);
    const RigidBodyState<AD> d = m.derivative(s, in);  // (2.30)
    const Quaternion<AD> de = conjugate(qr) * d.attitude;
    Eigen::Matrix<AD, 12, 1> r;
    r << d.position, d.velocity, AD(2) * de.x, AD(2) * de.y, AD(2) * de.z, d.body_rate;
    return r;
  };
  Eigen::Matrix<double, 4, 1> u0(p.mass * p.gravity, 0, 0, 0);
  return autodiff_linearisation<12, 4>(f, Eigen::Matrix<double, 12, 1>::Zero(), u0);
}

/// An LQR design: gain K and the Riccati solution P of (A, B, Q, R).
template <int N, int M>
struct LqrDesign {
  Eigen::Matrix<double, M, N> K = Eigen::Matrix<double, M, N>::Zero();
  CareSolution<N> care;
};
template <int N, int M>
LqrDesign<N, M> lqr_design(const Linearisation<N, M>& l, const Eigen::Matrix<double, N, 1>& q_diag,
                           const Eigen::Matrix<double, M, 1>& r_diag) {
  LqrDesign<N, M> d;
  const Eigen::Matrix<double, M, M> R = r_diag.asDiagonal();
  d.care = solve_continuous_are<N, M>(l.A, l.B, Eigen::Matrix<double, N, N>(q_diag.asDiagonal()), R);
  d.K = lqr_gain<N, M>(l.B, R, d.care.P);
  return d;
}

// ---- the laws -------------------------------------------------------------------------------------

template <class S, int N, int M, class Input>
struct LqrOutput {
  Input input{};
  Eigen::Matrix<S, N, 1> error = Eigen::Matrix<S, N, 1>::Zero();  ///< e
  S value{0};                                                     ///< e^T P e
  NoMemory<S> memory_rate{};
  bool singular{false};
  Input plant_input() const noexcept { return input; }
};

template <class S>
struct PvtolLqrOutput : LqrOutput<S, 6, 2, PvtolInput<S>> {
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(this->input.u1) && isfinite(this->input.u2);
  }
};

template <class S>
struct PvtolLqrHover {
  using Scalar = S;
  using Memory = NoMemory<S>;
  using Output = PvtolLqrOutput<S>;

  S gravity{1};                                                  ///< g of the design [m/s^2]
  Vec2<S> target = Vec2<S>::Zero();                              ///< (x_r, y_r) [m]
  Eigen::Matrix<S, 2, 6> K = Eigen::Matrix<S, 2, 6>::Zero();
  Eigen::Matrix<S, 6, 6> P = Eigen::Matrix<S, 6, 6>::Zero();

  Memory initial_memory(S /*t*/, const PvtolKinematics<S>&) const noexcept { return {}; }
  Output compute(S /*t*/, const PvtolKinematics<S>& k, const Memory&) const noexcept {
    const PvtolState<S>& x = k.cg;
    Output out;
    out.error << x.x - target.x(), x.vx, x.y - target.y(), x.vy, wrap_to_pi(x.theta), x.omega;
    const Eigen::Matrix<S, 2, 1> du = -K * out.error;
    out.input = {gravity + du[0], du[1]};
    out.value = out.error.dot(P * out.error);
    return out;
  }
  PlanarReference<S> reference_point(S /*t*/) const noexcept { return {target.x(), target.y(), S(0), S(0)}; }
};

template <class S>
struct Vtol6LqrOutput : LqrOutput<S, 12, 4, Vtol6Input<S>> {
  bool finite() const noexcept {
    using std::isfinite;
    return isfinite(this->input.thrust) && isfinite(this->input.torque.x()) && isfinite(this->input.torque.y()) &&
           isfinite(this->input.torque.z());
  }
};

template <class S>
struct Vtol6LqrHover {
  using Scalar = S;
  using Memory = NoMemory<S>;
  using Output = Vtol6LqrOutput<S>;

  S hover_thrust = S(9.81);                          ///< m g [N]
  Vec3<S> target = Vec3<S>::Zero();                ///< x_r [m]
  S yaw{0};                                        ///< heading of the hover attitude [rad]
  Eigen::Matrix<S, 4, 12> K = Eigen::Matrix<S, 4, 12>::Zero();
  Eigen::Matrix<S, 12, 12> P = Eigen::Matrix<S, 12, 12>::Zero();

  Memory initial_memory(S /*t*/, const RigidBodyKinematics<S>&) const noexcept { return {}; }
  Output compute(S /*t*/, const RigidBodyKinematics<S>& k, const Memory&) const noexcept {
    const RigidBodyState<S>& s = k.state;
    Output out;
    Quaternion<S> qe = conjugate(yaw_quaternion(yaw)) * s.attitude;
    using std::sqrt;
    const S n = sqrt(qe.squared_norm());
    const S sign = qe.w < S(0) ? S(-2) / n : S(2) / n;  // the shorter of q_e, -q_e
    out.error << s.position - target, s.velocity, qe.x * sign, qe.y * sign, qe.z * sign, s.body_rate;
    const Eigen::Matrix<S, 4, 1> du = -K * out.error;
    out.input.thrust = hover_thrust + du[0];
    out.input.torque = du.template tail<3>();
    out.value = out.error.dot(P * out.error);
    return out;
  }
  PointReference<S> reference_point(S /*t*/) const noexcept { return {target, Vec3<S>::Zero()}; }
};

}  // namespace vtolkit
