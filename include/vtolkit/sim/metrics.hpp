// Run metrics, computed the same way for every controller on a plant: the integrated metrics of
// the plant (plants.hpp, integrated with the state so that they carry the integrator's error
// control) and features read off the plant's samples (PlantSample) at the output samples and the
// accepted steps. docs/metrics.md defines each metric with its unit per plant.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "vtolkit/sim/plants.hpp"

namespace vtolkit {

/// The hover set of the recovery metrics (docs/metrics.md#recovery): the vehicle has recovered
/// while its CG is within `position` of the reference (position and velocity error, as
/// error_cg), moves slower than `speed`, is tilted less than `tilt` from upright and turns slower
/// than `rate`.
struct HoverSet {
  double position = 0.5;  ///< [m, m/s] bound on error_cg
  double speed = 0.1;     ///< [m/s]
  double tilt = 0.1;      ///< [rad]
  double rate = 0.1;      ///< [rad/s]
  bool contains(const PlantSample& p) const noexcept {
    return p.error_cg < position && p.speed < speed && p.tilt < tilt && p.rate < rate;
  }
};

/// The features every plant's metrics are made of (the registry names them per plant).
struct RunMetrics {
  static constexpr int max_costs = 8;
  std::array<double, max_costs> costs{};  ///< the plant's integrated metrics, in its cost_rates order
  int cost_count = 0;
  double peak_mu = 0;         ///< max error at the control point
  double final_mu = 0;        ///< error at the control point at the end
  double peak_error_cg = 0;   ///< max error at the CG
  double final_error_cg = 0;  ///< error at the CG at the end
  double peak_u1 = 0;         ///< max primary thrust per unit mass
  double min_u1 = std::numeric_limits<double>::infinity();
  double initial_u1 = 0;      ///< at t = 0
  double peak_abs_u2 = 0;     ///< max |u2| (PlantSample::u2)
  double final_angle = 0;     ///< PVTOL roll / rigid-body tilt at the end [rad]
  double turns = 0;           ///< (angle_end - angle_0) / 2 pi (PVTOL: net roll rotation in turns)
  double peak_thrust = 0;     ///< max PlantSample::thrust (rigid body: Tz [N])
  double peak_torque = 0;     ///< max PlantSample::torque (rigid body: |tau| [N m])
  double time_saturated = 0;  ///< output-sample intervals whose left sample's command was outside the
                              ///< actuator limits, summed [s] (resolution: one sample period)
  std::optional<double> settle_time;  ///< time the control-point error last fell below the
                                      ///< tolerance, interpolated between samples (none: not settled)
  double settle_tolerance = 0.05;
  /// the first output sample from which the vehicle stays inside the hover set to the end
  /// (none: the run did not complete or ended outside it)
  std::optional<double> recovery_time;
  double altitude_loss = 0;  ///< max(0, altitude at t = 0 - lowest altitude) [m]
  HoverSet hover;
};

/// Accumulates the sampled features; `finish` takes the integrated costs.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(double settle_tolerance, const HoverSet& hover = {}) {
    m_.settle_tolerance = settle_tolerance;
    m_.hover = hover;
  }

  /// A point on the trajectory (sample or accepted step).
  void point(const PlantSample& p) noexcept {
    m_.peak_mu = std::max(m_.peak_mu, p.mu);
    m_.peak_error_cg = std::max(m_.peak_error_cg, p.error_cg);
    m_.peak_u1 = std::max(m_.peak_u1, p.u1);
    m_.min_u1 = std::min(m_.min_u1, p.u1);
    m_.peak_abs_u2 = std::max(m_.peak_abs_u2, std::abs(p.u2));
    m_.peak_thrust = std::max(m_.peak_thrust, p.thrust);
    m_.peak_torque = std::max(m_.peak_torque, p.torque);
    min_altitude_ = std::min(min_altitude_, p.altitude);
  }
  /// A sample on the output grid (in time order).
  void sample(double t, const PlantSample& p) noexcept {
    if (first_) {
      m_.initial_u1 = p.u1;
      angle0_ = p.angle;
      altitude0_ = p.altitude;
      first_ = false;
    }
    if (!m_.hover.contains(p)) {
      outside_hover_ = true;
    } else if (outside_hover_) {  // back inside: recovered here unless it leaves again
      recovered_at_ = t;
      outside_hover_ = false;
    }
    point(p);
    const double tol = m_.settle_tolerance, mu = p.mu;
    if (!first_sample_ && prev_mu_ >= tol && mu < tol)  // entering: interpolate the crossing
      last_outside_ = prev_t_ + (t - prev_t_) * (prev_mu_ - tol) / (prev_mu_ - mu);
    if (!first_sample_ && prev_saturated_) m_.time_saturated += t - prev_t_;
    prev_saturated_ = p.saturated;
    if (mu >= tol) {
      any_outside_ = true;
      last_outside_ = t;
    }
    prev_t_ = t;
    prev_mu_ = mu;
    first_sample_ = false;
    m_.final_mu = mu;
    m_.final_error_cg = p.error_cg;
    m_.final_angle = p.angle;
  }
  /// The metrics, with the integrated costs `costs[0..n)` from the end state.
  RunMetrics finish(const double* costs, int n, bool completed) const noexcept {
    RunMetrics m = m_;
    m.cost_count = std::min(n, RunMetrics::max_costs);
    for (int i = 0; i < m.cost_count; ++i) m.costs[i] = costs[i];
    m.turns = (m.final_angle - angle0_) / 6.283185307179586476925286766559;
    // settled only if the run completed and the last sample is inside the tolerance
    if (completed && m.final_mu < m.settle_tolerance) m.settle_time = any_outside_ ? last_outside_ : 0.0;
    if (completed && !first_ && !outside_hover_) m.recovery_time = recovered_at_;
    m.altitude_loss = first_ ? 0.0 : std::max(0.0, altitude0_ - min_altitude_);
    return m;
  }

 private:
  RunMetrics m_;
  bool first_ = true, any_outside_ = false;
  bool first_sample_ = true, prev_saturated_ = false;
  double angle0_ = 0, last_outside_ = 0, prev_t_ = 0, prev_mu_ = 0;
  bool outside_hover_ = false;
  double recovered_at_ = 0, altitude0_ = 0, min_altitude_ = std::numeric_limits<double>::infinity();
};

}  // namespace vtolkit
