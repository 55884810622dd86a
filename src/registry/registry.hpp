// The registry: the one table of plants and controllers. A controller type registers once
// (ControllerEntry: its name, the plants it runs on, its parameters with default, unit, range and
// meaning, its diagnostic columns, its runner and its step-by-step factory); `vtolkit run`, `list`,
// `mc`, `reproduce`, the Python module and the generic test suite all read it. A plant (PlantEntry)
// owns its metrics, so every controller on it is measured the same way. docs/design.md explains
// how to add a controller.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "registry/parameters.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/models/vtol6.hpp"
#include "vtolkit/sim/metrics.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace vtolkit::app {

/// Sampled time histories, row-major, one row per sample.
struct TimeSeries {
  std::vector<std::string> columns;
  std::vector<double> data;
  std::size_t rows() const { return columns.empty() ? 0 : data.size() / columns.size(); }
  double at(std::size_t row, std::size_t col) const { return data[row * columns.size() + col]; }
  std::size_t column(const std::string& name) const;  ///< index; throws if absent
};

/// One metric of a plant: name, unit, definition, and how it is read off the run's features.
struct MetricSpec {
  std::string name, unit, definition;
  std::function<std::optional<double>(const RunMetrics&)> value;  ///< nullopt: undefined (not settled)
};

/// A plant (a model.type): its metrics and its CSV columns.
struct PlantEntry {
  std::string name;
  std::vector<MetricSpec> metrics;
  std::vector<std::string> state_columns;  ///< columns every run on it writes, before the controller's
  const MetricSpec* find_metric(const std::string& name) const;
  std::vector<std::string> metric_names() const;
  const std::vector<std::string>& metric_names_ref() const { return names_; }
  std::vector<std::string> names_;  ///< filled by the registry: metric_names() once
};

/// The plant entry of a model type (throws std::invalid_argument if unknown).
const PlantEntry& plant_entry(const std::string& model_type);
const std::vector<PlantEntry>& plant_registry();

/// A per-run quantity a controller declares (ControllerEntry::run_quantities): one of its diagnostic
/// columns reduced over the run's sampled rows (every simulation.sample_period, not the integrator's
/// steps). Campaigns write them to runs.csv after the plant's metrics and can summarise them.
struct RunQuantitySpec {
  enum class Reduce { max, mean, count_below };
  std::string name, unit, definition;
  std::string column;            ///< the diagnostic column it reduces
  Reduce reduce = Reduce::max;
  double threshold = 0.5;        ///< count_below: the number of rows with column < threshold
};

struct RunResult {
  TimeSeries series;
  RunMetrics metrics;  ///< the features; read them by name through the plant
  SimulationReport report;
  const PlantEntry* plant = nullptr;
  /// A metric by name (nullopt: undefined, e.g. settle_time of a run that did not settle). Throws
  /// std::out_of_range for a name the plant does not have.
  std::optional<double> metric(const std::string& name) const;
  /// The metric, or NaN when undefined.
  double metric_or_nan(const std::string& name) const;
  /// The controller's run quantities (ControllerEntry::run_quantities), in its order; NaN for a run
  /// without sampled rows.
  std::vector<std::pair<std::string, double>> quantities;
  std::optional<double> quantity(const std::string& name) const;  ///< nullopt: not declared
};

/// One evaluation of a controller from the step-by-step interface: plant state in, plant input,
/// memory rate and diagnostics out (vectors named by the instance).
struct ControllerEvaluation {
  std::vector<double> input, memory_rate, diagnostics;
  bool singular = false, finite = true;
};

/// A controller built from a scenario, evaluated step by step (Python, the generic tests).
class ControllerInstance {
 public:
  virtual ~ControllerInstance() = default;
  virtual std::vector<std::string> state_names() const = 0;       ///< the plant state layout
  virtual std::vector<std::string> input_names() const = 0;       ///< the plant input layout
  virtual std::vector<std::string> diagnostic_names() const = 0;  ///< the controller's diagnostics
  virtual std::size_t memory_size() const = 0;
  virtual std::vector<std::string> memory_names() const = 0;     ///< the memory layout
  virtual std::vector<double> initial_memory(double t, const std::vector<double>& state) const = 0;
  virtual ControllerEvaluation evaluate(double t, const std::vector<double>& state,
                                        const std::vector<double>& memory) const = 0;
  /// The same law in float (what firmware runs), inputs only.
  virtual std::vector<double> evaluate_float(double t, const std::vector<double>& state,
                                             const std::vector<double>& memory) const = 0;
  /// The scenario's initial plant state in this layout.
  virtual std::vector<double> scenario_initial_state() const = 0;
};

/// Receives each sampled row as soon as it is computed (streamed output: the run then keeps no
/// series in memory). `n` is the number of columns.
using RowSink = std::function<void(const double* row, std::size_t n)>;

/// Reports a configuration error at the position of `key` (the entry's parse hook uses it).
using FailAt = std::function<void(const std::string& key, const std::string& message)>;

/// A registered controller type.
struct ControllerEntry {
  std::string name, summary, thesis;
  std::vector<std::string> plants;   ///< model types it runs on
  std::vector<ParamSpec> params;     ///< ParamSpec::plants restricts a key to some of them
  /// Cross-key checks and derived defaults after the generic validation (optional). `given` lists
  /// the keys the scenario set.
  std::function<void(Scenario&, const std::vector<std::string>& given, const FailAt&)> finalize;
  /// The controller's own CSV columns for this scenario (after the plant's).
  std::function<std::vector<std::string>(const Scenario&)> diagnostic_columns;
  /// Build the closed loop and run it (numerical failure is report.status, never an exception).
  /// With a sink, the rows go to it as they are computed and the series stays empty.
  std::function<RunResult(const Scenario&, bool record_series, const RowSink* sink)> run;
  /// The step-by-step object.
  std::function<std::unique_ptr<ControllerInstance>(const Scenario&)> make;
  /// Per-run quantities reduced from the diagnostic columns (optional; e.g. the inversion's iteration
  /// and non-convergence counts of aero-cascade). run_scenario() fills RunResult::quantities.
  std::vector<RunQuantitySpec> run_quantities;
  bool supports(const std::string& model_type) const;
};

/// Every registered controller, in the order `vtolkit list` prints them.
const std::vector<ControllerEntry>& controller_registry();
const ControllerEntry* find_controller(const std::string& name);
const ControllerEntry& controller_entry(const Scenario& s);  ///< throws if none

/// Run a scenario to the end (or to its failure time). Does not throw for numerical failure:
/// that is report.status.
RunResult run_scenario(const Scenario& s, bool record_series = true);
/// The same with every sampled row handed to `sink` as it is computed (the series stays empty:
/// memory does not grow with the number of samples). `vtolkit run -o` streams its CSV this way.
RunResult run_scenario(const Scenario& s, const RowSink& sink);

/// The CSV column names of a run of this scenario: the plant's, then the controller's.
std::vector<std::string> run_columns(const Scenario& s);

/// The step-by-step controller of a scenario.
std::unique_ptr<ControllerInstance> make_controller(const Scenario& s);

// ---- model helpers shared by the registrations (plant_registry.cpp) -------------------------
/// The general-model parameters (2.30) of a vtol6 or symmetric-vtol model section (a symmetric
/// vehicle as (2.44): I = diag(Ixx, Ixx, Izz), E of (2.38)).
Vtol6Params<double> make_vtol6_params(const ModelConfig& m);
/// Offset c of the control point along the thrust axis, Ixx / (m l) (2.47); 0 when l = 0.
double control_point_offset(const ModelConfig& m);
/// The initial CG state of a 6DOF scenario (converting from the control point if needed).
RigidBodyState<double> initial_rigid_body_state(const Scenario& s);
/// The PVTOL model of a scenario and its initial CG state (converting from the control point with
/// the model's epsilon if needed).
Pvtol<double> make_pvtol(const ModelConfig& m);
PvtolState<double> initial_cg_state(const Scenario& s);

}  // namespace vtolkit::app
