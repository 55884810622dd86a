// Why a fixed-rate controller step (SampledController::update, SampledCascade6::update) did or did
// not produce a usable command. Flight code must not act on a command computed from a bad
// measurement: a NaN or infinite state component (a failed estimator, a dropped sensor) or a value
// outside the range the estimator can report must be rejected before the law is evaluated, because
// a law can turn such a state into a finite, plausible-looking command (the saturated virtual
// control (4.14) maps an infinite position to the bounded b0 phi(.)). Design: docs/design.md,
// "Firmware input checks".
#pragma once

#include <cstdint>

namespace vtolkit {

enum class UpdateStatus : std::uint8_t {
  ok,                  ///< the command is usable; the memory was advanced
  singular,            ///< the law's inversion is singular at this state (thrust direction undefined)
  non_finite_input,    ///< a measured state component or dt is NaN or infinite; nothing was computed
  out_of_range_input,  ///< a measured component beyond the measurement limit, |q| far from 1, or dt <= 0
  non_finite_output,   ///< the law gave a NaN or infinite command
};

constexpr const char* to_string(UpdateStatus s) noexcept {
  switch (s) {
    case UpdateStatus::ok: return "ok";
    case UpdateStatus::singular: return "singular";
    case UpdateStatus::non_finite_input: return "non_finite_input";
    case UpdateStatus::out_of_range_input: return "out_of_range_input";
    case UpdateStatus::non_finite_output: return "non_finite_output";
  }
  return "?";
}

/// The result of update(): true exactly when the command is usable (`if (!ctl.update(...))` reads
/// as before), and the reason otherwise.
struct UpdateResult {
  UpdateStatus status = UpdateStatus::ok;
  constexpr explicit operator bool() const noexcept { return status == UpdateStatus::ok; }
  constexpr bool operator==(UpdateStatus s) const noexcept { return status == s; }
};

/// Whether |v| <= limit for a finite v (false for NaN); `abs` found by ADL for autodiff scalars.
template <class S>
constexpr bool within_limit(const S& v, const S& limit) noexcept {
  using std::abs;
  return abs(v) <= limit;
}

}  // namespace vtolkit
