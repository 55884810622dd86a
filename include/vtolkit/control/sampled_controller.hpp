// Fixed-rate use of a cascade controller, as flight software runs it: `update(measurement, dt)`
// evaluates the law on the current memory, then advances the memory by one sample. The k2 branch
// reference is snapped to the k2 just computed (the "immediate past value" of the footnote to
// section 3.3.2); any other memory is advanced by an explicit Euler step of length dt.
// No heap, no exceptions; failure (singular inversion or a non-finite command) is the return value.
#pragma once

#include <cmath>

#include "vtolkit/control/cascade_controller.hpp"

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

  /// One control step. Returns false when the command is not usable (singular or non-finite);
  /// `out` then holds what was computed and the memory is left unchanged.
  bool update(const PvtolState<S>& cg, S dt, Output& out) noexcept {
    using std::isfinite;
    if (!started_) reset(cg);
    out = controller_.compute(cg, memory_);
    if (out.singular || !isfinite(out.u1) || !isfinite(out.u2)) return false;
    memory_ = memory_.advanced(out.memory_rate, dt, out.diag.k2);
    return true;
  }

  const Memory& memory() const noexcept { return memory_; }
  const Controller& controller() const noexcept { return controller_; }

 private:
  Controller controller_;
  Memory memory_{};
  bool started_ = false;
};

}  // namespace vtolkit
