// Integration of a closed loop with Boost.Odeint.
//
//   dopri5  adaptive Dormand-Prince 5(4) with rtol/atol and dense output at the sample times
//   rk4     classical fixed-step Runge-Kutta, steps of at most `fixed_step` that land on samples
//
// Modes: continuous (the controller is part of the right-hand side) or sampled-data
// (`control_rate` > 0: the controller is evaluated at t_k = k / rate, its inputs held until
// t_{k+1}, its memory advanced by the SampledController rules), as flight software runs it.
//
// The run ends early with a status: `diverged` (non-finite state or |x| beyond the divergence
// threshold), `singular` (the controller's inversion is singular at an accepted state) or
// `max_steps`. Rejected trial points never decide a status.
//
// A Loop is a ClosedLoopSystem (concepts.hpp; closed_loop.hpp builds one from any plant x
// controller): the right-hand side, control(t, x) with `singular` and finite(), the memory rule of
// one controller sample, held_derivative(t, x, dx, out) for the sampled-data mode, and
// switching(t, x) (possibly an empty array).
//
// Events (dopri5, continuous control): the control laws switch where a part's switching function
// changes sign (the non-negative clamp, the added-dynamics force of Chapter 4). After each accepted
// step the switching functions are compared with those at the step's start; on a sign change the
// crossing is located by bisection on the dense output, the interval up to it is integrated again
// from the step's start (so no step straddles the discontinuity) and the stepper restarts there.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include <boost/numeric/odeint.hpp>

#include "vtolkit/sim/concepts.hpp"

namespace vtolkit {

enum class Integrator { dopri5, rk4 };
enum class RunStatus { ok, diverged, singular, max_steps };

inline const char* to_string(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::diverged: return "diverged";
    case RunStatus::singular: return "singular";
    case RunStatus::max_steps: return "max_steps";
  }
  return "?";
}
inline const char* to_string(Integrator i) noexcept { return i == Integrator::dopri5 ? "dopri5" : "rk4"; }

struct SimulationOptions {
  double duration = 10.0;        ///< [s]
  double sample_period = 0.01;   ///< output period [s]
  Integrator integrator = Integrator::dopri5;
  double rtol = 1e-9;
  double atol = 1e-9;
  double initial_step = 1e-3;    ///< first trial step of dopri5 [s]
  double max_step = 0.0;         ///< dopri5 step bound [s]; 0 = unbounded
  double fixed_step = 1e-3;      ///< rk4 step [s]
  double control_rate = 0.0;     ///< [Hz]; 0 = continuous control
  double control_delay = 0.0;    ///< [s] sampled-data: the command of sample t_k acts from t_k + delay
                                 ///< (0 <= delay < 1/control_rate; the first command acts from t = 0)
  std::size_t max_steps = 10'000'000;
  bool locate_events = true;     ///< dopri5: locate switches of the control law as events
  std::size_t max_events = 100'000;  ///< beyond this, switches are left to step-size control
  double divergence_threshold = 1e8;  ///< |state| beyond this is divergence
};

struct SimulationReport {
  RunStatus status = RunStatus::ok;
  double t_end = 0.0;            ///< time reached (the failure time for a failed run)
  std::size_t steps = 0;         ///< accepted steps
  std::size_t rhs_evaluations = 0;
  std::size_t events = 0;        ///< located switches (integrator restarts)
  std::string message;
};

namespace detail {

template <class State>
bool state_ok(const State& x, double threshold) noexcept {
  for (double v : x)
    if (!std::isfinite(v) || std::abs(v) > threshold) return false;
  return true;
}

/// Samples t_k = k * period (k integer, no accumulation), with the duration as the last sample.
struct SampleClock {
  double period, duration;
  std::size_t k = 0;
  std::size_t count() const noexcept {
    const double n = std::floor(duration / period + 1e-9);
    const std::size_t m = static_cast<std::size_t>(n) + 1;
    return (static_cast<double>(m - 1) * period < duration * (1 - 1e-12)) ? m + 1 : m;
  }
  double time(std::size_t i) const noexcept { return std::min(static_cast<double>(i) * period, duration); }
};

template <class Loop>
struct CountingSystem {
  const Loop* loop;
  std::size_t* count;
  void operator()(const typename Loop::State& x, typename Loop::State& dx, double t) const {
    ++*count;
    (*loop)(x, dx, t);
  }
  auto switching(double t, const typename Loop::State& x) const noexcept { return loop->switching(t, x); }
};

/// Switching functions of a system at (t, x) (an empty array when it has none).
template <class System, class State>
auto switching_of(const System& sys, double t, const State& x) noexcept {
  if constexpr (requires { sys.switching(t, x); }) return sys.switching(t, x);
  else return std::array<double, 0>{};
}

/// Right-hand side with the inputs of `held` held (sampled-data mode).
template <class Loop>
struct HeldSystem {
  const Loop* loop;
  std::size_t* count;
  const typename Loop::Output* held;
  void operator()(const typename Loop::State& x, typename Loop::State& dx, double t) const {
    ++*count;
    loop->held_derivative(t, x, dx, *held);
  }
};

/// Integrate `sys` from (x, t0) to t1, calling on_sample(t, x) at every sample time in (t0, t1]
/// (and on_step(t, x) at each accepted step). Returns false on failure, with report filled.
template <class State, class System, class OnSample, class OnStep, class Check>
bool integrate_segment(System sys, State& x, double t0, double t1, const SimulationOptions& o,
                       SampleClock& clock, OnSample& on_sample, OnStep& on_step, Check& check,
                       SimulationReport& rep) {
  namespace odeint = boost::numeric::odeint;
  const std::size_t n_samples = clock.count();
  auto emit_until = [&](double t_hi, auto&& state_at) {
    while (clock.k < n_samples && clock.time(clock.k) <= t_hi * (1 + 1e-14) + 1e-14) {
      const double ts = clock.time(clock.k);
      on_sample(ts, state_at(ts));
      ++clock.k;
    }
  };
  if (o.integrator == Integrator::dopri5) {
    auto stepper = odeint::make_dense_output(o.atol, o.rtol, o.max_step > 0 ? o.max_step : 0.0,
                                             odeint::runge_kutta_dopri5<State>());
    const double span = t1 - t0;
    stepper.initialize(x, t0, std::min(o.initial_step, span));
    State xs, xa;
    constexpr bool has_events = requires(const System& q, const State& y) { q.switching(0.0, y); };
    using Switches = decltype(switching_of(sys, t0, x));
    Switches sw_a = switching_of(sys, t0, x);
    double last_dt = std::min(o.initial_step, span);
    while (stepper.current_time() < t1 * (1 - 1e-15) - 1e-300) {
      if (rep.steps >= o.max_steps) {
        rep.status = RunStatus::max_steps;
        rep.t_end = stepper.current_time();
        x = stepper.current_state();
        return false;
      }
      const double ta = stepper.current_time();
      xa = stepper.current_state();
      try {
        stepper.do_step(sys);
      } catch (const odeint::step_adjustment_error& e) {
        rep.status = RunStatus::max_steps;
        rep.t_end = stepper.current_time();
        rep.message = e.what();
        x = stepper.current_state();
        return false;
      }
      ++rep.steps;
      const double tc = stepper.current_time();
      const State& xc = stepper.current_state();
      last_dt = tc - ta;
      if (!check(tc, xc, rep)) {
        x = xc;
        return false;
      }
      if constexpr (has_events) {
        if (o.locate_events && rep.events < o.max_events) {
          const Switches sw_b = switching_of(sys, tc, xc);
          // earliest sign change of any switching function, located on the dense output
          double t_event = tc;
          bool found = false;
          for (std::size_t i = 0; i < sw_a.size(); ++i) {
            if ((sw_a[i] > 0) == (sw_b[i] > 0)) continue;
            double lo = ta, hi = tc;
            const bool lo_positive = sw_a[i] > 0;
            for (int it = 0; it < 60 && hi - lo > 1e-13 * (1 + std::abs(hi)); ++it) {
              const double mid = 0.5 * (lo + hi);
              stepper.calc_state(mid, xs);
              if ((switching_of(sys, mid, xs)[i] > 0) == lo_positive) lo = mid;
              else hi = mid;
            }
            if (hi < t_event) t_event = hi;
            found = true;
          }
          const double eps_t = 1e-10 * (1 + std::abs(ta));
          if (found && t_event - ta > eps_t && t_event < tc) {
            // Redo [ta, t_event] from the accepted state at ta so that no step straddles the
            // discontinuity, emit the samples inside it, and restart the stepper at the event.
            auto ctrl = odeint::make_controlled(o.atol, o.rtol, odeint::runge_kutta_dopri5<State>());
            State xe = xa;
            double te = ta;
            const double dt0 = std::max((t_event - ta) / 4, 1e-12);
            const std::size_t n_samples_e = clock.count();
            while (clock.k < n_samples_e && clock.time(clock.k) <= t_event) {
              const double ts = clock.time(clock.k);
              if (ts > te) {
                odeint::integrate_adaptive(ctrl, sys, xe, te, ts, dt0);
                te = ts;
              }
              on_sample(ts, xe);
              ++clock.k;
            }
            if (t_event > te) odeint::integrate_adaptive(ctrl, sys, xe, te, t_event, dt0);
            if (!check(t_event, xe, rep)) {
              x = xe;
              return false;
            }
            ++rep.events;
            on_step(t_event, xe);
            stepper.initialize(xe, t_event, std::max(last_dt, 1e-9));
            sw_a = switching_of(sys, t_event, xe);
            continue;
          }
          sw_a = sw_b;
        }
      }
      emit_until(std::min(tc, t1), [&](double ts) -> const State& {
        stepper.calc_state(ts, xs);
        return xs;
      });
      if (tc <= t1) on_step(tc, xc);
    }
    stepper.calc_state(t1, x);
    return true;
  }
  // fixed step RK4: equal sub-steps of at most fixed_step between consecutive samples / t1
  odeint::runge_kutta4<State> rk4;
  double t = t0;
  while (t < t1 * (1 - 1e-15) - 1e-300) {
    double target = t1;
    if (clock.k < n_samples) target = std::min(target, clock.time(clock.k));
    if (target <= t) target = t1;
    const double span = target - t;
    const auto n = static_cast<std::size_t>(std::ceil(span / o.fixed_step - 1e-9));
    const double h = span / static_cast<double>(std::max<std::size_t>(n, 1));
    for (std::size_t i = 0; i < std::max<std::size_t>(n, 1); ++i) {
      if (rep.steps >= o.max_steps) {
        rep.status = RunStatus::max_steps;
        rep.t_end = t;
        return false;
      }
      rk4.do_step(sys, x, t, h);
      t = (i + 1 == std::max<std::size_t>(n, 1)) ? target : t + h;
      ++rep.steps;
      if (!check(t, x, rep)) return false;
      on_step(t, x);
    }
    emit_until(t, [&](double) -> const State& { return x; });
  }
  return true;
}

}  // namespace detail

/// Simulate `loop` from augmented state x0 over [0, duration].
///   on_sample(t, x, out)  at every sample time, with the controller output in force at t
///   on_step(t, x, out)    at every accepted step (peaks between samples)
/// Returns the report; x0 holds the final (or failure) state.
template <ClosedLoopSystem Loop, class OnSample, class OnStep>
SimulationReport simulate(const Loop& loop, typename Loop::State& x, const SimulationOptions& o,
                          OnSample&& on_sample, OnStep&& on_step) {
  using State = typename Loop::State;
  using Output = typename Loop::Output;
  SimulationReport rep;
  detail::SampleClock clock{o.sample_period, o.duration};

  if (!detail::state_ok(x, o.divergence_threshold)) {
    rep.status = RunStatus::diverged;
    rep.message = "initial state not finite or beyond the divergence threshold";
    return rep;
  }

  if (o.control_rate <= 0.0) {
    // continuous control: the controller is evaluated inside the right-hand side
    Output last{};  // output at the last checked state, reused by on_step
    auto check = [&](double t, const State& xc, SimulationReport& r) {
      if (!detail::state_ok(xc, o.divergence_threshold)) {
        r.status = RunStatus::diverged;
        r.t_end = t;
        return false;
      }
      const Output& out = last = loop.control(t, xc);
      if (out.singular) {
        r.status = RunStatus::singular;
        r.t_end = t;
        return false;
      }
      if (!out.finite()) {
        r.status = RunStatus::diverged;
        r.t_end = t;
        return false;
      }
      return true;
    };
    auto sample = [&](double t, const State& xs) { on_sample(t, xs, loop.control(t, xs)); };
    auto step = [&](double t, const State& xs) { on_step(t, xs, last); };  // after check(t, xs)
    {
      const Output out0 = loop.control(0.0, x);
      if (out0.singular || !out0.finite()) {
        rep.status = out0.singular ? RunStatus::singular : RunStatus::diverged;
        return rep;
      }
    }
    sample(0.0, x);
    clock.k = 1;
    detail::CountingSystem<Loop> sys{&loop, &rep.rhs_evaluations};
    if (detail::integrate_segment(sys, x, 0.0, o.duration, o, clock, sample, step, check, rep))
      rep.t_end = o.duration;
    return rep;
  }

  // sampled-data control: zero-order hold between controller updates; with a computation delay
  // the previous command stays in force over [t_k, t_k + delay)
  const double dt_c = 1.0 / o.control_rate;
  std::size_t k = 0;
  Output held{}, in_force{};
  auto check = [&](double t, const State& xc, SimulationReport& r) {
    if (!detail::state_ok(xc, o.divergence_threshold)) {
      r.status = RunStatus::diverged;
      r.t_end = t;
      return false;
    }
    return true;
  };
  auto sample = [&](double t, const State& xs) { on_sample(t, xs, in_force); };
  auto step = [&](double t, const State& xs) { on_step(t, xs, in_force); };
  bool first = true;
  while (true) {
    const double tk = std::min(static_cast<double>(k) * dt_c, o.duration);
    if constexpr (requires { loop.sampled_control(k, tk, x); }) held = loop.sampled_control(k, tk, x);
    else held = loop.control(tk, x);
    if (held.singular || !held.finite()) {
      rep.status = held.singular ? RunStatus::singular : RunStatus::diverged;
      rep.t_end = tk;
      return rep;
    }
    if (first) {
      in_force = held;
      sample(0.0, x);
      clock.k = 1;
      first = false;
    }
    if (tk >= o.duration) break;
    // advance the controller memory by one sample (SampledController rules)
    const auto mem = loop.advanced_memory(Loop::memory(x), held, dt_c);
    mem.write(x.begin() + Loop::memory_offset);
    const double tk1 = std::min(static_cast<double>(k + 1) * dt_c, o.duration);
    double t_apply = tk;
    if (o.control_delay > 0 && tk + o.control_delay < tk1) {  // the previous command until t_k + delay
      t_apply = tk + o.control_delay;
      detail::HeldSystem<Loop> before{&loop, &rep.rhs_evaluations, &in_force};
      if (!detail::integrate_segment(before, x, tk, t_apply, o, clock, sample, step, check, rep)) return rep;
    }
    in_force = held;
    detail::HeldSystem<Loop> sys{&loop, &rep.rhs_evaluations, &in_force};
    if (!detail::integrate_segment(sys, x, t_apply, tk1, o, clock, sample, step, check, rep)) return rep;
    ++k;
  }
  rep.t_end = o.duration;
  return rep;
}

}  // namespace vtolkit
