#include "io/run_output.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"

namespace vtolkit::app {

void write_csv(std::ostream& out, const TimeSeries& s) {
  for (std::size_t i = 0; i < s.columns.size(); ++i) out << (i ? "," : "") << s.columns[i];
  out << '\n';
  const std::size_t n = s.columns.size();
  std::string line;
  for (std::size_t r = 0; r < s.rows(); ++r) {
    line.clear();
    for (std::size_t c = 0; c < n; ++c) {
      if (c) line += ',';
      line += format_double(s.data[r * n + c]);
    }
    line += '\n';
    out << line;
  }
}


std::string summary_json(const Scenario& s, const RunResult& r) {
  nlohmann::json j;
  j["scenario"] = {{"source", s.source}, {"name", s.name}, {"resolved", s.resolved_yaml}};
  const auto& o = s.simulation.options;
  j["integrator"] = {{"method", to_string(o.integrator)},
                     {"rtol", o.rtol},
                     {"atol", o.atol},
                     {"fixed_step", o.fixed_step},
                     {"control_rate", o.control_rate},
                     {"steps", r.report.steps},
                     {"rhs_evaluations", r.report.rhs_evaluations},
                     {"events", r.report.events},
                     {"locate_events", o.locate_events}};
  j["status"] = to_string(r.report.status);
  j["t_end"] = r.report.t_end;
  if (!r.report.message.empty()) j["message"] = r.report.message;
  // the plant's metrics (the same definitions for every controller on it), with their units
  if (r.plant) {
    nlohmann::json& m = j["metrics"];
    m = nlohmann::json::object();
    for (const MetricSpec& spec : r.plant->metrics) {
      const std::optional<double> v = spec.value(r.metrics);
      m[spec.name] = v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json();
      j["metric_units"][spec.name] = spec.unit;
    }
    m["settle_tolerance"] = r.metrics.settle_tolerance;
    m["recovery_set"] = {{"position", r.metrics.hover.position}, {"speed", r.metrics.hover.speed},
                         {"tilt", r.metrics.hover.tilt}, {"rate", r.metrics.hover.rate}};
    j["model"] = r.plant->name;
  }
  return j.dump(2) + "\n";
}

}  // namespace vtolkit::app
