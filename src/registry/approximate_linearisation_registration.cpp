// Registration of the Hauser-Sastry-Meyer approximate linearisation of the PVTOL
// (include/vtolkit/control/approximate_linearisation.hpp; docs/baselines.md#hsm).
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/approximate_linearisation.hpp"

namespace vtolkit::app {
namespace {

using namespace param;

template <class T>
ApproximateLinearisation<T> make(const Scenario& s) {
  const ControllerConfig& c = s.controller;
  ApproximateLinearisation<T> k;
  k.gravity = T(c.number("gravity"));
  k.target = Vec2<T>(T(c.number("target.x")), T(c.number("target.y")));
  k.k1 = T(c.number("gains.k1"));
  k.k2 = T(c.number("gains.k2"));
  k.k3 = T(c.number("gains.k3"));
  k.k4 = T(c.number("gains.k4"));
  return k;
}

const std::vector<std::string>& columns() {
  static const std::vector<std::string> c = {"xi1", "xi2", "v_x", "v_y"};
  return c;
}

std::vector<double> diagnostics(const ApproximateLinearisationOutput<double>& o) {
  return {o.u1, o.memory_rate.xi1, o.v.x(), o.v.y()};
}

/// The gains must make s^4 + k4 s^3 + k3 s^2 + k2 s + k1 Hurwitz (positive coefficients are not
/// enough): Routh-Hurwitz for a quartic with positive coefficients, k4 k3 > k2 and
/// k4 k3 k2 > k2^2 + k4^2 k1.
void finalize(Scenario& sc, const std::vector<std::string>&, const FailAt& fail) {
  const ControllerConfig& c = sc.controller;
  const double k1 = c.number("gains.k1"), k2 = c.number("gains.k2"), k3 = c.number("gains.k3"),
               k4 = c.number("gains.k4");
  if (!(k4 * k3 > k2) || !(k4 * k3 * k2 > k2 * k2 + k4 * k4 * k1))
    fail("gains", "s^4 + k4 s^3 + k3 s^2 + k2 s + k1 is not Hurwitz (Routh-Hurwitz needs k4 k3 > k2 and "
                  "k4 k3 k2 > k2^2 + k4^2 k1): the linearised error would not decay");
}

}  // namespace

ControllerEntry approximate_linearisation_entry() {
  ControllerEntry e;
  e.name = "approximate-linearisation";
  e.summary =
      "Hauser-Sastry-Meyer approximate linearisation of the PVTOL (Automatica 1992; not from the "
      "thesis): the model with eps = 0, u1 extended by two integrators (xi1 = u1, xi2 = u1'), is "
      "linearised to x'''' = v_x, y'''' = v_y, v = -k4 p''' - k3 p'' - k2 p' - k1 (p - target); the "
      "law ignores the plant's eps (tracking error O(eps)). Singular at xi1 = 0.";
  e.thesis = "none (the thesis's reference [26]; docs/baselines.md#hsm)";
  e.plants = {"pvtol"};
  e.params = {num("target.x", "0", "m", "set-point of x"),
              num("target.y", "0", "m", "set-point of y"),
              positive("gains.k1", "1", "1/s^4", "s^0 coefficient of s^4 + k4 s^3 + k3 s^2 + k2 s + k1"),
              positive("gains.k2", "4", "1/s^3", "s^1 coefficient"),
              positive("gains.k3", "6", "1/s^2", "s^2 coefficient"),
              positive("gains.k4", "4", "1/s", "s^3 coefficient (default (s + 1)^4)"),
              positive("gravity", "model.gravity", "m/s^2", "g assumed by the controller")};
  e.finalize = finalize;
  e.diagnostic_columns = [](const Scenario&) { return columns(); };
  e.run = [](const Scenario& s, bool record, const RowSink* sink) {
    return run_closed_loop<PvtolAppPlant>(s, make<double>(s), record,
                                          [](std::vector<double>& row, double, const auto&, const auto&, const auto& out) {
                                            const auto v = diagnostics(out);
                                            row.insert(row.end(), v.begin(), v.end());
                                          },
                                          sink);
  };
  e.make = [](const Scenario& s) {
    return make_instance<PvtolAppPlant>(s, make<double>(s), make<float>(s), columns(),
                                        [](const auto& o, const auto&, const auto&) { return diagnostics(o); },
                                        {"xi1", "xi2"});
  };
  return e;
}

}  // namespace vtolkit::app
