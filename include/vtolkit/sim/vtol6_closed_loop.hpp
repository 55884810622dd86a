// The 6DOF closed loop as one ODE for simulate(): plant state (2.30) with a quaternion attitude,
// controller memory (none for feedback linearisation) and three cost integrals.
//
// Augmented state layout:
//   [0..12]  x(3), v(3), q(4) = (w, x, y, z), Omega(3)     (plant, CG coordinates)
//   [13..)   controller memory
//   then     J_e   = int |[x - x_r; v]| dt                 (output error at the CG)
//            J_T   = int (|Tz| / m - g) dt                  (thrust per unit mass above hover)
//            J_tau = int |tau| dt
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/math/rotation.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit {

template <class Controller, class Plant = Vtol6<double>>
struct Vtol6ClosedLoop {
  using S = double;
  using Memory = typename Controller::Memory;
  using Output = typename Controller::Output;
  static constexpr int plant_size = RigidBodyState<S>::size;
  static constexpr int memory_size = Memory::size;
  static constexpr int cost_size = 3;
  static constexpr int memory_offset = plant_size;
  static constexpr int cost_offset = plant_size + memory_size;
  static constexpr int size = plant_size + memory_size + cost_size;
  using State = std::array<S, size>;

  Plant plant;  ///< Vtol6, or a plant with its interface (aero::AeroVtol6: with the normal drag)
  Controller controller;

  static RigidBodyState<S> plant_state(const State& x) noexcept { return RigidBodyState<S>::read(x.begin()); }
  static Memory memory(const State& x) noexcept { return Memory::read(x.begin() + memory_offset); }

  /// Augmented initial state for a vehicle starting at `s` (costs start at 0).
  State initial_state(const RigidBodyState<S>& s) const noexcept {
    State x{};
    s.write(x.begin());
    return x;
  }

  /// Controller output at an augmented state.
  Output control(const State& x) const noexcept { return controller.compute(plant_state(x)); }

  static constexpr int switch_count = 0;
  std::array<S, 0> switching(const State&) const noexcept { return {}; }

  /// |[x - x_r; v]|: the output error the linearising law drives to zero.
  S error_norm(const RigidBodyState<S>& s) const noexcept {
    using std::sqrt;
    return sqrt((s.position - controller.target_position).squaredNorm() + s.velocity.squaredNorm());
  }

  /// Continuous closed-loop right-hand side (Boost.Odeint system signature). One R(q) serves the
  /// controller and the plant.
  void operator()(const State& x, State& dx, S /*t*/) const noexcept {
    const RigidBodyState<S> s = plant_state(x);
    const Mat3<S> r = rotation_matrix(s.attitude);
    const Output out = controller.compute(s, r);
    rates(s, r, out.input, dx);
    out.memory_rate.write(dx.begin() + memory_offset);
  }

  /// Right-hand side with the inputs of `out` held and the memory frozen (sampled-data mode).
  void held_derivative(const State& x, State& dx, const Output& out) const noexcept {
    const RigidBodyState<S> s = plant_state(x);
    rates(s, rotation_matrix(s.attitude), out.input, dx);
    for (int i = 0; i < memory_size; ++i) dx[memory_offset + i] = S(0);
  }

 private:
  void rates(const RigidBodyState<S>& s, const Mat3<S>& r, const Vtol6Input<S>& u, State& dx) const noexcept {
    using std::abs;
    using std::sqrt;
    plant.derivative(s, u, r).write(dx.begin());
    dx[cost_offset + 0] = error_norm(s);
    dx[cost_offset + 1] = abs(u.thrust) / plant.params.mass - plant.params.gravity;
    dx[cost_offset + 2] = sqrt(u.torque.squaredNorm());
  }
};

}  // namespace vtolkit
