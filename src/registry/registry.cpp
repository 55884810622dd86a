#include "registry/registry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "registry/run_loop.hpp"

namespace vtolkit::app {

// The registrations (one function per controller type, each in its own file). Adding a controller
// is its header in include/vtolkit/control/, its registration file, and one line here.
ControllerEntry cascade_entry();                 // cascade_registration.cpp: Chapters 3-5
ControllerEntry feedback_linearisation_entry();  // feedback_linearisation_registration.cpp: section 2.4
ControllerEntry hover_pd_entry();                // hover_pd_registration.cpp: a small linear hover law
ControllerEntry aero_cascade_entry();            // aero_cascade_registration.cpp: Chapter 6
ControllerEntry geometric_se3_entry();           // geometric_se3_registration.cpp: Lee et al. 2010 (baseline)
ControllerEntry lqr_hover_entry();               // lqr_hover_registration.cpp: LQR about hover (baseline)
ControllerEntry full_backstepping_entry();       // full_backstepping_registration.cpp: Chapter 7
ControllerEntry approximate_linearisation_entry();  // approximate_linearisation_registration.cpp: HSM 1992 (baseline)
ControllerEntry filter_backstepping_entry();      // filter_backstepping_registration.cpp: Chapter 7
ControllerEntry px4_cascade_entry();              // px4_cascade_registration.cpp: PX4-style cascade (baseline)

const std::vector<ControllerEntry>& controller_registry() {
  static const std::vector<ControllerEntry> entries = {cascade_entry(), feedback_linearisation_entry(),
                                                       hover_pd_entry(), aero_cascade_entry(),
                                                       geometric_se3_entry(), lqr_hover_entry(),
                                                       approximate_linearisation_entry(), full_backstepping_entry(),
                                                       filter_backstepping_entry(), px4_cascade_entry()};
  return entries;
}

bool ControllerEntry::supports(const std::string& model_type) const {
  for (const auto& p : plants)
    if (p == model_type) return true;
  return false;
}

const ControllerEntry* find_controller(const std::string& name) {
  for (const auto& e : controller_registry())
    if (e.name == name) return &e;
  return nullptr;
}

const ControllerEntry& controller_entry(const Scenario& s) {
  const ControllerEntry* e = find_controller(s.controller.type);
  if (!e || !e->supports(s.model.type))
    throw std::invalid_argument("no controller " + s.controller.type + " for model " + s.model.type);
  return *e;
}

namespace {

/// Reduces the run quantities of a controller over the sampled rows as they pass.
class QuantityReducer {
 public:
  QuantityReducer(const ControllerEntry& e, const Scenario& s) : specs_(&e.run_quantities) {
    const std::vector<std::string> cols = run_columns(s);
    for (const auto& q : e.run_quantities) {
      std::size_t c = 0;
      while (c < cols.size() && cols[c] != q.column) ++c;
      if (c == cols.size())
        throw std::logic_error("run quantity " + q.name + " of " + e.name + ": no column " + q.column);
      index_.push_back(c);
    }
    acc_.assign(index_.size(), 0.0);
    if (!index_.empty())
      for (std::size_t i = 0; i < index_.size(); ++i)
        if ((*specs_)[i].reduce == RunQuantitySpec::Reduce::max) acc_[i] = -INFINITY;
  }
  void row(const double* r) {
    ++rows_;
    for (std::size_t i = 0; i < index_.size(); ++i) {
      const double v = r[index_[i]];
      switch ((*specs_)[i].reduce) {
        case RunQuantitySpec::Reduce::max: acc_[i] = std::isnan(v) || std::isnan(acc_[i]) ? NAN : std::max(acc_[i], v); break;
        case RunQuantitySpec::Reduce::mean: acc_[i] += v; break;
        case RunQuantitySpec::Reduce::count_below: acc_[i] += v < (*specs_)[i].threshold ? 1.0 : 0.0; break;
      }
    }
  }
  void finish(RunResult& r) const {
    for (std::size_t i = 0; i < index_.size(); ++i) {
      double v = acc_[i];
      if (rows_ == 0) v = NAN;
      else if ((*specs_)[i].reduce == RunQuantitySpec::Reduce::mean) v /= double(rows_);
      r.quantities.emplace_back((*specs_)[i].name, v);
    }
  }

 private:
  const std::vector<RunQuantitySpec>* specs_;
  std::vector<std::size_t> index_;
  std::vector<double> acc_;
  std::size_t rows_ = 0;
};

}  // namespace

RunResult run_scenario(const Scenario& s, bool record_series) {
  const ControllerEntry& e = controller_entry(s);
  if (e.run_quantities.empty()) return e.run(s, record_series, nullptr);
  QuantityReducer q(e, s);
  RunResult r;
  if (record_series) {
    r = e.run(s, true, nullptr);
    for (std::size_t i = 0; i < r.series.rows(); ++i) q.row(r.series.data.data() + i * r.series.columns.size());
  } else {  // the rows stream through the reducer and are not kept
    const RowSink sink = [&](const double* row, std::size_t) { q.row(row); };
    r = e.run(s, true, &sink);
  }
  q.finish(r);
  return r;
}

RunResult run_scenario(const Scenario& s, const RowSink& sink) {
  const ControllerEntry& e = controller_entry(s);
  if (e.run_quantities.empty()) return e.run(s, true, &sink);
  QuantityReducer q(e, s);
  const RowSink both = [&](const double* row, std::size_t n) {
    q.row(row);
    sink(row, n);
  };
  RunResult r = e.run(s, true, &both);
  q.finish(r);
  return r;
}

std::optional<double> RunResult::quantity(const std::string& name) const {
  for (const auto& [n, v] : quantities)
    if (n == name) return v;
  return std::nullopt;
}

std::vector<std::string> run_columns(const Scenario& s) {
  std::vector<std::string> c = plant_columns(s);
  const ControllerEntry& e = controller_entry(s);
  if (e.diagnostic_columns)
    for (const auto& d : e.diagnostic_columns(s)) c.push_back(d);
  return c;
}

std::unique_ptr<ControllerInstance> make_controller(const Scenario& s) { return controller_entry(s).make(s); }

}  // namespace vtolkit::app
