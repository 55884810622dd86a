// aero-cascade on model.type pvtol (Chapter 6, the planar cylindrical vehicle:
// include/vtolkit/control/aero_cascade_pvtol_controller.hpp, docs/chapter6.md sections 11-12): the
// PVTOL cascade's keys and parts (cascade_parts.hpp) with the drag of the plant's model.aero in the
// outer loop, and the tracking mode (position of lambda_r = int v_r, or velocity v_r only).
// aero_cascade_registration.cpp declares the entry and dispatches here by model type.
#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include <boost/mp11/algorithm.hpp>
#include <boost/mp11/list.hpp>

#include "aero/aero_config.hpp"
#include "registry/cascade_parts.hpp"
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/aero_cascade_pvtol_controller.hpp"

namespace vtolkit::app {
namespace {

namespace mp = boost::mp11;
using namespace cascade_parts;

template <class VC>
auto make_controller(const Scenario& s) {
  using T = scalar_of_t<VC>;
  using Coefficient = AeroCoefficientOf<T>;
  const ControllerConfig& c = s.controller;
  AeroCascadePvtolController<T, VC, AnyThrustLaw<T>, Coefficient> k;
  const double g = controller_gravity(s);
  k.virtual_control = make_virtual2<VC>(c, g);
  k.thrust_law = make_thrust_law<T>(c);
  k.attitude.gains = {T(c.number("gains.d1")), T(c.number("gains.d2"))};
  k.gravity = T(g);
  k.epsilon = T(c.number("epsilon"));
  const PvtolAppPlant plant = make_pvtol_plant(s);  // the drag model: the plant's (exact knowledge)
  k.aero.enabled = plant.aero_enabled && c.text("aero_model") == "plant";
  k.aero.mass = T(plant.mass);
  const aero::NormalDragParams<double>& d = plant.drag;
  k.aero.drag = {T(d.density), T(d.viscosity), T(d.reference_area), T(d.reference_length), T(d.smoothing_speed),
                 d.reynolds};
  k.aero.coefficient =  // the plant's model (or an RBF file's) times aero_model_scale, as on 6DOF
      Coefficient{controller_aero_coefficient(plant.coefficient, c.text("aero_model_file"), c.number("aero_model_scale"))};
  k.wind = plant.wind.template cast<T>();
  k.method = c.text("inversion") == "approximate" ? AeroInversionMethod::approximate : AeroInversionMethod::numerical;
  k.passes = int(c.number("passes"));
  k.newton.max_iterations = int(c.number("max_iterations"));
  k.newton.gravity = T(g);
  k.tracking = c.text("tracking") == "velocity" ? PlanarTracking::velocity : PlanarTracking::position;
  k.reference.from = Vec2<T>(T(c.number("reference_velocity.x")), T(c.number("reference_velocity.y")));
  k.reference.to = Vec2<T>(T(c.number("reference_velocity_to.x")), T(c.number("reference_velocity_to.y")));
  k.reference.start = T(c.number("reference_velocity_time"));
  k.reference.duration = T(c.number("reference_velocity_ramp"));
  return k;
}

template <class Out, class Mem, class VC>
void diagnostics(std::vector<double>& row, const VC& vc, const Out& out, const Mem& mem, const ControlPointState<double>& p) {
  diag2(row, vc, out, mem, p);
  const double v[] = {out.inversion_status == AeroInversionStatus::converged ? 1.0 : 0.0,
                      double(out.inversion_iterations), out.inversion_residual, out.drag.x(), out.drag.y(),
                      out.velocity_error.x(), out.velocity_error.y()};
  row.insert(row.end(), std::begin(v), std::end(v));
}

}  // namespace

std::vector<std::string> aero_cascade_pvtol_columns(const Scenario& s) {
  std::vector<std::string> cols = columns2(s);
  cols.insert(cols.end(), {"inversion_converged", "inversion_iterations", "inversion_residual", "model_drag_x",
                           "model_drag_y", "velocity_error_x", "velocity_error_y"});
  return cols;
}

RunResult run_aero_cascade_pvtol(const Scenario& s, bool record, const RowSink* sink) {
  return mp::mp_with_index<3>(virtual_index(s), [&](auto i) {
    using VC = mp::mp_at_c<VirtualControls2<double>, i>;
    const auto k = make_controller<VC>(s);
    return run_closed_loop<PvtolAppPlant>(s, k, record, [](std::vector<double>& row, double, const auto& loop,
                                                            const auto& xs, const auto& out) {
      diagnostics(row, loop.controller.virtual_control, out, loop.memory(xs), loop.plant.control_point(loop.kinematics(xs)));
    }, sink);
  });
}

std::unique_ptr<ControllerInstance> make_aero_cascade_pvtol(const Scenario& s) {
  return mp::mp_with_index<3>(virtual_index(s), [&](auto i) {
    using VC = mp::mp_at_c<VirtualControls2<double>, i>;
    using VCf = mp::mp_at_c<VirtualControls2<float>, i>;
    const auto k = make_controller<VC>(s);
    return make_instance<PvtolAppPlant>(s, k, make_controller<VCf>(s), aero_cascade_pvtol_columns(s),
                                        [k](const auto& out, const auto& mem, const PvtolKinematics<double>& kin) {
                                          std::vector<double> row;
                                          diagnostics(row, k.virtual_control, out, mem,
                                                      to_control_point(kin.cg, k.epsilon, kin.c, kin.s));
                                          return row;
                                        },
                                        memory_names2(s));
  });
}

std::vector<ParamSpec> aero_cascade_pvtol_params() {
  using namespace param;
  const std::vector<std::string> k2d = {"pvtol"};
  return {
      only_for(choice("tracking", "position", {"position", "velocity"},
                      "pvtol: track lambda_r(t) = int_0^t v_r (virtual control on the errors + lambda_r'') | "
                      "track v_r only, a_d = v_r' - C2 (sigma - v_r) (plain virtual control; the c11, c21 "
                      "gains unused; docs/chapter6.md section 12)"),
               k2d),
      only_for(num("reference_velocity.x", "0", "m/s", "pvtol: reference velocity v_r, horizontal, until the blend"), k2d),
      only_for(num("reference_velocity.y", "0", "m/s", "pvtol: reference velocity v_r, vertical, until the blend"), k2d),
      only_for(num("reference_velocity_to.x", "reference_velocity.x", "m/s",
                   "pvtol: v_r after the blend (default: no change)"),
               k2d),
      only_for(num("reference_velocity_to.y", "reference_velocity.y", "m/s",
                   "pvtol: v_r after the blend (default: no change)"),
               k2d),
      only_for(nonnegative("reference_velocity_time", "0", "s", "pvtol: start of the C3 (septic) blend of v_r"), k2d),
      only_for(positive("reference_velocity_ramp", "1.0", "s", "pvtol: duration of the blend"), k2d)};
}

void aero_cascade_pvtol_finalize(Scenario& sc, const std::vector<std::string>& given,
                                 const FailAt& fail) {
  auto has = [&](const std::string& k) { return std::find(given.begin(), given.end(), k) != given.end(); };
  ControllerConfig& c = sc.controller;
  for (const char* axis : {"x", "y"}) {
    const std::string to = std::string("reference_velocity_to.") + axis;
    if (!has(to)) c.values[to].number = c.number(std::string("reference_velocity.") + axis);
  }
  if (c.text("tracking") == "velocity") {
    if (c.text("virtual_control") != "plain")
      fail("virtual_control", "velocity tracking has its own virtual control a_d = v_r' - C2 (sigma - v_r): expected plain");
    for (const char* k : {"gains.c11", "gains.c21"})
      if (has(k)) fail(k, "has no effect with tracking: velocity (a_d = v_r' - C2 (sigma - v_r))");
  }
}

}  // namespace vtolkit::app
