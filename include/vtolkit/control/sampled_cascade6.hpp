// Fixed-rate use of the 6DOF cascade (Chapter 5), as flight software runs it: `update(state, dt)`
// evaluates the law at the controller's own clock t on the current memory, then advances the
// memory (the added dynamics delta, delta') by one semi-implicit Euler step of length dt and the
// clock by dt. The same rules as simulate()'s sampled-data mode (simulation.control_rate).
// No heap, no exceptions; failure (singular inversion or a non-finite command) is the return value.
#pragma once

#include <cmath>

#include "vtolkit/control/cascade6_controller.hpp"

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

  /// One control step for the measured CG state `s`. Returns false when the command is not usable
  /// (singular or non-finite); `out` then holds what was computed and memory and clock are unchanged.
  bool update(const RigidBodyState<S>& s, S dt, Output& out) noexcept {
    out = controller_.compute(s, memory_, time_);
    if (out.singular || !out.finite()) return false;
    memory_ = memory_.advanced(out.memory_rate, dt);
    time_ += dt;
    return true;
  }

  const Memory& memory() const noexcept { return memory_; }
  S time() const noexcept { return time_; }
  const Controller& controller() const noexcept { return controller_; }
  Controller& controller() noexcept { return controller_; }

 private:
  Controller controller_;
  Memory memory_{};
  S time_{0};
};

}  // namespace vtolkit
