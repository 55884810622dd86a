// The plant's high-frequency CN error (model.aero.cn_error, include/vtolkit/aero/coefficient_error.hpp,
// docs/chapter7_filter.md section 1): CN_true = CN (1 + eps sin(k Re/Re_ref) sin(k_alpha alpha)).
//   * the plant's drag equals the formula evaluated here independently (CN of the first-order model,
//     Re, alpha and the force magnitude recomputed from their definitions (2.49)-(2.57));
//   * eps = 0 is bit-identical to the plant without the keys, in the derivative and in a whole run;
//   * the controller keeps its own model: aero-cascade's drag column is unchanged by the error;
//   * the keys parse, are sampled by campaigns (set_scenario_number) and bad values are ConfigErrors
//     at their file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "aero/aero_config.hpp"
#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/aero/aero_vtol6.hpp"
#include "vtolkit/aero/cylinder_vehicle.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

const char* kScenario = R"(name: cn-error-test
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero:
    type: first-order
    wind: {x: 8.0}
    cn_error: {epsilon: 0.3, k: 7.0, k_alpha: 3.0, re_ref: 2.0e4}
controller:
  type: aero-cascade
  reference: {type: constant}
initial_state: {x: 0.1, y: 0, z: 0, pitch: 0.3}
simulation: {duration: 0.3, sample_period: 0.05, rtol: 1.0e-10, atol: 1.0e-10}
)";

std::string edit(std::string t, const std::string& a, const std::string& b) {
  t.replace(t.find(a), a.size(), b);
  return t;
}

TEST(CnError, PlantForceIsTheFormula) {
  const Scenario s = load_scenario_text(kScenario, "<test>");
  ASSERT_TRUE(s.model.aero);
  AppAeroVtol6 p;
  configure_aero(p, s.model.aero.get());
  ASSERT_TRUE(p.cn_error.active());
  const auto fo = aero::cylinder_first_order_model<double>();  // the table the scenario names (fit-a)
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int n = 0; n < 200; ++n) {
    RigidBodyState<double> st;
    st.velocity = 6.0 * Vec3<double>(g(rng), g(rng), g(rng));
    st.attitude = normalised(Quaternion<double>{g(rng), g(rng), g(rng), g(rng)});
    const Mat3<double> r = rotation_matrix(st.attitude);
    const Vec3<double> r3 = r.col(2);
    // independently: (2.49)-(2.57) with the smoothed norms, then (7f.1)
    const Vec3<double> v = st.velocity - Vec3<double>(8.0, 0, 0);
    const double eps = p.drag.smoothing_speed;
    const double V = std::sqrt(v.squaredNorm() + eps * eps);
    const double sin_a = v.dot(r3) / V;
    const Vec3<double> w = v - v.dot(r3) * r3;
    const double nw = std::sqrt(w.squaredNorm() + eps * eps);
    const double re = 1.225 * V * p.drag.reference_length / 1.7894e-5;
    const double cn_true = fo.normal(re, sin_a) * (1.0 + 0.3 * std::sin(7.0 * re / 2.0e4) * std::sin(3.0 * std::asin(sin_a)));
    const Vec3<double> expected = -0.5 * 1.225 * p.drag.reference_area * cn_true * V * V * w / nw;
    const Vec3<double> got = p.aero_force(st, r);
    EXPECT_NEAR((got - expected).norm(), 0.0, 1e-12 * (1 + expected.norm())) << n;
    // and it differs from the unperturbed drag where the factor is not 1
    const Vec3<double> plain = aero::normal_drag(p.drag, p.coefficient, v, r3);
    const double f = cn_true / fo.normal(re, sin_a);
    EXPECT_NEAR((got - f * plain).norm(), 0.0, 1e-12 * (1 + plain.norm()));
  }
}

TEST(CnError, ZeroEpsilonIsBitIdentical) {
  const Scenario base = load_scenario_text(edit(kScenario, "    cn_error: {epsilon: 0.3, k: 7.0, k_alpha: 3.0, re_ref: 2.0e4}\n", ""), "<test>");
  const Scenario zero = load_scenario_text(edit(kScenario, "epsilon: 0.3", "epsilon: 0.0"), "<test>");
  ASSERT_FALSE(zero.model.aero->cn_error.active());
  const RunResult a = run_scenario(base, true), b = run_scenario(zero, true);
  ASSERT_EQ(a.report.status, RunStatus::ok);
  ASSERT_EQ(a.series.rows(), b.series.rows());
  ASSERT_EQ(a.series.columns, b.series.columns);
  for (std::size_t i = 0; i < a.series.rows(); ++i)
    for (std::size_t j = 0; j < a.series.columns.size(); ++j) ASSERT_EQ(a.series.at(i, j), b.series.at(i, j)) << i << " " << j;
}

TEST(CnError, ControllerKeepsItsModelAndThePlantColumnShowsTheTrueCn) {
  const Scenario on = load_scenario_text(kScenario, "<test>");
  const Scenario off = load_scenario_text(edit(kScenario, "epsilon: 0.3", "epsilon: 0.0"), "<test>");
  const RunResult a = run_scenario(on, true), b = run_scenario(off, true);
  ASSERT_EQ(a.report.status, RunStatus::ok);
  // row 0: the same state (pitched, so sin alpha != 0 in the 8 m/s wind), so the controller's model drag is the same and the plant's differs
  EXPECT_EQ(a.series.at(0, a.series.column("model_drag_x")), b.series.at(0, b.series.column("model_drag_x")));
  EXPECT_EQ(b.series.at(0, b.series.column("model_drag_x")), b.series.at(0, b.series.column("drag_x")));
  const double re = a.series.at(0, a.series.column("reynolds")), sa = a.series.at(0, a.series.column("sin_alpha"));
  const double f = 1.0 + 0.3 * std::sin(7.0 * re / 2.0e4) * std::sin(3.0 * std::asin(sa));
  EXPECT_GT(std::abs(f - 1.0), 1e-3);
  EXPECT_NEAR(a.series.at(0, a.series.column("cn")), f * b.series.at(0, b.series.column("cn")), 1e-12);
  EXPECT_NEAR(a.series.at(0, a.series.column("drag_x")), f * b.series.at(0, b.series.column("drag_x")), 1e-12);
}

TEST(CnError, CampaignsSampleTheKeys) {
  Scenario s = load_scenario_text(kScenario, "<test>");
  const auto shared = s.model.aero;
  EXPECT_EQ(set_scenario_number(s, "model.aero.cn_error.epsilon", 0.1), "");
  EXPECT_EQ(set_scenario_number(s, "model.aero.cn_error.k", 20.0), "");
  EXPECT_EQ(s.model.aero->cn_error.epsilon, 0.1);
  EXPECT_EQ(s.model.aero->cn_error.k, 20.0);
  EXPECT_EQ(shared->cn_error.epsilon, 0.3);  // a copy: the parsed model is shared between runs
  EXPECT_NE(set_scenario_number(s, "model.aero.cn_error.epsilon", 1.5), "");
  EXPECT_NE(set_scenario_number(s, "model.aero.cn_error.re_ref", 0.0), "");
}

void expect_error(const std::string& text, const std::string& key, const std::string& fragment, int line) {
  try {
    load_scenario_text(text, "s.yaml");
    ADD_FAILURE() << "no error for " << key;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.file(), "s.yaml") << e.what();
  }
}

TEST(CnError, BadValuesAreConfigErrors) {
  expect_error(edit(kScenario, "epsilon: 0.3", "epsilon: 1.2"), "model.aero.cn_error.epsilon", "<=", 10);
  expect_error(edit(kScenario, "epsilon: 0.3", "epsilon: -0.1"), "model.aero.cn_error.epsilon", ">=", 10);
  expect_error(edit(kScenario, "re_ref: 2.0e4", "re_ref: 0"), "model.aero.cn_error.re_ref", "> 0", 10);
  expect_error(edit(kScenario, "k: 7.0", "k: -7.0"), "model.aero.cn_error.k", ">=", 10);
  expect_error(edit(kScenario, "k_alpha: 3.0", "kalpha: 3.0"), "model.aero.cn_error.kalpha", "unknown key", 10);
  expect_error(edit(kScenario, "type: first-order", "type: none"), "model.aero.cn_error.epsilon", "no effect", 10);
}

}  // namespace
