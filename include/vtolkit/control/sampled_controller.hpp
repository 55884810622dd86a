// Fixed-rate use of a cascade controller, as flight software runs it: `update(measurement, dt)`
// evaluates the law on the current memory, then advances the memory by one sample. The k2 branch
// reference is snapped to the k2 just computed (the "immediate past value" of the footnote to
// section 3.3.2); any other memory is advanced by an explicit Euler step of length dt.
// No heap, no exceptions; failure is the return value with its reason (update_status.hpp): a
// non-finite or out-of-range measurement is refused before the law is evaluated.
#pragma once

#include <cmath>

#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/update_status.hpp"

namespace vtolkit {

template <class Controller>
class SampledController {
 public:
  using S = typename Controller::Scalar;
  using Memory = typename Controller::Memory;
  using Output = typename Controller::Output;

  explicit SampledController(const Controller& c) noexcept : controller_(c) {}

  /// Reset the memory for a vehicle in CG state `cg` (call before the first update).
  void reset(const PvtolState<S>& cg) noexcept {
    memory_ = controller_.initial_memory(to_control_point(cg, controller_.epsilon));
    started_ = true;
  }

  /// One control step. The measurement is checked first: a NaN or infinite component (or dt) is
  /// non_finite_input, a component with |value| > measurement_limit() (or dt <= 0) is
  /// out_of_range_input; then nothing is computed, `out` is left as it was, and the memory (and
  /// whether it was started) is unchanged. Otherwise the law is evaluated: singular or a
  /// non-finite command is returned as such (`out` holds what was computed, memory unchanged).
  /// The result converts to false on every failure.
  UpdateResult update(const PvtolState<S>& cg, S dt, Output& out) noexcept {
    using std::isfinite;
    const S v[] = {cg.x, cg.vx, cg.y, cg.vy, cg.theta, cg.omega, dt};
    for (const S& x : v)
      if (!isfinite(x)) return {UpdateStatus::non_finite_input};
    for (int i = 0; i < 6; ++i)
      if (!within_limit(v[i], limit_)) return {UpdateStatus::out_of_range_input};
    if (!(dt > S(0))) return {UpdateStatus::out_of_range_input};
    if (!started_) reset(cg);
    out = controller_.compute(cg, memory_);
    if (out.singular) return {UpdateStatus::singular};
    if (!isfinite(out.u1) || !isfinite(out.u2)) return {UpdateStatus::non_finite_output};
    memory_ = memory_.advanced(out.memory_rate, dt, out.diag.k2);
    return {UpdateStatus::ok};
  }

  /// The largest |component| of a measurement update() accepts (x, vx, y, vy [m, m/s], theta
  /// [rad], omega [rad/s]; default 1e6): beyond it the estimator has failed.
  S measurement_limit() const noexcept { return limit_; }
  void set_measurement_limit(S limit) noexcept { limit_ = limit; }

  const Memory& memory() const noexcept { return memory_; }
  const Controller& controller() const noexcept { return controller_; }

 private:
  Controller controller_;
  Memory memory_{};
  bool started_ = false;
  S limit_ = S(1e6);
};

}  // namespace vtolkit
