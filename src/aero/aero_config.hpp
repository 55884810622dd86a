// model.aero of the 6DOF scenarios: which normal-drag model the plant feels (none, the first-order
// model (2.55) on the cylinder's cross-flow CD(Re), or an RBF network from `vtolkit aero fit`), the
// air and the reference geometry, and a constant wind. The keys live in the parameter table
// (aero_param_specs(), appended to the vtol6 and symmetric-vtol components), so `vtolkit list`
// prints them and the scenario parser validates them.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "aero/rbf_fit.hpp"
#include "registry/parameters.hpp"
#include "vtolkit/aero/aero_vtol6.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/aero/normal_drag.hpp"

namespace vtolkit::app {

/// A coefficient model chosen at run time (the network is shared, not copied: 32 KB).
struct AnyAeroCoefficient {
  std::variant<aero::FirstOrderAeroModel<double>, std::shared_ptr<const AppRbfNetwork>> model;

  template <class T>
  T normal(const T& re, const T& s) const noexcept {
    if (const auto* f = std::get_if<0>(&model)) return f->normal(re, s);
    return (*std::get<1>(model)).normal(re, s);
  }
  aero::CoefficientJet<double> normal_jet(double re, double s,
                                          aero::JetOrder order = aero::JetOrder::second) const noexcept {
    if (const auto* f = std::get_if<0>(&model)) return f->normal_jet(re, s, order);
    return (*std::get<1>(model)).normal_jet(re, s, order);
  }
};

using AppAeroVtol6 = aero::AeroVtol6<double, AnyAeroCoefficient>;

struct AeroModelConfig {
  std::string type = "none";   ///< none | first-order | rbf
  std::string table = "fit-a"; ///< first-order: fit-a | fit-b of data/aero/cylinder_cross_flow_cd.csv
  std::string file;            ///< rbf: the model file (resolved against the scenario's directory)
  aero::NormalDragParams<double> drag{};
  std::array<double, 3> wind{};  ///< [m/s], inertial frame
  std::shared_ptr<const AppRbfNetwork> network;  ///< rbf: loaded and validated at parse time
  bool enabled() const noexcept { return type != "none"; }
};

/// The model.aero.* parameters (keys relative to the model section, e.g. "aero.type").
std::vector<ParamSpec> aero_param_specs();

/// Reports a bad value at a node and key; must not return (the scenario parser's fail).
using AeroFail = std::function<void(const YAML::Node&, const std::string&, const std::string&)>;

/// model.aero from the model section's validated entries (key -> node, keys "aero.*"); `source`
/// is the scenario file (relative model files are resolved against its directory). The RBF model
/// file is loaded here, so its errors are reported when the scenario is read.
AeroModelConfig parse_aero_config(const std::map<std::string, YAML::Node>& values,
                                  const std::string& source, const AeroFail& fail);

/// Configure a 6DOF plant's aerodynamics (config null or type none: off).
void configure_aero(AppAeroVtol6& plant, const AeroModelConfig* config);

/// CSV columns added to a 6DOF run with aerodynamics: airspeed |v - w|, Re (2.57), sin alpha (2.56),
/// CN, and the drag A (inertial frame, 2.49).
std::vector<std::string> aero_columns();

/// The values of aero_columns() at a state.
std::array<double, 7> aero_row(const AppAeroVtol6& plant, const RigidBodyState<double>& s,
                               const Mat3<double>& r);

}  // namespace vtolkit::app
