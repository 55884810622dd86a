// Benchmarks of the Chapter 6 outer-loop inversion with the normal drag (aero_thrust_inversion.hpp,
// docs/chapter6.md): per evaluation, with the rates r3d', r3d'' the attitude stage needs,
//   * DragFree:            invert_thrust_direction (the Chapter 5 inversion), the baseline;
//   * Approximate/k:       k fixed-point passes (6.5) + frozen-gain rates (6.6);
//   * NumericalCold:       safeguarded Newton (6.10)-(6.12) from F/|F| + implicit-function rates (6.13)-(6.15);
//   * NumericalWarm:       the same, warm-started from the previous solution along a smooth demand
//                          path sampled at 100 Hz (the controller's situation);
//   * NumericalRootOnly:   Newton without the rates (warm);
//   * Controller*:         one whole control-law evaluation (plain virtual control, modified
//                          non-negative thrust, sphere attitude error) of Cascade6Controller
//                          (drag-free) and AeroCascade6Controller with (a) and (b), at 256 random
//                          states in an 8 m/s wind.
// First-order cylinder model (the spline on the cross-flow CD(Re)), Re from the speed.
// Counters: Newton iterations and drag-model calls per evaluation (mean), non-converged fraction.
// The demands cycle through 256 random (F, v) (|v| <= 15 m/s) or along the path, so the figures are
// throughput.
//
//   ./build/release/bench/vtolkit_bench --benchmark_filter='AeroInversion' --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <random>

#include "vtolkit/aero/cylinder_vehicle.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/control/aero_cascade6_controller.hpp"
#include "vtolkit/control/aero_thrust_inversion.hpp"
#include "vtolkit/control/attitude_backstepping6.hpp"
#include "vtolkit/control/cascade6_controller.hpp"
#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/control/virtual_control6.hpp"

namespace {

using namespace vtolkit;
using Model = AeroInversionModel<double, aero::FirstOrderAeroModel<double>>;

constexpr std::size_t kDemands = 256;  // power of two: the index wraps with a mask

struct DemandJet {
  Vec3<double> F;
  Vec3<double> v;
  AeroInversionRatesInput<double> rates;
};

const Model& model() {
  static const Model m = [] {
    Model x;
    x.enabled = true;
    x.mass = 2.0;
    x.drag = aero::cylinder_drag_params<double>();
    x.coefficient = aero::cylinder_first_order_model<double>();
    return x;
  }();
  return m;
}

const std::array<DemandJet, kDemands>& random_demands() {
  static const std::array<DemandJet, kDemands> d = [] {
    std::mt19937_64 rng(2007);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::array<DemandJet, kDemands> out;
    for (auto& x : out) {
      x.F = Vec3<double>(g(rng), g(rng), g(rng)).normalized() * (0.8 * 9.81 * u(rng));
      x.F.z() += 9.81;
      x.v = Vec3<double>(g(rng), g(rng), g(rng)).normalized() * (15.0 * u(rng));
      x.rates = {Vec3<double>(g(rng), g(rng), g(rng)), Vec3<double>(g(rng), g(rng), g(rng)),
                 Vec3<double>(g(rng), g(rng), g(rng)), Vec3<double>(g(rng), g(rng), g(rng))};
    }
    return out;
  }();
  return d;
}

/// A smooth figure-eight-like demand at 10 m/s through 5 m/s of wind, sampled at 100 Hz.
const std::array<DemandJet, kDemands>& path_demands() {
  static const std::array<DemandJet, kDemands> d = [] {
    std::array<DemandJet, kDemands> out;
    for (std::size_t i = 0; i < kDemands; ++i) {
      const double t = 0.01 * double(i), w = 2 * 3.14159265358979 / (0.01 * kDemands);
      DemandJet& x = out[i];
      x.v = Vec3<double>(10 * std::cos(w * t) - 5, 10 * std::sin(2 * w * t), 1.0);
      x.F = Vec3<double>(-10 * w * std::sin(w * t), 20 * w * std::cos(2 * w * t), 9.81);
      x.rates.v_dot = Vec3<double>(-10 * w * std::sin(w * t), 20 * w * std::cos(2 * w * t), 0);
      x.rates.F_dot = Vec3<double>(-10 * w * w * std::cos(w * t), -40 * w * w * std::sin(2 * w * t), 0);
    }
    return out;
  }();
  return d;
}

void BM_AeroInversionDragFree(benchmark::State& state) {
  const auto& d = random_demands();
  std::size_t i = 0;
  for (auto _ : state) {
    const DemandJet& x = d[i++ & (kDemands - 1)];
    benchmark::DoNotOptimize(invert_thrust_direction(x.F, x.rates.F_dot, x.rates.F_ddot, 9.81e-12));
  }
}
BENCHMARK(BM_AeroInversionDragFree);

void BM_AeroInversionApproximate(benchmark::State& state) {
  const auto& d = random_demands();
  const int passes = int(state.range(0));
  std::size_t i = 0;
  double evaluations = 0;
  for (auto _ : state) {
    const DemandJet& x = d[i++ & (kDemands - 1)];
    const AeroThrustInversion<double> r = approximate_aero_inversion(model(), x.F, x.v, x.rates, passes);
    evaluations += r.drag_evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["drag_calls"] = benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_AeroInversionApproximate)->Arg(1)->Arg(2)->Arg(3);

template <bool kWarm, bool kPath, bool kRates>
void numerical(benchmark::State& state) {
  const auto& d = kPath ? path_demands() : random_demands();
  std::size_t i = 0;
  double iterations = 0, evaluations = 0, failures = 0;
  Vec3<double> warm = Vec3<double>::UnitZ();
  for (auto _ : state) {
    const DemandJet& x = d[i++ & (kDemands - 1)];
    const Vec3<double> start = kWarm ? warm : Vec3<double>(x.F.normalized());
    const AeroThrustInversion<double> r = kRates ? numerical_aero_inversion(model(), x.F, x.v, x.rates, start)
                                                 : solve_aero_thrust_axis(model(), x.F, x.v, start);
    iterations += r.iterations;
    evaluations += r.drag_evaluations;
    failures += r.ok() ? 0.0 : 1.0;
    warm = r.direction.r3d;
    benchmark::DoNotOptimize(r);
  }
  state.counters["newton_iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["drag_calls"] = benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
  state.counters["not_converged"] = benchmark::Counter(failures, benchmark::Counter::kAvgIterations);
}

void BM_AeroInversionNumericalCold(benchmark::State& state) { numerical<false, false, true>(state); }
BENCHMARK(BM_AeroInversionNumericalCold);
void BM_AeroInversionNumericalWarmPath(benchmark::State& state) { numerical<true, true, true>(state); }
BENCHMARK(BM_AeroInversionNumericalWarmPath);
void BM_AeroInversionNumericalColdPath(benchmark::State& state) { numerical<false, true, true>(state); }
BENCHMARK(BM_AeroInversionNumericalColdPath);
void BM_AeroInversionNumericalRootOnlyWarmPath(benchmark::State& state) { numerical<true, true, false>(state); }
BENCHMARK(BM_AeroInversionNumericalRootOnlyWarmPath);
void BM_AeroInversionApproximatePath(benchmark::State& state) {
  const auto& d = path_demands();
  std::size_t i = 0;
  for (auto _ : state) {
    const DemandJet& x = d[i++ & (kDemands - 1)];
    benchmark::DoNotOptimize(approximate_aero_inversion(model(), x.F, x.v, x.rates, 2));
  }
}
BENCHMARK(BM_AeroInversionApproximatePath);

using Law = NonNegativeThrustLaw<double, ModifiedThrustLaw<double>>;
using VC = PlainVirtualControl6<double>;
using Att = SphereAttitudeBackstepping<double>;

template <class K>
void configure(K& k) {
  k.vehicle.mass = 2.0;
  k.vehicle.Ixx = 0.05;
  k.vehicle.Izz = 0.03;
  k.vehicle.eccentricity = 0.2;
  k.virtual_control.gains = TranslationalGains6<double>{1, 2, 1, 2};
  k.attitude.d1 = 4;
  k.attitude.d2 = 4;
}

const std::array<RigidBodyState<double>, kDemands>& random_states() {
  static const std::array<RigidBodyState<double>, kDemands> st = [] {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n;
    std::array<RigidBodyState<double>, kDemands> out;
    for (auto& s : out) {
      s.position = Vec3<double>(n(rng), n(rng), n(rng)) * 3.0;
      s.velocity = Vec3<double>(n(rng), n(rng), n(rng)) * 3.0;
      const Vec3<double> q = Vec3<double>(n(rng), n(rng), n(rng)).normalized() * 0.3;
      s.attitude = Quaternion<double>{std::sqrt(1 - q.squaredNorm()), q.x(), q.y(), q.z()};
      s.body_rate = Vec3<double>(n(rng), n(rng), 0.0);
    }
    return out;
  }();
  return st;
}

template <class K>
void controller(benchmark::State& state, const K& k) {
  const auto& st = random_states();
  std::size_t i = 0;
  for (auto _ : state) {
    const RigidBodyState<double>& s = st[i++ & (kDemands - 1)];
    benchmark::DoNotOptimize(k.compute_inputs(s, rotation_matrix(s.attitude), {}, 0.0));
  }
}

void BM_AeroInversionControllerDragFree(benchmark::State& state) {
  Cascade6Controller<double, VC, Law, Att> k;
  configure(k);
  controller(state, k);
  state.counters["controller_bytes"] = double(sizeof k);  // the whole law's parameters and tables
}
BENCHMARK(BM_AeroInversionControllerDragFree);

void BM_AeroInversionController(benchmark::State& state) {
  AeroCascade6Controller<double, VC, Law, Att, aero::FirstOrderAeroModel<double>> k;
  configure(k);
  k.aero = model();
  k.wind = Vec3<double>(8, 0, 0);
  k.method = state.range(0) == 0 ? AeroInversionMethod::approximate : AeroInversionMethod::numerical;
  controller(state, k);
  // the whole law's parameters and tables: the drag model (the spline of CD(Re)) is the only table
  state.counters["controller_bytes"] = double(sizeof k);
  state.counters["drag_model_bytes"] = double(sizeof k.aero);
}
BENCHMARK(BM_AeroInversionController)->ArgName("numerical")->Arg(0)->Arg(1);

}  // namespace
