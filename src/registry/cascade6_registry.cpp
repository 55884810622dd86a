#include "registry/cascade6_registry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "aero/aero_config.hpp"
#include "registry/parameters.hpp"
#include "registry/vtol6_registry.hpp"
#include "vtolkit/control/dynamic_virtual_control6.hpp"
#include "vtolkit/sim/metrics.hpp"
#include "vtolkit/sim/simulate.hpp"
#include "vtolkit/sim/vtol6_cascade_closed_loop.hpp"

namespace vtolkit::app {
namespace {

TranslationalGains6<double> gains_of(const ControllerConfig& c) {
  TranslationalGains6<double> g;
  g.c1h = c.c11;
  g.c2h = c.c12;
  g.c1v = c.c21;
  g.c2v = c.c22;
  return g;
}

SaturationKind saturation_of(const std::string& s) {
  return s == "algebraic" ? SaturationKind::algebraic : s == "arctan" ? SaturationKind::arctan : SaturationKind::tanh;
}

template <class VC>
VC make_virtual6(const ControllerConfig& c, double gravity) {
  VC v;
  v.gains = gains_of(c);
  if constexpr (std::is_same_v<VC, SaturatedVirtualControl6<double>>) {
    v.b0 = c.b0;
    v.saturation = saturation_of(c.saturation);
  }
  if constexpr (std::is_same_v<VC, DynamicVirtualControl6<double>>) {
    v.gravity = gravity;
    v.c0 = c.c0;
    v.D1 = c.D1;
    v.D2 = c.D2;
    v.K = c.K;
    v.repulsion = c.repulsion == "inverse" ? RepulsionProfile::inverse : RepulsionProfile::thesis;
    v.deflect = c.deflection != "none";
  }
  return v;
}

/// The controller of a 6DOF cascade scenario (the model's parameters: exact knowledge).
template <class VC, class Att>
Cascade6Controller<double, VC, AnyThrustLaw<double>, Att> make_cascade6(const Scenario& s) {
  const ControllerConfig& cc = s.controller;
  const ControllerConfig::Cascade6& c6 = *cc.cascade6;
  const RigidBodyModelConfig& rb = *s.model.rigid_body;
  Cascade6Controller<double, VC, AnyThrustLaw<double>, Att> k;
  const double g = cc.gravity.value_or(s.model.gravity);
  k.vehicle.mass = rb.mass;
  k.vehicle.gravity = g;
  k.vehicle.Ixx = rb.Ixx;
  k.vehicle.Izz = rb.Izz;
  k.vehicle.eccentricity = rb.eccentricity;
  k.virtual_control = make_virtual6<VC>(cc, g);
  k.thrust_law = make_thrust_law(cc);
  k.attitude.d1 = cc.d1;
  k.attitude.d2 = cc.d2;
  k.yaw_damping = c6.yaw_damping;
  k.reference = make_reference(c6);
  return k;
}

template <class VC, class Att>
RunResult run_typed6(const Scenario& s, bool record_series) {
  using Controller = Cascade6Controller<double, VC, AnyThrustLaw<double>, Att>;
  using Loop = Vtol6CascadeClosedLoop<Controller, AppAeroVtol6>;
  Loop loop;
  loop.plant.params = make_vtol6_params(s.model);
  configure_aero(loop.plant, s.model.aero.get());  // the plant feels the drag, the controller does not
  loop.controller = make_cascade6<VC, Att>(s);
  Controller& k = loop.controller;
  const RigidBodyModelConfig& rb = *s.model.rigid_body;
  typename Loop::State x = loop.initial_state(initial_rigid_body_state(s));
  const double c = k.offset(), m = rb.mass, ixx = rb.Ixx;

  RunResult r;
  if (record_series) r.series.columns = cascade6_columns(s);
  MetricsAccumulator acc(s.simulation.settle_tolerance);
  auto tilt_of = [](const Mat3<double>& rot) { return std::acos(std::clamp(rot(2, 2), -1.0, 1.0)); };
  auto u2_of = [&](const typename Loop::Output& out) {
    return std::hypot(out.input.torque.x(), out.input.torque.y()) / ixx;
  };
  auto& data = r.series.data;
  auto on_sample = [&](double t, const typename Loop::State& xs, const typename Loop::Output& out) {
    const RigidBodyState<double> st = Loop::plant_state(xs);
    const Mat3<double> rot = rotation_matrix(st.attitude);
    const double tilt = tilt_of(rot);
    acc.sample(t, out.diag.mu_norm, out.input.thrust / m, u2_of(out), out.diag.psi_norm, tilt);
    if (!record_series) return;
    const auto& d = out.diag;
    append_rigid_body_row(data, t, st, rot, c);
    const double row[] = {out.input.thrust, out.Tx, out.Ty, out.input.torque.z(),
                          d.T_bar, d.k1, d.r3d.x(), d.r3d.y(), d.r3d.z(),
                          d.a_d.x(), d.a_d.y(), d.a_d.z(), d.psi_norm,
                          d.attitude.error_angle, d.attitude.zeta1, d.attitude.zeta2, d.attitude.lyapunov,
                          tilt, d.reference.p.x(), d.reference.p.y(), d.reference.p.z(), d.mu_norm};
    data.insert(data.end(), std::begin(row), std::end(row));
    if constexpr (std::is_same_v<VC, DynamicVirtualControl6<double>>) {
      const auto mem = Loop::memory(xs);
      for (int i = 0; i < 3; ++i) data.push_back(mem.delta[i]);
      for (int i = 0; i < 3; ++i) data.push_back(mem.delta_dot[i]);
    }
    if (loop.plant.aero_enabled) {
      const auto a = aero_row(loop.plant, st, rot);
      data.insert(data.end(), a.begin(), a.end());
    }
  };
  auto on_step = [&](double, const typename Loop::State&, const typename Loop::Output& out) {
    // `out` comes from the step check (compute with diagnostics)
    acc.point(out.diag.mu_norm, out.input.thrust / m, u2_of(out), out.diag.psi_norm);
  };
  r.report = simulate(loop, x, s.simulation.options, on_sample, on_step);
  const int o = Loop::cost_offset;
  r.metrics = acc.finish(x[o], x[o + 1], x[o + 2], r.report.status == RunStatus::ok);
  return r;
}

template <class VC, class Att>
Cascade6Evaluation evaluate_typed6(const Scenario& s, const RigidBodyState<double>& st,
                                   const DynamicMemory6<double>& memory, double t) {
  const auto k = make_cascade6<VC, Att>(s);
  typename VC::Memory m{};
  if constexpr (std::is_same_v<VC, DynamicVirtualControl6<double>>) m = memory;
  const auto o = k.compute(st, m, t);
  Cascade6Evaluation e;
  e.out.input = o.input;
  e.out.Tx = o.Tx;
  e.out.Ty = o.Ty;
  e.out.mu_norm = o.mu_norm;
  e.out.diag = o.diag;
  e.out.singular = o.singular;
  if constexpr (std::is_same_v<VC, DynamicVirtualControl6<double>>) {
    e.out.memory_rate = o.memory_rate;
    e.memory_size = DynamicMemory6<double>::size;
  }
  return e;
}

template <class VC>
Cascade6Evaluation evaluate_attitude(const Scenario& s, const RigidBodyState<double>& st,
                                     const DynamicMemory6<double>& memory, double t) {
  if (s.controller.cascade6->attitude_error == "angles")
    return evaluate_typed6<VC, EulerAttitudeBackstepping<double>>(s, st, memory, t);
  return evaluate_typed6<VC, SphereAttitudeBackstepping<double>>(s, st, memory, t);
}

template <class VC>
RunResult run_attitude(const Scenario& s, bool record_series) {
  if (s.controller.cascade6->attitude_error == "angles")
    return run_typed6<VC, EulerAttitudeBackstepping<double>>(s, record_series);
  return run_typed6<VC, SphereAttitudeBackstepping<double>>(s, record_series);
}

}  // namespace

bool is_cascade6_run(const Scenario& s) {
  return s.controller.type == "cascade" && is_rigid_body_model(s.model.type);
}

ReferenceTrajectory<double> make_reference(const ControllerConfig::Cascade6& c) {
  ReferenceTrajectory<double> r;
  r.kind = c.reference == "step" ? ReferenceKind::step : c.reference == "helix" ? ReferenceKind::helix : ReferenceKind::constant;
  r.p0 = Vec3<double>(c.position[0], c.position[1], c.position[2]);
  r.p1 = Vec3<double>(c.to[0], c.to[1], c.to[2]);
  r.t_step = c.time;
  r.centre = Vec3<double>(c.centre[0], c.centre[1], c.centre[2]);
  r.radius = c.radius;
  r.rate = c.rate;
  r.phase = c.phase;
  r.climb = c.climb;
  return r;
}

std::vector<std::string> cascade6_columns(const Scenario& s) {
  std::vector<std::string> cols = {
      "t",        "x",        "y",        "z",           "vx",          "vy",      "vz",
      "lambda_x", "lambda_y", "lambda_z", "sigma_x",     "sigma_y",     "sigma_z", "qw",
      "qx",       "qy",       "qz",       "roll",        "pitch",       "yaw",     "omega_x",
      "omega_y",  "omega_z",  "T_z",      "T_x",         "T_y",         "tau_z",   "T_bar",
      "k1",       "r3d_x",    "r3d_y",    "r3d_z",       "ad_x",        "ad_y",    "ad_z",
      "psi_norm", "error_angle", "zeta1", "zeta2",       "lyapunov",    "tilt",    "ref_x",
      "ref_y",    "ref_z",    "mu_norm"};
  if (s.controller.virtual_control == "dynamic")
    cols.insert(cols.end(), {"delta_x", "delta_y", "delta_z", "delta_dot_x", "delta_dot_y", "delta_dot_z"});
  if (s.model.aero && s.model.aero->enabled())
    for (const auto& a : aero_columns()) cols.push_back(a);
  return cols;
}

Cascade6Evaluation evaluate_cascade6(const Scenario& s, const RigidBodyState<double>& state,
                                     const DynamicMemory6<double>& memory, double t) {
  if (!is_cascade6_run(s) || !s.controller.cascade6 || !s.model.rigid_body)
    throw std::invalid_argument("not a 6DOF cascade scenario (controller.type cascade on model.type symmetric-vtol)");
  if (s.controller.virtual_control == "plain")
    return evaluate_attitude<PlainVirtualControl6<double>>(s, state, memory, t);
  if (s.controller.virtual_control == "saturated")
    return evaluate_attitude<SaturatedVirtualControl6<double>>(s, state, memory, t);
  return evaluate_attitude<DynamicVirtualControl6<double>>(s, state, memory, t);
}

RunResult run_cascade6(const Scenario& s, bool record_series) {
  if (!is_cascade6_run(s) || !s.controller.cascade6 || !s.model.rigid_body)
    throw std::invalid_argument("not a 6DOF cascade scenario");
  if (s.controller.virtual_control == "plain") return run_attitude<PlainVirtualControl6<double>>(s, record_series);
  if (s.controller.virtual_control == "saturated")
    return run_attitude<SaturatedVirtualControl6<double>>(s, record_series);
  return run_attitude<DynamicVirtualControl6<double>>(s, record_series);
}

}  // namespace vtolkit::app
