// The registry: scenario configuration -> model and controller objects, and the one path from a
// Scenario to a result used by the CLI, the Python module and campaigns.
#pragma once

#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/any_virtual_control.hpp"
#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/sim/metrics.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace vtolkit::app {

using PvtolCascade =
    CascadeController<double, AnyVirtualControl<double>, AnyThrustLaw<double>>;

Pvtol<double> make_pvtol(const ModelConfig& m);
AnyThrustLaw<double> make_thrust_law(const ControllerConfig& c);
AnyVirtualControl<double> make_virtual_control(const ControllerConfig& c, double gravity);
PvtolCascade make_pvtol_cascade(const ControllerConfig& c, const ModelConfig& m);

/// The initial CG state of the plant described by a scenario (converting from control-point
/// coordinates with the model's epsilon if needed).
PvtolState<double> initial_cg_state(const Scenario& s);

/// Sampled time histories, row-major, one row per sample.
struct TimeSeries {
  std::vector<std::string> columns;
  std::vector<double> data;
  std::size_t rows() const { return columns.empty() ? 0 : data.size() / columns.size(); }
  double at(std::size_t row, std::size_t col) const { return data[row * columns.size() + col]; }
  std::size_t column(const std::string& name) const;  ///< index; throws if absent
};

struct RunResult {
  TimeSeries series;
  RunMetrics metrics;
  SimulationReport report;
};

/// Run a scenario to the end (or to its failure time). Does not throw for numerical failure:
/// that is report.status.
RunResult run_scenario(const Scenario& s, bool record_series = true);

/// The CSV column names of a PVTOL run with this controller, in order: the common columns, then
/// ad_plain_x, ad_plain_y (the uncured -C1 lambda - C2 sigma) for saturated/dynamic virtual
/// controls, then delta_x, delta_y, delta_dot_x, delta_dot_y for the dynamic one.
std::vector<std::string> pvtol_columns(const ControllerConfig& c);

}  // namespace vtolkit::app
