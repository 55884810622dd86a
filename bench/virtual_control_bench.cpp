// Chapter 4: one controller evaluation per virtual control (plain, saturated, dynamic) with the
// conventional thrust law, as static types and through the registry's AnyVirtualControl, and a
// whole Fig. 4.2 run (15 s, dopri5 at 1e-9) per virtual control with its step count.
// The budget: the dynamic part at most about twice the cost of the plain one.
//
//   ./build/release/bench/vtolkit_bench --benchmark_filter='VirtualControl|Fig4_2'

#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "registry/cascade_registration.hpp"
#include "registry/registry.hpp"
#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/any_virtual_control.hpp"
#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace {

using namespace vtolkit;

constexpr std::size_t kN = 64;

struct Sample {
  ControlPointState<double> p;
  DynamicMemory<double> m;
};

std::array<Sample, kN> samples() {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> pos(-2, 2), vel(-1, 1), ang(-3.14, 3.14), small(-0.3, 0.3);
  std::array<Sample, kN> out;
  for (auto& s : out) {
    s.p = {pos(rng), vel(rng), pos(rng), vel(rng), ang(rng), vel(rng)};
    s.m.delta = {small(rng), small(rng)};
    s.m.delta_dot = {small(rng), small(rng)};
  }
  return out;
}

template <class VC>
void BM_VirtualControl(benchmark::State& st) {
  CascadeController<double, VC, ConventionalThrustLaw<double>> c;
  const auto xs = samples();
  std::size_t i = 0;
  for (auto _ : st) {
    const Sample& s = xs[i++ & (kN - 1)];
    typename decltype(c)::Memory mem;
    mem.k2_ref = 0.0;
    if constexpr (std::is_same_v<typename VC::Memory, DynamicMemory<double>>) mem.virtual_control = s.m;
    auto out = c.compute(s.p, mem);
    benchmark::DoNotOptimize(out.u2);
  }
}
BENCHMARK(BM_VirtualControl<PlainVirtualControl<double>>);
BENCHMARK(BM_VirtualControl<SaturatedVirtualControl<double>>);
BENCHMARK(BM_VirtualControl<DynamicVirtualControl<double>>);

void BM_AnyVirtualControl(benchmark::State& st) {
  const char* vc = st.range(0) == 0 ? "plain" : st.range(0) == 1 ? "saturated" : "dynamic";
  const app::Scenario sc = app::load_scenario_text(
      std::string("model: {type: pvtol}\ncontroller: {type: cascade, thrust_law: conventional, virtual_control: ") +
          vc + "}\ninitial_state: {}\nsimulation: {duration: 1}\n",
      "<bench>");
  const app::PvtolCascade c = app::make_pvtol_cascade(sc);
  const auto xs = samples();
  std::size_t i = 0;
  for (auto _ : st) {
    const Sample& s = xs[i++ & (kN - 1)];
    app::PvtolCascade::Memory mem;
    mem.virtual_control = s.m;
    auto out = c.compute(s.p, mem);
    benchmark::DoNotOptimize(out.u2);
  }
  st.SetLabel(vc);
}
BENCHMARK(BM_AnyVirtualControl)->Arg(0)->Arg(1)->Arg(2);

void BM_Fig4_2(benchmark::State& st) {
  const char* vc = st.range(0) == 0 ? "plain" : st.range(0) == 1 ? "saturated" : "dynamic";
  const app::Scenario s = app::load_scenario_file(
      std::string(VTOLKIT_SOURCE_DIR) + "/scenarios/thesis/fig4_2.yaml",
      {{"controller.virtual_control", vc}, {"simulation.sample_period", "15"}});
  app::RunResult r;
  for (auto _ : st) {
    r = app::run_scenario(s, false);
    benchmark::DoNotOptimize(r.metrics.costs[2]);
  }
  st.counters["steps"] = double(r.report.steps);
  st.counters["rhs_evals"] = double(r.report.rhs_evaluations);
  st.counters["events"] = double(r.report.events);
  st.SetLabel(vc);
}
BENCHMARK(BM_Fig4_2)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
