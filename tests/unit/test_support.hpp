// Shared helpers of the property tests of the cascade controller (tests/unit/*_test.cpp).
//
// Everything here is test scaffolding that is independent of the code under test: thrust-law
// configurations, random states, the analytic solution of a second-order linear ODE, a plain
// RK4 step, and the Eigen::AutoDiffScalar types of the derivative checks (the functions the core
// needs but Eigen does not provide come from the public vtolkit/math/autodiff.hpp).
#pragma once

#include "vtolkit/math/autodiff.hpp"  // AutoDiffScalar support: atan, floor, isfinite

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/any_virtual_control.hpp"
#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/plain_virtual_control.hpp"
#include "vtolkit/control/sampled_controller.hpp"
#include "vtolkit/models/control_point.hpp"
#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace vtolkit::test {

/// Forward-mode dual number with one direction (a directional / time derivative).
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
/// Second-order forward mode (derivative of a derivative) along one direction.
using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD, 1, 1>>;

inline AD ad(double value, double derivative) {
  return AD(value, Eigen::Matrix<double, 1, 1>(derivative));
}
inline double val(const AD& a) { return a.value(); }
inline double der(const AD& a) { return a.derivatives()[0]; }

/// t -> v0 + v1 t + v2 t^2 / 2 as a second-order jet at t = 0: value v0, first derivative v1,
/// second derivative v2.
inline AD2 jet2(double v0, double v1, double v2) {
  AD2 r;
  r.value() = ad(v0, v1);
  Eigen::Matrix<AD, 1, 1> d;
  d[0] = ad(v1, v2);
  r.derivatives() = d;
  return r;
}
inline double jet_value(const AD2& a) { return a.value().value(); }
inline double jet_d1(const AD2& a) { return a.value().derivatives()[0]; }
inline double jet_d2(const AD2& a) { return a.derivatives()[0].derivatives()[0]; }

// ---- thrust-law configurations ----------------------------------------------------------------
enum class LawKind { conventional, modified, nonneg_modified, weighted, nonneg_weighted };

struct LawSpec {
  LawKind kind;
  double rho;  ///< weight ratio wx^2/wy^2 (weighted laws only)
  std::string name() const {
    switch (kind) {
      case LawKind::conventional: return "conventional";
      case LawKind::modified: return "modified";
      case LawKind::nonneg_modified: return "nonneg_modified";
      case LawKind::weighted: return "weighted_rho" + std::to_string(rho);
      case LawKind::nonneg_weighted: return "nonneg_weighted_rho" + std::to_string(rho);
    }
    return "?";
  }
  bool vertical_linearisation() const {
    return (kind == LawKind::weighted || kind == LawKind::nonneg_weighted) && rho == 0.0;
  }
};

/// Every thrust law of Chapter 3, the weighted one at several ratios including 0 (3.70).
inline std::vector<LawSpec> all_laws() {
  return {{LawKind::conventional, 1.0},   {LawKind::modified, 1.0},
          {LawKind::nonneg_modified, 1.0}, {LawKind::weighted, 0.0},
          {LawKind::weighted, 0.3},        {LawKind::weighted, 1.0},
          {LawKind::weighted, 4.0},        {LawKind::weighted, 18.0},
          {LawKind::nonneg_weighted, 0.0}, {LawKind::nonneg_weighted, 0.5},
          {LawKind::nonneg_weighted, 4.0}};
}

template <class S>
AnyThrustLaw<S> make_law(const LawSpec& spec) {
  AnyThrustLaw<S> l;
  const S rho = S(spec.rho);
  switch (spec.kind) {
    case LawKind::conventional: l.law = ConventionalThrustLaw<S>{}; break;
    case LawKind::modified: l.law = ModifiedThrustLaw<S>{}; break;
    case LawKind::nonneg_modified: l.law = NonNegativeThrustLaw<S, ModifiedThrustLaw<S>>{}; break;
    case LawKind::weighted: l.law = WeightedThrustLaw<S>{rho}; break;
    case LawKind::nonneg_weighted:
      l.law = NonNegativeThrustLaw<S, WeightedThrustLaw<S>>{WeightedThrustLaw<S>{rho}};
      break;
  }
  return l;
}

/// Controller gains and model constants (thesis conventions by default: all poles at -1, g = 1).
struct Config {
  double c11 = 1, c12 = 2, c21 = 1, c22 = 2, d1 = 1, d2 = 2;
  double gravity = 1, epsilon = 0;
};

template <class S>
using Controller = CascadeController<S, PlainVirtualControl<S>, AnyThrustLaw<S>>;

template <class S>
Controller<S> make_controller(const LawSpec& spec, const Config& c = {}) {
  Controller<S> k;
  k.virtual_control.gains = {S(c.c11), S(c.c12), S(c.c21), S(c.c22)};
  k.attitude.gains = {S(c.d1), S(c.d2)};
  k.thrust_law = make_law<S>(spec);
  k.gravity = S(c.gravity);
  k.epsilon = S(c.epsilon);
  return k;
}

using Loop = PvtolClosedLoop<Controller<double>>;

inline Loop make_loop(const LawSpec& spec, const Config& c = {}) {
  Loop loop;
  loop.plant.params.gravity = c.gravity;
  loop.plant.params.epsilon = c.epsilon;
  loop.controller = make_controller<double>(spec, c);
  return loop;
}

template <class S, class T>
PvtolState<S> cast_state(const PvtolState<T>& s) {
  return {S(s.x), S(s.vx), S(s.y), S(s.vy), S(s.theta), S(s.omega)};
}

// ---- Chapter 4 virtual controls ----------------------------------------------------------------
template <class S>
using Controller4 = CascadeController<S, AnyVirtualControl<S>, AnyThrustLaw<S>>;

/// Saturated (4.14) with each saturation (0-2) and added dynamics (4.18)-(4.23) with the thesis
/// profile (3), the inverse repulsion profile (4) and no deflection (5); thesis constants.
constexpr int kVirtualVariants = 6;
inline const char* virtual_name(int which) {
  const char* names[] = {"saturated tanh",  "saturated algebraic", "saturated arctan",
                         "dynamic thesis", "dynamic inverse",     "dynamic no deflection"};
  return names[which];
}

template <class S>
AnyVirtualControl<S> make_virtual(int which) {
  AnyVirtualControl<S> v;
  if (which < 3) {
    SaturatedVirtualControl<S> sat;
    sat.saturation = which == 0 ? SaturationKind::tanh
                     : which == 1 ? SaturationKind::algebraic
                                  : SaturationKind::arctan;
    v.part = sat;
  } else {
    DynamicVirtualControl<S> dyn;
    if (which == 4) dyn.repulsion = RepulsionProfile::inverse;
    if (which == 5) dyn.deflection = DeflectionProfile::none;
    v.part = dyn;
  }
  return v;
}

// ---- states -------------------------------------------------------------------------------------
constexpr double kPiD = 3.14159265358979323846;

/// A random CG state in a box: |position| <= 2, |velocity| <= 1.5, theta in [-pi, pi],
/// |omega| <= 2.
inline PvtolState<double> random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0), vel(-1.5, 1.5), ang(-kPiD, kPiD),
      rate(-2.0, 2.0);
  PvtolState<double> s;
  s.x = pos(rng);
  s.vx = vel(rng);
  s.y = pos(rng);
  s.vy = vel(rng);
  s.theta = ang(rng);
  s.omega = rate(rng);
  return s;
}

/// A random control-point state from the Monte Carlo set (3.64): |lambda| <= 1, |sigma| <= 1,
/// |theta| <= pi, |omega| <= 1 (uniform in radius and angle).
inline ControlPointState<double> random_set_364(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), ang(-kPiD, kPiD);
  ControlPointState<double> p;
  const double rl = unit(rng), al = ang(rng), rs = unit(rng), as = ang(rng);
  p.lambda_x = rl * std::cos(al);
  p.lambda_y = rl * std::sin(al);
  p.sigma_x = rs * std::cos(as);
  p.sigma_y = rs * std::sin(as);
  p.theta = ang(rng);
  p.omega = 2.0 * unit(rng) - 1.0;
  return p;
}

/// Fig. 3.6: stationary, inverted, one unit below the origin (control-point coordinates).
inline ControlPointState<double> fig36_state() {
  ControlPointState<double> p;
  p.lambda_y = -1.0;
  p.theta = kPiD;
  return p;
}

// ---- closed-loop vector field -------------------------------------------------------------------
/// Plant derivative (2.24) under the controller's command: the closed-loop velocity of the plant.
inline PvtolState<double> closed_loop_plant_rate(const Loop& loop, const PvtolState<double>& s,
                                                 const Loop::Output& out) {
  return loop.plant.derivative(s, {out.u1, out.u2});
}

// ---- analytic solution of z'' = -d1 z - d2 z' -----------------------------------------------------
/// Closed form from z(0) = z0, z'(0) = zd0 (derived by hand from the characteristic roots of
/// s^2 + d2 s + d1; independent of the code under test). Returns {z(t), z'(t)}.
inline std::array<double, 2> second_order_solution(double d1, double d2, double z0, double zd0,
                                                   double t) {
  const double disc = d2 * d2 - 4.0 * d1;
  if (std::abs(disc) < 1e-14) {  // double root r: z = (z0 + (zd0 - r z0) t) e^{rt}
    const double r = -d2 / 2.0, b = zd0 - r * z0, e = std::exp(r * t);
    return {(z0 + b * t) * e, (b + r * (z0 + b * t)) * e};
  }
  if (disc > 0) {  // distinct real roots: z = A e^{r1 t} + B e^{r2 t}
    const double q = std::sqrt(disc), r1 = (-d2 + q) / 2.0, r2 = (-d2 - q) / 2.0;
    const double A = (zd0 - r2 * z0) / (r1 - r2), B = z0 - A;
    const double e1 = std::exp(r1 * t), e2 = std::exp(r2 * t);
    return {A * e1 + B * e2, A * r1 * e1 + B * r2 * e2};
  }
  // complex roots alpha +- i beta: z = e^{alpha t} (z0 cos(beta t) + C sin(beta t))
  const double alpha = -d2 / 2.0, beta = std::sqrt(-disc) / 2.0, C = (zd0 - alpha * z0) / beta;
  const double e = std::exp(alpha * t), cb = std::cos(beta * t), sb = std::sin(beta * t);
  return {e * (z0 * cb + C * sb), e * (alpha * (z0 * cb + C * sb) + beta * (C * cb - z0 * sb))};
}

// ---- simulation ---------------------------------------------------------------------------------
struct Sample {
  double t;
  Loop::State x;
  Loop::Output out;
};

struct Trajectory {
  SimulationReport report;
  std::vector<Sample> samples;  ///< at the sample times
  std::vector<Sample> steps;    ///< at every accepted step
};

inline SimulationOptions tight_options(double duration, double period = 0.01) {
  SimulationOptions o;
  o.duration = duration;
  o.sample_period = period;
  o.rtol = 1e-10;
  o.atol = 1e-10;
  o.max_steps = 400'000;
  return o;
}

inline Trajectory run(const Loop& loop, const PvtolState<double>& cg0, const SimulationOptions& o) {
  Trajectory tr;
  auto x = loop.initial_state(cg0);
  tr.report = simulate(
      loop, x, o,
      [&](double t, const Loop::State& xs, const Loop::Output& out) {
        tr.samples.push_back({t, xs, out});
      },
      [&](double t, const Loop::State& xs, const Loop::Output& out) {
        tr.steps.push_back({t, xs, out});
      });
  return tr;
}

inline double rel_err(double a, double b) { return std::abs(a - b) / (1.0 + std::abs(b)); }

}  // namespace vtolkit::test
