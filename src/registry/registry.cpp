#include "registry/registry.hpp"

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
ControllerEntry approximate_linearisation_entry();  // approximate_linearisation_registration.cpp: HSM 1992 (baseline)

const std::vector<ControllerEntry>& controller_registry() {
  static const std::vector<ControllerEntry> entries = {cascade_entry(), feedback_linearisation_entry(),
                                                       hover_pd_entry(), aero_cascade_entry(),
                                                       geometric_se3_entry(), lqr_hover_entry(),
                                                       approximate_linearisation_entry()};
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

RunResult run_scenario(const Scenario& s, bool record_series) {
  return controller_entry(s).run(s, record_series, nullptr);
}
RunResult run_scenario(const Scenario& s, const RowSink& sink) { return controller_entry(s).run(s, true, &sink); }

std::vector<std::string> run_columns(const Scenario& s) {
  std::vector<std::string> c = plant_columns(s);
  const ControllerEntry& e = controller_entry(s);
  if (e.diagnostic_columns)
    for (const auto& d : e.diagnostic_columns(s)) c.push_back(d);
  return c;
}

std::unique_ptr<ControllerInstance> make_controller(const Scenario& s) { return controller_entry(s).make(s); }

}  // namespace vtolkit::app
