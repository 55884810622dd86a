// The PVTOL closed loop as one ODE: plant state (CG coordinates, 2.24) + controller memory +
// the cost integrals of Table 3.1, integrated together so that the costs get error control.
//
// Augmented state layout:
//   [0..5]   x, vx, y, vy, theta, omega          (plant, CG coordinates)
//   [6..6+M) controller memory (k2 branch reference, virtual-control memory)
//   then     J_mu  = int |mu| dt                 (mu at the true control point)
//            J_u1  = int (|u1| - g) dt           (Table 3.1's second cost; g = 1 in the thesis)
//            J_u2  = int |u2| dt
#pragma once

#include <array>
#include <cmath>

#include "vtolkit/models/control_point.hpp"
#include "vtolkit/models/pvtol.hpp"

namespace vtolkit {

template <class Controller>
struct PvtolClosedLoop {
  using S = double;
  using Memory = typename Controller::Memory;
  using Output = typename Controller::Output;
  static constexpr int plant_size = 6;
  static constexpr int memory_size = Memory::size;
  static constexpr int cost_size = 3;
  static constexpr int memory_offset = plant_size;
  static constexpr int cost_offset = plant_size + memory_size;
  static constexpr int size = plant_size + memory_size + cost_size;
  using State = std::array<S, size>;

  Pvtol<S> plant;
  Controller controller;

  static PvtolState<S> plant_state(const State& x) noexcept {
    return {x[0], x[1], x[2], x[3], x[4], x[5]};
  }
  static Memory memory(const State& x) noexcept { return Memory::read(x.begin() + memory_offset); }

  /// Augmented initial state for a vehicle starting at `cg` (costs start at 0).
  State initial_state(const PvtolState<S>& cg) const noexcept {
    State x{};
    x[0] = cg.x; x[1] = cg.vx; x[2] = cg.y; x[3] = cg.vy; x[4] = cg.theta; x[5] = cg.omega;
    controller.initial_memory(to_control_point(cg, controller.epsilon)).write(x.begin() + memory_offset);
    return x;
  }

  /// Controller output at an augmented state.
  Output control(const State& x) const noexcept { return controller.compute(plant_state(x), memory(x)); }

  /// Switching functions at an augmented state (see CascadeController::switching).
  static constexpr int switch_count = Controller::switch_count;
  std::array<S, switch_count> switching(const State& x) const noexcept {
    return controller.switching(to_control_point(plant_state(x), controller.epsilon), memory(x));
  }

  /// Control-point state of the true plant (model epsilon).
  ControlPointState<S> control_point(const State& x) const noexcept {
    return to_control_point(plant_state(x), plant.params.epsilon);
  }

  static S mu_norm(const ControlPointState<S>& p) noexcept {
    using std::sqrt;
    return sqrt(p.lambda_x * p.lambda_x + p.sigma_x * p.sigma_x + p.lambda_y * p.lambda_y +
                p.sigma_y * p.sigma_y);
  }

  /// Right-hand side with the inputs held at `u` and the memory frozen (sampled-data mode).
  void held_derivative(const State& x, State& dx, const PvtolInput<S>& u) const noexcept {
    plant_rates(x, dx, u);
    for (int i = 0; i < memory_size; ++i) dx[memory_offset + i] = S(0);
  }

  /// Continuous closed-loop right-hand side (Boost.Odeint system signature). One sincos of
  /// theta serves the coordinate change, the controller and the plant.
  void operator()(const State& x, State& dx, S /*t*/) const noexcept {
    using std::cos;
    using std::sin;
    const PvtolState<S> cg = plant_state(x);
    const S c = cos(cg.theta), s = sin(cg.theta);
    const ControlPointState<S> p = to_control_point(cg, controller.epsilon, c, s);
    Output out;
    if constexpr (requires { controller.compute_inputs(p, memory(x), c, s); })
      out = controller.compute_inputs(p, memory(x), c, s);  // no diagnostics: not integrated
    else
      out = controller.compute(p, memory(x), c, s);
    plant_rates(cg, c, s, dx, {out.u1, out.u2});
    out.memory_rate.write(dx.begin() + memory_offset);
  }

 private:
  void plant_rates(const State& x, State& dx, const PvtolInput<S>& u) const noexcept {
    using std::cos;
    using std::sin;
    const PvtolState<S> cg = plant_state(x);
    plant_rates(cg, cos(cg.theta), sin(cg.theta), dx, u);
  }
  void plant_rates(const PvtolState<S>& cg, S c, S s, State& dx,
                   const PvtolInput<S>& u) const noexcept {
    using std::abs;
    const PvtolState<S> d = plant.derivative(cg, u, c, s);
    dx[0] = d.x; dx[1] = d.vx; dx[2] = d.y; dx[3] = d.vy; dx[4] = d.theta; dx[5] = d.omega;
    dx[cost_offset + 0] = mu_norm(to_control_point(cg, plant.params.epsilon, c, s));
    dx[cost_offset + 1] = abs(u.u1) - plant.params.gravity;
    dx[cost_offset + 2] = abs(u.u2);
  }
};

}  // namespace vtolkit
