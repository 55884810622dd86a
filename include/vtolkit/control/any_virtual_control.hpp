// A virtual control chosen at run time: plain (4.2), saturated (4.14) or with added dynamics
// (4.18). Its memory is that of the dynamic part (delta, delta'); the other parts keep it at 0.
#pragma once

#include <array>
#include <variant>

#include "vtolkit/control/dynamic_virtual_control.hpp"
#include "vtolkit/control/plain_virtual_control.hpp"
#include "vtolkit/control/saturated_virtual_control.hpp"

namespace vtolkit {

template <class S>
struct AnyVirtualControl {
  using Memory = DynamicMemory<S>;
  using Variant =
      std::variant<PlainVirtualControl<S>, SaturatedVirtualControl<S>, DynamicVirtualControl<S>>;
  Variant part{PlainVirtualControl<S>{}};

  Vec2<S> value(const Vec2<S>& lambda, const Vec2<S>& sigma, const Memory& m) const noexcept {
    return std::visit([&](const auto& p) { return p.value(lambda, sigma, sub(p, m)); }, part);
  }
  Vec2<S> rate(const Vec2<S>& lambda, const Vec2<S>& sigma, const Vec2<S>& a, const Vec2<S>& v,
               const Memory& m) const noexcept {
    return std::visit([&](const auto& p) { return p.rate(lambda, sigma, a, v, sub(p, m)); }, part);
  }
  Vec2<S> accel(const Vec2<S>& lambda, const Vec2<S>& sigma, const Vec2<S>& a,
                const Vec2<S>& a_dot, const Vec2<S>& v, const Vec2<S>& v_dot,
                const Memory& m) const noexcept {
    return std::visit(
        [&](const auto& p) { return p.accel(lambda, sigma, a, a_dot, v, v_dot, sub(p, m)); }, part);
  }
  Memory memory_rate(const Vec2<S>& a, const Vec2<S>& a_dot, const Vec2<S>& v,
                     const Vec2<S>& v_dot, const Memory& m) const noexcept {
    if (const auto* d = std::get_if<DynamicVirtualControl<S>>(&part))
      return d->memory_rate(a, a_dot, v, v_dot, m);
    return {};
  }
  /// Switching functions of the part (+1 where it has none).
  std::array<S, 2> switching(const Vec2<S>& v, const Vec2<S>& v_dot) const noexcept {
    if (const auto* d = std::get_if<DynamicVirtualControl<S>>(&part)) return d->switching(v, v_dot);
    return {S(1), S(1)};
  }
  static constexpr bool has_switching = true;
  const DynamicVirtualControl<S>* dynamic() const noexcept {
    return std::get_if<DynamicVirtualControl<S>>(&part);
  }

 private:
  template <class P>
  static decltype(auto) sub(const P&, const Memory& m) noexcept {
    if constexpr (std::is_same_v<typename P::Memory, Memory>) return (m);
    else return typename P::Memory{};
  }
};

}  // namespace vtolkit
