// The generic suite: every registered controller x every plant it supports gets these tests
// without writing any (Crocoddyl's factory pattern, driven by the registry itself). A controller
// adds only the structural tests of its own derivation.
//   - finite outputs (or a reported `singular`) over random and extreme states
//   - the float twin (what firmware runs) agrees with double on ordinary states
//   - determinism: the same inputs give the same bits
//   - its parameters round-trip through the resolved YAML, and every numeric one can be sampled
//   - a closed-loop run from each standard start ends in a reported status with finite rows
//   - the columns a run writes are the ones the registry declares
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

struct Case {
  std::string controller, plant, variant;  ///< variant: "" or "key=value" (one choice changed)
};

/// A default scenario of `controller` on `plant` (epsilon 0.1 on the PVTOL, where feedback
/// linearisation needs it), with one choice changed.
std::string scenario_text(const Case& c, const std::string& initial_state, double duration = 4.0) {
  std::string model = "{type: " + c.plant + (c.plant == "pvtol" ? ", epsilon: 0.1" : "") + "}";
  std::string controller = "{type: " + c.controller;
  if (!c.variant.empty()) {
    const auto eq = c.variant.find('=');
    controller += ", " + c.variant.substr(0, eq) + ": " + c.variant.substr(eq + 1);
  }
  controller += "}";
  return "model: " + model + "\ncontroller: " + controller + "\ninitial_state: " + initial_state +
         "\nsimulation: {duration: " + std::to_string(duration) + ", sample_period: 0.05}\n";
}

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (const ControllerEntry& e : controller_registry())
    for (const std::string& plant : e.plants) {
      out.push_back({e.name, plant, ""});
      for (const ParamSpec& p : e.params)  // every value of every choice, one at a time
        if (p.kind == ParamKind::choice && p.applies_to(plant))
          for (const auto& v : p.choices)
            if (v != p.default_text && !(plant != "pvtol" && v == "thesis-raw"))
              out.push_back({e.name, plant, p.key + "=" + v});
    }
  return out;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string s = info.param.controller + "_" + info.param.plant + (info.param.variant.empty() ? "" : "_" + info.param.variant);
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s + "_" + std::to_string(info.index);
}

bool rigid(const Case& c) { return c.plant != "pvtol"; }

/// A random plant state: the PVTOL's (x, vx, y, vy, theta, omega) or the rigid body's 13 numbers
/// (unit quaternion), with positions and velocities up to `scale` and rates up to `rate`.
std::vector<double> random_state(std::mt19937& rng, bool rigid_body, double scale, double rate) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  if (!rigid_body)
    return {scale * u(rng), scale * u(rng), scale * u(rng), scale * u(rng), 3.14159 * u(rng), rate * u(rng)};
  std::vector<double> x(13);
  for (int i = 0; i < 6; ++i) x[i] = scale * u(rng);
  double n = 0;
  for (int i = 6; i < 10; ++i) n += (x[i] = u(rng)) * x[i];
  n = std::sqrt(n);
  for (int i = 6; i < 10; ++i) x[i] /= n;
  for (int i = 10; i < 13; ++i) x[i] = rate * u(rng);
  return x;
}

class EveryRegisteredController : public ::testing::TestWithParam<Case> {
 protected:
  Scenario scenario(const std::string& initial = "{}") const {
    return load_scenario_text(scenario_text(GetParam(), initial), "<generic>");
  }
};

TEST_P(EveryRegisteredController, OutputsAreFiniteOrReportedSingular) {
  const Scenario s = scenario();
  const auto c = make_controller(s);
  std::mt19937 rng(12345);
  int evaluated = 0, singular = 0;
  for (const auto& [scale, rate] : std::vector<std::pair<double, double>>{{1, 1}, {10, 10}, {1e3, 50}}) {
    for (int i = 0; i < 300; ++i) {
      const auto x = random_state(rng, rigid(GetParam()), scale, rate);
      const auto m = c->initial_memory(0.0, x);
      ASSERT_EQ(m.size(), c->memory_size());
      const ControllerEvaluation e = c->evaluate(0.5, x, m);
      ASSERT_EQ(e.input.size(), c->input_names().size());
      ASSERT_EQ(e.memory_rate.size(), c->memory_size());
      ASSERT_EQ(e.diagnostics.size(), c->diagnostic_names().size());
      const bool inputs_finite =
          std::all_of(e.input.begin(), e.input.end(), [](double v) { return std::isfinite(v); });
      EXPECT_EQ(e.finite, inputs_finite);
      // a command is either finite or flagged: never a silent NaN
      EXPECT_TRUE(inputs_finite || e.singular) << "state scale " << scale << " #" << i;
      ++evaluated;
      singular += e.singular;
    }
  }
  EXPECT_LT(singular, evaluated / 2) << "most random states should be regular";
}

TEST_P(EveryRegisteredController, FloatTwinAgreesWithDouble) {
  const Scenario s = scenario();
  const auto c = make_controller(s);
  std::mt19937 rng(777);
  std::vector<double> rel;
  for (int i = 0; i < 400; ++i) {
    const auto x = random_state(rng, rigid(GetParam()), 1.0, 1.0);
    const auto m = c->initial_memory(0.0, x);
    const ControllerEvaluation d = c->evaluate(0.25, x, m);
    if (d.singular || !d.finite) continue;
    const auto f = c->evaluate_float(0.25, x, m);
    ASSERT_EQ(f.size(), d.input.size());
    double scale = 1, err = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      scale = std::max(scale, std::abs(d.input[k]));
      err = std::max(err, std::abs(f[k] - d.input[k]));
    }
    rel.push_back(err / scale);
  }
  ASSERT_GT(rel.size(), 200u);
  std::sort(rel.begin(), rel.end());
  // single precision: typical error ~1e-7; near-singular states amplify it, so the bounds are on
  // the median and the 95th percentile
  EXPECT_LT(rel[rel.size() / 2], 1e-5);
  EXPECT_LT(rel[rel.size() * 95 / 100], 1e-3);
}

TEST_P(EveryRegisteredController, EvaluationAndRunsAreDeterministic) {
  const Scenario s = scenario("{}");
  const auto c = make_controller(s);
  std::mt19937 rng(99);
  const auto x = random_state(rng, rigid(GetParam()), 1.0, 1.0);
  const auto m = c->initial_memory(0.0, x);
  const auto a = c->evaluate(0.1, x, m), b = c->evaluate(0.1, x, m);
  EXPECT_EQ(a.input, b.input);
  EXPECT_EQ(a.memory_rate, b.memory_rate);
  const RunResult r1 = run_scenario(s, true), r2 = run_scenario(s, true);
  EXPECT_EQ(r1.series.data, r2.series.data);
  EXPECT_EQ(r1.report.steps, r2.report.steps);
}

TEST_P(EveryRegisteredController, ParametersRoundTripAndEveryNumberCanBeSampled) {
  const Scenario s = scenario();
  const Scenario again = load_scenario_text(s.resolved_yaml, "<resolved>");
  ASSERT_EQ(again.controller.values.size(), s.controller.values.size());
  for (const auto& [key, v] : s.controller.values) {
    ASSERT_TRUE(again.controller.has(key)) << key;
    const ParamValue& w = again.controller.values.at(key);
    EXPECT_EQ(v.kind, w.kind) << key;
    if (v.kind == ParamKind::number || v.kind == ParamKind::integer) {
      EXPECT_EQ(v.number, w.number) << key;
    } else {
      EXPECT_EQ(v.text, w.text) << key;
    }
  }
  // every numeric parameter listed for this plant: its value can be sampled, and a value outside
  // its range is refused
  const ControllerEntry& e = *find_controller(GetParam().controller);
  int numeric = 0;
  for (const ParamSpec& p : e.params) {
    if (!p.applies_to(GetParam().plant) || (p.kind != ParamKind::number && p.kind != ParamKind::integer)) continue;
    ++numeric;
    Scenario t = s;
    const std::string key = "controller." + p.key;
    EXPECT_TRUE(is_numeric_scenario_key(key)) << key;
    EXPECT_EQ(set_scenario_number(t, key, s.controller.number(p.key)), "") << key;
    if (p.min > -1e299) {
      EXPECT_NE(set_scenario_number(t, key, p.min - 1.0), "") << key;
    }
  }
  EXPECT_GT(numeric, 0);
}

TEST_P(EveryRegisteredController, ClosedLoopRunsFromTheStandardStartsEndInAReportedStatus) {
  const std::vector<std::string> starts =
      rigid(GetParam())
          ? std::vector<std::string>{"{x: 1, y: -0.5, z: 0.3}", "{roll: 3.0, pitch: 0.1}", "{omega_x: 8, omega_y: -6}"}
          : std::vector<std::string>{"{x: 1, y: -1}", "{theta: 3.1}", "{omega: 8}"};
  for (const auto& start : starts) {
    const Scenario s = scenario(start);
    const RunResult r = run_scenario(s, true);
    SCOPED_TRACE(start + ": " + to_string(r.report.status));
    EXPECT_EQ(r.series.columns, run_columns(s));
    EXPECT_TRUE(std::all_of(r.series.data.begin(), r.series.data.end(), [](double v) { return std::isfinite(v); }));
    if (r.report.status == RunStatus::ok) {
      EXPECT_DOUBLE_EQ(r.report.t_end, s.simulation.options.duration);
    } else {
      EXPECT_LT(r.report.t_end, s.simulation.options.duration);
    }
    ASSERT_TRUE(r.plant);
    for (const auto& m : r.plant->metrics) {  // every metric of the plant is defined or says why not
      const auto v = r.metric(m.name);
      if (v) {
        EXPECT_TRUE(std::isfinite(*v) || r.report.status != RunStatus::ok) << m.name;
      } else {
        // only the "from then on" metrics may be undefined: the run did not end inside their band
        EXPECT_TRUE(m.name == "settle_time" || m.name == "recovery_time") << m.name;
      }
    }
    // the controller's own columns are the ones its step-by-step object names
    const auto c = make_controller(s);
    const std::vector<std::string> plant = plant_entry(s.model.type).state_columns;
    std::vector<std::string> expected = plant;
    for (const auto& d : c->diagnostic_names()) expected.push_back(d);
    EXPECT_EQ(r.series.columns, expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryRegisteredController, ::testing::ValuesIn(all_cases()), case_name);

TEST(Registry, EveryPlantOfAControllerIsAPlantAndEveryControllerIsListed) {
  for (const ControllerEntry& e : controller_registry()) {
    EXPECT_FALSE(e.plants.empty()) << e.name;
    for (const auto& p : e.plants) EXPECT_NO_THROW(plant_entry(p)) << e.name << " on " << p;
    EXPECT_TRUE(find_component("controller", e.name)) << e.name;  // `vtolkit list` prints it
    EXPECT_TRUE(e.run && e.make && e.diagnostic_columns) << e.name;
  }
}

}  // namespace
