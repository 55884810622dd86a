// A scenario: the one description of a run that the CLI and Python share.
// YAML -> validated, typed Scenario; every error names file:line:col and the key.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "scenario/config_error.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace vtolkit::app {

struct ModelConfig {
  std::string type = "pvtol";
  double gravity = 1.0;
  double epsilon = 0.0;
};

struct ControllerConfig {
  std::string type = "cascade";
  std::string thrust_law = "modified-nonnegative";
  double weight_ratio = 1.0;
  std::string virtual_control = "plain";
  double b0 = 0.5;                  ///< saturated (4.14)
  std::string saturation = "tanh";
  double c0 = 0.8, D1 = 100, D2 = 20, K = 50;  ///< dynamic (4.18)-(4.23), (4.44)-(4.45)
  std::string repulsion = "thesis", deflection = "thesis";
  double c11 = 1, c12 = 2, c21 = 1, c22 = 2, d1 = 1, d2 = 2;
  std::optional<double> epsilon;  ///< default: the model's
  std::optional<double> gravity;  ///< default: the model's
};

enum class Coordinates { control_point, centre_of_gravity };

struct InitialStateConfig {
  Coordinates coordinates = Coordinates::control_point;
  /// control point: lambda_x, sigma_x, lambda_y, sigma_y, theta, omega;
  /// centre of gravity: x, vx, y, vy, theta, omega
  std::array<double, 6> values{};
};

struct SimulationConfig {
  SimulationOptions options;
  double settle_tolerance = 0.05;
};

struct Scenario {
  std::string source;  ///< file name (or "<string>") the scenario came from
  std::string name, description;
  ModelConfig model;
  ControllerConfig controller;
  InitialStateConfig initial_state;
  SimulationConfig simulation;
  std::string resolved_yaml;  ///< the scenario after overrides, as YAML (for summaries)
};

/// One `--set key.path=value` override (value parsed as YAML).
struct Override {
  std::string path;
  std::string value;
};

/// Parse "key.path=value"; throws ConfigError naming the argument if malformed.
Override parse_override(const std::string& argument);

/// Load and validate a scenario file, applying overrides in order. Throws ConfigError.
Scenario load_scenario_file(const std::string& path, const std::vector<Override>& overrides = {});

/// Same, from YAML text; `source` names it in error messages.
Scenario load_scenario_text(const std::string& yaml, const std::string& source,
                            const std::vector<Override>& overrides = {});

}  // namespace vtolkit::app
