// Registration of full backstepping with dynamic extension (Chapter 7:
// include/vtolkit/control/full_backstepping6.hpp, docs/chapter7.md) on the symmetric vehicle. The
// drag model is the plant's model.aero (as aero-cascade's: aero_model plant | none, aero_model_scale,
// aero_model_file), the reference keys those of the Chapter 6 cascade (cascade_parts).
#include <string>
#include <vector>

#include "registry/cascade_parts.hpp"
#include "registry/controller_aero.hpp"
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/full_backstepping6.hpp"

namespace vtolkit::app {
namespace {

using namespace param;

template <class T>
auto make(const Scenario& s) {
  const ControllerConfig& cc = s.controller;
  const RigidBodyModelConfig& rb = *s.model.rigid_body;
  FullBackstepping6Controller<T, AeroCoefficientOf<T>> k;
  k.vehicle.mass = T(rb.mass);
  k.vehicle.gravity = T(cc.number("gravity"));
  k.vehicle.Ixx = T(rb.Ixx);
  k.vehicle.Izz = T(rb.Izz);
  k.vehicle.eccentricity = T(rb.eccentricity);
  for (int i = 0; i < 4; ++i) k.gains.k[std::size_t(i)] = T(cc.number("gains.k" + std::to_string(i + 1)));
  k.yaw_damping = T(cc.number("yaw_damping"));
  k.max_condition = T(cc.number("max_condition"));
  k.min_thrust = T(cc.number("min_thrust"));
  k.reference = cascade_parts::make_reference<T>(cc);
  set_controller_aero<T>(s, k.aero, k.wind);  // the plant's model.aero, aero_model*
  return k;
}

const std::vector<std::string>& columns() {
  static const std::vector<std::string> c = {"lyapunov", "z1_norm", "z2_norm", "z3_norm", "z4_norm",
                                             "T_ext",    "T_ext_dot", "T_ext_ddot", "condition",
                                             "model_drag_x", "model_drag_y", "model_drag_z"};
  return c;
}

template <class Out>
std::vector<double> diagnostics(const Out& o) {
  const auto& d = o.diag;
  return {d.lyapunov, d.z_norm[0], d.z_norm[1], d.z_norm[2], d.z_norm[3], d.thrust, d.thrust_rate,
          d.thrust_accel, d.condition, d.drag.x(), d.drag.y(), d.drag.z()};
}

void finalize(Scenario& sc, const std::vector<std::string>& given, const FailAt& fail) {
  cascade_parts::check_reference_keys(sc.controller, given, fail);
  check_controller_aero_keys(sc, given, fail);
}

}  // namespace

ControllerEntry full_backstepping_entry() {
  ControllerEntry e;
  e.name = "full-backstepping";
  e.summary =
      "Full backstepping with dynamic extension (Chapter 7): the control-point thrust T and its rate are "
      "controller states, T'' and the angular accelerations (wx', wy') enter lambda'''' at the same order "
      "through the decoupling matrix M = [r3 | (T I + dA/dr3) r1 | -(T I + dA/dr3) r2], four-step vector "
      "backstepping z1..z4 with V = sum 1/2 |z_i|^2, V' = -sum k_i |z_i|^2 on the model with the drag at "
      "the control point's airspeed; the drag's first and second time derivatives explicitly. T -> 0 "
      "(cond(M) > max_condition or T < min_thrust) is the run status singular.";
  e.thesis = "Ch. 7 (section 1.1: full backstepping with dynamic extension; derived: docs/chapter7.md)";
  e.plants = {"symmetric-vtol"};
  e.params = {positive("gains.k1", "1.0", "1/s", "step-1 gain k1 of (7.14)"),
              positive("gains.k2", "1.5", "1/s", "step-2 gain k2 of (7.14)"),
              positive("gains.k3", "2.0", "1/s", "step-3 gain k3 of (7.14)"),
              positive("gains.k4", "2.5", "1/s", "step-4 gain k4 of (7.14)"),
              positive("gravity", "model.gravity", "m/s^2", "g assumed by the controller"),
              nonnegative("yaw_damping", "0.02", "N m s", "k of tau_z = -k wz (2.45)"),
              num("max_condition", "3000", "-",
                  "the decoupling matrix's Frobenius condition number (columns 2, 3 over m g; 3 at hover "
                  "without drag) above which the law is singular", 3.0, false, 1e12),
              nonnegative("min_thrust", "0.001", "N", "the extension's thrust T below which the law is singular"),
              choice("aero_model", "plant", {"plant", "none"},
                     "the drag model of the law: the plant's model.aero | none (drag-free backstepping)"),
              num("aero_model_scale", "1", "-",
                  "factor on the controller's CN against the plant's (1: exact knowledge)", 0.0, false, 10.0),
              text("aero_model_file",
                   "an RBF model file (`vtolkit aero fit -o`; relative to the scenario file) whose CN the law "
                   "uses instead of the plant's (needs model.aero); empty: the plant's")};
  for (ParamSpec& p : cascade_parts::reference_params()) e.params.push_back(std::move(p));
  e.finalize = finalize;
  e.diagnostic_columns = [](const Scenario&) { return columns(); };
  e.run = [](const Scenario& s, bool record, const RowSink* sink) {
    return run_closed_loop<RigidBodyAppPlant>(s, make<double>(s), record,
                                              [](std::vector<double>& row, double, const auto&, const auto&, const auto& out) {
                                                const auto v = diagnostics(out);
                                                row.insert(row.end(), v.begin(), v.end());
                                              },
                                              sink);
  };
  e.make = [](const Scenario& s) {
    return make_instance<RigidBodyAppPlant>(s, make<double>(s), make<float>(s), columns(),
                                            [](const auto& o, const auto&, const auto&) { return diagnostics(o); },
                                            std::vector<std::string>{"T_ext", "T_ext_dot"});
  };
  return e;
}

}  // namespace vtolkit::app
