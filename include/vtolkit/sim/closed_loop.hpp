// One closed loop for every plant x controller pair (concepts.hpp): the plant state, the
// controller memory and the plant's metric integrals as one ODE for simulate().
//
// Augmented state layout:
//   [0, plant_size)            plant state (Plant::write_state)
//   [memory_offset, +M)        controller memory (Controller::Memory)
//   [cost_offset, +cost_size)  the plant's integrated metrics (plants.hpp)
//
// Time is simulate()'s time, handed to the controller (references are functions of time); the
// kinematics (cos/sin of the roll, R(q)) are computed once per evaluation and shared by the
// controller, the plant and the metrics.
#pragma once

#include <array>

#include "vtolkit/sim/concepts.hpp"
#include "vtolkit/sim/plants.hpp"

namespace vtolkit {

template <class P, class C>
  requires ControllerFor<C, P>
struct ClosedLoop {
  using S = double;
  using PlantType = P;
  using ControllerType = C;
  using Memory = typename C::Memory;
  using Output = typename C::Output;
  using Kinematics = typename P::Kinematics;
  using Reference = typename P::Reference;
  static constexpr int plant_size = P::state_size;
  static constexpr int memory_size = Memory::size;
  static constexpr int memory_offset = plant_size;
  static constexpr int cost_offset = plant_size + memory_size;
  static constexpr int cost_size = P::cost_size;
  static constexpr int size = cost_offset + cost_size;
  using State = std::array<S, size>;

  P plant;
  C controller;

  static typename P::State plant_state(const State& x) noexcept { return P::read_state(x.data()); }
  static Memory memory(const State& x) noexcept { return Memory::read(x.begin() + memory_offset); }
  Kinematics kinematics(const State& x) const noexcept { return plant.kinematics(plant_state(x)); }

  /// Augmented initial state for a vehicle starting at `s` at time t0 (metrics start at 0).
  State initial_state(const typename P::State& s, S t0 = 0) const noexcept {
    State x{};
    P::write_state(s, x.data());
    controller.initial_memory(t0, plant.kinematics(s)).write(x.begin() + memory_offset);
    return x;
  }

  /// The reference the metrics measure against (the controller's, or the origin at rest).
  Reference reference(S t) const noexcept {
    if constexpr (requires { controller.reference_point(t); }) return controller.reference_point(t);
    else return Reference{};
  }

  /// Controller output (with diagnostics) at time t and augmented state x.
  Output control(S t, const State& x) const noexcept { return controller.compute(t, kinematics(x), memory(x)); }
  /// The same at t = 0, for time-invariant controllers (every PVTOL controller).
  Output control(const State& x) const noexcept { return control(S(0), x); }

  /// Switching functions of the controller (sign changes are located as events).
  auto switching(S t, const State& x) const noexcept {
    if constexpr (requires(const Kinematics& k, const Memory& m) { controller.switching(t, k, m); })
      return controller.switching(t, kinematics(x), memory(x));
    else return std::array<S, 0>{};
  }

  /// Continuous closed-loop right-hand side (Boost.Odeint system signature).
  void operator()(const State& x, State& dx, S t) const noexcept {
    const Kinematics k = kinematics(x);
    const Memory m = memory(x);
    Output out;
    if constexpr (requires { controller.compute_inputs(t, k, m); }) out = controller.compute_inputs(t, k, m);
    else out = controller.compute(t, k, m);
    const typename P::Input u = out.plant_input();
    plant.rates(k, u, dx.data());
    plant.cost_rates(k, u, reference(t), dx.data() + cost_offset);
    out.memory_rate.write(dx.begin() + memory_offset);
  }

  /// Right-hand side with the inputs of `held` held and the memory frozen (sampled-data mode).
  void held_derivative(S t, const State& x, State& dx, const Output& held) const noexcept {
    const Kinematics k = kinematics(x);
    const typename P::Input u = held.plant_input();
    plant.rates(k, u, dx.data());
    plant.cost_rates(k, u, reference(t), dx.data() + cost_offset);
    for (int i = 0; i < memory_size; ++i) dx[memory_offset + i] = S(0);
  }

  /// The memory after one controller sample of length dt (the controller's rule, else Euler).
  Memory advanced_memory(const Memory& m, const Output& out, S dt) const noexcept {
    if constexpr (requires { controller.advanced_memory(m, out, dt); }) return controller.advanced_memory(m, out, dt);
    else return m.advanced(out.memory_rate, dt);
  }

  /// The plant's control point at augmented state x (plants that have one: the PVTOL).
  auto control_point(const State& x) const noexcept
    requires requires(const P& p, const Kinematics& k) { p.control_point(k); }
  {
    return plant.control_point(kinematics(x));
  }
  /// The plant's control-point error norm (the PVTOL's |mu|, against the origin by default).
  template <class Point>
  static S mu_norm(const Point& p) noexcept
    requires requires { P::mu_norm(p); }
  {
    return P::mu_norm(p);
  }

  /// What the sampled metrics read at augmented state x and time t with output `out` applied.
  PlantSample sample(S t, const State& x, const Output& out) const noexcept {
    return plant.sample(kinematics(x), out.plant_input(), reference(t));
  }
};

/// The PVTOL closed loop (every PVTOL controller; the metrics of Table 3.1).
template <class C>
using PvtolClosedLoop = ClosedLoop<PvtolPlant, C>;

/// A 6DOF closed loop (feedback linearisation, the Chapter 5 cascade, ...), Vtol6 by default or an
/// aero plant (aero::AeroVtol6).
template <class C, class Dynamics = Vtol6<double>>
using Vtol6ClosedLoop = ClosedLoop<RigidBodyPlant<Dynamics>, C>;

}  // namespace vtolkit
