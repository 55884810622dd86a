#include "scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "aero/aero_config.hpp"
#include "registry/parameters.hpp"
#include "registry/registry.hpp"
#include "scenario/yaml_input.hpp"
#include "vtolkit/math/rotation.hpp"

namespace vtolkit::app {
namespace {

constexpr const char* kOverrideSource = "<command line --set>";
/// Largest value of an integer key (below 2^53, so exact as a double and as std::size_t).
constexpr double kMaxInteger = 9.0e15;
/// Most output samples of one run (rows of the CSV, held in memory until written: a 6DOF run has
/// 32 columns, a few more with model.aero; 1e6 rows of 40 columns are 320 MB of doubles).
constexpr double kMaxOutputRows = 1.0e6;

/// A flattened scalar entry: dotted key, node, and whether it came from --set.
struct Entry {
  std::string key;
  YAML::Node node;
};

class Parser {
 public:
  Parser(std::string source, std::vector<Override> overridden)
      : source_(std::move(source)), overridden_(std::move(overridden)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const {
    if (const Override* o = overriding(key)) {
      if (o->origin_file.empty()) throw ConfigError(kOverrideSource, 1, 1, key, message);
      throw ConfigError(o->origin_file, o->origin_line, o->origin_column, key, message);
    }
    int line = 1, col = 1;
    if (node.IsDefined()) {
      const YAML::Mark m = node.Mark();
      if (m.line >= 0) {
        line = m.line + 1;
        col = m.column + 1;
      } else {
        // a node with no position in the file was made by an override below `key` (--set
        // nosuch.key=1 creates the section "nosuch"): name that override
        for (const auto& o : overridden_)
          if (o.path.rfind(key + ".", 0) == 0) {
            if (o.origin_file.empty()) throw ConfigError(kOverrideSource, 1, 1, o.path, message);
            throw ConfigError(o.origin_file, o.origin_line, o.origin_column, o.path, message);
          }
      }
    }
    throw ConfigError(source_, line, col, key, message);
  }

  /// The last override that set `key` (or a section containing it), if any.
  const Override* overriding(const std::string& key) const {
    const Override* found = nullptr;
    for (const auto& o : overridden_)
      if (key == o.path || key.rfind(o.path + ".", 0) == 0) found = &o;
    return found;
  }

  /// Flatten a mapping into dotted scalar keys (nested mappings become "a.b").
  void flatten(const YAML::Node& map, const std::string& prefix, const std::string& section_key,
               std::vector<Entry>& out) const {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      const std::string dotted = prefix.empty() ? k : prefix + "." + k;
      const std::string full = section_key.empty() ? dotted : section_key + "." + dotted;
      if (it->second.IsMap()) {
        flatten(it->second, dotted, section_key, out);
      } else if (it->second.IsScalar() || it->second.IsNull()) {
        out.push_back({dotted, it->second});
        key_nodes_[full] = it->first;
      } else {
        fail(it->second, full, "expected a scalar value, got a sequence");
      }
      key_nodes_[full] = it->first;
    }
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
  }

  /// Validate the entries of a section against a component; returns key -> node.
  std::map<std::string, YAML::Node> validate(const YAML::Node& section, const std::string& name,
                                             const ComponentSpec& spec,
                                             const std::set<std::string>& ignore = {},
                                             const std::string& model = "") const {
    std::vector<Entry> entries;
    flatten(section, "", name, entries);
    std::map<std::string, YAML::Node> values;
    std::vector<std::string> allowed;
    for (const auto& p : spec.params)
      if (model.empty() || p.applies_to(model)) allowed.push_back(p.key);
    for (const auto& e : entries) {
      const std::string full = name + "." + e.key;
      if (ignore.count(e.key)) continue;
      const ParamSpec* p = spec.find(e.key);
      if (!p) {
        const YAML::Node at = key_nodes_.count(full) ? key_nodes_.at(full) : e.node;
        fail(at, full,
             "unknown key" + std::string(spec.name.empty() ? "" : " for " + spec.section + " type '" + spec.name + "'") +
                 "; expected one of: " + join(allowed));
      }
      if (!model.empty() && !p->applies_to(model)) {
        const YAML::Node at = key_nodes_.count(full) ? key_nodes_.at(full) : e.node;
        fail(at, full, "applies to model.type " + join(p->plants) + " only, not " + model);
      }
      check_value(e.node, full, *p);
      values[e.key] = e.node;
    }
    for (const auto& p : spec.params)
      if (p.required && (model.empty() || p.applies_to(model)) && !values.count(p.key))
        fail(section, name + "." + p.key, "missing required field (" + p.meaning + ")");
    return values;
  }

  void check_value(const YAML::Node& node, const std::string& key, const ParamSpec& p) const {
    if (node.IsNull()) fail(node, key, "missing value; expected " + expected(p));
    const std::string raw = node.Scalar();
    switch (p.kind) {
      case ParamKind::number:
      case ParamKind::integer: {
        double v = 0;
        if (!YAML::convert<double>::decode(node, v))
          fail(node, key, "expected " + expected(p) + ", got \"" + raw + "\"");
        if (!std::isfinite(v)) fail(node, key, "expected a finite number, got " + raw);
        if (p.kind == ParamKind::integer && std::floor(v) != v)
          fail(node, key, "expected an integer, got " + raw);
        if (p.kind == ParamKind::integer && v > kMaxInteger)
          fail(node, key, "expected an integer <= 9e15 (the limit of integer keys), got " + raw);
        const bool below = p.min_exclusive ? !(v > p.min) : !(v >= p.min);
        if (below || v > p.max) {
          std::ostringstream o;  // the table's default bounds (+-1e300) are not printed by expected()
          if (v > p.max && p.max >= 1e299) o << " (the limit is " << p.max << ")";
          if (below && p.min <= -1e299) o << " (the limit is " << p.min << ")";
          fail(node, key, "expected " + expected(p) + ", got " + raw + o.str());
        }
        break;
      }
      case ParamKind::choice: {
        bool ok = false;
        for (const auto& c : p.choices) ok = ok || c == raw;
        if (!ok) fail(node, key, "unknown value \"" + raw + "\"; expected one of: " + join(p.choices));
        break;
      }
      case ParamKind::boolean: {
        bool b = false;
        if (!YAML::convert<bool>::decode(node, b)) fail(node, key, "expected true or false, got " + raw);
        break;
      }
      case ParamKind::text:
        break;
    }
  }

  static std::string expected(const ParamSpec& p) {
    switch (p.kind) {
      case ParamKind::number:
      case ParamKind::integer: {
        std::string s = p.kind == ParamKind::integer ? "an integer" : "a number";
        if (p.min > -1e299) {
          std::ostringstream o;
          o << (p.min_exclusive ? " > " : " >= ") << p.min;
          s += o.str();
        }
        if (p.max < 1e299) {
          std::ostringstream o;
          o << " and <= " << p.max;
          s += o.str();
        }
        return s;
      }
      case ParamKind::choice: return "one of: " + join(p.choices);
      case ParamKind::boolean: return "true or false";
      case ParamKind::text: return "text";
    }
    return "?";
  }

  static double number(const std::map<std::string, YAML::Node>& v, const std::string& key,
                       double def) {
    auto it = v.find(key);
    return it == v.end() ? def : it->second.as<double>();
  }
  static std::string str(const std::map<std::string, YAML::Node>& v, const std::string& key,
                         const std::string& def) {
    auto it = v.find(key);
    return it == v.end() ? def : it->second.Scalar();
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<Override> overridden_;
  mutable std::map<std::string, YAML::Node> key_nodes_;
};

using NumberSetter = void (*)(Scenario&, double);

struct NumericKey {
  const char* key;
  NumberSetter set;
};

/// One component of model.aero's wind (no-op without an aerodynamic model: the parse assigns the
/// wind itself, and set_scenario_number refuses the key then).
void set_wind(Scenario& s, int i, double v) {
  if (!s.model.aero) return;
  auto a = std::make_shared<AeroModelConfig>(*s.model.aero);
  a->wind[static_cast<std::size_t>(i)] = v;
  s.model.aero = std::move(a);
}

/// One parameter of model.aero's CN error (7f.1), as set_wind.
void set_cn_error(Scenario& s, double aero::CoefficientError<double>::*field, double v) {
  if (!s.model.aero) return;
  auto a = std::make_shared<AeroModelConfig>(*s.model.aero);
  a->cn_error.*field = v;
  s.model.aero = std::move(a);
}

/// One number of model.aero's gust or turbulence (docs/wind.md), as set_wind.
template <class Assign>
void set_aero(Scenario& s, Assign assign) {
  if (!s.model.aero) return;
  auto a = std::make_shared<AeroModelConfig>(*s.model.aero);
  assign(*a);
  s.model.aero = std::move(a);
}

const std::vector<NumericKey>& numeric_keys() {
  using RbState = RigidBodyInitialState;
  struct Rb {
    /// The 6DOF parameters (created if absent: the model parse assigns them before it builds
    /// rigid_body from the same values).
    static RigidBodyModelConfig& model(Scenario& s) {
      if (!s.model.rigid_body) s.model.rigid_body.emplace();
      return *s.model.rigid_body;
    }
    /// A 6DOF initial-state entry, or (pvtol_index >= 0) the PVTOL's values[pvtol_index].
    static void state(Scenario& s, int pvtol_index, std::array<double, 3> RbState::*field, int i,
                      double v) {
      if (s.initial_state.rigid_body) ((*s.initial_state.rigid_body).*field)[i] = v;
      else if (pvtol_index >= 0) s.initial_state.values[pvtol_index] = v;
    }
    /// One raw quaternion component (a campaign normalises q once all its keys are set).
    static void quaternion(Scenario& s, int i, double v) {
      if (s.initial_state.rigid_body) s.initial_state.rigid_body->quaternion[i] = v;
    }
  };
  static const std::vector<NumericKey> keys = {
      {"model.gravity", [](Scenario& s, double v) { s.model.gravity = v; }},
      {"model.epsilon", [](Scenario& s, double v) { s.model.epsilon = v; }},
      // 6DOF models (vtol6, symmetric-vtol): the rigid-body parameters; symmetric-vtol has no
      // inertia.yy (Iyy = Ixx, kept so by inertia.xx)
      {"model.mass", [](Scenario& s, double v) {
         if (s.model.type == "pvtol") s.model.mass = v;  // the drag's A/m (docs/chapter6.md section 11)
         else Rb::model(s).mass = v;
       }},
      {"model.inertia.xx",
       [](Scenario& s, double v) {
         Rb::model(s).Ixx = v;
         if (s.model.type == "symmetric-vtol") Rb::model(s).Iyy = v;
       }},
      {"model.inertia.yy", [](Scenario& s, double v) { Rb::model(s).Iyy = v; }},
      {"model.inertia.zz", [](Scenario& s, double v) { Rb::model(s).Izz = v; }},
      {"model.eccentricity", [](Scenario& s, double v) { Rb::model(s).eccentricity = v; }},
      // the plant's parameter error (docs/realism.md#plant-error): the plant's only
      {"model.plant_error.mass", [](Scenario& s, double v) { Rb::model(s).plant_error.mass = v; }},
      {"model.plant_error.inertia", [](Scenario& s, double v) { Rb::model(s).plant_error.inertia = v; }},
      {"model.plant_error.lever", [](Scenario& s, double v) { Rb::model(s).plant_error.lever = v; }},
      // initial state: names shared by the PVTOL (values[]) and the 6DOF models (rigid_body),
      // set on the one the scenario has; then the 6DOF-only and the PVTOL-only names
      {"initial_state.lambda_x", [](Scenario& s, double v) { Rb::state(s, 0, &RbState::position, 0, v); }},
      {"initial_state.sigma_x", [](Scenario& s, double v) { Rb::state(s, 1, &RbState::velocity, 0, v); }},
      {"initial_state.lambda_y", [](Scenario& s, double v) { Rb::state(s, 2, &RbState::position, 1, v); }},
      {"initial_state.sigma_y", [](Scenario& s, double v) { Rb::state(s, 3, &RbState::velocity, 1, v); }},
      {"initial_state.x", [](Scenario& s, double v) { Rb::state(s, 0, &RbState::position, 0, v); }},
      {"initial_state.vx", [](Scenario& s, double v) { Rb::state(s, 1, &RbState::velocity, 0, v); }},
      {"initial_state.y", [](Scenario& s, double v) { Rb::state(s, 2, &RbState::position, 1, v); }},
      {"initial_state.vy", [](Scenario& s, double v) { Rb::state(s, 3, &RbState::velocity, 1, v); }},
      {"initial_state.lambda_z", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::position, 2, v); }},
      {"initial_state.sigma_z", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::velocity, 2, v); }},
      {"initial_state.z", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::position, 2, v); }},
      {"initial_state.vz", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::velocity, 2, v); }},
      {"initial_state.roll", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::euler, 0, v); }},
      {"initial_state.pitch", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::euler, 1, v); }},
      {"initial_state.yaw", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::euler, 2, v); }},
      {"initial_state.qw", [](Scenario& s, double v) { Rb::quaternion(s, 0, v); }},
      {"initial_state.qx", [](Scenario& s, double v) { Rb::quaternion(s, 1, v); }},
      {"initial_state.qy", [](Scenario& s, double v) { Rb::quaternion(s, 2, v); }},
      {"initial_state.qz", [](Scenario& s, double v) { Rb::quaternion(s, 3, v); }},
      {"initial_state.omega_x", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::body_rate, 0, v); }},
      {"initial_state.omega_y", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::body_rate, 1, v); }},
      {"initial_state.omega_z", [](Scenario& s, double v) { Rb::state(s, -1, &RbState::body_rate, 2, v); }},
      {"initial_state.theta", [](Scenario& s, double v) { s.initial_state.values[4] = v; }},
      {"initial_state.omega", [](Scenario& s, double v) { s.initial_state.values[5] = v; }},
      {"simulation.duration", [](Scenario& s, double v) { s.simulation.options.duration = v; }},
      {"simulation.sample_period",
       [](Scenario& s, double v) { s.simulation.options.sample_period = v; }},
      {"simulation.rtol", [](Scenario& s, double v) { s.simulation.options.rtol = v; }},
      {"simulation.atol", [](Scenario& s, double v) { s.simulation.options.atol = v; }},
      {"simulation.initial_step",
       [](Scenario& s, double v) { s.simulation.options.initial_step = v; }},
      {"simulation.max_step", [](Scenario& s, double v) { s.simulation.options.max_step = v; }},
      {"simulation.fixed_step", [](Scenario& s, double v) { s.simulation.options.fixed_step = v; }},
      {"simulation.control_rate",
       [](Scenario& s, double v) { s.simulation.options.control_rate = v; }},
      {"simulation.max_steps",  // validated 1 <= v <= kMaxInteger: the cast is defined
       [](Scenario& s, double v) {
         s.simulation.options.max_steps = static_cast<std::size_t>(std::clamp(v, 1.0, kMaxInteger));
       }},
      {"simulation.divergence_threshold",
       [](Scenario& s, double v) { s.simulation.options.divergence_threshold = v; }},
      {"simulation.settle_tolerance", [](Scenario& s, double v) { s.simulation.settle_tolerance = v; }},
      {"simulation.recovery_position", [](Scenario& s, double v) { s.simulation.hover.position = v; }},
      {"simulation.recovery_speed", [](Scenario& s, double v) { s.simulation.hover.speed = v; }},
      {"simulation.recovery_tilt", [](Scenario& s, double v) { s.simulation.hover.tilt = v; }},
      {"simulation.recovery_rate", [](Scenario& s, double v) { s.simulation.hover.rate = v; }},
      // actuators (docs/realism.md#actuators)
      {"actuators.thrust_min", [](Scenario& s, double v) { s.actuators.thrust_min = v; }},
      {"actuators.thrust_max", [](Scenario& s, double v) { s.actuators.thrust_max = v; }},
      {"actuators.torque_max", [](Scenario& s, double v) { s.actuators.torque_max = v; }},
      {"actuators.lateral_max", [](Scenario& s, double v) { s.actuators.lateral_max = v; }},
      {"actuators.thrust_rate_max", [](Scenario& s, double v) { s.actuators.thrust_rate_max = v; }},
      {"actuators.time_constant", [](Scenario& s, double v) { s.actuators.time_constant = v; }},
      {"simulation.control_delay", [](Scenario& s, double v) { s.simulation.options.control_delay = v; }},
      // sensors (docs/realism.md#sensors)
      {"sensors.position_std", [](Scenario& s, double v) { s.sensors.position_std = v; }},
      {"sensors.velocity_std", [](Scenario& s, double v) { s.sensors.velocity_std = v; }},
      {"sensors.attitude_std", [](Scenario& s, double v) { s.sensors.attitude_std = v; }},
      {"sensors.rate_std", [](Scenario& s, double v) { s.sensors.rate_std = v; }},
      {"sensors.position_bias", [](Scenario& s, double v) { s.sensors.position_bias = v; }},
      {"sensors.velocity_bias", [](Scenario& s, double v) { s.sensors.velocity_bias = v; }},
      {"sensors.attitude_bias", [](Scenario& s, double v) { s.sensors.attitude_bias = v; }},
      {"sensors.rate_bias", [](Scenario& s, double v) { s.sensors.rate_bias = v; }},
      {"sensors.seed",  // validated 0 <= v <= kMaxInteger: the cast is defined
       [](Scenario& s, double v) { s.sensors.seed = static_cast<std::uint64_t>(std::clamp(v, 0.0, kMaxInteger)); }},
      // the constant wind of model.aero (campaigns sample it; a copy: the parsed model is shared)
      {"model.aero.wind.x", [](Scenario& s, double v) { set_wind(s, 0, v); }},
      {"model.aero.wind.y", [](Scenario& s, double v) { set_wind(s, 1, v); }},
      {"model.aero.wind.z", [](Scenario& s, double v) { set_wind(s, 2, v); }},
      {"model.aero.cn_error.epsilon",
       [](Scenario& s, double v) { set_cn_error(s, &aero::CoefficientError<double>::epsilon, v); }},
      {"model.aero.cn_error.k", [](Scenario& s, double v) { set_cn_error(s, &aero::CoefficientError<double>::k, v); }},
      {"model.aero.cn_error.k_alpha",
       [](Scenario& s, double v) { set_cn_error(s, &aero::CoefficientError<double>::k_alpha, v); }},
      {"model.aero.cn_error.re_ref",
       [](Scenario& s, double v) { set_cn_error(s, &aero::CoefficientError<double>::re_ref, v); }},
      // the gust and the turbulence of model.aero (docs/wind.md)
      {"model.aero.gust.x", [](Scenario& s, double v) { set_aero(s, [v](AeroModelConfig& a) { a.gust.amplitude[0] = v; }); }},
      {"model.aero.gust.y", [](Scenario& s, double v) { set_aero(s, [v](AeroModelConfig& a) { a.gust.amplitude[1] = v; }); }},
      {"model.aero.gust.z", [](Scenario& s, double v) { set_aero(s, [v](AeroModelConfig& a) { a.gust.amplitude[2] = v; }); }},
      {"model.aero.gust.start", [](Scenario& s, double v) { set_aero(s, [v](AeroModelConfig& a) { a.gust.start = v; }); }},
      {"model.aero.gust.rise_time",
       [](Scenario& s, double v) { set_aero(s, [v](AeroModelConfig& a) { a.gust.rise_time = v; }); }},
      {"model.aero.turbulence.w20",
       [](Scenario& s, double v) { set_aero(s, [v](AeroModelConfig& a) { a.turbulence.w20 = v; }); }},
      {"model.aero.turbulence.altitude",
       [](Scenario& s, double v) { set_aero(s, [v](AeroModelConfig& a) { a.turbulence.altitude = v; }); }},
      {"model.aero.turbulence.speed",
       [](Scenario& s, double v) { set_aero(s, [v](AeroModelConfig& a) { a.turbulence.speed = v; }); }},
  };
  return keys;
}

/// The table entry of a numeric key. With a model type, the model and initial_state sections are
/// looked up in that model's components (model.inertia.* exists for vtol6, not for the PVTOL); without
/// one, and for the other sections, in the first component of the section that has the key.
const ParamSpec* spec_of(const std::string& key, const std::string& model_type = "",
                         const std::string& controller_type = "") {
  const auto dot = key.find('.');
  if (dot == std::string::npos) return nullptr;
  const std::string section = key.substr(0, dot), rest = key.substr(dot + 1);
  if (!controller_type.empty() && section == "controller") {
    const ComponentSpec* c = find_component("controller", controller_type);
    const ParamSpec* p = c ? c->find(rest) : nullptr;
    return p && p->applies_to(model_type) ? p : nullptr;
  }
  if (!model_type.empty() && (section == "model" || section == "initial_state")) {
    const ComponentSpec* c = section == "model" ? find_component("model", model_type)
                                                : find_component_for_model("initial_state", model_type);
    return c ? c->find(rest) : nullptr;
  }
  for (const auto& c : component_specs())
    if (c.section == section)
      if (const ParamSpec* p = c.find(rest)) return p;
  return nullptr;
}

/// Assign every validated numeric entry of a section through the key table (one mapping from
/// scenario keys to fields, shared with campaign sampling).
void assign_numbers(Scenario& sc, const std::string& section,
                    const std::map<std::string, YAML::Node>& values) {
  for (const auto& [key, node] : values) {
    const std::string full = section + "." + key;
    for (const auto& k : numeric_keys())
      if (full == k.key) k.set(sc, node.as<double>());
  }
}

/// Cross-key checks of the actuators section (empty: consistent); the message starts with the key.
std::string actuator_consistency(const ActuatorConfig& a) {
  if (!(a.thrust_min < a.thrust_max)) {
    std::ostringstream o;
    o << "thrust_min " << a.thrust_min << " must be below actuators.thrust_max " << a.thrust_max;
    return o.str();
  }
  if (a.thrust_rate_max < ActuatorConfig::inf && !(a.time_constant > 0))
    return "thrust_rate_max needs actuators.time_constant > 0 (the rate limit acts on the lag's state; a pure "
           "rate limiter is a discontinuous right-hand side)";
  return {};
}

[[noreturn]] void fail_override(const Override& o, const std::string& message) {
  if (o.origin_file.empty()) throw ConfigError(kOverrideSource, 1, 1, o.path, message);
  throw ConfigError(o.origin_file, o.origin_line, o.origin_column, o.path, message);
}

void apply_override(YAML::Node root, const Override& o) {
  std::vector<std::string> parts;
  std::stringstream ss(o.path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  YAML::Node value;
  try {
    value = load_yaml_text(o.value, o.origin_file.empty() ? kOverrideSource : o.origin_file);
  } catch (const ConfigError& e) {
    fail_override(o, "value is not valid YAML: " + e.message());
  }
  // Walk down creating maps; yaml-cpp nodes are handles, so reassignment edits the tree.
  // A numeric part indexes an existing sequence (e.g. sampling.0.reading in a campaign).
  // (digits only, and small enough to be an index: std::stoul would throw out_of_range)
  auto is_index = [](const std::string& p) {
    return !p.empty() && p.size() <= 9 && p.find_first_not_of("0123456789") == std::string::npos;
  };
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    if (cur.IsSequence()) {
      if (!is_index(parts[i]) || std::stoul(parts[i]) >= cur.size())
        fail_override(o, "'" + parts[i] + "' is not an index of the list here (0.." +
                             std::to_string(cur.size() ? cur.size() - 1 : 0) + ")");
      chain.push_back(cur[std::stoul(parts[i])]);
      continue;
    }
    YAML::Node next = cur[parts[i]];
    if (next.IsDefined() && !next.IsMap() && !next.IsNull() && !next.IsSequence())
      fail_override(o, "'" + parts[i] + "' is a value, not a section");
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    }
    chain.push_back(next);
  }
  if (chain.back().IsSequence()) {
    if (!is_index(parts.back()) || std::stoul(parts.back()) >= chain.back().size())
      fail_override(o, "'" + parts.back() + "' is not an index of the list here");
    chain.back()[std::stoul(parts.back())] = value;
    return;
  }
  chain.back()[parts.back()] = value;
}

/// A parameter's default as the table prints it (the table is the one source of defaults).
double default_number(const ComponentSpec& spec, const std::string& key) {
  const ParamSpec* p = spec.find(key);
  return p ? std::stod(p->default_text) : 0.0;
}

/// initial_state of vtol6 / symmetric-vtol: CG or control point, angles or quaternion.
RigidBodyInitialState parse_rigid_body_initial_state(const Parser& P, const YAML::Node& n,
                                                     const std::string& model_type) {
  const ComponentSpec& spec = *find_component_for_model("initial_state", model_type);
  const auto v = P.validate(n, "initial_state", spec);
  const char* cg[] = {"x", "y", "z", "vx", "vy", "vz"};
  const char* cp[] = {"lambda_x", "lambda_y", "lambda_z", "sigma_x", "sigma_y", "sigma_z"};
  const char* eu[] = {"roll", "pitch", "yaw"};
  const char* qu[] = {"qw", "qx", "qy", "qz"};
  auto first = [&](const char* const* keys, int count) -> const char* {
    for (int i = 0; i < count; ++i)
      if (v.count(keys[i])) return keys[i];
    return nullptr;
  };
  RigidBodyInitialState is;
  const bool any_cg = first(cg, 6) != nullptr, any_cp = first(cp, 6) != nullptr;
  if (any_cg && any_cp) {
    const char* k = first(cp, 6);
    P.fail(v.at(k), std::string("initial_state.") + k,
           "mixes control-point coordinates (lambda_*, sigma_*) with CG coordinates (x, y, z, vx, vy, "
           "vz); use one set");
  }
  is.coordinates = any_cp ? Coordinates::control_point : Coordinates::centre_of_gravity;
  const char* const* names = any_cp ? cp : cg;
  for (int i = 0; i < 3; ++i) {
    is.position[i] = Parser::number(v, names[i], 0.0);
    is.velocity[i] = Parser::number(v, names[3 + i], 0.0);
  }
  const bool any_eu = first(eu, 3) != nullptr, any_q = first(qu, 4) != nullptr;
  if (any_eu && any_q) {
    const char* k = first(qu, 4);
    P.fail(v.at(k), std::string("initial_state.") + k,
           "mixes a quaternion (qw, qx, qy, qz) with angles (roll, pitch, yaw); use one");
  }
  for (int i = 0; i < 3; ++i) is.euler[i] = Parser::number(v, eu[i], 0.0);
  is.quaternion_given = any_q;
  if (any_q) {
    double q[4], norm2 = 0;
    for (int i = 0; i < 4; ++i) {
      q[i] = Parser::number(v, qu[i], i == 0 ? 1.0 : 0.0);
      norm2 += q[i] * q[i];
    }
    const double norm = std::sqrt(norm2);
    if (!(std::abs(norm - 1.0) <= 1e-3)) {
      std::ostringstream o;
      o << "expected a unit quaternion (qw, qx, qy, qz), got |q| = " << norm
        << " (it is normalised only within 1e-3 of 1)";
      const char* k = first(qu, 4);
      P.fail(v.at(k), std::string("initial_state.") + k, o.str());
    }
    for (int i = 0; i < 4; ++i) is.quaternion[i] = q[i] / norm;
  }
  const char* om[] = {"omega_x", "omega_y", "omega_z"};
  for (int i = 0; i < 3; ++i) is.body_rate[i] = Parser::number(v, om[i], 0.0);
  return is;
}

Scenario parse(const YAML::Node& root_in, const std::string& source,
               const std::vector<Override>& overrides) {
  YAML::Node root = root_in;  // edited in place by overrides (marks of the file are kept)
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source, 1, 1, "", "a scenario must be a YAML mapping");
  apply_overrides(root, overrides);
  Parser P(source, overrides);
  Scenario sc;
  sc.source = source;

  // top level: only known keys; sections must be mappings
  const ComponentSpec& top = *find_component("scenario", "");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    const ParamSpec* p = top.find(k);
    if (!p) {
      std::vector<std::string> allowed;
      for (const auto& q : top.params) allowed.push_back(q.key);
      P.fail(it->first, k, "unknown key; expected one of: " + Parser::join(allowed));
    }
    if (k != "name" && k != "description" && !it->second.IsMap())
      P.fail(it->second, k, "expected a mapping (section)");
  }
  for (const auto& p : top.params)
    if (p.required && !root[p.key].IsDefined()) P.fail(root, p.key, "missing required section");
  if (root["name"]) sc.name = root["name"].Scalar();
  if (root["description"]) sc.description = root["description"].Scalar();

  auto typed_section = [&](const std::string& section) -> std::pair<YAML::Node, const ComponentSpec*> {
    YAML::Node n = root[section];
    YAML::Node t = n["type"];
    if (!t.IsDefined()) P.fail(n, section + ".type", "missing required field; expected one of: " +
                                                         Parser::join(component_names(section)));
    const std::string name = t.Scalar();
    const ComponentSpec* spec = find_component(section, name);
    if (!spec)
      P.fail(t, section + ".type",
             "unknown " + section + " \"" + name + "\"; expected one of: " +
                 Parser::join(component_names(section)));
    return {n, spec};
  };

  {  // model
    auto [n, spec] = typed_section("model");
    const auto v = P.validate(n, "model", *spec, {"type"});
    sc.model.type = spec->name;
    sc.model.gravity = default_number(*spec, "gravity");  // 1 for the PVTOL, 9.81 for 6DOF models
    assign_numbers(sc, "model", v);
    if (is_rigid_body_model(spec->name)) {  // section 2.4: SI parameters, defaults from the table
      RigidBodyModelConfig rb;
      const ComponentSpec& model_spec = *spec;  // (clang 14 cannot capture a structured binding)
      // model.preset (vtol6): a named vehicle's values replace the table's defaults; keys given win
      const std::string preset = Parser::str(v, "preset", "none");
      const RigidBodyPreset* vehicle = find_rigid_body_preset(preset);
      rb.preset = preset;
      auto get = [&](const char* key) {
        double def = default_number(model_spec, key);
        if (vehicle)
          for (const auto& [k, value] : vehicle->values)
            if (k == key) def = value;
        return Parser::number(v, key, def);
      };
      if (vehicle) rb.thrust_max = vehicle->thrust_max, rb.arm = vehicle->arm;
      rb.mass = get("mass");
      rb.Ixx = get("inertia.xx");
      rb.Iyy = spec->find("inertia.yy") ? get("inertia.yy") : rb.Ixx;  // symmetric: Iyy = Ixx
      rb.Izz = get("inertia.zz");
      rb.eccentricity = get("eccentricity");
      rb.quaternion_gain = get("quaternion_gain");
      rb.plant_error.mass = get("plant_error.mass");
      rb.plant_error.inertia = get("plant_error.inertia");
      rb.plant_error.lever = get("plant_error.lever");
      sc.model.rigid_body = rb;
      AeroModelConfig aero = parse_aero_config(v, P.source(), [&](const YAML::Node& at, const std::string& key,
                                                                  const std::string& message) { P.fail(at, key, message); });
      if (aero.enabled()) sc.model.aero = std::make_shared<const AeroModelConfig>(std::move(aero));
    } else if (spec->name == "pvtol") {  // the planar cylinder vehicle (docs/chapter6.md section 11)
      auto fail = [&](const YAML::Node& at, const std::string& key, const std::string& message) {
        P.fail(at, key, message);
      };
      AeroModelConfig aero = parse_aero_config(v, P.source(), fail);
      if (aero.enabled()) {
        if (!v.count("gravity"))
          fail(v.at("aero.type"), "model.gravity",
               "missing: model.aero is in SI units (rho, S, Re from m/s), so the PVTOL must be too; set "
               "gravity (9.81 m/s^2), the default 1 is the normalised PVTOL");
        sc.model.aero = std::make_shared<const AeroModelConfig>(std::move(aero));
      } else if (v.count("mass")) {
        fail(v.at("mass"), "model.mass", "has no effect without model.aero (the PVTOL's inputs are per unit mass)");
      }
    }
  }
  {  // controller: the registered type's parameters for this model, defaults filled in
    const auto controller_section = typed_section("controller");  // no structured binding: clang 14
    const YAML::Node n = controller_section.first;                // cannot capture one in a lambda
    const ComponentSpec* spec = controller_section.second;
    if (!spec->applies_to(sc.model.type))
      P.fail(n["type"], "controller.type",
             "controller \"" + spec->name + "\" is not available for model \"" + sc.model.type +
                 "\"; expected one of: " + Parser::join(component_names("controller", sc.model.type)));
    const auto v = P.validate(n, "controller", *spec, {"type"}, sc.model.type);
    auto& c = sc.controller;
    c.type = spec->name;
    std::vector<std::string> given;
    for (const ParamSpec& p : spec->params) {
      if (!p.applies_to(sc.model.type)) continue;
      ParamValue pv;
      pv.kind = p.kind;
      const auto it = v.find(p.key);
      if (it != v.end()) given.push_back(p.key);
      switch (p.kind) {
        case ParamKind::number:
        case ParamKind::integer:
          if (it != v.end()) pv.number = it->second.as<double>();
          else if (p.default_text == "model.epsilon") pv.number = sc.model.epsilon, pv.inherits = p.default_text;
          else if (p.default_text == "model.gravity") pv.number = sc.model.gravity, pv.inherits = p.default_text;
          else {  // a default the entry derives in finalize (e.g. "g/2") is NaN until then
            char* end = nullptr;
            pv.number = std::strtod(p.default_text.c_str(), &end);
            if (end == p.default_text.c_str() || *end != '\0') pv.number = std::nan("");
          }
          break;
        case ParamKind::boolean:
          pv.flag = it != v.end() ? it->second.as<bool>() : p.default_text == "true";
          break;
        case ParamKind::choice:
        case ParamKind::text:
          pv.text = it != v.end() ? it->second.Scalar() : (p.default_text == "\"\"" ? "" : p.default_text);
          break;
      }
      c.values[p.key] = pv;
    }
    if (const ControllerEntry* e = find_controller(c.type); e && e->finalize)
      e->finalize(sc, given, [&](const std::string& key, const std::string& message) {
        if (key.rfind("model.", 0) == 0) {  // a model key the controller needs otherwise
          const YAML::Node m = root["model"][key.substr(6)];
          P.fail(m.IsDefined() ? m : n["type"], key, message);
        }
        P.fail(v.count(key) ? v.at(key) : n, "controller." + key, message);
      });
  }
  if (is_rigid_body_model(sc.model.type)) {  // initial state of a 6DOF model
    sc.initial_state.rigid_body = parse_rigid_body_initial_state(P, root["initial_state"], sc.model.type);
  } else {  // initial state
    YAML::Node n = root["initial_state"];
    const ComponentSpec& spec = *find_component("initial_state", "");
    const auto v = P.validate(n, "initial_state", spec);
    const char* cp[] = {"lambda_x", "sigma_x", "lambda_y", "sigma_y"};
    const char* cg[] = {"x", "vx", "y", "vy"};
    bool any_cp = false, any_cg = false;
    for (auto k : cp) any_cp = any_cp || v.count(k);
    for (auto k : cg) any_cg = any_cg || v.count(k);
    if (any_cp && any_cg) {
      for (auto k : cg)
        if (v.count(k))
          P.fail(v.at(k), std::string("initial_state.") + k,
                 "mixes CG coordinates (x, vx, y, vy) with control-point coordinates "
                 "(lambda_*, sigma_*); use one set");
    }
    auto& is = sc.initial_state;
    is.coordinates = any_cg ? Coordinates::centre_of_gravity : Coordinates::control_point;
    assign_numbers(sc, "initial_state", v);
  }
  {  // simulation
    YAML::Node n = root["simulation"];
    const ComponentSpec& spec = *find_component("simulation", "");
    const auto v = P.validate(n, "simulation", spec);
    auto& o = sc.simulation.options;
    assign_numbers(sc, "simulation", v);
    o.integrator = Parser::str(v, "integrator", "dopri5") == "rk4" ? Integrator::rk4 : Integrator::dopri5;
    if (v.count("locate_events")) o.locate_events = v.at("locate_events").as<bool>();
    if (o.sample_period > o.duration)
      P.fail(v.count("sample_period") ? v.at("sample_period") : n, "simulation.sample_period",
             "expected a number <= simulation.duration");
    // the sampled output is held in memory: its rows are bounded
    const double rows = std::floor(o.duration / o.sample_period) + 1;
    if (rows > kMaxOutputRows) {
      std::ostringstream m;
      m << "sample_period " << o.sample_period << " s over duration " << o.duration << " s gives " << rows
        << " output rows; the limit is " << kMaxOutputRows
        << " rows (raise simulation.sample_period or shorten simulation.duration)";
      const bool period_given = v.count("sample_period") != 0;
      P.fail(period_given ? v.at("sample_period") : v.at("duration"),
             period_given ? "simulation.sample_period" : "simulation.duration", m.str());
    }
    // the run holds its turbulence record in memory (docs/wind.md#dryden): it is bounded too
    if (sc.model.aero && sc.model.aero->turbulence.enabled() &&
        o.duration * sc.model.aero->turbulence.sample_rate > kMaxTurbulenceSamples) {
      std::ostringstream m;
      m << "duration " << o.duration << " s at model.aero.turbulence.sample_rate "
        << sc.model.aero->turbulence.sample_rate << " Hz gives more than " << kMaxTurbulenceSamples
        << " turbulence samples (lower the sample rate or shorten simulation.duration)";
      P.fail(v.at("duration"), "simulation.duration", m.str());
    }
  }
  if (root["actuators"].IsDefined()) {  // optional: actuator limits and lag (docs/realism.md)
    YAML::Node n = root["actuators"];
    const auto v = P.validate(n, "actuators", *find_component("actuators", ""), {}, sc.model.type);
    assign_numbers(sc, "actuators", v);
    if (const std::string e = actuator_consistency(sc.actuators); !e.empty()) {
      const char* key = e.rfind("thrust_rate_max", 0) == 0 ? "thrust_rate_max" : "thrust_min";
      P.fail(v.count(key) ? v.at(key) : n, std::string("actuators.") + key, e);
    }
  }
  if (root["sensors"].IsDefined()) {  // optional: sensor noise and bias (docs/realism.md#sensors)
    YAML::Node n = root["sensors"];
    const auto v = P.validate(n, "sensors", *find_component("sensors", ""));
    assign_numbers(sc, "sensors", v);
    if (sc.sensors.enabled() && !(sc.simulation.options.control_rate > 0)) {
      const YAML::Node rate = std::as_const(root)["simulation"]["control_rate"];  // const: no key made
      P.fail(rate.IsDefined() ? rate : n, "simulation.control_rate",
             "sensors need sampled-data control: expected simulation.control_rate > 0 (the noise is drawn per "
             "controller sample)");
    }
  }
  {
    const auto& o = sc.simulation.options;
    const YAML::Node d = std::as_const(root)["simulation"]["control_delay"];  // const: no key made
    if (o.control_delay > 0 && !(o.control_rate > 0 && o.control_delay < 1.0 / o.control_rate)) {
      std::ostringstream m;
      m << "expected a delay below one controller period (1/control_rate"
        << (o.control_rate > 0 ? " = " + std::to_string(1.0 / o.control_rate) + " s" : std::string(", and control_rate > 0"))
        << "), got " << o.control_delay;
      P.fail(d, "simulation.control_delay", m.str());
    }
  }
  YAML::Emitter em;
  em << root;
  sc.resolved_yaml = em.c_str();
  return sc;
}

}  // namespace

const std::vector<RigidBodyPreset>& rigid_body_presets() {
  // Crazyflie 2.x class (docs/baselines.md#crazyflie): four rotors on arms of 46 mm, 30 g, about
  // 0.15 N per rotor; a quadrotor has no lateral force from its torques, so eccentricity 0.
  static const std::vector<RigidBodyPreset> p = {
      {"crazyflie",
       "Crazyflie-class nano quadrotor: m = 0.03 kg, J = diag(1.43e-5, 1.43e-5, 2.89e-5) kg m^2, arm 0.046 m, "
       "total thrust <= 0.6 N, no input coupling",
       {{"mass", 0.03}, {"inertia.xx", 1.43e-5}, {"inertia.yy", 1.43e-5}, {"inertia.zz", 2.89e-5}, {"eccentricity", 0.0}},
       0.6,
       0.046}};
  return p;
}
const RigidBodyPreset* find_rigid_body_preset(const std::string& name) {
  for (const auto& p : rigid_body_presets())
    if (p.name == name) return &p;
  return nullptr;
}

void apply_overrides(YAML::Node root, const std::vector<Override>& overrides) {
  for (const auto& o : overrides) apply_override(root, o);
}

Scenario load_scenario_node(YAML::Node root, const std::string& source,
                            const std::vector<Override>& overrides) {
  return parse(root, source, overrides);
}

/// A numeric parameter of some registered controller ("controller.gains.c11"), if `key` is one.
const ParamSpec* any_controller_number(const std::string& key) {
  if (key.rfind("controller.", 0) != 0) return nullptr;
  const std::string rest = key.substr(std::string("controller.").size());
  for (const ControllerEntry& e : controller_registry())
    for (const ParamSpec& p : e.params)
      if (p.key == rest && (p.kind == ParamKind::number || p.kind == ParamKind::integer)) return &p;
  return nullptr;
}

bool is_numeric_scenario_key(const std::string& key) {
  if (any_controller_number(key)) return true;
  for (const auto& k : numeric_keys())
    if (key == k.key) return true;
  return false;
}

std::string set_scenario_number(Scenario& s, const std::string& key, double value) {
  if (key.rfind("controller.", 0) == 0) {  // the controller's own parameters (registry)
    const std::string rest = key.substr(std::string("controller.").size());
    const ParamSpec* p = spec_of(key, s.model.type, s.controller.type);
    if (!p || !s.controller.has(rest) || (p->kind != ParamKind::number && p->kind != ParamKind::integer))
      return "not a numeric parameter of controller " + s.controller.type + " on model " + s.model.type;
    if (!std::isfinite(value)) return "sampled value is not finite";
    const bool below = p->min_exclusive ? !(value > p->min) : !(value >= p->min);
    if (below || value > p->max) {
      std::ostringstream o;
      o << "sampled value " << value << " is outside the range of " << key;
      return o.str();
    }
    s.controller.set_number(rest, value);
    return {};
  }
  const NumericKey* entry = nullptr;
  for (const auto& k : numeric_keys())
    if (key == k.key) entry = &k;
  if (!entry) return "not a numeric scenario key";
  if (key.rfind("model.aero.", 0) == 0 && !s.model.aero)
    return "model.aero.type is none: there is no aerodynamic model whose " + key.substr(11) + " to set";
  if (key == "model.mass" && s.model.type == "pvtol" && !s.model.aero)  // as the file and --set refuse it
    return "model.mass of the PVTOL is the drag's A/m only: it has no effect without model.aero";
  const bool model_key = key.rfind("model.", 0) == 0;
  const bool state_key = key.rfind("initial_state.", 0) == 0;
  const ParamSpec* p = spec_of(key, s.model.type);
  if ((model_key || state_key) && !p)
    return "not a numeric scenario key for model " + s.model.type +
           (is_rigid_body_model(s.model.type) ? std::string(" (a 6DOF model)") : std::string(" (the PVTOL)"));
  if (!std::isfinite(value)) return "sampled value is not finite";
  if (p && p->kind == ParamKind::integer && (std::floor(value) != value || value > kMaxInteger)) {
    std::ostringstream o;
    o << "sampled value " << value << " of " << key << " is not an integer <= 9e15";
    return o.str();
  }
  if (p) {
    const bool below = p->min_exclusive ? !(value > p->min) : !(value >= p->min);
    if (below || value > p->max) {
      std::ostringstream o;
      o << "sampled value " << value << " is outside the range of " << key;
      return o.str();
    }
  }
  if (key == "model.eccentricity" && s.model.rigid_body && value == 0.0)
    return "sampled value 0 of model.eccentricity makes the decoupling matrix of feedback "
           "linearisation singular";
  const std::string name = state_key ? key.substr(std::string("initial_state.").size()) : std::string();
  auto one_of = [&](std::initializer_list<const char*> names) {
    for (const char* n : names)
      if (name == n) return true;
    return false;
  };
  const bool cp_key = name.rfind("lambda", 0) == 0 || name.rfind("sigma", 0) == 0;
  if (state_key && s.initial_state.rigid_body) {
    // 6DOF: CG or control-point position/velocity; angles or quaternion (switching from one
    // attitude form to the other starts from the attitude the scenario had)
    RigidBodyInitialState& rb = *s.initial_state.rigid_body;
    if (one_of({"x", "y", "z", "vx", "vy", "vz"})) rb.coordinates = Coordinates::centre_of_gravity;
    if (cp_key) rb.coordinates = Coordinates::control_point;
    if (one_of({"roll", "pitch", "yaw"}) && rb.quaternion_given) {
      const auto e = euler_from_quaternion(
          Quaternion<double>{rb.quaternion[0], rb.quaternion[1], rb.quaternion[2], rb.quaternion[3]});
      rb.euler = {e.roll, e.pitch, e.yaw};
      rb.quaternion_given = false;
    }
    if (one_of({"qw", "qx", "qy", "qz"}) && !rb.quaternion_given) {
      const auto q = quaternion_from_euler(EulerAngles<double>{rb.euler[0], rb.euler[1], rb.euler[2]});
      rb.quaternion = {q.w, q.x, q.y, q.z};
      rb.quaternion_given = true;
    }
  } else if (state_key) {
    if (one_of({"x", "vx", "y", "vy"})) s.initial_state.coordinates = Coordinates::centre_of_gravity;
    if (cp_key) s.initial_state.coordinates = Coordinates::control_point;
  }
  if (key == "simulation.duration" || key == "simulation.sample_period") {  // the parse's row limit
    const auto& o = s.simulation.options;
    const double duration = key == "simulation.duration" ? value : o.duration;
    const double period = key == "simulation.sample_period" ? value : o.sample_period;
    if (std::floor(duration / period) + 1 > kMaxOutputRows) {
      std::ostringstream m;
      m << "sampled value " << value << " of " << key << " gives more than " << kMaxOutputRows << " output rows";
      return m.str();
    }
  }
  if ((key == "simulation.duration" || key == "model.aero.turbulence.w20") && s.model.aero) {
    const auto& t = s.model.aero->turbulence;  // the run's turbulence record is bounded (docs/wind.md#dryden)
    const double duration = key == "simulation.duration" ? value : s.simulation.options.duration;
    const bool on = key == "model.aero.turbulence.w20" ? value > 0 : t.enabled();
    if (on && duration * t.sample_rate > kMaxTurbulenceSamples)
      return "sampled value " + std::to_string(value) + " of " + key + " gives more than 2e6 turbulence samples";
  }
  if (key.rfind("sensors.", 0) == 0 && key != "sensors.seed" && value != 0 &&
      !(s.simulation.options.control_rate > 0))
    return key + " needs sampled-data control (simulation.control_rate > 0)";
  if (key == "simulation.control_delay" && value > 0 &&
      !(s.simulation.options.control_rate > 0 && value < 1.0 / s.simulation.options.control_rate))
    return "sampled value of simulation.control_delay is not below one controller period";
  if (key.rfind("actuators.", 0) == 0) {
    if (p && !p->applies_to(s.model.type))
      return key + " applies to model.type " + p->plants.front() + " only, not " + s.model.type;
    Scenario trial = s;
    entry->set(trial, value);
    if (const std::string e = actuator_consistency(trial.actuators); !e.empty())
      return "sampled value of " + key + ": actuators." + e;
  }
  entry->set(s, value);
  for (auto& [k, v] : s.controller.values)  // controller defaults that follow the model
    if (v.inherits == key) v.number = value;
  return {};
}

double ControllerConfig::number(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) throw std::out_of_range("controller " + type + " has no parameter " + key);
  return it->second.number;
}
const std::string& ControllerConfig::text(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) throw std::out_of_range("controller " + type + " has no parameter " + key);
  return it->second.text;
}
bool ControllerConfig::flag(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) throw std::out_of_range("controller " + type + " has no parameter " + key);
  return it->second.flag;
}

Override parse_override(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(kOverrideSource, 1, 1, argument, "expected key.path=value");
  Override o{argument.substr(0, eq), argument.substr(eq + 1)};
  if (o.path.front() == '.' || o.path.back() == '.' || o.path.find("..") != std::string::npos)
    throw ConfigError(kOverrideSource, 1, 1, o.path, "malformed key path");
  return o;
}

Scenario load_scenario_text(const std::string& yaml, const std::string& source,
                            const std::vector<Override>& overrides) {
  return parse(load_yaml_text(yaml, source), source, overrides);
}

Scenario load_scenario_file(const std::string& path, const std::vector<Override>& overrides) {
  return load_scenario_text(read_yaml_file(path, "scenario"), path, overrides);
}

}  // namespace vtolkit::app
