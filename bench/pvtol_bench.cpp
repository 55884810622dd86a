// Benchmarks of the PVTOL cascade (Chapter 3): one controller evaluation per thrust law and scalar,
// one closed-loop right-hand side, and whole 40 s runs of the Fig. 3.6 case (theta = pi,
// lambda_y = -1, rest 0) with dopri5 at rtol = atol = 1e-9 and with fixed-step RK4 at dt = 1e-3.
//
// The per-call benchmarks cycle through a small table of random states (fixed seed) so that the
// compiler cannot fold the evaluation into a constant; consecutive calls are independent, so the
// figures are throughput (pipelined), not the latency of one isolated call.
//
//   ./build/release/bench/vtolkit_bench --benchmark_min_time=0.2
//   ./build/release/bench/vtolkit_bench --benchmark_filter='Compute<double'

#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <type_traits>

#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/plain_virtual_control.hpp"
#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/math/angle.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace {

using namespace vtolkit;

constexpr std::size_t kStates = 64;  // power of two: the index wraps with a mask
static_assert((kStates & (kStates - 1)) == 0);

template <class S>
using Conventional = ConventionalThrustLaw<S>;
template <class S>
using Modified = ModifiedThrustLaw<S>;
template <class S>
using ModifiedNonNegative = NonNegativeThrustLaw<S, ModifiedThrustLaw<S>>;
template <class S>
using Weighted = WeightedThrustLaw<S>;

/// Weight ratio rho = wx^2/wy^2 used for the weighted law (rho = 1 would be the modified law).
constexpr double kWeightRatio = 0.5;

template <class Law>
Law make_law() {
  Law law{};
  if constexpr (requires { law.weight_ratio; }) law.weight_ratio = decltype(law.weight_ratio)(kWeightRatio);
  return law;
}

/// The registry's controller type with its variant set to `Law`.
template <class S, class Law>
AnyThrustLaw<S> make_any() {
  AnyThrustLaw<S> any;
  any.law = make_law<Law>();
  return any;
}

/// Random control-point states over the region the thesis simulates (|lambda| <= 2, |sigma| <= 1,
/// any roll, |omega| <= 2), in double; the controller memory is the principal k2 branch.
std::array<ControlPointState<double>, kStates> random_states() {
  std::mt19937_64 rng(20070601);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), vel(-1.0, 1.0), ang(-kPi<double>, kPi<double>),
      rate(-2.0, 2.0);
  std::array<ControlPointState<double>, kStates> states;
  for (auto& p : states) {
    p.lambda_x = pos(rng);
    p.lambda_y = pos(rng);
    p.sigma_x = vel(rng);
    p.sigma_y = vel(rng);
    p.theta = ang(rng);
    p.omega = rate(rng);
  }
  return states;
}

template <class S>
ControlPointState<S> cast_state(const ControlPointState<double>& p) {
  return {S(p.lambda_x), S(p.sigma_x), S(p.lambda_y), S(p.sigma_y), S(p.theta), S(p.omega)};
}

template <class C>
void run_compute(benchmark::State& state, const C& controller) {
  using S = typename C::Scalar;
  using Memory = typename C::Memory;
  struct Point {
    ControlPointState<S> p;
    Memory m;
  };
  std::array<Point, kStates> points;
  const auto states = random_states();
  for (std::size_t i = 0; i < kStates; ++i) {
    points[i].p = cast_state<S>(states[i]);
    points[i].m = controller.initial_memory(points[i].p);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const Point& pt = points[i];
    auto out = controller.compute(pt.p, pt.m);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (kStates - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// One cascade evaluation with `Law` as the static thrust-law type.
template <class S, template <class> class Law>
void BM_Compute(benchmark::State& state) {
  CascadeController<S, PlainVirtualControl<S>, Law<S>> controller;
  controller.thrust_law = make_law<Law<S>>();
  run_compute(state, controller);
}

/// One cascade evaluation through the run-time AnyThrustLaw wrapper (the registry's type) holding
/// `Law`.
template <class S, template <class> class Law>
void BM_ComputeAny(benchmark::State& state) {
  CascadeController<S, PlainVirtualControl<S>, AnyThrustLaw<S>> controller;
  controller.thrust_law = make_any<S, Law<S>>();
  run_compute(state, controller);
}

/// Latency of one evaluation: the next call's state depends on the previous call's output (through
/// a multiplication by a zero the compiler cannot see), so calls cannot overlap. This is the figure
/// for one control update in flight software; the benchmarks above measure pipelined throughput.
template <class S, template <class> class Law>
void BM_ComputeLatency(benchmark::State& state) {
  CascadeController<S, PlainVirtualControl<S>, Law<S>> controller;
  controller.thrust_law = make_law<Law<S>>();
  using Memory = typename decltype(controller)::Memory;
  std::array<ControlPointState<S>, kStates> ps;
  std::array<Memory, kStates> ms;
  const auto states = random_states();
  for (std::size_t i = 0; i < kStates; ++i) {
    ps[i] = cast_state<S>(states[i]);
    ms[i] = controller.initial_memory(ps[i]);
  }
  S zero = S(0);
  benchmark::DoNotOptimize(zero);
  S carry = S(0);
  std::size_t i = 0;
  for (auto _ : state) {
    ControlPointState<S> p = ps[i];
    p.omega += zero * carry;
    const auto out = controller.compute(p, ms[i]);
    carry = out.u2 + out.u1 + out.diag.psi_norm + out.memory_rate.k2_ref;
    i = (i + 1) & (kStates - 1);
  }
  benchmark::DoNotOptimize(carry);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

BENCHMARK(BM_Compute<double, Conventional>);
BENCHMARK(BM_Compute<double, Modified>);
BENCHMARK(BM_Compute<double, ModifiedNonNegative>);
BENCHMARK(BM_Compute<double, Weighted>);
BENCHMARK(BM_ComputeAny<double, Conventional>);
BENCHMARK(BM_ComputeAny<double, Modified>);
BENCHMARK(BM_ComputeAny<double, ModifiedNonNegative>);
BENCHMARK(BM_ComputeAny<double, Weighted>);
BENCHMARK(BM_Compute<float, Conventional>);
BENCHMARK(BM_Compute<float, Modified>);
BENCHMARK(BM_Compute<float, ModifiedNonNegative>);
BENCHMARK(BM_Compute<float, Weighted>);
BENCHMARK(BM_ComputeAny<float, Conventional>);
BENCHMARK(BM_ComputeAny<float, Modified>);
BENCHMARK(BM_ComputeAny<float, ModifiedNonNegative>);
BENCHMARK(BM_ComputeAny<float, Weighted>);
BENCHMARK(BM_ComputeLatency<double, Conventional>);
BENCHMARK(BM_ComputeLatency<double, ModifiedNonNegative>);
BENCHMARK(BM_ComputeLatency<float, Conventional>);
BENCHMARK(BM_ComputeLatency<float, ModifiedNonNegative>);

// ---------------------------------------------------------------------------------------------
// Closed loop: one right-hand side and whole runs.

template <class Law>
using StaticLoop = PvtolClosedLoop<CascadeController<double, PlainVirtualControl<double>, Law>>;
using AnyLoop = PvtolClosedLoop<CascadeController<double, PlainVirtualControl<double>, AnyThrustLaw<double>>>;

template <class Loop, class Law>
Loop make_loop() {
  Loop loop;
  if constexpr (std::is_same_v<std::remove_cvref_t<decltype(loop.controller.thrust_law)>, AnyThrustLaw<double>>)
    loop.controller.thrust_law = make_any<double, Law>();
  else
    loop.controller.thrust_law = make_law<Law>();
  return loop;
}

template <class Loop, class Law>
void BM_ClosedLoopRhs(benchmark::State& state) {
  const Loop loop = make_loop<Loop, Law>();
  using State = typename Loop::State;
  std::array<State, kStates> xs;
  const auto states = random_states();
  for (std::size_t i = 0; i < kStates; ++i)
    xs[i] = loop.initial_state(to_centre_of_gravity(states[i], loop.plant.params.epsilon));
  State dx{};
  std::size_t i = 0;
  for (auto _ : state) {
    loop(xs[i], dx, 0.0);
    benchmark::DoNotOptimize(dx);
    benchmark::ClobberMemory();
    i = (i + 1) & (kStates - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

BENCHMARK(BM_ClosedLoopRhs<StaticLoop<Conventional<double>>, Conventional<double>>);
BENCHMARK(BM_ClosedLoopRhs<StaticLoop<ModifiedNonNegative<double>>, ModifiedNonNegative<double>>);
BENCHMARK(BM_ClosedLoopRhs<AnyLoop, Conventional<double>>);
BENCHMARK(BM_ClosedLoopRhs<AnyLoop, ModifiedNonNegative<double>>);

/// The Fig. 3.6 initial state at the centre of gravity (epsilon = 0: CG = control point).
PvtolState<double> fig3_6_initial_state() {
  PvtolState<double> s0;
  s0.theta = kPi<double>;
  s0.y = -1.0;
  return s0;
}

/// Whole 40 s run. Arguments: 0 = dopri5 at rtol = atol = 1e-9, 1 = RK4 at dt = 1e-3; the second
/// argument is the output sample period in ms (0 = one sample at the end only). The driver evaluates
/// the controller at every sample and accepted step even when the observers ignore it.
template <class Loop, class Law>
void BM_Simulate40s(benchmark::State& state) {
  const Loop loop = make_loop<Loop, Law>();
  SimulationOptions o;
  o.duration = 40.0;
  o.rtol = o.atol = 1e-9;
  o.fixed_step = 1e-3;
  o.integrator = state.range(0) == 0 ? Integrator::dopri5 : Integrator::rk4;
  o.sample_period = state.range(1) > 0 ? static_cast<double>(state.range(1)) * 1e-3 : o.duration;
  const auto x0 = loop.initial_state(fig3_6_initial_state());
  SimulationReport rep;
  for (auto _ : state) {
    auto x = x0;
    rep = simulate(loop, x, o, [](double, const auto&, const auto&) {},
                   [](double, const auto&, const auto&) {});
    benchmark::DoNotOptimize(x);
  }
  if (rep.status != RunStatus::ok) state.SkipWithError(to_string(rep.status));
  state.counters["rhs_evals"] = static_cast<double>(rep.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(rep.steps);
}

void sim_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"rk4", "sample_ms"})->Args({0, 10})->Args({0, 0})->Args({1, 10})->Unit(benchmark::kMicrosecond);
}

/// Lower bound for the driver: the same dopri5 dense-output stepper at rtol = atol = 1e-9 through
/// Odeint's integrate_adaptive, with no status checks, no samples and no observer-side controller
/// evaluations. The gap to BM_Simulate40s/rk4:0/sample_ms:0 is the driver's own overhead.
template <class Loop, class Law>
void BM_RawDopri5_40s(benchmark::State& state) {
  namespace odeint = boost::numeric::odeint;
  using State = typename Loop::State;
  const Loop loop = make_loop<Loop, Law>();
  const State x0 = loop.initial_state(fig3_6_initial_state());
  std::size_t rhs = 0, steps = 0;
  for (auto _ : state) {
    State x = x0;
    rhs = 0;
    auto sys = [&](const State& xi, State& dxi, double t) {
      ++rhs;
      loop(xi, dxi, t);
    };
    steps = odeint::integrate_adaptive(
        odeint::make_dense_output(1e-9, 1e-9, odeint::runge_kutta_dopri5<State>()), sys, x, 0.0, 40.0,
        1e-3);
    benchmark::DoNotOptimize(x);
  }
  state.counters["rhs_evals"] = static_cast<double>(rhs);
  state.counters["steps"] = static_cast<double>(steps);
}

BENCHMARK(BM_RawDopri5_40s<StaticLoop<Conventional<double>>, Conventional<double>>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RawDopri5_40s<StaticLoop<ModifiedNonNegative<double>>, ModifiedNonNegative<double>>)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_Simulate40s<StaticLoop<Conventional<double>>, Conventional<double>>)->Apply(sim_args);
BENCHMARK(BM_Simulate40s<StaticLoop<ModifiedNonNegative<double>>, ModifiedNonNegative<double>>)->Apply(sim_args);
BENCHMARK(BM_Simulate40s<AnyLoop, Conventional<double>>)->Apply(sim_args);
BENCHMARK(BM_Simulate40s<AnyLoop, ModifiedNonNegative<double>>)->Apply(sim_args);

}  // namespace
