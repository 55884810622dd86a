// A thrust law chosen at run time (scenario files, Python). Firmware that knows its law at compile
// time should use the concrete type instead; this wrapper costs one switch per call.
#pragma once

#include <cstddef>
#include <utility>
#include <variant>

#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/math/inline.hpp"

namespace vtolkit {

template <class S>
struct AnyThrustLaw {
  using Variant =
      std::variant<ConventionalThrustLaw<S>, ModifiedThrustLaw<S>,
                   NonNegativeThrustLaw<S, ModifiedThrustLaw<S>>, WeightedThrustLaw<S>,
                   NonNegativeThrustLaw<S, WeightedThrustLaw<S>>>;
  Variant law{ConventionalThrustLaw<S>{}};
  static constexpr std::size_t law_count = std::variant_size_v<Variant>;

  VTOLKIT_ALWAYS_INLINE S value(const Vec2<S>& F, S c, S s) const noexcept {
    return dispatch([&](const auto& l) { return l.value(F, c, s); });
  }
  VTOLKIT_ALWAYS_INLINE S rate(const Vec2<S>& F, const Vec2<S>& F_dot, S c, S s, S omega) const noexcept {
    return dispatch([&](const auto& l) { return l.rate(F, F_dot, c, s, omega); });
  }
  /// Sign changes mark a switch of the law (the non-negative clamp); +1 for smooth laws.
  S switching(const Vec2<S>& F, S c, S s) const noexcept {
    return dispatch([&](const auto& l) -> S {
      if constexpr (requires { l.switching(F, c, s); }) return l.switching(F, c, s);
      else return S(1);
    });
  }
  // 6DOF overloads (thrust per unit mass along r3, see thrust_law.hpp)
  VTOLKIT_ALWAYS_INLINE S value(const Vec3<S>& F, const Vec3<S>& r3) const noexcept {
    return dispatch([&](const auto& l) { return l.value(F, r3); });
  }
  VTOLKIT_ALWAYS_INLINE S rate(const Vec3<S>& F, const Vec3<S>& F_dot, const Vec3<S>& r3,
                               const Vec3<S>& r3_dot) const noexcept {
    return dispatch([&](const auto& l) { return l.rate(F, F_dot, r3, r3_dot); });
  }
  S switching(const Vec3<S>& F, const Vec3<S>& r3) const noexcept {
    return dispatch([&](const auto& l) -> S {
      if constexpr (requires { l.switching(F, r3); }) return l.switching(F, r3);
      else return S(1);
    });
  }

 private:
  /// A chain of index comparisons generated for every alternative of Variant (a fold over
  /// std::index_sequence; the compiler turns it into a switch): unlike std::visit (a table of
  /// function pointers in GCC 12) it inlines, which measured ~9% of a campaign's time. A law added
  /// to Variant is dispatched without editing this function. (The registry uses Boost.Mp11's
  /// mp_with_index for the same job; the core keeps to Eigen and the standard library.)
  template <class F>
  VTOLKIT_ALWAYS_INLINE S dispatch(F&& f) const noexcept {
    return dispatch_impl(f, std::make_index_sequence<law_count>{});
  }
  template <class F, std::size_t... I>
  VTOLKIT_ALWAYS_INLINE S dispatch_impl(F& f, std::index_sequence<I...>) const noexcept {
    S r{};
    (void)((law.index() == I && (r = f(*std::get_if<I>(&law)), true)) || ...);
    return r;
  }
};

}  // namespace vtolkit
