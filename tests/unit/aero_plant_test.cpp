// The 6DOF plant with the normal drag (aero::AeroVtol6, model.aero of the scenarios):
//   * aero off is exactly Vtol6; aero on adds A(v - w, R ez)/m to v' and nothing else;
//   * still air: with no inputs the drag only dissipates (dE/dt = v.A <= 0); wind pushes a vehicle
//     at rest downwind, and moving with the wind cancels the drag;
//   * scenarios: model.aero keys parse (first-order, rbf from a model file, wind), the run records
//     the drag columns consistently with the plant, and its CG departs from the drag-free run by
//     (A/m) t^2 / 2 at first; bad aero keys and files are ConfigErrors at the right place.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "aero/aero_config.hpp"
#include "aero/aero_model_file.hpp"
#include "registry/registry.hpp"
#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/aero/aero_vtol6.hpp"
#include "vtolkit/aero/cylinder_vehicle.hpp"

#ifndef VTOLKIT_SOURCE_DIR
#define VTOLKIT_SOURCE_DIR "."
#endif

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

AppAeroVtol6 plant_with_first_order(const Vec3<double>& wind) {
  AppAeroVtol6 p;
  p.params.mass = 2.0;
  p.params.inertia = Vec3<double>(0.05, 0.05, 0.03);
  p.params.coupling = coupling_matrix(0.2);
  p.aero_enabled = true;
  p.drag = aero::cylinder_drag_params<double>();
  p.coefficient.model = aero::cylinder_first_order_model<double>();
  p.wind = wind;
  return p;
}

RigidBodyState<double> random_state(std::mt19937& rng) {
  std::normal_distribution<double> g;
  RigidBodyState<double> s;
  s.position = Vec3<double>(g(rng), g(rng), g(rng));
  s.velocity = 10.0 * Vec3<double>(g(rng), g(rng), g(rng));
  s.attitude = normalised(Quaternion<double>{g(rng), g(rng), g(rng), g(rng)});
  s.body_rate = Vec3<double>(g(rng), g(rng), g(rng));
  return s;
}

TEST(AeroVtol6, OffIsTheRigidBodyAndOnAddsTheDragOverTheMass) {
  std::mt19937 rng(1);
  AppAeroVtol6 p = plant_with_first_order(Vec3<double>(3, -1, 0.5));
  const Vtol6<double> body{p.params};
  for (int k = 0; k < 50; ++k) {
    const RigidBodyState<double> s = random_state(rng);
    Vtol6Input<double> u;
    u.thrust = 15 + k;
    u.torque = Vec3<double>(0.1, -0.2, 0.05);
    const Mat3<double> r = rotation_matrix(s.attitude);
    const RigidBodyState<double> d0 = body.derivative(s, u, r);
    p.aero_enabled = false;
    const RigidBodyState<double> off = p.derivative(s, u, r);
    EXPECT_EQ(off.velocity, d0.velocity);
    EXPECT_EQ(off.body_rate, d0.body_rate);
    p.aero_enabled = true;
    const RigidBodyState<double> on = p.derivative(s, u, r);
    const Vec3<double> a = aero::normal_drag(p.drag, p.coefficient, Vec3<double>(s.velocity - p.wind),
                                             Vec3<double>(r.col(2)));
    EXPECT_NEAR((on.velocity - d0.velocity - a / p.params.mass).norm(), 0.0, 1e-12 * (1 + a.norm()));
    EXPECT_EQ(on.position, d0.position);
    EXPECT_EQ(on.body_rate, d0.body_rate);  // at the CG: no aerodynamic moment
    EXPECT_EQ(on.attitude.w, d0.attitude.w);
    EXPECT_NEAR(a.dot(r.col(2)), 0.0, 1e-12 * (1 + a.norm()));  // normal force only
  }
}

TEST(AeroVtol6, StillAirDissipatesAndWindPushesDownwind) {
  std::mt19937 rng(2);
  const AppAeroVtol6 still = plant_with_first_order(Vec3<double>::Zero());
  const Vtol6<double> body{still.params};
  for (int k = 0; k < 50; ++k) {
    const RigidBodyState<double> s = random_state(rng);
    const Vtol6Input<double> none{};
    const RigidBodyState<double> d = still.derivative(s, none);
    // dE/dt with E = m|v|^2/2 + Omega^T I Omega/2 + m g z: the drag's power v.A
    const Vec3<double>& w = s.body_rate;
    const Vec3<double> iw = still.params.inertia.cwiseProduct(w);
    const double de = still.params.mass * s.velocity.dot(d.velocity) + iw.dot(d.body_rate) +
                      still.params.mass * still.params.gravity * d.position.z();
    EXPECT_LE(de, 1e-9);
    EXPECT_NEAR(de, s.velocity.dot(still.aero_force(s, rotation_matrix(s.attitude))), 1e-9 * (1 + std::abs(de)));
    (void)body;
  }
  const Vec3<double> wind(8, 0, 0);
  const AppAeroVtol6 windy = plant_with_first_order(wind);
  RigidBodyState<double> rest;  // upright, at rest
  const Vec3<double> f = windy.aero_force(rest, Mat3<double>::Identity());
  EXPECT_GT(f.x(), 5.0);  // q CD(Re = 1.4e5) V^2 = 0.0766 * 1.139 * 64 = 5.58 N
  EXPECT_NEAR(f.x(), 0.5 * 1.225 * 0.125 * windy.coefficient.normal(1.711e4 * 8.0, 0.0) * 64, 0.05);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
  rest.velocity = wind;  // drifting with the air: no drag
  EXPECT_LT(windy.aero_force(rest, Mat3<double>::Identity()).norm(), 1e-12);
}

std::string write_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "vtolkit_aero_plant_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

const char* kScenario = R"(name: aero-test
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero:
    type: first-order
    wind: {x: 8.0}
controller:
  type: feedback-linearisation
  yaw: damp
  target: {x: 0, y: 0, z: 0}
initial_state: {x: 0, y: 0, z: 0}
simulation: {duration: 0.05, sample_period: 0.01, rtol: 1.0e-11, atol: 1.0e-11}
)";

TEST(AeroScenario, FirstOrderInWindRecordsTheDragAndPushesTheCg) {
  const Scenario s = load_scenario_text(kScenario, "<test>");
  ASSERT_TRUE(s.model.aero);
  EXPECT_EQ(s.model.aero->type, "first-order");
  EXPECT_EQ(s.model.aero->wind[0], 8.0);
  const RunResult r = run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  EXPECT_EQ(r.series.columns, run_columns(s));
  const std::size_t cx = r.series.column("x"), cd = r.series.column("drag_x"), ca = r.series.column("airspeed");
  const double a0 = r.series.at(0, cd) / 2.0;  // A/m at t = 0
  EXPECT_NEAR(r.series.at(0, ca), 8.0, 1e-12);
  EXPECT_NEAR(r.series.at(0, cd), 5.58, 0.01);
  // the same run without aerodynamics
  const Scenario s0 = load_scenario_text(kScenario, "<test>", {{"model.aero.type", "none"}, {"model.aero.wind", "{}"}});
  EXPECT_FALSE(s0.model.aero);
  const RunResult r0 = run_scenario(s0, true);
  EXPECT_EQ(r0.series.columns, run_columns(s0));
  EXPECT_EQ(r.series.columns.size(), r0.series.columns.size() + aero_columns().size());  // the drag columns
  const std::size_t last = r.series.rows() - 1;
  const double t = r.series.at(last, 0);
  const double dx = r.series.at(last, cx) - r0.series.at(last, r0.series.column("x"));
  EXPECT_NEAR(dx, 0.5 * a0 * t * t, 0.05 * 0.5 * a0 * t * t);  // early: the controller has not reacted
}

TEST(AeroScenario, RbfModelFileFromTheFitTool) {
  // a small network fitted to the first-order samples, written as `vtolkit aero fit -o` does
  std::vector<AeroSample> data;
  const auto fo = aero::cylinder_first_order_model<double>();
  for (int i = 0; i < 25; ++i)
    for (int j = 0; j < 13; ++j) {
      const double re = std::exp(std::log(1e3) + (std::log(1e7) - std::log(1e3)) * i / 24.0);
      const double alpha = -1.5707963267948966 + 3.141592653589793 * j / 12.0;
      data.push_back({re, alpha, fo.normal(re, std::sin(alpha)), int(data.size()) + 2});
    }
  RbfFitOptions o;
  o.n_sin = 4;
  o.n_re = 12;
  const RbfFitResult fit = fit_rbf(data, o);
  std::ostringstream yaml;
  write_rbf_model(yaml, fit.network, {"test", "", &fit});
  write_file("net.yaml", yaml.str());
  std::string text = kScenario;
  text.replace(text.find("type: first-order"), 17, "type: rbf\n    file: net.yaml");
  const std::string path = write_file("scenario.yaml", text);
  const Scenario s = load_scenario_file(path);  // net.yaml is found next to the scenario
  ASSERT_TRUE(s.model.aero && s.model.aero->network);
  EXPECT_EQ(s.model.aero->network->n_re, 12);
  const RunResult r = run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  // the drag at t = 0 is the network's: q CN_net(Re, 0) V |w| (smoothed norms) at 8 m/s, and the coarse
  // network (9 centre intervals over 4 decades, near the crisis) is within 10% of the first-order
  // model's 5.58 N
  const double re = 1.225 * 8.0 * 0.25 / 1.7894e-5 * std::sqrt(1 + 0.01 * 0.01 / 64);
  const double expected = 0.5 * 1.225 * 0.125 * s.model.aero->network->normal(re, 0.0) * 8.0 * std::sqrt(64 + 1e-4);
  EXPECT_NEAR(r.series.at(0, r.series.column("drag_x")), expected, 1e-9 * expected);
  EXPECT_NEAR(r.series.at(0, r.series.column("drag_x")), 5.58, 0.56);
}

void expect_scenario_error(const std::string& text, const std::string& key, const std::string& fragment,
                           int line = 0) {
  try {
    load_scenario_text(text, "s.yaml");
    ADD_FAILURE() << "no error for " << key;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    if (line) {
      EXPECT_EQ(e.line(), line) << e.what();
    }
  }
}

TEST(AeroScenario, BadAeroKeysAreConfigErrors) {
  std::string t = kScenario;
  auto edit = [&](const std::string& a, const std::string& b) {
    std::string x = t;
    x.replace(x.find(a), a.size(), b);
    return x;
  };
  expect_scenario_error(edit("type: first-order", "type: spline"), "model.aero.type", "first-order", 8);
  expect_scenario_error(edit("type: first-order", "type: rbf"), "model.aero.file", "missing required field", 8);
  expect_scenario_error(edit("type: first-order", "type: rbf\n    file: /nonexistent/net.yaml"),
                        "model.aero.file", "cannot open", 9);
  expect_scenario_error(edit("type: first-order", "type: rbf\n    table: fit-b\n    file: x.yaml"),
                        "model.aero.table", "first-order only", 9);
  expect_scenario_error(edit("type: first-order", "type: none"), "model.aero.wind.x", "no effect", 9);
  expect_scenario_error(edit("wind: {x: 8.0}", "wind: {x: 8.0}\n    area: -1"), "model.aero.area", "> 0", 10);
  expect_scenario_error(edit("wind: {x: 8.0}", "wind: {x: 8.0}\n    colour: red"), "model.aero.colour", "unknown key", 10);
  // a bad model file is reported in that file
  write_file("bad.yaml", "type: rbf\nbasis: cross-flow\nre_range: [1, 10]\ncentres: [2, 2]\nwidth: [1, 1]\nweights:\n  - [1, 2]\n  - [1]\n");
  const std::string path = write_file("s2.yaml", edit("type: first-order", "type: rbf\n    file: bad.yaml"));
  try {
    load_scenario_file(path);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(e.file().find("bad.yaml"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 8) << e.what();
    EXPECT_EQ(e.key(), "weights[1]") << e.what();
  }
}

TEST(AeroScenario, ShippedExampleRuns) {
  const Scenario s = load_scenario_file(std::string(VTOLKIT_SOURCE_DIR) + "/scenarios/aero/cylinder_gust.yaml");
  ASSERT_TRUE(s.model.aero);
  const RunResult r = run_scenario(s, true);
  EXPECT_EQ(r.report.status, RunStatus::ok);
  // the CG is pushed downwind
  EXPECT_GT(r.series.at(r.series.rows() - 1, r.series.column("x")), 0.01);
}

}  // namespace
