// One closed loop for every plant x controller pair (concepts.hpp): the plant state, the
// controller memory and the plant's metric integrals as one ODE for simulate().
//
// Augmented state layout:
//   [0, plant_size)            plant state (Plant::write_state)
//   [memory_offset, +M)        controller memory (Controller::Memory)
//   [cost_offset, +cost_size)  the plant's integrated metrics (plants.hpp)
//   [actuator_offset, +A)      the actuator states of the lag (actuators.hpp; zero and constant
//                              without one, so an actuator-free run is the same run bit for bit)
//
// Time is simulate()'s time, handed to the controller (references are functions of time); the
// kinematics (cos/sin of the roll, R(q)) are computed once per evaluation and shared by the
// controller, the plant and the metrics.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "vtolkit/sim/actuators.hpp"
#include "vtolkit/sim/concepts.hpp"
#include "vtolkit/sim/sensors.hpp"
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
  using Input = typename P::Input;
  using Channels = ActuatorChannels<Input>;
  static constexpr int actuator_offset = cost_offset + cost_size;
  static constexpr int actuator_size = Channels::size;
  static constexpr int size = actuator_offset + actuator_size;
  using State = std::array<S, size>;

  P plant;
  C controller;
  Actuators<actuator_size> actuators{};  ///< limits and lag between command and plant (default: off)
  SensorNoise sensors{};                 ///< what the controller sees in sampled-data mode (default: the state)

  static typename P::State plant_state(const State& x) noexcept { return P::read_state(x.data()); }
  static Memory memory(const State& x) noexcept { return Memory::read(x.begin() + memory_offset); }
  Kinematics kinematics(const State& x) const noexcept { return plant.kinematics(plant_state(x)); }

  /// Augmented initial state for a vehicle starting at `s` at time t0 (metrics start at 0).
  State initial_state(const typename P::State& s, S t0 = 0) const noexcept {
    State x{};
    P::write_state(s, x.data());
    const Kinematics k = plant.kinematics(s);
    const Memory m = controller.initial_memory(t0, k);
    m.write(x.begin() + memory_offset);
    if (actuators.lagged()) {  // the actuators start at the first (saturated) command
      const Output out = controller.compute(t0, k, m);
      if (out.finite()) {
        const auto a = actuators.saturate(Channels::to_array(out.plant_input()));
        std::copy(a.begin(), a.end(), x.begin() + actuator_offset);
      }
    }
    return x;
  }

  /// The reference the metrics measure against (the controller's, or the origin at rest).
  Reference reference(S t) const noexcept {
    if constexpr (requires { controller.reference_point(t); }) return controller.reference_point(t);
    else return Reference{};
  }

  /// Controller output (with diagnostics) at time t and augmented state x.
  Output control(S t, const State& x) const noexcept { return controller.compute(t, kinematics(x), memory(x)); }
  /// The controller output of sampled-data sample k at time t: computed from the measured state
  /// (sensors.hpp; the true state when the sensors are off), the memory the controller's own.
  Output sampled_control(std::uint64_t k, S t, const State& x) const noexcept {
    if constexpr (requires(const typename P::State& s) { sensors.measured(s, k); }) {
      if (sensors.enabled())
        return controller.compute(t, plant.kinematics(sensors.measured(plant_state(x), k)), memory(x));
    }
    return control(t, x);
  }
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
    const Input command = out.plant_input();
    const Input u = applied_input(x, command);
    plant_rates(t, k, u, dx);
    plant.cost_rates(k, u, reference(t), dx.data() + cost_offset);
    out.memory_rate.write(dx.begin() + memory_offset);
    actuator_rates(x, command, dx);
  }

  /// The plant's rates at time t (a plant with a time-varying wind, plants.hpp; else time-invariant).
  void plant_rates(S t, const Kinematics& k, const Input& u, State& dx) const noexcept {
    if constexpr (requires { plant.rates(t, k, u, dx.data()); }) plant.rates(t, k, u, dx.data());
    else plant.rates(k, u, dx.data());
  }

  /// The plant's input at augmented state x for `command`: the command itself without actuator
  /// limits or lag, its saturation with limits only, the actuator states with the lag.
  Input applied_input(const State& x, const Input& command) const noexcept {
    if constexpr (actuator_size == 0) return command;
    else {
      if (!actuators.enabled()) return command;
      if (actuators.lagged()) return Channels::from_array(command, x.data() + actuator_offset);
      return Channels::from_array(command, actuators.saturate(Channels::to_array(command)).data());
    }
  }
  /// Whether `command` lies outside the actuator limits (the time-at-saturation metric).
  bool saturated(const Input& command) const noexcept {
    if constexpr (actuator_size == 0) return false;
    else return actuators.saturated(Channels::to_array(command));
  }
  /// The actuator states' rates (zero without the lag: the states stay constant).
  void actuator_rates(const State& x, const Input& command, State& dx) const noexcept {
    if constexpr (actuator_size > 0) {
      if (actuators.lagged())
        actuators.rates(x.data() + actuator_offset, Channels::to_array(command), dx.data() + actuator_offset);
      else
        for (int i = 0; i < actuator_size; ++i) dx[actuator_offset + i] = S(0);
    }
  }

  /// Right-hand side with the inputs of `held` held and the memory frozen (sampled-data mode).
  void held_derivative(S t, const State& x, State& dx, const Output& held) const noexcept {
    const Kinematics k = kinematics(x);
    const Input command = held.plant_input();
    const Input u = applied_input(x, command);
    plant_rates(t, k, u, dx);
    plant.cost_rates(k, u, reference(t), dx.data() + cost_offset);
    for (int i = 0; i < memory_size; ++i) dx[memory_offset + i] = S(0);
    actuator_rates(x, command, dx);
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
    const Input command = out.plant_input();
    PlantSample p = plant.sample(kinematics(x), applied_input(x, command), reference(t));
    p.saturated = saturated(command);
    return p;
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
