// Writers for run results: the time-series CSV and the JSON summary.
#pragma once

#include <ostream>
#include <string>

#include "registry/registry.hpp"

namespace vtolkit::app {

void write_csv(std::ostream& out, const TimeSeries& series);

/// JSON summary: scenario, integrator, status, metrics (non-finite values are null).
std::string summary_json(const Scenario& s, const RunResult& r);

}  // namespace vtolkit::app
