// Actuator limits and first-order lag between the controller's command and the plant's input
// (docs/realism.md#actuators). A plant option, the same for every controller: the closed loop
// (closed_loop.hpp) applies it to the command of any controller.
//
// Channels (in the plant's input units): PVTOL (u1 [m/s^2], u2 [rad/s^2]); rigid body
// (Tz [N], tau_x, tau_y, tau_z [N m]). Per channel i:
//   saturation      s_i(u) = min(max(u_i, lower_i), upper_i)
//   lag (tau > 0)   a_i' = clamp((s_i(u) - a_i) / tau, -rate_max_i, rate_max_i)   the applied input is a
//   no lag          the applied input is s(u)
// With the lag, a(t) stays in [lower, upper] when it starts there: a' points into the box whenever a
// is on its boundary (s(u) is inside), so the first-order response is a convex combination of the
// start and the targets. A rate limit needs the lag (a pure rate limiter is a discontinuous
// right-hand side); the scenario parser refuses it without one.
#pragma once

#include <algorithm>
#include <array>
#include <limits>

#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

/// How an input type is split into actuator channels (no channels: the plant has no actuator model).
template <class Input>
struct ActuatorChannels {
  static constexpr int size = 0;
  static std::array<double, 0> to_array(const Input&) noexcept { return {}; }
  static Input from_array(const Input& command, const double*) noexcept { return command; }
};

template <>
struct ActuatorChannels<PvtolInput<double>> {
  static constexpr int size = 2;
  static std::array<double, 2> to_array(const PvtolInput<double>& u) noexcept { return {u.u1, u.u2}; }
  static PvtolInput<double> from_array(const PvtolInput<double>&, const double* a) noexcept { return {a[0], a[1]}; }
};

template <>
struct ActuatorChannels<Vtol6Input<double>> {
  static constexpr int size = 4;
  static std::array<double, 4> to_array(const Vtol6Input<double>& u) noexcept {
    return {u.thrust, u.torque.x(), u.torque.y(), u.torque.z()};
  }
  static Vtol6Input<double> from_array(const Vtol6Input<double>&, const double* a) noexcept {
    Vtol6Input<double> u;
    u.thrust = a[0];
    u.torque = Vec3<double>(a[1], a[2], a[3]);
    return u;
  }
};

/// Limits and lag of N channels (defaults: off, the command is the plant's input bit for bit).
template <int N>
struct Actuators {
  static constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, N> lower = filled(-inf);
  std::array<double, N> upper = filled(inf);
  std::array<double, N> rate_max = filled(inf);  ///< |a_i'| bound [units/s] (needs the lag)
  double time_constant = 0;                      ///< tau [s]; 0 = no lag

  static constexpr std::array<double, N> filled(double v) noexcept {
    std::array<double, N> a{};
    for (auto& x : a) x = v;
    return a;
  }
  bool lagged() const noexcept { return time_constant > 0; }
  bool limited() const noexcept {
    for (int i = 0; i < N; ++i)
      if (lower[i] > -inf || upper[i] < inf) return true;
    return false;
  }
  bool enabled() const noexcept { return lagged() || limited(); }

  std::array<double, N> saturate(const std::array<double, N>& u) const noexcept {
    std::array<double, N> s;
    for (int i = 0; i < N; ++i) s[i] = std::min(std::max(u[i], lower[i]), upper[i]);
    return s;
  }
  /// Whether any channel of the command lies outside its limits.
  bool saturated(const std::array<double, N>& u) const noexcept {
    for (int i = 0; i < N; ++i)
      if (u[i] < lower[i] || u[i] > upper[i]) return true;
    return false;
  }
  /// a' of the lag for actuator state a and command u (lagged() only).
  void rates(const double* a, const std::array<double, N>& u, double* da) const noexcept {
    const std::array<double, N> s = saturate(u);
    for (int i = 0; i < N; ++i) da[i] = std::clamp((s[i] - a[i]) / time_constant, -rate_max[i], rate_max[i]);
  }
};

}  // namespace vtolkit
