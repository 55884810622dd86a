// A scenario: the one description of a run that the CLI and Python share.
// YAML -> validated, typed Scenario; every error names file:line:col and the key.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "registry/parameters.hpp"
#include "scenario/config_error.hpp"
#include "vtolkit/sim/metrics.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace vtolkit::app {

struct AeroModelConfig;  // model.aero (src/aero/aero_config.hpp)

/// The 6DOF models (model.type vtol6 or symmetric-vtol, section 2.4), SI units.
struct RigidBodyModelConfig {
  double mass = 1.0;                          ///< m [kg]
  double Ixx = 0.02, Iyy = 0.02, Izz = 0.01;  ///< principal inertia [kg m^2] (symmetric: Iyy = Ixx)
  double eccentricity = 0.1;                  ///< l [m] of E (2.38)
  double quaternion_gain = 1.0;               ///< [1/s]
  /// model.plant_error: factors on the plant's own mass, inertia (all three moments) and lever l.
  /// The plant flies m f_m, I f_I, l f_l; every controller keeps mass, inertia.*, eccentricity as
  /// its model (docs/realism.md#plant-error). 1: the plant is the model, bit for bit.
  struct PlantError {
    double mass = 1.0, inertia = 1.0, lever = 1.0;
  } plant_error{};
  std::string preset = "none";                ///< model.preset (vtol6): the named vehicle the defaults came from
  /// The preset vehicle's total thrust limit [N] and rotor arm [m] (infinite, 0 without a preset): data
  /// for the controllers' defaults (px4-cascade's thrust.full); the plant's limits are `actuators`.
  double thrust_max = std::numeric_limits<double>::infinity(), arm = 0;
};

/// A named 6DOF vehicle (model.preset): model keys with their values, and its rotor data.
struct RigidBodyPreset {
  std::string name, description;
  std::vector<std::pair<std::string, double>> values;  ///< model keys (mass, inertia.xx, ...)
  double thrust_max = 0, arm = 0;                      ///< [N] total, [m] rotor to CG
};
/// The presets of model.preset (docs/baselines.md#crazyflie).
const std::vector<RigidBodyPreset>& rigid_body_presets();
const RigidBodyPreset* find_rigid_body_preset(const std::string& name);

struct ModelConfig {
  std::string type = "pvtol";
  double gravity = 1.0;   ///< [m/s^2]; 9.81 by default for the 6DOF models
  double epsilon = 0.0;
  double mass = 1.0;      ///< pvtol: m [kg] of the drag's A/m (model.aero only); 6DOF: rigid_body->mass
  std::optional<RigidBodyModelConfig> rigid_body;  ///< set for vtol6 and symmetric-vtol
  std::shared_ptr<const AeroModelConfig> aero;     ///< model.aero (null: none)
};

/// One validated controller parameter (kind as its ParamSpec declares).
struct ParamValue {
  ParamKind kind = ParamKind::number;
  double number = 0;   ///< number, integer
  std::string text;    ///< choice, text
  bool flag = false;   ///< boolean
  std::string inherits;  ///< "model.epsilon" / "model.gravity": a default that follows that model key
};

/// The controller section: its registered type and every parameter that type declares for the
/// scenario's model, defaults filled in (keys are the dotted keys of the registry, "gains.c11").
struct ControllerConfig {
  std::string type = "cascade";
  std::map<std::string, ParamValue> values;

  bool has(const std::string& key) const { return values.count(key) != 0; }
  /// The value of `key` (throws std::out_of_range naming the key if the type has no such key).
  double number(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  bool flag(const std::string& key) const;
  void set_number(const std::string& key, double v) {
    ParamValue& p = values[key];
    if (p.kind != ParamKind::integer) p.kind = ParamKind::number;
    p.number = v;
    p.inherits.clear();
  }
  void set_text(const std::string& key, const std::string& v) { values[key].kind = ParamKind::choice, values[key].text = v; }
};

enum class Coordinates { control_point, centre_of_gravity };

/// Initial state of a 6DOF model.
struct RigidBodyInitialState {
  Coordinates coordinates = Coordinates::centre_of_gravity;
  std::array<double, 3> position{};  ///< CG x or control point lambda [m]
  std::array<double, 3> velocity{};  ///< CG v or control point sigma [m/s]
  bool quaternion_given = false;
  std::array<double, 3> euler{};     ///< roll, pitch, yaw [rad] (2.27)
  std::array<double, 4> quaternion{1, 0, 0, 0};  ///< qw, qx, qy, qz (normalised)
  std::array<double, 3> body_rate{}; ///< omega_x, omega_y, omega_z [rad/s]
};

struct InitialStateConfig {
  Coordinates coordinates = Coordinates::control_point;
  /// control point: lambda_x, sigma_x, lambda_y, sigma_y, theta, omega;
  /// centre of gravity: x, vx, y, vy, theta, omega
  std::array<double, 6> values{};
  std::optional<RigidBodyInitialState> rigid_body;  ///< set for the 6DOF models
};

struct SimulationConfig {
  SimulationOptions options;
  double settle_tolerance = 0.05;
  HoverSet hover;  ///< simulation.recovery_*: the hover set of recovery_time
};

/// The actuators between the controller's command and the plant (section `actuators`,
/// docs/realism.md#actuators); the defaults are off. Units are the plant's input units: the PVTOL's
/// u1 [m/s^2] and u2 [rad/s^2], the 6DOF models' Tz [N] and tau [N m] (symmetric-vtol: Tx, Ty [N]).
struct ActuatorConfig {
  static constexpr double inf = std::numeric_limits<double>::infinity();
  double thrust_min = -inf, thrust_max = inf;  ///< u1 or Tz
  double torque_max = inf;       ///< |u2| (pvtol); |tau_i| (vtol6); |tau_z| (symmetric-vtol)
  double lateral_max = inf;      ///< |Tx|, |Ty| (symmetric-vtol)
  double thrust_rate_max = inf;  ///< |d/dt| of the applied thrust (needs the lag)
  double time_constant = 0;      ///< tau [s] of the first-order lag of every channel; 0 = none
};

/// Sensor noise and bias of the sampled-data mode (section `sensors`, docs/realism.md#sensors);
/// the defaults are off. The noise of sample k is drawn from the Random123 stream keyed by
/// (seed, run, k): a campaign sets seed and run to its seed and the run index.
struct SensorConfig {
  double position_std = 0, velocity_std = 0, attitude_std = 0, rate_std = 0;      ///< m, m/s, rad, rad/s
  double position_bias = 0, velocity_bias = 0, attitude_bias = 0, rate_bias = 0;  ///< on every component
  std::uint64_t seed = 0, run = 0;
  bool enabled() const {
    return position_std > 0 || velocity_std > 0 || attitude_std > 0 || rate_std > 0 || position_bias != 0 ||
           velocity_bias != 0 || attitude_bias != 0 || rate_bias != 0;
  }
};

struct Scenario {
  std::string source;  ///< file name (or "<string>") the scenario came from
  std::string name, description;
  ModelConfig model;
  ControllerConfig controller;
  InitialStateConfig initial_state;
  SimulationConfig simulation;
  ActuatorConfig actuators;
  SensorConfig sensors;
  std::string resolved_yaml;  ///< the scenario after overrides, as YAML (for summaries)
};

/// One `--set key.path=value` override (value parsed as YAML). An override that comes from a
/// file (a campaign's controller block, say) carries its origin so that errors point there.
struct Override {
  std::string path;
  std::string value;
  std::string origin_file{};  ///< empty: the command line
  int origin_line = 1, origin_column = 1;
};

/// Parse "key.path=value"; throws ConfigError naming the argument if malformed.
Override parse_override(const std::string& argument);

/// Apply overrides (in order) to a YAML tree, creating sections as needed. Throws ConfigError.
void apply_overrides(YAML::Node root, const std::vector<Override>& overrides);

/// Validate a scenario given as a YAML mapping node (marks give the error positions in `source`).
/// The node is edited in place by the overrides.
Scenario load_scenario_node(YAML::Node root, const std::string& source,
                            const std::vector<Override>& overrides = {});

/// Load and validate a scenario file, applying overrides in order. Throws ConfigError.
Scenario load_scenario_file(const std::string& path, const std::vector<Override>& overrides = {});

/// Set one numeric scenario key (e.g. "initial_state.lambda_x", "model.epsilon",
/// "controller.gains.c11") on a validated scenario, as campaign sampling does. Returns an empty
/// string on success, else what is wrong (unknown or non-numeric key, a key the scenario's model
/// does not have, value out of range). The model and initial-state keys act on the scenario's
/// model: on a 6DOF one (vtol6, symmetric-vtol) initial_state.x / lambda_x / roll / qw ... set
/// RigidBodyInitialState (switching its coordinates, and between angles and quaternion, as the
/// key implies), model.mass / inertia.* / eccentricity set RigidBodyModelConfig. Quaternion
/// components are stored as given: set all four, then normalise (a campaign run does).
std::string set_scenario_number(Scenario& s, const std::string& key, double value);

/// Whether `key` names a numeric scenario key that set_scenario_number accepts.
bool is_numeric_scenario_key(const std::string& key);

/// Same, from YAML text; `source` names it in error messages.
Scenario load_scenario_text(const std::string& yaml, const std::string& source,
                            const std::vector<Override>& overrides = {});

}  // namespace vtolkit::app
