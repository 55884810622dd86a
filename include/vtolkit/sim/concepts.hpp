// The extension point of vtolkit as C++20 concepts: what a plant, a controller memory, a controller
// output and a controller must provide so that the generic closed loop (closed_loop.hpp), simulate()
// (simulate.hpp), the registry and the generic test suite can use them. docs/design.md explains the
// shape; a new controller is a type that satisfies ControllerFor<C, Plant> for the plants it supports.
//
//   Plant       State (with size, read, write), Input, Kinematics (the state with its shared
//               subexpressions: cos/sin of the roll angle, R(q)), Reference (what the metrics measure
//               against), kinematics(state), rates(kinematics, input, dx), and the plant-side metric
//               integrands cost_rates(kinematics, input, reference, dc) with cost_size entries.
//   Memory      size, write(it), read(it), advanced(rate, dt): the controller's own integrated state.
//   Output      plant_input() (the plant's Input), memory_rate (a Memory), singular, finite().
//   Controller  Memory, Output, compute(t, kinematics, memory), initial_memory(t, kinematics);
//               optional: compute_inputs(t, kinematics, memory) (the same inputs without diagnostics,
//               used inside the right-hand side), switching(t, kinematics, memory) (sign changes are
//               discontinuities, located as events), reference_point(t) (the plant's Reference; default:
//               the origin at rest), advanced_memory(memory, output, dt) (sampled-data rule; default:
//               memory.advanced(output.memory_rate, dt)).
#pragma once

#include <concepts>
#include <cstddef>

namespace vtolkit {

template <class M>
concept ControllerMemory = requires(const M& m, const M& rate, double* it, const double* cit, double dt) {
  { M::size } -> std::convertible_to<int>;
  m.write(it);
  { M::read(cit) } -> std::same_as<M>;
  { m.advanced(rate, dt) } -> std::same_as<M>;
};

template <class P>
concept Plant = requires(const P& p, const typename P::State& x, const typename P::Kinematics& k,
                         const typename P::Input& u, const typename P::Reference& r, double* out,
                         const double* in) {
  typename P::State;
  typename P::Input;
  typename P::Kinematics;
  typename P::Reference;
  { P::state_size } -> std::convertible_to<int>;
  { P::cost_size } -> std::convertible_to<int>;
  { P::read_state(in) } -> std::same_as<typename P::State>;
  P::write_state(x, out);
  { p.kinematics(x) } -> std::same_as<typename P::Kinematics>;
  p.rates(k, u, out);
  p.cost_rates(k, u, r, out);
};

template <class O, class P>
concept ControllerOutputFor = requires(const O& o) {
  { o.plant_input() } -> std::convertible_to<typename P::Input>;
  o.memory_rate;
  { o.singular } -> std::convertible_to<bool>;
  { o.finite() } -> std::convertible_to<bool>;
};

/// A controller usable on plant P (its scalar is double here; the same type templated on float
/// or an autodiff scalar is what firmware and the derivative tests use).
template <class C, class P>
concept ControllerFor = Plant<P> && ControllerMemory<typename C::Memory> &&
    ControllerOutputFor<typename C::Output, P> &&
    requires(const C& c, double t, const typename P::Kinematics& k, const typename C::Memory& m) {
      { c.compute(t, k, m) } -> std::same_as<typename C::Output>;
      { c.initial_memory(t, k) } -> std::same_as<typename C::Memory>;
    };

/// What simulate() integrates: an ODE system over a fixed-size augmented state, the controller
/// evaluated at (t, x), the right-hand side with the inputs held (sampled-data mode), and the
/// memory rule of one controller sample.
template <class L>
concept ClosedLoopSystem = requires(const L& l, const typename L::State& x, typename L::State& dx, double t,
                                    const typename L::Output& out, const typename L::Memory& m) {
  typename L::State;
  typename L::Output;
  typename L::Memory;
  { L::memory_offset } -> std::convertible_to<int>;
  l(x, dx, t);
  { l.control(t, x) } -> std::same_as<typename L::Output>;
  l.held_derivative(t, x, dx, out);
  { L::memory(x) } -> std::same_as<typename L::Memory>;
  { l.advanced_memory(m, out, t) } -> std::same_as<typename L::Memory>;
  l.switching(t, x);
};

}  // namespace vtolkit
