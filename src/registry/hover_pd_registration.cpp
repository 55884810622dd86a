// Registration of the hover PD controller (include/vtolkit/control/hover_pd.hpp): the whole of
// what adding a controller takes besides its header and one line in registry.cpp.
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/hover_pd.hpp"

namespace vtolkit::app {
namespace {

using namespace param;

template <class T>
HoverPdController<T> make(const Scenario& s) {
  const ControllerConfig& c = s.controller;
  HoverPdController<T> k;
  k.gravity = T(c.number("gravity"));
  k.target = Vec2<T>(T(c.number("target.x")), T(c.number("target.y")));
  k.kp = T(c.number("gains.kp"));
  k.kd = T(c.number("gains.kd"));
  k.k_theta = T(c.number("gains.k_theta"));
  k.k_omega = T(c.number("gains.k_omega"));
  k.max_tilt = T(c.number("max_tilt"));
  return k;
}

std::vector<double> diagnostics(const HoverPdOutput<double>& o) { return {o.theta_d, o.a_cmd.x(), o.a_cmd.y()}; }

}  // namespace

ControllerEntry hover_pd_entry() {
  ControllerEntry e;
  e.name = "hover-pd";
  e.summary =
      "Linear small-angle PD hover law at the CG (not from the thesis; not global): u1 = g + ay, "
      "theta_d = clamp(-ax/g), u2 = -k_theta (theta - theta_d) - k_omega omega, with "
      "(ax, ay) = -kp (p - target) - kd p'.";
  e.thesis = "none (a baseline; include/vtolkit/control/hover_pd.hpp derives its linearisation)";
  e.plants = {"pvtol"};
  e.params = {num("target.x", "0", "m", "set-point of x"),
              num("target.y", "0", "m", "set-point of y"),
              positive("gains.kp", "1.0", "1/s^2", "position gain"),
              positive("gains.kd", "2.0", "1/s", "velocity gain"),
              positive("gains.k_theta", "16", "1/s^2", "roll gain"),
              positive("gains.k_omega", "8", "1/s", "roll-rate gain"),
              num("max_tilt", "0.5", "rad", "bound of the desired roll", 0.0, true, 1.5),
              positive("gravity", "model.gravity", "m/s^2", "g assumed by the controller")};
  e.diagnostic_columns = [](const Scenario&) { return std::vector<std::string>{"theta_d", "ax_cmd", "ay_cmd"}; };
  e.run = [](const Scenario& s, bool record, const RowSink* sink) {
    return run_closed_loop<PvtolAppPlant>(s, make<double>(s), record,
                                          [](std::vector<double>& row, double, const auto&, const auto&, const auto& out) {
                                            const auto v = diagnostics(out);
                                            row.insert(row.end(), v.begin(), v.end());
                                          },
                                          sink);
  };
  e.make = [](const Scenario& s) {
    return make_instance<PvtolAppPlant>(s, make<double>(s), make<float>(s), {"theta_d", "ax_cmd", "ay_cmd"},
                                        [](const auto& o, const auto&, const auto&) { return diagnostics(o); });
  };
  return e;
}

}  // namespace vtolkit::app
