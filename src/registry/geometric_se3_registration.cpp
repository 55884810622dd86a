// Registration of the geometric SE(3) tracking baseline (include/vtolkit/control/geometric_se3.hpp;
// docs/baselines.md#se3) on the 6DOF models: the torque input of vtol6, and on symmetric-vtol the
// same torque realised by the lateral thrusts (Tx, Ty) = (-tau_y, tau_x) / l of (2.44).
#include <cmath>

#include "registry/cascade_parts.hpp"
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/geometric_se3.hpp"

namespace vtolkit::app {
namespace {

using namespace param;

// The paper's example vehicle and gains: m = 4.34 kg, J11 = 0.0820 kg m^2, kx = 16, kv = 5.6,
// kR = 8.81, kOmega = 2.54. The defaults scale them to the scenario's vehicle (kx, kv by m/4.34;
// kR, kOmega by Ixx/0.0820), which keeps the paper's closed-loop rates kx/m, kv/m, kR/J11, kOmega/J11.
constexpr double kPaperMass = 4.34, kPaperIxx = 0.0820;

template <class T>
GeometricSe3Controller<T> make(const Scenario& s) {
  const ControllerConfig& c = s.controller;
  const Vtol6Params<double> p = make_vtol6_params(s.model);
  GeometricSe3Controller<T> k;
  k.mass = T(p.mass);
  k.gravity = T(p.gravity);
  k.inertia = p.inertia.cast<T>();
  k.gains.kx = T(c.number("gains.kx"));
  k.gains.kv = T(c.number("gains.kv"));
  k.gains.kR = T(c.number("gains.kR"));
  k.gains.kOmega = T(c.number("gains.kOmega"));
  k.reference = cascade_parts::make_reference<T>(c);
  k.yaw = T(c.number("reference.yaw"));
  k.desired_rates = c.text("desired_rates") == "neglect" ? DesiredRates::neglect : DesiredRates::compute;
  return k;
}

const std::vector<std::string>& columns() {
  static const std::vector<std::string> c = {"psi_R", "e_R_x", "e_R_y", "e_R_z", "e_Omega_x", "e_Omega_y", "e_Omega_z"};
  return c;
}

std::vector<double> diagnostics(const GeometricSe3Output<double>& o) {
  const auto& e = o.errors;
  return {e.psi, e.e_R.x(), e.e_R.y(), e.e_R.z(), e.e_Omega.x(), e.e_Omega.y(), e.e_Omega.z()};
}

void finalize(Scenario& sc, const std::vector<std::string>& given, const FailAt& fail) {
  auto has = [&](const char* k) { return std::find(given.begin(), given.end(), k) != given.end(); };
  ControllerConfig& c = sc.controller;
  const Vtol6Params<double> p = make_vtol6_params(sc.model);
  if (!has("gains.kx")) c.values["gains.kx"].number = 16.0 * p.mass / kPaperMass;
  if (!has("gains.kv")) c.values["gains.kv"].number = 5.6 * p.mass / kPaperMass;
  if (!has("gains.kR")) c.values["gains.kR"].number = 8.81 * p.inertia.x() / kPaperIxx;
  if (!has("gains.kOmega")) c.values["gains.kOmega"].number = 2.54 * p.inertia.x() / kPaperIxx;
  // reference.yaw (the heading b1d) applies to every reference type; the rest must fit the type
  std::vector<std::string> path_keys;
  for (const auto& k : given)
    if (k != "reference.yaw") path_keys.push_back(k);
  cascade_parts::check_reference_keys(c, path_keys, fail);
}

}  // namespace

ControllerEntry geometric_se3_entry() {
  ControllerEntry e;
  e.name = "se3-geometric";
  e.summary =
      "Geometric tracking on SE(3) (Lee, Leok, McClamroch, CDC 2010; not from the thesis), z-up: "
      "Tz = Fd . R ez, Fd = -kx ex - kv ev + m g Ez + m xd'', Rd from rd3 = Fd/|Fd| and the heading "
      "b1d, tau = -kR eR - kOmega eOmega + Omega x J Omega - J (hat(Omega) R^T Rd Omega_d - R^T Rd "
      "Omega_d'). The CG follows the reference; the body force E tau of the coupling is not modelled "
      "(symmetric-vtol: tau is realised by Tx, Ty).";
  e.thesis = "none (a baseline; docs/baselines.md#se3 maps the paper's e3-down form to z up)";
  e.plants = {"vtol6", "symmetric-vtol"};
  e.params = {num("gains.kx", "16 m/4.34", "N/m", "position gain (the paper's 16 at m = 4.34 kg)", 0.0, true),
              num("gains.kv", "5.6 m/4.34", "N s/m", "velocity gain (the paper's 5.6 at m = 4.34 kg)", 0.0, true),
              num("gains.kR", "8.81 Ixx/0.0820", "N m", "attitude gain (the paper's 8.81 at J11 = 0.0820)", 0.0, true),
              num("gains.kOmega", "2.54 Ixx/0.0820", "N m s", "angular-rate gain (the paper's 2.54 at J11 = 0.0820)",
                  0.0, true),
              num("reference.yaw", "0", "rad", "heading b1d = (cos yaw, sin yaw, 0)"),
              choice("desired_rates", "compute", {"compute", "neglect"},
                     "Omega_d, Omega_d' from the reference's jerk and snap along the model | zero")};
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
                                            [](const auto& o, const auto&, const auto&) { return diagnostics(o); });
  };
  return e;
}

}  // namespace vtolkit::app
