// Benchmarks of Chapter 7's full backstepping (control/full_backstepping6.hpp, docs/chapter7.md):
//   * DragValue:        A(v, r3) alone (normal_drag), the order-zero model the filter design needs;
//   * DragTimeJet:      A, A', A'' along a motion by (7.1)-(7.10) (normal_drag_time_jet.hpp);
//   * DragHessianChain: the same A', A'' from the full Jacobian and the 6x6 Hessians of
//                       normal_drag_jet by the chain rule (the alternative the explicit form avoids);
//   * Controller:       one whole evaluation of FullBackstepping6Controller (drag staged, the two
//                       Jacobian directions, the 3x3 cofactor inverse) and, for scale, with the drag model off;
//   * FilterController: one whole evaluation of FilterBacksteppingController (filter-backstepping,
//                       docs/chapter7_filter.md: the drag once, at order zero), with and without the drag.
// The controller benchmarks time compute_inputs (the closed loop's integration path); the
// ...WithDiagnostics ones compute (the recorded samples: the filter design then solves its two 4x4
// Lyapunov equations (7f.9) for V). Each controller benchmark reports sizeof(controller) and Memory::size (numbers of state) as counters.
// First-order cylinder model, Re from the speed; 256 random motions / states (|v| <= 15 m/s), cycled.
//
//   ./build/release/bench/vtolkit_bench --benchmark_filter='FullBackstepping' --benchmark_min_time=0.3
#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <random>

#include "vtolkit/aero/cylinder_vehicle.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/aero/normal_drag_time_jet.hpp"
#include "vtolkit/control/filter_backstepping.hpp"
#include "vtolkit/control/full_backstepping6.hpp"

namespace {

using namespace vtolkit;
using Model = aero::FirstOrderAeroModel<double>;
constexpr std::size_t kCount = 256;

struct Motion {
  Vec3<double> v, v1, v2, r3, r31, r32;
};

Vec3<double> gaussian3(std::mt19937_64& rng, double sd) {
  std::normal_distribution<double> n(0.0, sd);
  return {n(rng), n(rng), n(rng)};
}

const std::array<Motion, kCount>& motions() {
  static const std::array<Motion, kCount> m = [] {
    std::array<Motion, kCount> a{};
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (Motion& x : a) {
      x.r3 = gaussian3(rng, 1.0).normalized();
      x.v = gaussian3(rng, 1.0).normalized() * (15.0 * u(rng));
      x.v1 = gaussian3(rng, 5.0);
      x.v2 = gaussian3(rng, 10.0);
      const Vec3<double> t = gaussian3(rng, 1.0);
      x.r31 = t - x.r3 * t.dot(x.r3);
      x.r32 = gaussian3(rng, 2.0) - x.r3 * x.r31.squaredNorm();
    }
    return a;
  }();
  return m;
}

const Model& model() {
  static const Model m = aero::cylinder_first_order_model<double>();
  return m;
}

void FullBackstepping_DragValue(benchmark::State& st) {
  const auto p = aero::cylinder_drag_params<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const Motion& m = motions()[i++ & (kCount - 1)];
    benchmark::DoNotOptimize(aero::normal_drag(p, model(), m.v, m.r3));
  }
}
BENCHMARK(FullBackstepping_DragValue);

void FullBackstepping_DragTimeJet(benchmark::State& st) {
  const auto p = aero::cylinder_drag_params<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const Motion& m = motions()[i++ & (kCount - 1)];
    benchmark::DoNotOptimize(aero::normal_drag_time_jet(p, model(), m.v, m.v1, m.v2, m.r3, m.r31, m.r32));
  }
}
BENCHMARK(FullBackstepping_DragTimeJet);

void FullBackstepping_DragHessianChain(benchmark::State& st) {
  const auto p = aero::cylinder_drag_params<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const Motion& m = motions()[i++ & (kCount - 1)];
    const auto j = aero::normal_drag_jet(p, model(), m.v, m.r3, aero::JetOrder::second);
    Eigen::Matrix<double, 6, 1> z1;
    z1 << m.v1, m.r31;
    Vec3<double> a1 = j.d_v * m.v1 + j.d_r3 * m.r31;
    Vec3<double> a2 = j.d_v * m.v2 + j.d_r3 * m.r32;
    for (int k = 0; k < 3; ++k) a2[k] += z1.dot(j.hessian[std::size_t(k)] * z1);
    benchmark::DoNotOptimize(a1);
    benchmark::DoNotOptimize(a2);
  }
}
BENCHMARK(FullBackstepping_DragHessianChain);

FullBackstepping6Controller<double, Model> controller(bool aero_on) {
  FullBackstepping6Controller<double, Model> k;
  k.vehicle.mass = 2.0;
  k.vehicle.gravity = 9.81;
  k.vehicle.Ixx = 0.05;
  k.vehicle.Izz = 0.03;
  k.vehicle.eccentricity = 0.2;
  k.aero.enabled = aero_on;
  k.aero.mass = 2.0;
  k.aero.drag = aero::cylinder_drag_params<double>();
  k.aero.coefficient = model();
  k.wind = Vec3<double>(4, 0, 0);
  k.reference.kind = ReferenceKind::helix;
  k.reference.radius = 20;
  return k;
}

FilterBacksteppingController<double, Model> filter_controller(bool aero_on) {
  FilterBacksteppingController<double, Model> k;  // the robustness campaign's filter-wn80
  k.vehicle.mass = 2.0;
  k.vehicle.gravity = 9.81;
  k.vehicle.Ixx = 0.05;
  k.vehicle.Izz = 0.03;
  k.vehicle.eccentricity = 0.2;
  k.omega_n = 80;
  k.aero_enabled = aero_on;
  k.drag = aero::cylinder_drag_params<double>();
  k.coefficient = model();
  k.wind = Vec3<double>(4, 0, 0);
  k.reference.kind = ReferenceKind::helix;
  k.reference.radius = 20;
  return k;
}

template <class Controller>
void controller_bench(benchmark::State& st, const Controller& k, const typename Controller::Memory& mem,
                      bool diagnostics = false) {
  std::array<RigidBodyKinematics<double>, kCount> states{};
  std::mt19937_64 rng(4);
  for (auto& s : states) {
    RigidBodyState<double> x;
    x.position = gaussian3(rng, 5.0);
    x.velocity = gaussian3(rng, 5.0);
    const Vec3<double> q = gaussian3(rng, 0.2);
    x.attitude = {1.0, q.x(), q.y(), 0.0};
    x.attitude = normalised(x.attitude);
    x.body_rate = Vec3<double>(gaussian3(rng, 0.5).x(), gaussian3(rng, 0.5).y(), 0.0);
    s = rigid_body_kinematics(x);
  }
  std::size_t i = 0, singular = 0;
  for (auto _ : st) {
    // compute_inputs: what the closed loop calls on its integration path; compute adds the diagnostics
    const auto out = diagnostics ? k.compute(double(i) * 1e-3, states[i & (kCount - 1)], mem)
                                 : k.compute_inputs(double(i) * 1e-3, states[i & (kCount - 1)], mem);
    singular += out.singular;
    ++i;
    benchmark::DoNotOptimize(out);
  }
  st.counters["singular_fraction"] = double(singular) / double(i);
  st.counters["sizeof_controller"] = double(sizeof(Controller));
  st.counters["memory_size"] = double(Controller::Memory::size);
}
FullBacksteppingMemory<double> full_memory() { return {19.62, 0.5}; }
FilterBacksteppingMemory<double> filter_memory() {
  FilterBacksteppingMemory<double> m;
  m.q = Vec3<double>(-10.0, 0.3, 19.62);
  m.q_dot = Vec3<double>(0.2, -5.0, 0.1);
  m.xi1 = Vec3<double>(0.01, -0.02, 0.005);
  m.thrust = 21.0;
  m.thrust_dot = 0.5;
  return m;
}
void FullBackstepping_Controller(benchmark::State& st) { controller_bench(st, controller(true), full_memory()); }
void FullBackstepping_ControllerDragFree(benchmark::State& st) {
  controller_bench(st, controller(false), full_memory());
}
void FullBackstepping_FilterController(benchmark::State& st) {
  controller_bench(st, filter_controller(true), filter_memory());
}
void FullBackstepping_FilterControllerDragFree(benchmark::State& st) {
  controller_bench(st, filter_controller(false), filter_memory());
}
void FullBackstepping_ControllerWithDiagnostics(benchmark::State& st) {
  controller_bench(st, controller(true), full_memory(), true);
}
void FullBackstepping_FilterControllerWithDiagnostics(benchmark::State& st) {
  controller_bench(st, filter_controller(true), filter_memory(), true);
}
BENCHMARK(FullBackstepping_Controller);
BENCHMARK(FullBackstepping_ControllerWithDiagnostics);
BENCHMARK(FullBackstepping_FilterControllerWithDiagnostics);
BENCHMARK(FullBackstepping_ControllerDragFree);
BENCHMARK(FullBackstepping_FilterController);
BENCHMARK(FullBackstepping_FilterControllerDragFree);

}  // namespace
