// The one table of scenario sections, components and their parameters. The scenario parser
// validates against it and `vtolkit list` prints it, so documentation and validation agree.
#pragma once

#include <string>
#include <vector>

namespace vtolkit::app {

enum class ParamKind { number, integer, text, choice, boolean };

struct ParamSpec {
  std::string key;          ///< dotted key inside its section, e.g. "gains.c11"
  ParamKind kind = ParamKind::number;
  std::string default_text; ///< as printed by `vtolkit list`; empty = required
  std::string units;
  std::string meaning;
  std::vector<std::string> choices;  ///< for ParamKind::choice
  double min = -1e300;      ///< numeric range
  double max = 1e300;
  bool min_exclusive = false;
  bool required = false;
  /// Model types this key applies to (empty: every model the component applies to); a key given
  /// for another model is refused with a message that says which models it is for.
  std::vector<std::string> plants{};
  bool applies_to(const std::string& model) const {
    if (plants.empty()) return true;
    for (const auto& m : plants)
      if (m == model) return true;
    return false;
  }
};

struct ComponentSpec {
  std::string section;      ///< "model", "controller", "initial_state", "simulation", "scenario"
  std::string name;         ///< value of `type` selecting it ("" for sections without a type)
  std::string summary;
  std::string thesis;       ///< where in the thesis it comes from
  std::vector<ParamSpec> params;
  /// Model types it applies to (controllers, initial states); empty: every model.
  std::vector<std::string> models{};
  bool applies_to(const std::string& model) const {
    if (models.empty()) return true;
    for (const auto& m : models)
      if (m == model) return true;
    return false;
  }
  const ParamSpec* find(const std::string& key) const {
    for (const auto& p : params)
      if (p.key == key) return &p;
    return nullptr;
  }
};

/// Builders of parameter specs (used by the tables and the registrations).
namespace param {
ParamSpec num(std::string key, std::string def, std::string units, std::string meaning,
              double min = -1e300, bool min_exclusive = false, double max = 1e300);
ParamSpec positive(std::string key, std::string def, std::string units, std::string meaning);
ParamSpec nonnegative(std::string key, std::string def, std::string units, std::string meaning);
ParamSpec choice(std::string key, std::string def, std::vector<std::string> choices, std::string meaning);
ParamSpec text(std::string key, std::string meaning);
/// The same spec restricted to some model types.
ParamSpec only_for(ParamSpec p, std::vector<std::string> plants);
}  // namespace param

/// Every component known to the registry, in the order `vtolkit list` prints them: the model,
/// initial-state and simulation sections of this table, and one component per registered
/// controller (registry.hpp) generated from its entry.
const std::vector<ComponentSpec>& component_specs();

/// The component of `section` named `name` (nullptr if none).
const ComponentSpec* find_component(const std::string& section, const std::string& name);

/// Names of the components of a section (for "expected one of" messages); with `model`, only
/// those that apply to that model type.
std::vector<std::string> component_names(const std::string& section);
std::vector<std::string> component_names(const std::string& section, const std::string& model);

/// The component of a section without a `type` key (initial_state) that applies to `model`.
const ComponentSpec* find_component_for_model(const std::string& section, const std::string& model);

/// Model types with a rigid-body (6DOF) state: vtol6 and symmetric-vtol.
bool is_rigid_body_model(const std::string& model_type);

}  // namespace vtolkit::app
