// Sensor noise and bias of the sampled-data mode (docs/realism.md#sensors): at controller sample k
// the controller sees the measured state
//   p~ = p + sigma_p n_p + b_p,  v~ = v + sigma_v n_v + b_v,  w~ = w + sigma_w n_w + b_w   (per component)
//   PVTOL:       theta~ = theta + sigma_a n_a + b_a
//   rigid body:  q~ = normalised(q (x) (1, d/2)),  d = sigma_a n_a + b_a   (a small body-frame rotation,
//                first order in d)
// with n_* independent standard normal numbers drawn for sample k from a NoiseSource: the caller's
// counter-based generator, so a draw depends on (its key, k) only. The application's source is
// Random123's Philox keyed by (campaign seed, run index, sample index), PhiloxSensorNoise in
// src/registry/run_loop.hpp.
// The plant and the metrics keep the true state; the controller's memory is its own (not measured).
#pragma once

#include <cstdint>

#include "vtolkit/math/rotation.hpp"
#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

/// Independent standard normal numbers for controller sample k (n <= 12).
struct NoiseSource {
  virtual ~NoiseSource() = default;
  virtual void standard_normals(std::uint64_t k, double* out, int n) const noexcept = 0;
};

/// Standard deviations and biases per state group (units of the state: m, m/s, rad, rad/s).
struct SensorNoise {
  double position_std = 0, velocity_std = 0, attitude_std = 0, rate_std = 0;
  double position_bias = 0, velocity_bias = 0, attitude_bias = 0, rate_bias = 0;
  const NoiseSource* source = nullptr;  ///< needed when a std is > 0

  bool random() const noexcept { return position_std > 0 || velocity_std > 0 || attitude_std > 0 || rate_std > 0; }
  bool biased() const noexcept {
    return position_bias != 0 || velocity_bias != 0 || attitude_bias != 0 || rate_bias != 0;
  }
  bool enabled() const noexcept { return random() || biased(); }

  /// The measured PVTOL state at sample k (6 draws: x, y, vx, vy, theta, omega).
  PvtolState<double> measured(const PvtolState<double>& s, std::uint64_t k) const noexcept {
    double n[6] = {};
    if (random() && source) source->standard_normals(k, n, 6);
    PvtolState<double> m = s;
    m.x += position_std * n[0] + position_bias;
    m.y += position_std * n[1] + position_bias;
    m.vx += velocity_std * n[2] + velocity_bias;
    m.vy += velocity_std * n[3] + velocity_bias;
    m.theta += attitude_std * n[4] + attitude_bias;
    m.omega += rate_std * n[5] + rate_bias;
    return m;
  }

  /// The measured rigid-body state at sample k (12 draws: position, velocity, attitude, rate).
  RigidBodyState<double> measured(const RigidBodyState<double>& s, std::uint64_t k) const noexcept {
    double n[12] = {};
    if (random() && source) source->standard_normals(k, n, 12);
    RigidBodyState<double> m = s;
    for (int i = 0; i < 3; ++i) {
      m.position[i] += position_std * n[i] + position_bias;
      m.velocity[i] += velocity_std * n[3 + i] + velocity_bias;
      m.body_rate[i] += rate_std * n[9 + i] + rate_bias;
    }
    const double d[3] = {attitude_std * n[6] + attitude_bias, attitude_std * n[7] + attitude_bias,
                         attitude_std * n[8] + attitude_bias};
    m.attitude = normalised(s.attitude * Quaternion<double>{1.0, d[0] / 2, d[1] / 2, d[2] / 2});
    return m;
  }
};

}  // namespace vtolkit
