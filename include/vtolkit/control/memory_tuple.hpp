// The memory of a controller made of parts: the parts' memories side by side, in order (each part
// with size, read, write and advanced: the ControllerMemory concept of sim/concepts.hpp). The 6DOF
// cascade's memory is MemoryTuple<virtual control's, attitude stage's>, so an attitude stage with
// internal states (the filters of Chapter 7's filter-based backstepping) needs no new memory type.
// Layout: the parts' entries in order; a part of size 0 (NoMemory) takes no room.
#pragma once

#include <cstddef>
#include <tuple>
#include <utility>

namespace vtolkit {

template <class... Parts>
struct MemoryTuple {
  std::tuple<Parts...> parts{};
  static constexpr int size = (0 + ... + Parts::size);

  template <std::size_t I>
  auto& get() noexcept {
    return std::get<I>(parts);
  }
  template <std::size_t I>
  const auto& get() const noexcept {
    return std::get<I>(parts);
  }

  template <class It>
  void write(It it) const noexcept {
    write_parts(it, std::index_sequence_for<Parts...>{});
  }
  template <class It>
  static MemoryTuple read(It it) noexcept {
    MemoryTuple m;
    m.read_parts(it, std::index_sequence_for<Parts...>{});
    return m;
  }
  /// One explicit step of every part (each by its own rule).
  template <class T>
  MemoryTuple advanced(const MemoryTuple& rate, T dt) const noexcept {
    MemoryTuple m;
    advance_parts(m, rate, dt, std::index_sequence_for<Parts...>{});
    return m;
  }

 private:
  template <std::size_t I>
  static constexpr int offset() noexcept {
    constexpr int sizes[] = {Parts::size..., 0};
    int o = 0;
    for (std::size_t k = 0; k < I; ++k) o += sizes[k];
    return o;
  }
  template <class It, std::size_t... I>
  void write_parts(It it, std::index_sequence<I...>) const noexcept {
    (std::get<I>(parts).write(it + offset<I>()), ...);
  }
  template <class It, std::size_t... I>
  void read_parts(It it, std::index_sequence<I...>) noexcept {
    ((std::get<I>(parts) = std::tuple_element_t<I, std::tuple<Parts...>>::read(it + offset<I>())), ...);
  }
  template <class T, std::size_t... I>
  void advance_parts(MemoryTuple& m, const MemoryTuple& rate, T dt, std::index_sequence<I...>) const noexcept {
    ((std::get<I>(m.parts) = std::get<I>(parts).advanced(std::get<I>(rate.parts), dt)), ...);
  }
};

}  // namespace vtolkit
