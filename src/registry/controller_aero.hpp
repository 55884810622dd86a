// A controller's copy of the plant's drag model (aero-cascade on the 6DOF vehicle,
// full-backstepping): its keys aero_model (plant | none), aero_model_scale and aero_model_file, checked
// at load and turned into the controller's AeroInversionModel and wind. One definition for both.
#pragma once

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "aero/aero_config.hpp"
#include "aero/aero_model_file.hpp"
#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/control/aero_thrust_inversion.hpp"

namespace vtolkit::app {

/// Refuses aero_model_scale and aero_model_file without a model.aero; resolves the file against the
/// scenario's directory (once: campaigns copy the scenario) and checks that it loads.
inline void check_controller_aero_keys(Scenario& sc, const std::vector<std::string>& given, const FailAt& fail) {
  if (!sc.model.aero && std::find(given.begin(), given.end(), "aero_model_scale") != given.end())
    fail("aero_model_scale", "needs a model.aero (it scales the controller's copy of the plant's CN)");
  const std::string file = sc.controller.text("aero_model_file");
  if (file.empty()) return;
  if (!sc.model.aero) fail("aero_model_file", "needs a model.aero (the file replaces the plant's coefficient model)");
  namespace fs = std::filesystem;
  fs::path p(file);
  std::error_code ec;
  if (p.is_relative() && fs::is_regular_file(sc.source, ec)) p = fs::path(sc.source).parent_path() / p;
  if (!fs::is_regular_file(p, ec)) fail("aero_model_file", "cannot open the aero model file " + p.string());
  try {
    (void)load_rbf_model_file(p.string());
  } catch (const std::exception& err) {
    fail("aero_model_file", err.what());
  }
  sc.controller.values["aero_model_file"].text = p.string();
}

/// The controller's drag model and wind from the plant's model.aero (configured by the plant's own
/// code), with the controller's aero_model, aero_model_scale and aero_model_file. Mass: the vehicle's.
template <class T>
void set_controller_aero(const Scenario& s, AeroInversionModel<T, AeroCoefficientOf<T>>& aero, Vec3<T>& wind) {
  const ControllerConfig& cc = s.controller;
  AppAeroVtol6 plant;
  configure_aero(plant, s.model.aero.get());
  aero.enabled = plant.aero_enabled && cc.text("aero_model") == "plant";
  aero.mass = T(s.model.rigid_body->mass);
  const aero::NormalDragParams<double>& d = plant.drag;
  aero.drag = {T(d.density), T(d.viscosity), T(d.reference_area), T(d.reference_length), T(d.smoothing_speed),
               d.reynolds};
  aero.coefficient = AeroCoefficientOf<T>{
      controller_aero_coefficient(plant.coefficient, cc.text("aero_model_file"), cc.number("aero_model_scale"))};
  wind = plant.wind.template cast<T>();
}

}  // namespace vtolkit::app
