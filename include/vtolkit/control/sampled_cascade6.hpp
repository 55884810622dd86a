// Fixed-rate use of the 6DOF cascade (Chapter 5), as flight software runs it: `update(state, dt)`
// evaluates the law at the controller's own clock t on the current memory, then advances the
// memory (the added dynamics delta, delta') by one semi-implicit Euler step of length dt and the
// clock by dt. The same rules as simulate()'s sampled-data mode (simulation.control_rate).
// No heap, no exceptions; failure is the return value with its reason (update_status.hpp): a
// non-finite or out-of-range measurement is refused before the law is evaluated.
#pragma once

#include <cmath>

#include "vtolkit/control/cascade6_controller.hpp"
#include "vtolkit/control/update_status.hpp"

namespace vtolkit {

template <class Controller>
class SampledCascade6 {
 public:
  using S = typename Controller::Scalar;
  using Memory = typename Controller::Memory;
  using Output = typename Controller::Output;

  explicit SampledCascade6(const Controller& c) noexcept : controller_(c), memory_(c.initial_memory()) {}

  /// Restart the memory and set the clock (the reference's time) to t0.
  void reset(S t0 = S(0)) noexcept {
    memory_ = controller_.initial_memory();
    time_ = t0;
  }

  /// One control step for the measured CG state `s`. The measurement is checked first: a NaN or
  /// infinite component (or dt) is non_finite_input; a position, velocity or body-rate component
  /// with |value| > measurement_limit(), an attitude with | |q|^2 - 1 | > 0.1, or dt <= 0 is
  /// out_of_range_input; then nothing is computed and `out`, memory and clock are unchanged.
  /// Otherwise singular or a non-finite command is returned as such (`out` holds what was
  /// computed; memory and clock unchanged). The result converts to false on every failure.
  UpdateResult update(const RigidBodyState<S>& s, S dt, Output& out) noexcept {
    using std::isfinite;
    const S q[] = {s.attitude.w, s.attitude.x, s.attitude.y, s.attitude.z};
    S q2 = S(0);
    for (const S& x : q) {
      if (!isfinite(x)) return {UpdateStatus::non_finite_input};
      q2 += x * x;
    }
    if (!isfinite(dt)) return {UpdateStatus::non_finite_input};
    for (int i = 0; i < 3; ++i)
      if (!isfinite(s.position[i]) || !isfinite(s.velocity[i]) || !isfinite(s.body_rate[i]))
        return {UpdateStatus::non_finite_input};
    for (int i = 0; i < 3; ++i)
      if (!within_limit(s.position[i], limit_) || !within_limit(s.velocity[i], limit_) ||
          !within_limit(s.body_rate[i], limit_))
        return {UpdateStatus::out_of_range_input};
    if (!within_limit(S(q2 - S(1)), S(0.1)) || !(dt > S(0))) return {UpdateStatus::out_of_range_input};
    out = controller_.compute(s, memory_, time_);
    if (out.singular) return {UpdateStatus::singular};
    if (!out.finite()) return {UpdateStatus::non_finite_output};
    memory_ = memory_.advanced(out.memory_rate, dt);
    time_ += dt;
    return {UpdateStatus::ok};
  }

  /// The largest |component| of position [m], velocity [m/s] and body rate [rad/s] update()
  /// accepts (default 1e6): beyond it the estimator has failed.
  S measurement_limit() const noexcept { return limit_; }
  void set_measurement_limit(S limit) noexcept { limit_ = limit; }

  const Memory& memory() const noexcept { return memory_; }
  S time() const noexcept { return time_; }
  const Controller& controller() const noexcept { return controller_; }
  Controller& controller() noexcept { return controller_; }

 private:
  Controller controller_;
  Memory memory_{};
  S time_{0};
  S limit_ = S(1e6);
};

}  // namespace vtolkit
