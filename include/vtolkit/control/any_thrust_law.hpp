// A thrust law chosen at run time (scenario files, Python). Firmware that knows its law at compile
// time should use the concrete type instead; this wrapper costs one switch per call.
#pragma once

#include <variant>

#include "vtolkit/control/thrust_law.hpp"

namespace vtolkit {

template <class S>
struct AnyThrustLaw {
  using Variant =
      std::variant<ConventionalThrustLaw<S>, ModifiedThrustLaw<S>,
                   NonNegativeThrustLaw<S, ModifiedThrustLaw<S>>, WeightedThrustLaw<S>,
                   NonNegativeThrustLaw<S, WeightedThrustLaw<S>>>;
  Variant law{ConventionalThrustLaw<S>{}};

  S value(const Vec2<S>& F, S c, S s) const noexcept {
    return std::visit([&](const auto& l) { return l.value(F, c, s); }, law);
  }
  S rate(const Vec2<S>& F, const Vec2<S>& F_dot, S c, S s, S omega) const noexcept {
    return std::visit([&](const auto& l) { return l.rate(F, F_dot, c, s, omega); }, law);
  }
  /// Sign changes mark a switch of the law (the non-negative clamp); +1 for smooth laws.
  S switching(const Vec2<S>& F, S c, S s) const noexcept {
    return std::visit(
        [&](const auto& l) -> S {
          if constexpr (requires { l.switching(F, c, s); }) return l.switching(F, c, s);
          else return S(1);
        },
        law);
  }
};

}  // namespace vtolkit
