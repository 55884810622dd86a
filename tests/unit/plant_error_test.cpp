// The plant's parameter error (model.plant_error, docs/realism.md#plant-error): the plant flies
// m f_m, I f_I and the lever l f_l while every controller keeps model.mass, inertia.*, eccentricity.
//   * the plant's derivative is that of a symmetric vehicle built here with the scaled parameters;
//   * factors of 1 are bit-identical to the scenario without the keys over a whole run;
//   * the controller keeps its model: at t = 0 (the same state) full backstepping's command and its
//     extension thrust are the same with and without the error, while the plant's response differs;
//   * the keys are sampled by campaigns (set_scenario_number) and bad values are ConfigErrors at
//     their file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

const char* kScenario = R"(name: plant-error-test
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  plant_error: {mass: 1.1, inertia: 0.9, lever: 1.05}
controller:
  type: full-backstepping
  reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}
initial_state: {lambda_x: 0.3, lambda_y: -0.2, lambda_z: 0.1, sigma_y: 10, sigma_z: 0.5}
simulation: {duration: 1.0, sample_period: 0.05, rtol: 1.0e-9, atol: 1.0e-9}
)";

std::string edit(std::string t, const std::string& a, const std::string& b) {
  t.replace(t.find(a), a.size(), b);
  return t;
}
const std::string kNoError = edit(kScenario, "  plant_error: {mass: 1.1, inertia: 0.9, lever: 1.05}\n", "");

TEST(PlantError, PlantFliesTheScaledParameters) {
  const Scenario s = load_scenario_text(kScenario, "<test>");
  const RigidBodyAppPlant p = make_rigid_body_plant(s);
  SymmetricVtolParams<double> truth;  // written out: 2.2 kg, Ixx = Iyy = 0.045, Izz = 0.027, l = 0.21
  truth.mass = 2.2;
  truth.Ixx = 0.045;
  truth.Izz = 0.027;
  truth.eccentricity = 0.21;
  truth.gravity = 9.81;
  Vtol6<double> reference;
  reference.params = general_params(truth);
  RigidBodyState<double> st;
  st.velocity = Vec3<double>(1.0, -2.0, 0.5);
  st.attitude = normalised(Quaternion<double>{0.9, 0.2, -0.3, 0.1});
  st.body_rate = Vec3<double>(0.4, -0.7, 0.2);
  Vtol6Input<double> u;
  u.thrust = 23.0;
  u.torque = Vec3<double>(0.3, -0.2, 0.01);
  const Mat3<double> r = rotation_matrix(st.attitude);
  const RigidBodyState<double> got = p.derivative(st, u, r), want = reference.derivative(st, u, r);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(got.velocity[i], want.velocity[i], 1e-14 * (1 + std::abs(want.velocity[i]))) << i;
    EXPECT_NEAR(got.body_rate[i], want.body_rate[i], 1e-14 * (1 + std::abs(want.body_rate[i]))) << i;
  }
  // and not the model's (so the comparison above can fail)
  const RigidBodyAppPlant nominal = make_rigid_body_plant(load_scenario_text(kNoError, "<test>"));
  const RigidBodyState<double> n = nominal.derivative(st, u, r);
  EXPECT_GT((n.velocity - got.velocity).norm(), 0.5);
  EXPECT_GT((n.body_rate - got.body_rate).norm(), 0.5);
  // the control point of the metrics and of the initial state stays the model's c = Ixx/(m l)
  EXPECT_DOUBLE_EQ(p.control_point_offset, 0.05 / (2.0 * 0.2));
}

TEST(PlantError, UnitFactorsAreBitIdentical) {
  const Scenario base = load_scenario_text(kNoError, "<test>");
  const Scenario ones = load_scenario_text(edit(kScenario, "{mass: 1.1, inertia: 0.9, lever: 1.05}", "{mass: 1, inertia: 1, lever: 1}"), "<test>");
  const RunResult a = run_scenario(base, true), b = run_scenario(ones, true);
  ASSERT_EQ(a.report.status, RunStatus::ok);
  ASSERT_EQ(a.series.rows(), b.series.rows());
  ASSERT_EQ(a.series.columns, b.series.columns);
  for (std::size_t i = 0; i < a.series.rows(); ++i)
    for (std::size_t j = 0; j < a.series.columns.size(); ++j) ASSERT_EQ(a.series.at(i, j), b.series.at(i, j)) << i << " " << j;
}

TEST(PlantError, ControllerKeepsItsModel) {
  const RunResult a = run_scenario(load_scenario_text(kScenario, "<test>"), true);
  const RunResult b = run_scenario(load_scenario_text(kNoError, "<test>"), true);
  ASSERT_EQ(a.report.status, RunStatus::ok);
  for (const char* c : {"T_z", "tau_x", "tau_y", "T_ext", "lambda_x"})  // row 0: the same state, the same law
    EXPECT_EQ(a.series.at(0, a.series.column(c)), b.series.at(0, b.series.column(c))) << c;
  // T_ext(0) = m |lambda_r''(0) + g Ez| with the model's m = 2 kg (helix: |lambda_r''| = 20 * 0.5^2 = 5)
  EXPECT_NEAR(a.series.at(0, a.series.column("T_ext")), 2.0 * std::hypot(5.0, 9.81), 1e-9);
  const std::size_t last = a.series.rows() - 1;
  EXPECT_GT(std::abs(a.series.at(last, a.series.column("lambda_z")) - b.series.at(last, b.series.column("lambda_z"))), 1e-3);
}

TEST(PlantError, CampaignsSampleTheKeys) {
  Scenario s = load_scenario_text(kNoError, "<test>");
  EXPECT_EQ(set_scenario_number(s, "model.plant_error.mass", 0.95), "");
  EXPECT_EQ(set_scenario_number(s, "model.plant_error.inertia", 1.08), "");
  EXPECT_EQ(set_scenario_number(s, "model.plant_error.lever", 0.92), "");
  EXPECT_EQ(s.model.rigid_body->plant_error.mass, 0.95);
  EXPECT_EQ(s.model.rigid_body->plant_error.inertia, 1.08);
  EXPECT_EQ(s.model.rigid_body->plant_error.lever, 0.92);
  EXPECT_EQ(s.model.rigid_body->mass, 2.0);  // the model (the controllers') is unchanged
  EXPECT_NE(set_scenario_number(s, "model.plant_error.mass", 0.0), "");
  EXPECT_NE(set_scenario_number(s, "model.plant_error.lever", 11.0), "");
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

TEST(PlantError, BadValuesAreConfigErrors) {
  expect_error(edit(kScenario, "mass: 1.1,", "mass: 0,"), "model.plant_error.mass", "> 0", 7);
  expect_error(edit(kScenario, "lever: 1.05", "lever: -1"), "model.plant_error.lever", "> 0", 7);
  expect_error(edit(kScenario, "inertia: 0.9", "inertia: 20"), "model.plant_error.inertia", "<= 10", 7);
  expect_error(edit(kScenario, "lever: 1.05", "levr: 1.05"), "model.plant_error.levr", "unknown key", 7);
}

}  // namespace
