// Benchmarks of the 6DOF core (section 2.4): one right-hand side of the rigid body (2.30) and of
// the symmetric vehicle (2.43), one evaluation of the feedback-linearising controller (2.33) per
// yaw channel and scalar, one closed-loop right-hand side, and RK4 steps per second of the closed
// loop: bare Odeint steps (the integrator's own cost: 4 right-hand sides per step) and the
// simulate() driver at dt = 1e-3 (which also checks the state and evaluates the controller at
// every step).
//
// The vehicle and start are those of scenarios/thesis/fig2_7.yaml (the symmetric vehicle tumbling
// under feedback linearisation, yaw damped). Per-call benchmarks cycle through a table of random
// states (fixed seed), so the figures are throughput.
//
//   ./build/release/bench/vtolkit_bench --benchmark_filter='Vtol6|Rk4'

#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>

#include <boost/numeric/odeint.hpp>

#include "vtolkit/control/feedback_linearisation.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"
#include "vtolkit/sim/simulate.hpp"
#include "vtolkit/sim/closed_loop.hpp"

namespace {

using namespace vtolkit;

constexpr std::size_t kStates6 = 64;  // power of two
static_assert((kStates6 & (kStates6 - 1)) == 0);

template <class S>
SymmetricVtolParams<S> fig27_vehicle() {
  SymmetricVtolParams<S> p;
  p.mass = S(2.0);
  p.gravity = S(9.81);
  p.Ixx = S(0.05);
  p.Izz = S(0.03);
  p.eccentricity = S(0.2);
  return p;
}

/// Random states: |x| <= 2 m, |v| <= 2 m/s, roll and yaw anywhere, |pitch| <= 1.3, |Omega| <= 3.
template <class S>
std::array<RigidBodyState<S>, kStates6> random_states6() {
  std::mt19937_64 rng(20070602);
  std::uniform_real_distribution<double> pos(-2, 2), vel(-2, 2), ang(-3.14, 3.14), pitch(-1.3, 1.3),
      rate(-3, 3);
  std::array<RigidBodyState<S>, kStates6> out;
  for (auto& s : out) {
    s.position = Vec3<S>(S(pos(rng)), S(pos(rng)), S(pos(rng)));
    s.velocity = Vec3<S>(S(vel(rng)), S(vel(rng)), S(vel(rng)));
    s.attitude = quaternion_from_euler(EulerAngles<S>{S(ang(rng)), S(pitch(rng)), S(ang(rng))});
    s.body_rate = Vec3<S>(S(rate(rng)), S(rate(rng)), S(rate(rng)));
  }
  return out;
}

template <class S>
void BM_Vtol6Rhs(benchmark::State& state) {
  Vtol6<S> plant;
  plant.params = general_params(fig27_vehicle<S>());
  const auto states = random_states6<S>();
  Vtol6Input<S> u;
  u.thrust = S(20);
  u.torque = Vec3<S>(S(0.1), S(-0.2), S(0.05));
  std::size_t i = 0;
  for (auto _ : state) {
    auto d = plant.derivative(states[i], u);
    benchmark::DoNotOptimize(d);
    i = (i + 1) & (kStates6 - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <class S>
void BM_SymmetricVtolRhs(benchmark::State& state) {
  SymmetricVtol<S> plant;
  plant.params = fig27_vehicle<S>();
  const auto states = random_states6<S>();
  const SymmetricVtolInput<S> u{S(1), S(-2), S(20), S(0.05)};
  std::size_t i = 0;
  for (auto _ : state) {
    auto d = plant.derivative(states[i], u);
    benchmark::DoNotOptimize(d);
    i = (i + 1) & (kStates6 - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <class S>
Vtol6FeedbackLinearisation<S> make_controller(YawChannel channel) {
  Vtol6FeedbackLinearisation<S> c;
  c.model = general_params(fig27_vehicle<S>());
  c.yaw_channel = channel;
  if constexpr (std::is_same_v<S, float>) c.solve_tolerance = 1e-6;
  return c;
}

/// One controller evaluation; range(0): 0 = yaw linearised (2.32), 1 = yaw damped (Fig. 2.7).
template <class S>
void BM_Vtol6FeedbackLinearisation(benchmark::State& state) {
  const auto c = make_controller<S>(state.range(0) == 0 ? YawChannel::linearise : YawChannel::damp);
  const auto states = random_states6<S>();
  std::size_t i = 0;
  for (auto _ : state) {
    auto out = c.compute(states[i]);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (kStates6 - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

using Loop6 = Vtol6ClosedLoop<Vtol6FeedbackLinearisation<double>>;

Loop6 make_loop6(YawChannel channel) {
  Loop6 loop;
  loop.plant.params = general_params(fig27_vehicle<double>());
  loop.controller = make_controller<double>(channel);
  return loop;
}

/// The start of Fig. 2.7.
RigidBodyState<double> fig27_start() {
  RigidBodyState<double> s;
  s.position = Vec3<double>(0.5, -0.3, 0.2);
  s.attitude = quaternion_from_euler(EulerAngles<double>{0.1, -0.05, 0.0});
  return s;
}

void BM_Vtol6ClosedLoopRhs(benchmark::State& state) {
  const Loop6 loop = make_loop6(state.range(0) == 0 ? YawChannel::linearise : YawChannel::damp);
  const auto states = random_states6<double>();
  std::array<Loop6::State, kStates6> xs;
  for (std::size_t i = 0; i < kStates6; ++i) xs[i] = loop.initial_state(states[i]);
  Loop6::State dx{};
  std::size_t i = 0;
  for (auto _ : state) {
    loop(xs[i], dx, 0.0);
    benchmark::DoNotOptimize(dx);
    benchmark::ClobberMemory();
    i = (i + 1) & (kStates6 - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// Bare RK4 steps (Odeint runge_kutta4, dt = 1e-3) of the closed loop of Fig. 2.7 (yaw damped),
/// restarted every 1500 steps (1.5 s, the figure's span). items/s = RK4 steps per second.
void BM_Vtol6ClosedLoopRk4Steps(benchmark::State& state) {
  namespace odeint = boost::numeric::odeint;
  const Loop6 loop = make_loop6(YawChannel::damp);
  const Loop6::State x0 = loop.initial_state(fig27_start());
  odeint::runge_kutta4<Loop6::State> rk4;
  Loop6::State x = x0;
  double t = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    rk4.do_step(loop, x, t, 1e-3);
    t += 1e-3;
    if (++n == 1500) {
      benchmark::DoNotOptimize(x);
      x = x0;
      t = 0;
      n = 0;
    }
  }
  benchmark::DoNotOptimize(x);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// The simulate() driver: Fig. 2.7 (1.5 s) with fixed-step RK4 at dt = 1e-3 and one sample at the
/// end. Reported: steps per second (items/s) and the time of a whole run.
void BM_Vtol6SimulateRk4(benchmark::State& state) {
  const Loop6 loop = make_loop6(YawChannel::damp);
  SimulationOptions o;
  o.duration = 1.5;
  o.integrator = Integrator::rk4;
  o.fixed_step = 1e-3;
  o.sample_period = o.duration;
  const Loop6::State x0 = loop.initial_state(fig27_start());
  SimulationReport rep;
  std::int64_t steps = 0;
  for (auto _ : state) {
    Loop6::State x = x0;
    rep = simulate(loop, x, o, [](double, const auto&, const auto&) {}, [](double, const auto&, const auto&) {});
    benchmark::DoNotOptimize(x);
    steps += static_cast<std::int64_t>(rep.steps);
  }
  if (rep.status != RunStatus::ok) state.SkipWithError(to_string(rep.status));
  state.SetItemsProcessed(steps);
  state.counters["steps"] = static_cast<double>(rep.steps);
  state.counters["rhs_evals"] = static_cast<double>(rep.rhs_evaluations);
}

BENCHMARK(BM_Vtol6Rhs<double>);
BENCHMARK(BM_Vtol6Rhs<float>);
BENCHMARK(BM_SymmetricVtolRhs<double>);
BENCHMARK(BM_SymmetricVtolRhs<float>);
BENCHMARK(BM_Vtol6FeedbackLinearisation<double>)->ArgName("damp")->Arg(0)->Arg(1);
BENCHMARK(BM_Vtol6FeedbackLinearisation<float>)->ArgName("damp")->Arg(0)->Arg(1);
BENCHMARK(BM_Vtol6ClosedLoopRhs)->ArgName("damp")->Arg(0)->Arg(1);
BENCHMARK(BM_Vtol6ClosedLoopRk4Steps);
BENCHMARK(BM_Vtol6SimulateRk4)->Unit(benchmark::kMicrosecond);

}  // namespace
