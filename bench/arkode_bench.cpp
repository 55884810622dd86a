// SUNDIALS ARKODE (ERKStep, Debian's libsundials-dev 6.4) on the PVTOL closed loop: the per-call
// overhead of a C library with N_Vector state against Boost.Odeint's dopri5 on std::array, and how
// many right-hand sides an 8th-order table saves (docs/performance.md#integrator). Same case as
// BM_RawDopri5_40s in pvtol_bench.cpp: the Fig. 3.6 initial state (theta = pi, y = -1), 40 s,
// rtol = atol = 1e-9, the static conventional and non-negative modified cascades (12 states).
// A measurement, not a library integrator: ARKODE is not used by vtolkit. Built only when CMake
// finds SUNDIALS (bench/CMakeLists.txt).
//
//   ./build/release/bench/vtolkit_bench --benchmark_filter='Arkode|RawDopri5'
//
// Arguments: table 0 = ARKODE_DORMAND_PRINCE_7_4_5 (the dopri5 pair of Odeint), 1 =
// ARKODE_FEHLBERG_13_7_8, 2 = ARKODE_VERNER_8_5_6; one_step 0 = one ERKStepEvolve call to 40 s
// (ARK_NORMAL), 1 = a call per step (ARK_ONE_STEP), the pattern of vtolkit's driver, which checks
// the state, observes and looks for switching events after every accepted step.
#include <arkode/arkode_erkstep.h>
#include <benchmark/benchmark.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <array>
#include <cstdint>

#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/plain_virtual_control.hpp"
#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/math/angle.hpp"
#include "vtolkit/sim/closed_loop.hpp"

namespace {

using namespace vtolkit;

template <class Law>
using Loop = PvtolClosedLoop<CascadeController<double, PlainVirtualControl<double>, Law>>;
using Conventional = ConventionalThrustLaw<double>;
using ModifiedNonNegative = NonNegativeThrustLaw<double, ModifiedThrustLaw<double>>;

template <class L>
int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  using State = typename L::State;
  const L& loop = *static_cast<const L*>(user);
  State x, dx;
  const double* yp = N_VGetArrayPointer(y);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = yp[i];
  loop(x, dx, t);
  double* dp = N_VGetArrayPointer(ydot);
  for (std::size_t i = 0; i < dx.size(); ++i) dp[i] = dx[i];
  return 0;
}

template <class Law>
void BM_Arkode40s(benchmark::State& state) {
  using L = Loop<Law>;
  const L loop{};
  PvtolState<double> s0;
  s0.theta = kPi<double>;
  s0.y = -1.0;
  const auto x0 = loop.initial_state(s0);
  constexpr ARKODE_ERKTableID kTables[] = {ARKODE_DORMAND_PRINCE_7_4_5, ARKODE_FEHLBERG_13_7_8,
                                           ARKODE_VERNER_8_5_6};
  const ARKODE_ERKTableID table = kTables[state.range(0)];
  const bool one_step = state.range(1) != 0;

  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(static_cast<sunindextype>(x0.size()), ctx);
  double* yp = N_VGetArrayPointer(y);
  for (std::size_t i = 0; i < x0.size(); ++i) yp[i] = x0[i];
  void* mem = ERKStepCreate(rhs<L>, 0.0, y, ctx);
  ERKStepSetUserData(mem, const_cast<L*>(&loop));
  ERKStepSetTableNum(mem, table);
  ERKStepSStolerances(mem, 1e-9, 1e-9);
  ERKStepSetMaxNumSteps(mem, 1000000);
  long steps = 0, nfe = 0;
  double final_y = 0, t_end = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < x0.size(); ++i) yp[i] = x0[i];
    ERKStepReInit(mem, rhs<L>, 0.0, y);
    ERKStepSetStopTime(mem, 40.0);
    double t = 0;
    if (one_step) {
      while (t < 40.0)
        if (ERKStepEvolve(mem, 40.0, y, &t, ARK_ONE_STEP) < 0) break;
    } else {
      ERKStepEvolve(mem, 40.0, y, &t, ARK_NORMAL);
    }
    final_y = yp[1];
    t_end = t;
    benchmark::DoNotOptimize(final_y);
  }
  if (t_end < 40.0) state.SkipWithError("ARKODE stopped before 40 s");
  ERKStepGetNumSteps(mem, &steps);
  ERKStepGetNumRhsEvals(mem, &nfe);
  state.counters["rhs_evals"] = static_cast<double>(nfe);
  state.counters["steps"] = static_cast<double>(steps);
  ERKStepFree(&mem);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}

void arkode_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"table", "one_step"});
  for (int table : {0, 1, 2})
    for (int one_step : {0, 1}) b->Args({table, one_step});
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_Arkode40s<Conventional>)->Apply(arkode_args);
BENCHMARK(BM_Arkode40s<ModifiedNonNegative>)->Apply(arkode_args);

}  // namespace
