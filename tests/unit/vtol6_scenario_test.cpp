// Scenario parsing and the registry for the 6DOF models and the feedback-linearisation baseline:
// defaults from the parameter table (gravity 9.81 for the 6DOF models, 1 for the PVTOL), initial
// states at the CG or the control point and as angles or a quaternion, the errors
// (file:line:col: key: message), the runners and their CSV columns.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "registry/parameters.hpp"
#include "registry/registry.hpp"
#include "registry/registry.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

const char* kVtol6 = R"(
model: {type: vtol6, mass: 1.5, inertia: {xx: 0.03, yy: 0.04, zz: 0.02}, eccentricity: 0.1}
controller: {type: feedback-linearisation, target: {x: 1, y: 2, z: 3, yaw: 0.5}}
initial_state: {x: 0.1, roll: 0.05, pitch: -0.02, yaw: 0.4, omega_x: 0.1}
simulation: {duration: 1.0}
)";

ConfigError parse_error(const std::string& yaml, const std::vector<Override>& sets = {}) {
  try {
    load_scenario_text(yaml, "test.yaml", sets);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return ConfigError("", 0, 0, "", "");
}

TEST(Vtol6Scenario, ParsesWithTableDefaults) {
  const Scenario s = load_scenario_text(kVtol6, "test.yaml");
  EXPECT_EQ(s.model.type, "vtol6");
  EXPECT_EQ(s.model.gravity, 9.81);
  ASSERT_TRUE(s.model.rigid_body);
  EXPECT_EQ(s.model.rigid_body->mass, 1.5);
  EXPECT_EQ(s.model.rigid_body->Iyy, 0.04);
  EXPECT_EQ(s.model.rigid_body->quaternion_gain, 1.0);
  EXPECT_EQ(s.controller.type, "feedback-linearisation");
  EXPECT_EQ(s.controller.number("target.z"), 3.0);
  EXPECT_EQ(s.controller.number("target.yaw"), 0.5);
  EXPECT_EQ(s.controller.text("yaw"), "linearise");
  EXPECT_EQ(s.controller.number("gains.kp"), 1.0);  // the registry's default
  ASSERT_TRUE(s.initial_state.rigid_body);
  EXPECT_EQ(s.initial_state.rigid_body->coordinates, Coordinates::centre_of_gravity);
  EXPECT_EQ(s.initial_state.rigid_body->euler[2], 0.4);
  // the PVTOL keeps g = 1 by default
  const Scenario p = load_scenario_text(
      "model: {type: pvtol}\ncontroller: {type: cascade}\ninitial_state: {}\nsimulation: {duration: 1}\n",
      "p.yaml");
  EXPECT_EQ(p.model.gravity, 1.0);
  EXPECT_FALSE(p.model.rigid_body);
  EXPECT_FALSE(p.initial_state.rigid_body);
  // symmetric: Iyy = Ixx
  const Scenario q = load_scenario_text(
      "model: {type: symmetric-vtol, inertia: {xx: 0.07}}\ncontroller: {type: feedback-linearisation}\n"
      "initial_state: {}\nsimulation: {duration: 1}\n",
      "q.yaml");
  EXPECT_EQ(q.model.rigid_body->Iyy, 0.07);
}

TEST(Vtol6Scenario, InitialStateAtTheControlPointAndAsQuaternion) {
  const std::string base =
      "model: {type: symmetric-vtol, mass: 2, inertia: {xx: 0.05, zz: 0.03}, eccentricity: 0.2}\n"
      "controller: {type: feedback-linearisation, yaw: damp}\nsimulation: {duration: 1}\n";
  const Scenario s = load_scenario_text(
      base + "initial_state: {lambda_x: 1, lambda_z: 2, sigma_y: 0.5, roll: 0.3, omega_x: 0.4}\n", "s.yaml");
  const double c = 0.05 / (2 * 0.2);
  EXPECT_DOUBLE_EQ(control_point_offset(s.model), c);
  const RigidBodyState<double> cg = initial_rigid_body_state(s);
  const ControlPoint6<double> p = to_control_point(cg, c);
  EXPECT_NEAR(p.lambda.x(), 1.0, 1e-15);
  EXPECT_NEAR(p.lambda.z(), 2.0, 1e-15);
  EXPECT_NEAR(p.sigma.y(), 0.5, 1e-15);
  EXPECT_NEAR(cg.position.y(), c * std::sin(0.3), 1e-15);  // r3 = (0, -sin phi, cos phi)
  // quaternion, normalised within 1e-3
  const Scenario q = load_scenario_text(base + "initial_state: {qw: 0.7071, qx: 0.7071}\n", "q.yaml");
  const RigidBodyState<double> s2 = initial_rigid_body_state(q);
  EXPECT_NEAR(s2.attitude.squared_norm(), 1.0, 1e-15);
  EXPECT_NEAR(euler_from_quaternion(s2.attitude).roll, 3.14159265358979 / 2, 1e-12);
}

TEST(Vtol6Scenario, ErrorsNameFileLineColumnAndKey) {
  // a cascade is a PVTOL controller
  auto e = parse_error("model: {type: vtol6}\ncontroller:\n  type: cascade\ninitial_state: {}\nsimulation: {duration: 1}\n");
  EXPECT_EQ(e.key(), "controller.type");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.message().find("not available for model \"vtol6\""), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("feedback-linearisation"), std::string::npos);
  // PVTOL keys are not 6DOF keys
  e = parse_error("model: {type: vtol6}\ncontroller: {type: feedback-linearisation}\n"
                  "initial_state: {theta: 1}\nsimulation: {duration: 1}\n");
  EXPECT_EQ(e.key(), "initial_state.theta");
  e = parse_error("model: {type: vtol6, epsilon: 0.1}\ncontroller: {type: feedback-linearisation}\n"
                  "initial_state: {}\nsimulation: {duration: 1}\n");
  EXPECT_EQ(e.key(), "model.epsilon");
  // Iyy is not a parameter of the symmetric vehicle
  e = parse_error("model: {type: symmetric-vtol, inertia: {yy: 0.1}}\ncontroller: {type: feedback-linearisation}\n"
                  "initial_state: {}\nsimulation: {duration: 1}\n");
  EXPECT_EQ(e.key(), "model.inertia.yy");
  // mixing coordinates or attitude forms
  const std::string head = "model: {type: vtol6}\ncontroller: {type: feedback-linearisation}\nsimulation: {duration: 1}\n";
  e = parse_error(head + "initial_state:\n  x: 1\n  lambda_y: 2\n");
  EXPECT_EQ(e.key(), "initial_state.lambda_y");
  EXPECT_EQ(e.line(), 6);
  e = parse_error(head + "initial_state: {roll: 1, qw: 1}\n");
  EXPECT_EQ(e.key(), "initial_state.qw");
  e = parse_error(head + "initial_state: {qw: 2}\n");
  EXPECT_EQ(e.key(), "initial_state.qw");
  EXPECT_NE(e.message().find("unit quaternion"), std::string::npos);
  // non-positive inertia
  e = parse_error("model: {type: vtol6, inertia: {xx: 0}}\ncontroller: {type: feedback-linearisation}\n"
                  "initial_state: {}\nsimulation: {duration: 1}\n");
  EXPECT_EQ(e.key(), "model.inertia.xx");
  // the PVTOL needs eps > 0, and has no yaw
  e = parse_error("model: {type: pvtol}\ncontroller: {type: feedback-linearisation}\ninitial_state: {}\n"
                  "simulation: {duration: 1}\n");
  EXPECT_EQ(e.key(), "model.epsilon");
  EXPECT_NE(e.message().find("dynamic extension"), std::string::npos);
  e = parse_error("model: {type: pvtol, epsilon: 0.2}\ncontroller: {type: feedback-linearisation, target: {yaw: 1}}\n"
                  "initial_state: {}\nsimulation: {duration: 1}\n");
  EXPECT_EQ(e.key(), "controller.target.yaw");
  // no coupling: the decoupling matrix is singular
  e = parse_error("model: {type: vtol6, eccentricity: 0}\ncontroller: {type: feedback-linearisation}\n"
                  "initial_state: {}\nsimulation: {duration: 1}\n");
  EXPECT_EQ(e.key(), "model.eccentricity");
  EXPECT_EQ(e.line(), 1);
  // an override is named as such
  e = parse_error(kVtol6, {Override{"model.mass", "-1"}});
  EXPECT_EQ(e.file(), "<command line --set>");
  EXPECT_EQ(e.key(), "model.mass");
}

TEST(Vtol6Scenario, RunsWithTheColumnsItDeclares) {
  const Scenario s = load_scenario_text(kVtol6, "test.yaml");
  const RunResult r = run_scenario(s);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  // the plant's columns, then the controller's diagnostics
  std::vector<std::string> expected = plant_entry("vtol6").state_columns;
  for (const char* c : {"ax_cmd", "ay_cmd", "az_cmd", "yaw_error"}) expected.push_back(c);
  EXPECT_EQ(r.series.columns, expected);
  EXPECT_EQ(run_columns(s), expected);
  EXPECT_EQ(r.series.rows(), 101u);
  // the outputs move towards the target on the linear response; yaw too
  const std::size_t last = r.series.rows() - 1;
  EXPECT_LT(std::abs(r.series.at(last, r.series.column("z")) - 3.0), 3.0);
  EXPECT_GT(r.series.at(last, r.series.column("z")), 0.5);
  // the quaternion column is unit and the angles agree with it
  const double w = r.series.at(last, r.series.column("qw")), x = r.series.at(last, r.series.column("qx")),
               y = r.series.at(last, r.series.column("qy")), z = r.series.at(last, r.series.column("qz"));
  EXPECT_NEAR(w * w + x * x + y * y + z * z, 1.0, 1e-12);
  EXPECT_GT(r.metric_or_nan("cost_mu"), 0.0);

  // the PVTOL with eps > 0
  const Scenario p = load_scenario_text(
      "model: {type: pvtol, epsilon: 0.3}\ncontroller: {type: feedback-linearisation, target: {x: 0.5}}\n"
      "initial_state: {x: 0.5, theta: 0.01}\nsimulation: {duration: 3}\n",
      "p.yaml");
  const RunResult rp = run_scenario(p);
  ASSERT_EQ(rp.report.status, RunStatus::ok);
  std::vector<std::string> expected_p = plant_entry("pvtol").state_columns;
  for (const char* c : {"ax_cmd", "ay_cmd"}) expected_p.push_back(c);
  EXPECT_EQ(rp.series.columns, expected_p);
  EXPECT_EQ(run_columns(p), expected_p);
  const std::size_t lp = rp.series.rows() - 1;
  EXPECT_NEAR(rp.series.at(lp, rp.series.column("x")), 0.5, 1e-7);  // held
  EXPECT_GT(std::abs(rp.series.at(lp, rp.series.column("theta"))), 0.5);  // fell: theta'' = (g/eps) sin theta
}

TEST(Vtol6Scenario, SampledDataControlHoldsTheInputs) {
  const Scenario s = load_scenario_text(kVtol6, "test.yaml", {Override{"simulation.control_rate", "200"}});
  const RunResult r = run_scenario(s);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  const Scenario c = load_scenario_text(kVtol6, "test.yaml");
  const RunResult rc = run_scenario(c);
  // close to the continuous run, not identical
  const std::size_t z = r.series.column("z"), last = r.series.rows() - 1;
  EXPECT_NEAR(r.series.at(last, z), rc.series.at(last, z), 1e-2);
  EXPECT_NE(r.series.at(last, z), rc.series.at(last, z));
}

TEST(Vtol6Scenario, TableListsTheModelsWithUnits) {
  const ComponentSpec* v = find_component("model", "vtol6");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->find("mass")->units, "kg");
  EXPECT_EQ(v->find("inertia.xx")->units, "kg m^2");
  EXPECT_EQ(v->find("gravity")->default_text, "9.81");
  ASSERT_NE(find_component("model", "symmetric-vtol"), nullptr);
  const ComponentSpec* fl = find_component("controller", "feedback-linearisation");
  ASSERT_NE(fl, nullptr);
  EXPECT_TRUE(fl->applies_to("pvtol"));
  EXPECT_TRUE(fl->applies_to("vtol6"));
  EXPECT_FALSE(find_component("controller", "cascade")->applies_to("vtol6"));
  EXPECT_EQ(find_component_for_model("initial_state", "vtol6")->name, "rigid-body");
  EXPECT_EQ(find_component_for_model("initial_state", "pvtol")->name, "");
  EXPECT_EQ(find_component_for_model("initial_state", "symmetric-vtol")->find("omega_z")->units, "rad/s");
  // campaign sampling refuses the PVTOL-only keys on a 6DOF scenario (initial_state.x is a 6DOF
  // key too: the CG position)
  Scenario s = load_scenario_text(kVtol6, "test.yaml");
  EXPECT_FALSE(set_scenario_number(s, "initial_state.theta", 1.0).empty());
  EXPECT_TRUE(set_scenario_number(s, "initial_state.x", 1.0).empty());
}

}  // namespace
