#include "registry/registry.hpp"

#include "registry/cascade6_registry.hpp"

#include <stdexcept>
#include <type_traits>

#include "registry/vtol6_registry.hpp"
#include "vtolkit/sim/pvtol_closed_loop.hpp"

namespace vtolkit::app {

Pvtol<double> make_pvtol(const ModelConfig& m) {
  Pvtol<double> p;
  p.params.gravity = m.gravity;
  p.params.epsilon = m.epsilon;
  return p;
}

AnyThrustLaw<double> make_thrust_law(const ControllerConfig& c) {
  AnyThrustLaw<double> t;
  WeightedThrustLaw<double> w;
  w.weight_ratio = c.weight_ratio;
  if (c.thrust_law == "conventional") t.law = ConventionalThrustLaw<double>{};
  else if (c.thrust_law == "modified") t.law = ModifiedThrustLaw<double>{};
  else if (c.thrust_law == "modified-nonnegative")
    t.law = NonNegativeThrustLaw<double, ModifiedThrustLaw<double>>{};
  else if (c.thrust_law == "weighted") t.law = w;
  else if (c.thrust_law == "weighted-nonnegative")
    t.law = NonNegativeThrustLaw<double, WeightedThrustLaw<double>>{w};
  else throw std::invalid_argument("unknown thrust law " + c.thrust_law);
  return t;
}

AnyVirtualControl<double> make_virtual_control(const ControllerConfig& c, double gravity) {
  const TranslationalGains<double> gains{c.c11, c.c12, c.c21, c.c22};
  AnyVirtualControl<double> v;
  if (c.virtual_control == "plain") {
    v.part = PlainVirtualControl<double>{gains};
  } else if (c.virtual_control == "saturated") {
    SaturatedVirtualControl<double> p;
    p.gains = gains;
    p.b0 = c.b0;
    p.saturation = c.saturation == "algebraic" ? SaturationKind::algebraic
                   : c.saturation == "arctan"  ? SaturationKind::arctan
                                               : SaturationKind::tanh;
    v.part = p;
  } else if (c.virtual_control == "dynamic") {
    DynamicVirtualControl<double> p;
    p.gains = gains;
    p.gravity = gravity;
    p.c0 = c.c0;
    p.D1 = c.D1;
    p.D2 = c.D2;
    p.K = c.K;
    p.repulsion = c.repulsion == "inverse" ? RepulsionProfile::inverse : RepulsionProfile::thesis;
    p.deflection = c.deflection == "none"         ? DeflectionProfile::none
                   : c.deflection == "thesis-raw" ? DeflectionProfile::thesis_raw
                                                  : DeflectionProfile::thesis;
    v.part = p;
  } else {
    throw std::invalid_argument("unknown virtual control " + c.virtual_control);
  }
  return v;
}

PvtolCascade make_pvtol_cascade(const ControllerConfig& c, const ModelConfig& m) {
  PvtolCascade k;
  k.virtual_control = make_virtual_control(c, c.gravity.value_or(m.gravity));
  k.thrust_law = make_thrust_law(c);
  k.attitude.gains = {c.d1, c.d2};
  k.gravity = c.gravity.value_or(m.gravity);
  k.epsilon = c.epsilon.value_or(m.epsilon);
  return k;
}

PvtolState<double> initial_cg_state(const Scenario& s) {
  const auto& v = s.initial_state.values;
  if (s.initial_state.coordinates == Coordinates::centre_of_gravity)
    return {v[0], v[1], v[2], v[3], v[4], v[5]};
  ControlPointState<double> p{v[0], v[1], v[2], v[3], v[4], v[5]};
  return to_centre_of_gravity(p, s.model.epsilon);
}

std::size_t TimeSeries::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw std::out_of_range("no column " + name);
}

std::vector<std::string> pvtol_columns(const ControllerConfig& c) {
  std::vector<std::string> cols = {
      "t",      "lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta",   "omega",    "x",
      "vx",     "y",        "vy",      "u1",       "u2",      "u1_bar",  "k1",       "k2",
      "k2_dot", "k2_ddot",  "zeta1",   "zeta2",    "psi_norm", "ad_x",   "ad_y",     "mu_norm"};
  if (c.virtual_control != "plain") cols.insert(cols.end(), {"ad_plain_x", "ad_plain_y"});
  if (c.virtual_control == "dynamic")
    cols.insert(cols.end(), {"delta_x", "delta_y", "delta_dot_x", "delta_dot_y"});
  return cols;
}

namespace {

/// The run of one statically typed cascade. run_scenario dispatches on the virtual control once,
/// so the closed loop's right-hand side has no per-stage dispatch for it (and the plain and
/// saturated parts carry no added-dynamics memory), which measured about 30% of a registry
/// controller evaluation.
template <class VirtualControl>
RunResult run_typed(const Scenario& s, bool record_series) {
  using Controller = CascadeController<double, VirtualControl, AnyThrustLaw<double>>;
  using Loop = PvtolClosedLoop<Controller>;
  const PvtolCascade any = make_pvtol_cascade(s.controller, s.model);
  Controller controller;
  controller.virtual_control = std::get<VirtualControl>(any.virtual_control.part);
  controller.thrust_law = any.thrust_law;
  controller.attitude = any.attitude;
  controller.gravity = any.gravity;
  controller.epsilon = any.epsilon;
  Loop loop{make_pvtol(s.model), controller};
  typename Loop::State x = loop.initial_state(initial_cg_state(s));

  RunResult r;
  if (record_series) r.series.columns = pvtol_columns(s.controller);
  constexpr bool cured = !std::is_same_v<VirtualControl, PlainVirtualControl<double>>;
  constexpr bool dynamic = std::is_same_v<VirtualControl, DynamicVirtualControl<double>>;
  const TranslationalGains<double> gains{s.controller.c11, s.controller.c12, s.controller.c21,
                                         s.controller.c22};
  MetricsAccumulator acc(s.simulation.settle_tolerance);
  auto& data = r.series.data;
  auto on_sample = [&](double t, const typename Loop::State& xs, const typename Loop::Output& out) {
    const PvtolState<double> cg = Loop::plant_state(xs);
    const ControlPointState<double> p = loop.control_point(xs);
    const double mu = Loop::mu_norm(p);
    acc.sample(t, mu, out.u1, out.u2, out.diag.psi_norm, p.theta);
    if (!record_series) return;
    const auto& d = out.diag;
    const double row[] = {t,      p.lambda_x, p.sigma_x, p.lambda_y, p.sigma_y,  p.theta,
                          p.omega, cg.x,      cg.vx,     cg.y,       cg.vy,      out.u1,
                          out.u2, d.u1_bar,   d.k1,      d.k2,       d.k2_dot,   d.k2_ddot,
                          d.zeta1, d.zeta2,   d.psi_norm, d.a_d.x(), d.a_d.y(),  mu};
    data.insert(data.end(), std::begin(row), std::end(row));
    if constexpr (cured) {
      const Vec2<double> a = gains.apply(Vec2<double>(p.lambda_x, p.lambda_y),
                                         Vec2<double>(p.sigma_x, p.sigma_y));
      data.insert(data.end(), {a.x(), a.y()});
    }
    if constexpr (dynamic) {
      const auto m = Loop::memory(xs).virtual_control;
      data.insert(data.end(), {m.delta.x(), m.delta.y(), m.delta_dot.x(), m.delta_dot.y()});
    }
  };
  auto on_step = [&](double, const typename Loop::State& xs, const typename Loop::Output& out) {
    acc.point(Loop::mu_norm(loop.control_point(xs)), out.u1, out.u2, out.diag.psi_norm);
  };
  r.report = simulate(loop, x, s.simulation.options, on_sample, on_step);
  const int c = Loop::cost_offset;
  r.metrics = acc.finish(x[c], x[c + 1], x[c + 2], r.report.status == RunStatus::ok);
  return r;
}

}  // namespace

RunResult run_scenario(const Scenario& s, bool record_series) {
  if (is_cascade6_run(s)) return run_cascade6(s, record_series);  // Chapter 5
  if (is_feedback_linearisation_run(s)) return run_feedback_linearisation(s, record_series);  // section 2.4
  if (s.model.type != "pvtol" || s.controller.type != "cascade")
    throw std::invalid_argument("no runner for model " + s.model.type + " with controller " +
                                s.controller.type);
  if (s.controller.virtual_control == "plain")
    return run_typed<PlainVirtualControl<double>>(s, record_series);
  if (s.controller.virtual_control == "saturated")
    return run_typed<SaturatedVirtualControl<double>>(s, record_series);
  return run_typed<DynamicVirtualControl<double>>(s, record_series);
}

}  // namespace vtolkit::app
