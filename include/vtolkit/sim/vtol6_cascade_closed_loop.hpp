// The 6DOF cascade closed loop (Chapter 5) as one ODE for simulate(): the plant (2.30) of the
// symmetric vehicle (general parameters of (2.44)) or an aero plant with its interface, the
// controller memory, a clock (the reference is a function of time, and simulate() hands control()
// only the state) and the cost integrals of Table 3.1 in 6DOF form.
//
// Augmented state layout:
//   [0..12]  x(3), v(3), q(4), Omega(3)            plant, CG coordinates
//   [13..)   controller memory (delta, delta' for the added dynamics)
//   then     t                                     clock, t' = 1
//   then     J_mu = int |[lambda - lambda_r; sigma - lambda_r']| dt
//            J_T  = int (|Tz|/m - g) dt              (the 6DOF int (|u1| - 1) with g = 1)
//            J_w  = int |(l Ty, l Tx)| / Ixx dt       (commanded lateral angular acceleration: int |u2|)
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/math/rotation.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

template <class Controller, class Plant = Vtol6<double>>
struct Vtol6CascadeClosedLoop {
  using S = double;
  using Memory = typename Controller::Memory;
  using Output = typename Controller::Output;
  static constexpr int plant_size = RigidBodyState<S>::size;
  static constexpr int memory_size = Memory::size;
  static constexpr int memory_offset = plant_size;
  static constexpr int clock_offset = plant_size + memory_size;
  static constexpr int cost_offset = clock_offset + 1;
  static constexpr int cost_size = 3;
  static constexpr int size = cost_offset + cost_size;
  using State = std::array<S, size>;

  Plant plant;
  Controller controller;

  static RigidBodyState<S> plant_state(const State& x) noexcept { return RigidBodyState<S>::read(x.begin()); }
  static Memory memory(const State& x) noexcept { return Memory::read(x.begin() + memory_offset); }
  static S time(const State& x) noexcept { return x[clock_offset]; }

  State initial_state(const RigidBodyState<S>& s) const noexcept {
    State x{};
    s.write(x.begin());
    controller.initial_memory().write(x.begin() + memory_offset);
    return x;
  }

  Output control(const State& x) const noexcept {
    const RigidBodyState<S> s = plant_state(x);
    return controller.compute(s, rotation_matrix(s.attitude), memory(x), time(x));
  }

  static constexpr int switch_count = Controller::switch_count;
  std::array<S, switch_count> switching(const State& x) const noexcept {
    const RigidBodyState<S> s = plant_state(x);
    return controller.switching(s, rotation_matrix(s.attitude), memory(x), time(x));
  }

  void operator()(const State& x, State& dx, S /*t*/) const noexcept {
    const RigidBodyState<S> s = plant_state(x);
    const Mat3<S> r = rotation_matrix(s.attitude);
    const Memory mem = memory(x);
    const Output out = controller.compute_inputs(s, r, mem, time(x));
    rates(s, r, out, out.mu_norm, dx);
    out.memory_rate.write(dx.begin() + memory_offset);
  }

  /// Sampled-data mode: inputs of `out` held, memory frozen, the clock runs.
  void held_derivative(const State& x, State& dx, const Output& out) const noexcept {
    const RigidBodyState<S> s = plant_state(x);
    rates(s, rotation_matrix(s.attitude), out, mu_norm(x), dx);  // the error now, the inputs of the last sample
    for (int i = 0; i < memory_size; ++i) dx[memory_offset + i] = S(0);
  }

  /// |[lambda - lambda_r; sigma - lambda_r']| at an augmented state.
  S mu_norm(const State& x) const noexcept {
    const RigidBodyState<S> s = plant_state(x);
    const auto e = controller.tracking_error(s, rotation_matrix(s.attitude), controller.reference.jet(time(x)));
    return std::sqrt(e.e.squaredNorm() + e.e_dot.squaredNorm());
  }

 private:
  void rates(const RigidBodyState<S>& s, const Mat3<S>& r, const Output& out, S mu, State& dx) const noexcept {
    using std::abs;
    using std::sqrt;
    plant.derivative(s, out.input, r).write(dx.begin());
    dx[clock_offset] = S(1);
    dx[cost_offset + 0] = mu;
    dx[cost_offset + 1] = abs(out.input.thrust) / plant.params.mass - plant.params.gravity;
    dx[cost_offset + 2] = sqrt(out.input.torque.x() * out.input.torque.x() + out.input.torque.y() * out.input.torque.y()) /
                          plant.params.inertia.x();
  }
};

}  // namespace vtolkit
