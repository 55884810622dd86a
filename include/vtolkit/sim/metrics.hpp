// Run metrics: the cost integrals of Table 3.1 (taken from the integrated cost states, so they
// carry the integrator's error control) and features read off the samples and accepted steps.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace vtolkit {

struct RunMetrics {
  double cost_mu = 0;      ///< int |mu| dt                        (Table 3.1, row 1)
  double cost_u1 = 0;      ///< int (|u1| - g) dt                   (Table 3.1, row 2; g = 1 there)
  double cost_u2 = 0;      ///< int |u2| dt                         (Table 3.1, row 3)
  double cost_total = 0;   ///< int (|mu| + |u1| - g + |u2|) dt      (Table 3.1, row 4)
  double peak_mu = 0;      ///< max |mu|
  double peak_u1 = 0;      ///< max u1
  double min_u1 = std::numeric_limits<double>::infinity();  ///< min u1
  double peak_abs_u2 = 0;  ///< max |u2|
  double peak_psi = 0;     ///< max |psi|
  double initial_u1 = 0;   ///< u1 at t = 0
  double final_mu = 0;     ///< |mu| at the end
  double final_theta = 0;  ///< theta at the end [rad]
  double turns = 0;        ///< (theta_end - theta_0) / 2 pi: net roll rotation in turns
  std::optional<double> settle_time;  ///< time |mu| last fell below the tolerance, linearly
                                      ///< interpolated between samples (none: not settled)
  double settle_tolerance = 0.05;
};

/// Accumulates the sampled features; `finish` takes the integrated costs.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(double settle_tolerance) { m_.settle_tolerance = settle_tolerance; }

  /// A point on the trajectory (sample or accepted step).
  void point(double mu, double u1, double u2, double psi) noexcept {
    m_.peak_mu = std::max(m_.peak_mu, mu);
    m_.peak_u1 = std::max(m_.peak_u1, u1);
    m_.min_u1 = std::min(m_.min_u1, u1);
    m_.peak_abs_u2 = std::max(m_.peak_abs_u2, std::abs(u2));
    m_.peak_psi = std::max(m_.peak_psi, psi);
  }
  /// A sample on the output grid (in time order).
  void sample(double t, double mu, double u1, double u2, double psi, double theta) noexcept {
    if (first_) {
      m_.initial_u1 = u1;
      theta0_ = theta;
      first_ = false;
    }
    point(mu, u1, u2, psi);
    const double tol = m_.settle_tolerance;
    if (!first_sample_ && prev_mu_ >= tol && mu < tol)  // entering: interpolate the crossing
      last_outside_ = prev_t_ + (t - prev_t_) * (prev_mu_ - tol) / (prev_mu_ - mu);
    if (mu >= tol) {
      any_outside_ = true;
      last_outside_ = t;
    }
    prev_t_ = t;
    prev_mu_ = mu;
    first_sample_ = false;
    m_.final_mu = mu;
    m_.final_theta = theta;
    t_last_ = t;
  }
  RunMetrics finish(double cost_mu, double cost_u1, double cost_u2, bool completed) const noexcept {
    RunMetrics m = m_;
    m.cost_mu = cost_mu;
    m.cost_u1 = cost_u1;
    m.cost_u2 = cost_u2;
    m.cost_total = cost_mu + cost_u1 + cost_u2;
    m.turns = (m.final_theta - theta0_) / 6.283185307179586476925286766559;
    // settled only if the run completed and the last sample is inside the tolerance
    if (completed && m.final_mu < m.settle_tolerance)
      m.settle_time = any_outside_ ? last_outside_ : 0.0;
    return m;
  }

 private:
  RunMetrics m_;
  bool first_ = true, any_outside_ = false;
  bool first_sample_ = true;
  double theta0_ = 0, last_outside_ = 0, t_last_ = 0, prev_t_ = 0, prev_mu_ = 0;
};

}  // namespace vtolkit
