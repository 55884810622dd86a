// Benchmarks of the 6DOF cascade of Chapter 5 (docs/chapter5.md): one controller evaluation per
// attitude error (roll/pitch angles, sphere), thrust-law type (the run-time AnyThrustLaw of the
// registry, the concrete NonNegativeThrustLaw<ModifiedThrustLaw>) and scalar; the added-dynamics
// virtual control outside and inside its active region; compute_inputs (what the closed loop
// integrates) against compute (with diagnostics); one closed-loop right-hand side; and whole 20 s
// runs from a hard start (roll 2.5 rad, lambda = (1, -1, 0.5)) with dopri5 at rtol = atol = 1e-9 and
// no output (one sample at the end), reporting accepted steps and right-hand-side evaluations.
//
// The vehicle is the test suite's small ducted fan (tests/unit/cascade6_support.hpp: m = 1 kg,
// Ixx = 0.02, Izz = 0.01 kg m^2, l = 0.1 m, c = 0.2 m), the law the non-negative modified one, the
// reference the origin. Per-call benchmarks cycle through a table of random states (fixed seed) with
// R = R(q) precomputed (as the closed loop hands it over), so the figures are throughput; the
// `WithRotation` variant includes R(q).
//
//   ./build/release/bench/vtolkit_bench --benchmark_filter='Cascade6'

#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <type_traits>

#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/attitude_backstepping6.hpp"
#include "vtolkit/control/cascade6_controller.hpp"
#include "vtolkit/control/dynamic_virtual_control6.hpp"
#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/control/virtual_control6.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/sim/simulate.hpp"
#include "vtolkit/sim/closed_loop.hpp"

namespace {

using namespace vtolkit;

constexpr std::size_t kStates6c = 64;  // power of two: the index wraps with a mask
static_assert((kStates6c & (kStates6c - 1)) == 0);

template <class S>
using NonNegModified = NonNegativeThrustLaw<S, ModifiedThrustLaw<S>>;
template <class S>
using Angles = EulerAttitudeBackstepping<S>;
template <class S>
using Sphere = SphereAttitudeBackstepping<S>;

template <class S>
SymmetricVtolParams<S> ducted_fan() {
  SymmetricVtolParams<S> p;
  p.mass = S(1.0);
  p.gravity = S(9.81);
  p.Ixx = S(0.02);
  p.Izz = S(0.01);
  p.eccentricity = S(0.1);
  return p;
}

/// The controller with the non-negative modified law, either concrete or through AnyThrustLaw.
template <class S, class VC, class Law, class Att>
Cascade6Controller<S, VC, Law, Att> make_cascade6() {
  Cascade6Controller<S, VC, Law, Att> k;
  k.vehicle = ducted_fan<S>();
  if constexpr (std::is_same_v<Law, AnyThrustLaw<S>>) k.thrust_law.law = NonNegModified<S>{};
  if constexpr (requires { k.virtual_control.deflect; }) k.virtual_control.gravity = k.vehicle.gravity;
  return k;
}

/// Random CG states: |x| <= 2 m, |v| <= 1 m/s, roll and yaw anywhere, |pitch| <= 1.3 rad,
/// |wx|, |wy| <= 2 rad/s, |wz| <= 0.5 rad/s.
template <class S>
struct Point6 {
  RigidBodyState<S> s;
  Mat3<S> R;
};

template <class S, class Memory>
struct Table6 {
  std::array<Point6<S>, kStates6c> points;
  std::array<Memory, kStates6c> memory;
};

/// `active`: for the added dynamics, delta is chosen so that s = a_d_bar + g Ez lies inside the
/// region |s| < c0 g (at 0.2..0.9 of its radius), where the repulsion and h2 are evaluated.
template <class C>
Table6<typename C::Scalar, typename C::Memory> random_table6(const C& k, bool active) {
  using S = typename C::Scalar;
  std::mt19937_64 rng(20070605);
  std::uniform_real_distribution<double> pos(-2, 2), vel(-1, 1), ang(-3.14, 3.14), pitch(-1.3, 1.3),
      rate(-2, 2), yaw_rate(-0.5, 0.5), radius(0.2, 0.9), unit(-1, 1);
  Table6<S, typename C::Memory> t;
  for (std::size_t i = 0; i < kStates6c; ++i) {
    RigidBodyState<S>& s = t.points[i].s;
    s.position = Vec3<S>(S(pos(rng)), S(pos(rng)), S(pos(rng)));
    s.velocity = Vec3<S>(S(vel(rng)), S(vel(rng)), S(vel(rng)));
    s.attitude = quaternion_from_euler(EulerAngles<S>{S(ang(rng)), S(pitch(rng)), S(ang(rng))});
    s.body_rate = Vec3<S>(S(rate(rng)), S(rate(rng)), S(yaw_rate(rng)));
    t.points[i].R = rotation_matrix(s.attitude);
    t.memory[i] = k.initial_memory();
    if constexpr (requires { t.memory[i].template get<0>().delta_dot; }) {
      if (active) {
        const auto x = k.tracking_error(s, t.points[i].R, k.reference.jet(S(0)));
        const Vec3<S> a_d = PlainJet6<S>::value(k.virtual_control.gains, x);
        Vec3<S> dir(S(unit(rng)), S(unit(rng)), S(unit(rng)));
        dir.normalize();
        const S r = S(radius(rng)) * k.virtual_control.c0 * k.virtual_control.gravity;
        Vec3<S> target = dir * r;  // s = a_d + delta + g Ez
        target.z() -= k.virtual_control.gravity;
        t.memory[i].template get<0>().delta = target - a_d;
        t.memory[i].template get<0>().delta_dot = Vec3<S>(S(unit(rng)), S(unit(rng)), S(unit(rng)));
      }
    }
  }
  return t;
}

enum class Call { compute, compute_inputs, with_rotation };

template <class C>
void run_cascade6(benchmark::State& state, const C& k, Call call, bool active = false) {
  using S = typename C::Scalar;
  const auto table = random_table6(k, active);
  std::size_t i = 0;
  for (auto _ : state) {
    const Point6<S>& p = table.points[i];
    if (call == Call::compute) {
      auto out = k.compute(p.s, p.R, table.memory[i], S(0));
      benchmark::DoNotOptimize(out);
    } else if (call == Call::compute_inputs) {
      auto out = k.compute_inputs(p.s, p.R, table.memory[i], S(0));
      benchmark::DoNotOptimize(out);
    } else {
      auto out = k.compute(p.s, table.memory[i], S(0));
      benchmark::DoNotOptimize(out);
    }
    i = (i + 1) & (kStates6c - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// One evaluation of compute() (diagnostics included), R(q) given.
template <class S, template <class> class Law, template <class> class Att>
void BM_Cascade6Compute(benchmark::State& state) {
  run_cascade6(state, make_cascade6<S, PlainVirtualControl6<S>, Law<S>, Att<S>>(), Call::compute);
}

/// compute_inputs(): only what the closed loop integrates (no diagnostics).
template <class S, template <class> class Law, template <class> class Att>
void BM_Cascade6ComputeInputs(benchmark::State& state) {
  run_cascade6(state, make_cascade6<S, PlainVirtualControl6<S>, Law<S>, Att<S>>(), Call::compute_inputs);
}

/// compute(s, mem, t): R = R(q) evaluated inside.
template <class S, template <class> class Law, template <class> class Att>
void BM_Cascade6ComputeWithRotation(benchmark::State& state) {
  run_cascade6(state, make_cascade6<S, PlainVirtualControl6<S>, Law<S>, Att<S>>(), Call::with_rotation);
}

/// The added-dynamics virtual control (DynamicVirtualControl6); range(0): 0 = delta = 0 (outside the
/// active region), 1 = inside it (repulsion and the continuous h2 evaluated).
template <class S, template <class> class Law, template <class> class Att>
void BM_Cascade6ComputeDynamic(benchmark::State& state) {
  run_cascade6(state, make_cascade6<S, DynamicVirtualControl6<S>, Law<S>, Att<S>>(), Call::compute,
               state.range(0) != 0);
}

// ---- closed loop ------------------------------------------------------------------------------

template <template <class> class Att, class VC = PlainVirtualControl6<double>>
using Loop6c = Vtol6ClosedLoop<Cascade6Controller<double, VC, AnyThrustLaw<double>, Att<double>>>;

template <class Loop>
Loop make_loop6c() {
  Loop loop;
  loop.plant.params = general_params(ducted_fan<double>());
  loop.controller = make_cascade6<double, typename std::remove_cvref_t<decltype(loop.controller.virtual_control)>,
                                  AnyThrustLaw<double>,
                                  typename std::remove_cvref_t<decltype(loop.controller.attitude)>>();
  return loop;
}

/// One right-hand side of the closed loop (plant, controller memory, clock, costs).
template <class Loop>
void BM_Cascade6ClosedLoopRhs(benchmark::State& state) {
  const Loop loop = make_loop6c<Loop>();
  const auto table = random_table6(loop.controller, true);
  std::array<typename Loop::State, kStates6c> xs;
  for (std::size_t i = 0; i < kStates6c; ++i) {
    xs[i] = loop.initial_state(table.points[i].s);
    table.memory[i].write(xs[i].begin() + Loop::memory_offset);
  }
  typename Loop::State dx{};
  std::size_t i = 0;
  for (auto _ : state) {
    loop(xs[i], dx, 0.0);
    benchmark::DoNotOptimize(dx);
    benchmark::ClobberMemory();
    i = (i + 1) & (kStates6c - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// The hard start: control point at (1, -1, 0.5), at rest, roll 2.5 rad (nearly inverted).
RigidBodyState<double> hard_start6() {
  const double c = control_point_offset(ducted_fan<double>());
  const Quaternion<double> q = quaternion_from_euler(EulerAngles<double>{2.5, 0.0, 0.0});
  const Vec3<double> zero = Vec3<double>::Zero();
  return cg_from_control_point(ControlPoint6<double>{Vec3<double>(1.0, -1.0, 0.5), zero}, q, zero, c);
}

/// Whole 20 s run, dopri5 at rtol = atol = 1e-9, one sample at the end (no output).
template <class Loop>
void BM_Cascade6Simulate20s(benchmark::State& state) {
  const Loop loop = make_loop6c<Loop>();
  SimulationOptions o;
  o.duration = 20.0;
  o.sample_period = o.duration;
  o.integrator = Integrator::dopri5;
  o.rtol = o.atol = 1e-9;
  const auto x0 = loop.initial_state(hard_start6());
  SimulationReport rep;
  for (auto _ : state) {
    auto x = x0;
    rep = simulate(loop, x, o, [](double, const auto&, const auto&) {}, [](double, const auto&, const auto&) {});
    benchmark::DoNotOptimize(x);
  }
  if (rep.status != RunStatus::ok) state.SkipWithError(to_string(rep.status));
  state.counters["steps"] = static_cast<double>(rep.steps);
  state.counters["rhs_evals"] = static_cast<double>(rep.rhs_evaluations);
  state.counters["events"] = static_cast<double>(rep.events);
}

template <class S>
using Any = AnyThrustLaw<S>;

BENCHMARK(BM_Cascade6Compute<double, Any, Angles>);
BENCHMARK(BM_Cascade6Compute<double, Any, Sphere>);
BENCHMARK(BM_Cascade6Compute<double, NonNegModified, Angles>);
BENCHMARK(BM_Cascade6Compute<double, NonNegModified, Sphere>);
BENCHMARK(BM_Cascade6ComputeInputs<double, Any, Angles>);
BENCHMARK(BM_Cascade6ComputeInputs<double, Any, Sphere>);
BENCHMARK(BM_Cascade6ComputeWithRotation<double, Any, Sphere>);
BENCHMARK(BM_Cascade6ComputeDynamic<double, Any, Angles>)->ArgName("active")->Arg(0)->Arg(1);
BENCHMARK(BM_Cascade6ComputeDynamic<double, Any, Sphere>)->ArgName("active")->Arg(0)->Arg(1);
BENCHMARK(BM_Cascade6Compute<float, Any, Angles>);
BENCHMARK(BM_Cascade6Compute<float, Any, Sphere>);
BENCHMARK(BM_Cascade6Compute<float, NonNegModified, Angles>);
BENCHMARK(BM_Cascade6Compute<float, NonNegModified, Sphere>);

BENCHMARK(BM_Cascade6ClosedLoopRhs<Loop6c<Angles>>);
BENCHMARK(BM_Cascade6ClosedLoopRhs<Loop6c<Sphere>>);
BENCHMARK(BM_Cascade6ClosedLoopRhs<Loop6c<Sphere, DynamicVirtualControl6<double>>>);

BENCHMARK(BM_Cascade6Simulate20s<Loop6c<Angles>>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cascade6Simulate20s<Loop6c<Sphere>>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cascade6Simulate20s<Loop6c<Sphere, DynamicVirtualControl6<double>>>)->Unit(benchmark::kMillisecond);

}  // namespace
