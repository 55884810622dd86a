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

namespace {
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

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
  const auto& m = r.metrics;
  j["metrics"] = {{"cost_mu", finite_or_null(m.cost_mu)},
                  {"cost_u1", finite_or_null(m.cost_u1)},
                  {"cost_u2", finite_or_null(m.cost_u2)},
                  {"cost_total", finite_or_null(m.cost_total)},
                  {"peak_mu", finite_or_null(m.peak_mu)},
                  {"peak_u1", finite_or_null(m.peak_u1)},
                  {"min_u1", finite_or_null(m.min_u1)},
                  {"peak_abs_u2", finite_or_null(m.peak_abs_u2)},
                  {"peak_psi", finite_or_null(m.peak_psi)},
                  {"initial_u1", finite_or_null(m.initial_u1)},
                  {"final_mu", finite_or_null(m.final_mu)},
                  {"final_theta", finite_or_null(m.final_theta)},
                  {"turns", finite_or_null(m.turns)},
                  {"settle_time", m.settle_time ? nlohmann::json(*m.settle_time) : nlohmann::json()},
                  {"settle_tolerance", m.settle_tolerance}};
  return j.dump(2) + "\n";
}

}  // namespace vtolkit::app
