// Registration of filter-based backstepping (Chapter 7: include/vtolkit/control/filter_backstepping.hpp,
// docs/chapter7_filter.md) on the symmetric vehicle. The references are Chapter 6's
// (cascade_parts::reference_params); the controller's drag model is the plant's model.aero without
// its CN error (exact knowledge of the nominal model), or none, times aero_model_scale.
#include <algorithm>
#include <string>
#include <vector>

#include "aero/aero_config.hpp"
#include "registry/cascade_parts.hpp"
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/filter_backstepping.hpp"

namespace vtolkit::app {
namespace {

using namespace param;

template <class T>
auto make(const Scenario& s) {
  using Coefficient = AeroCoefficientOf<T>;
  const ControllerConfig& c = s.controller;
  const RigidBodyModelConfig& rb = *s.model.rigid_body;
  FilterBacksteppingController<T, Coefficient> k;
  const double g = c.number("gravity");
  k.vehicle.mass = T(rb.mass);
  k.vehicle.gravity = T(g);
  k.vehicle.Ixx = T(rb.Ixx);
  k.vehicle.Izz = T(rb.Izz);
  k.vehicle.eccentricity = T(rb.eccentricity);
  k.gains.c1h = T(c.number("gains.c11"));
  k.gains.c2h = T(c.number("gains.c12"));
  k.gains.c1v = T(c.number("gains.c21"));
  k.gains.c2v = T(c.number("gains.c22"));
  k.k1 = T(c.number("gains.k1"));
  k.k2 = T(c.number("gains.k2"));
  k.omega_n = T(c.number("filter.omega_n"));
  k.zeta = T(c.number("filter.zeta"));
  k.yaw_damping = T(c.number("yaw_damping"));
  k.min_thrust = T(c.number("singular_thrust") * rb.mass * g);
  k.reference = cascade_parts::make_reference<T>(c);
  AppAeroVtol6 plant;  // the plant's model.aero, configured by the plant's code; its cn_error is not copied
  configure_aero(plant, s.model.aero.get());
  k.aero_enabled = plant.aero_enabled && c.text("aero_model") == "plant";
  const aero::NormalDragParams<double>& d = plant.drag;
  k.drag = {T(d.density), T(d.viscosity), T(d.reference_area), T(d.reference_length), T(d.smoothing_speed), d.reynolds};
  k.coefficient = Coefficient{controller_aero_coefficient(plant.coefficient, "", c.number("aero_model_scale"))};
  k.wind = plant.wind.template cast<T>();
  return k;
}

const std::vector<std::string>& columns() {
  static const std::vector<std::string> c = {"lyapunov_compensated", "filter_error", "T_bar",      "T_bar_dot",
                                             "compensated_error",    "xi_norm",      "z_norm",     "ud_x",
                                             "ud_y",                 "ud_z",         "model_drag_x", "model_drag_y",
                                             "model_drag_z"};
  return c;
}

const std::vector<std::string>& memory_names() {
  static const std::vector<std::string> n = {"q_x",   "q_y",   "q_z",   "q_dot_x", "q_dot_y", "q_dot_z", "xi1_x",
                                             "xi1_y", "xi1_z", "xi2_x", "xi2_y",   "xi2_z",   "T_bar", "T_bar_dot"};
  return n;
}

template <class Out, class Mem>
std::vector<double> diagnostics(const Out& out, const Mem& mem) {
  const auto& d = out.diag;
  return {d.lyapunov, d.filter_error, mem.thrust, mem.thrust_dot, d.compensated_error, d.xi_norm, d.z_norm,
          d.u_d.x(),  d.u_d.y(),      d.u_d.z(),  d.drag.x(),     d.drag.y(),          d.drag.z()};
}

}  // namespace

ControllerEntry filter_backstepping_entry() {
  ControllerEntry e;
  e.name = "filter-backstepping";
  e.summary =
      "Filter-based backstepping on the 6DOF symmetric vehicle with the normal drag (Chapter 7): the desired "
      "thrust vector u_d = m(lambda_r'' - C1 e - C2 e' + g Ez) - A(v - wind, r3) at the actual axis (the drag "
      "model at order zero only), a second-order command filter (omega_n, zeta) whose outputs replace u_d' "
      "and u_d'', an inner backstep on the thrust vector T_bar r3 with T_bar, T_bar' as controller states, and "
      "a compensating filter driven by the filter error, so that the compensated errors obey a strict "
      "Lyapunov function (docs/chapter7_filter.md).";
  e.thesis = "Ch. 7 (section 1.1: the filter-based alternative to full backstepping; derived: docs/chapter7_filter.md)";
  e.plants = {"symmetric-vtol"};
  e.params = {positive("gains.c11", "1.0", "1/s^2", "horizontal position gain C1 of u_d (7f.3)"),
              positive("gains.c12", "2.0", "1/s", "horizontal velocity gain C2 of u_d (7f.3)"),
              positive("gains.c21", "1.0", "1/s^2", "vertical position gain C1 of u_d (7f.3)"),
              positive("gains.c22", "2.0", "1/s", "vertical velocity gain C2 of u_d (7f.3)"),
              positive("gains.k1", "16", "1/s^2", "inner loop stiffness K1 of z'' = -K1 z - K2 z' (7f.6)"),
              positive("gains.k2", "8", "1/s", "inner loop damping K2 (7f.6)"),
              positive("filter.omega_n", "20", "rad/s", "command filter bandwidth omega_n (7f.4)"),
              positive("filter.zeta", "1.0", "-", "command filter damping zeta (7f.4)"),
              num("singular_thrust", "0.001", "-",
                  "|T_bar| below this fraction of m g is reported as the singular status (T_bar = 0 is the "
                  "dynamic extension's singularity, (7f.6))", 0.0, true, 0.5),
              positive("gravity", "model.gravity", "m/s^2", "g assumed by the controller"),
              nonnegative("yaw_damping", "0.02", "N m s", "k of tau_z = -k wz (2.45)"),
              choice("aero_model", "plant", {"plant", "none"},
                     "the drag model in u_d: the plant's model.aero without its cn_error | none"),
              num("aero_model_scale", "1", "-",
                  "factor on the controller's CN against the plant's nominal one (1: exact knowledge)", 0.0, false,
                  10.0)};
  for (ParamSpec& p : cascade_parts::reference_params()) e.params.push_back(std::move(p));
  e.finalize = [](Scenario& sc, const std::vector<std::string>& given, const FailAt& fail) {
    cascade_parts::check_reference_keys(sc.controller, given, fail);
    if (!sc.model.aero && std::find(given.begin(), given.end(), "aero_model_scale") != given.end())
      fail("aero_model_scale", "needs a model.aero (it scales the controller's copy of the plant's CN)");
  };
  e.diagnostic_columns = [](const Scenario&) { return columns(); };
  using Reduce = RunQuantitySpec::Reduce;
  e.run_quantities = {{"filter_error_max", "N", "max over the sampled rows of |q - u_d|", "filter_error", Reduce::max},
                      {"filter_error_mean", "N", "mean over the sampled rows of |q - u_d|", "filter_error", Reduce::mean}};
  e.run = [](const Scenario& s, bool record, const RowSink* sink) {
    return run_closed_loop<RigidBodyAppPlant>(
        s, make<double>(s), record,
        [](std::vector<double>& row, double, const auto& loop, const auto& xs, const auto& out) {
          const std::vector<double> v = diagnostics(out, loop.memory(xs));
          row.insert(row.end(), v.begin(), v.end());
        },
        sink);
  };
  e.make = [](const Scenario& s) {
    return make_instance<RigidBodyAppPlant>(
        s, make<double>(s), make<float>(s), columns(),
        [](const auto& out, const auto& mem, const auto&) { return diagnostics(out, mem); }, memory_names());
  };
  return e;
}

}  // namespace vtolkit::app
