// Benchmarks of the normal-drag models (thesis section 2.4.4): one drag evaluation A(v, r3) with
// value only, with the Jacobian (dA/dv, dA/dr3) and with the Hessians, for
//   * the first-order model (2.55) on the cylinder's cross-flow CD(Re) spline, and
//   * the RBF network (2.61) on an n x n centre grid, n = 4 ... 64 (16 ... 4096 centres),
// plus the coefficient CN(Re, sin alpha) alone, and the RBF coefficient evaluated naively (one
// exp per centre) against the grid's separable evaluation (n_sin + n_re exps). Counters: centres
// and bytes of weights, the network's memory (8 bytes per centre; no centre coordinates are stored
// on a grid). This is the complexity-and-memory axis Chapter 6 compares.
//
// The calls cycle through 64 random air velocities (0.5-60 m/s, any direction) and body axes
// (fixed seed), so the figures are throughput, not the latency of an isolated call.
//
//   ./build/release/bench/vtolkit_bench --benchmark_filter='Aero' --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>

#include "vtolkit/aero/cylinder_vehicle.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/aero/rbf_network.hpp"

namespace {

using namespace vtolkit::aero;

constexpr std::size_t kPoints = 64;  // power of two: the index wraps with a mask
using Network = RbfNetwork<double, 4096, 64>;

struct AirPoint {
  Vec3<double> v, r3;
};

const std::array<AirPoint, kPoints>& points() {
  static const std::array<AirPoint, kPoints> pts = [] {
    std::mt19937_64 rng(2007);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> speed(0.5, 60.0);
    std::array<AirPoint, kPoints> p;
    for (auto& a : p) {
      a.v = Vec3<double>(g(rng), g(rng), g(rng)).normalized() * speed(rng);
      a.r3 = Vec3<double>(g(rng), g(rng), g(rng)).normalized();
    }
    return p;
  }();
  return pts;
}

const FirstOrderAeroModel<double>& first_order() {
  static const auto m = cylinder_first_order_model<double>();
  return m;
}

/// An n x n network over Re in [1e2, 1e7] with random weights (the cost does not depend on them).
Network network(int n) {
  Network net = make_rbf_grid<double, 4096, 64>(n, n, 1e2, 1e7, RbfBasis::cross_flow,
                                                ReynoldsScale::log, 1.0, n >= 6 ? 2 : 0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < net.centres(); ++i) net.weights[std::size_t(i)] = u(rng);
  return net;
}

template <class Model>
void run_drag(benchmark::State& state, const Model& m, JetOrder order) {
  const auto p = cylinder_drag_params<double>();
  const auto& pts = points();
  std::size_t i = 0;
  for (auto _ : state) {
    const AirPoint& a = pts[i];
    auto j = normal_drag_jet(p, m, a.v, a.r3, order);
    benchmark::DoNotOptimize(j);
    i = (i + 1) & (kPoints - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void add_network_counters(benchmark::State& state, const Network& n) {
  state.counters["centres"] = n.centres();
  state.counters["weight_bytes"] = double(n.centres()) * sizeof(double);
}

void BM_AeroFirstOrderDrag(benchmark::State& state) {
  run_drag(state, first_order(), JetOrder(state.range(0)));
  state.counters["spline_knots"] = first_order().cross_flow_cd.size();
  state.counters["model_bytes"] = sizeof(FirstOrderAeroModel<double>);
}

void BM_AeroRbfDrag(benchmark::State& state) {
  const Network n = network(int(state.range(1)));
  run_drag(state, n, JetOrder(state.range(0)));
  add_network_counters(state, n);
}

/// The scalar-generic drag (value only) for comparison with the jet's value path.
void BM_AeroFirstOrderDragGeneric(benchmark::State& state) {
  const auto p = cylinder_drag_params<double>();
  const auto& pts = points();
  std::size_t i = 0;
  for (auto _ : state) {
    const AirPoint& a = pts[i];
    auto f = normal_drag(p, first_order(), a.v, a.r3);
    benchmark::DoNotOptimize(f);
    i = (i + 1) & (kPoints - 1);
  }
}

template <class F>
void run_coefficient(benchmark::State& state, F f) {
  std::array<double, kPoints> re, s;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> lre(std::log(1e2), std::log(1e7)), us(-1.0, 1.0);
  for (std::size_t k = 0; k < kPoints; ++k) {
    re[k] = std::exp(lre(rng));
    s[k] = us(rng);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    auto c = f(re[i], s[i]);
    benchmark::DoNotOptimize(c);
    i = (i + 1) & (kPoints - 1);
  }
}

void BM_AeroFirstOrderCoefficient(benchmark::State& state) {
  const JetOrder order = JetOrder(state.range(0));
  run_coefficient(state, [&](double re, double s) { return first_order().normal_jet(re, s, order); });
}

void BM_AeroRbfCoefficient(benchmark::State& state) {
  const Network n = network(int(state.range(1)));
  const JetOrder order = JetOrder(state.range(0));
  run_coefficient(state, [&](double re, double s) { return n.normal_jet(re, s, order); });
  add_network_counters(state, n);
}

/// (2.61) summed centre by centre, one exp each: what a network with scattered centres costs.
void BM_AeroRbfCoefficientNaive(benchmark::State& state) {
  const Network n = network(int(state.range(0)));
  const double ks = 1 / (n.width_sin * n.width_sin), kr = 1 / (n.width_re * n.width_re);
  run_coefficient(state, [&](double re, double s) {
    const double xi = (s + 1) / 2, eta = n.normalised_re(re);
    double sum = 0;
    for (int i = 0; i < n.n_sin; ++i)
      for (int j = 0; j < n.n_re; ++j) {
        const double a = xi - n.node_sin(i), b = eta - n.node_re(j);
        sum += n.weights[std::size_t(i * n.n_re + j)] * std::exp(-0.5 * (a * a * ks + b * b * kr));
      }
    return sum * (1 - s * s);
  });
  add_network_counters(state, n);
}

void orders(benchmark::internal::Benchmark* b) {
  for (int o = 0; o <= 2; ++o) b->Arg(o);
  b->ArgName("order");
}
void orders_and_sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"order", "n"});
  for (int o = 0; o <= 2; ++o)
    for (int n : {4, 8, 12, 16, 24, 32, 48, 64}) b->Args({o, n});
}
void sizes(benchmark::internal::Benchmark* b) {
  b->ArgName("n");
  for (int n : {4, 8, 12, 16, 24, 32, 48, 64}) b->Arg(n);
}

BENCHMARK(BM_AeroFirstOrderDrag)->Apply(orders);
BENCHMARK(BM_AeroFirstOrderDragGeneric);
BENCHMARK(BM_AeroRbfDrag)->Apply(orders_and_sizes);
BENCHMARK(BM_AeroFirstOrderCoefficient)->Apply(orders);
BENCHMARK(BM_AeroRbfCoefficient)->Apply(orders_and_sizes);
BENCHMARK(BM_AeroRbfCoefficientNaive)->Apply(sizes);

}  // namespace
