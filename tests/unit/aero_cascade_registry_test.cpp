// The registry's aero-cascade (src/registry/aero_cascade_registration.cpp) against independent
// references: with aero_model: none it is the registry's drag-free `cascade` bit for bit (so every
// shared key reaches the controller as the cascade reads it); with the plant's model.aero its drag
// model is the plant's (the diagnostic model_drag against the plant's own aero_force); and the
// float twin (what firmware would run) agrees with the double controller.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/math/rotation.hpp"

namespace {

using namespace vtolkit;
using namespace vtolkit::app;

// scenarios/chapter6/cylinder_wind.yaml with a dynamic virtual control and a step reference, so that
// the memory and the reference keys are exercised too
std::string scenario(const std::string& type, const std::string& extra) {
  return "model:\n  type: symmetric-vtol\n  mass: 2.0\n  inertia: {xx: 0.05, zz: 0.03}\n  eccentricity: 0.2\n"
         "  aero: {type: first-order, table: fit-a, wind: {x: 8.0, y: -1.0, z: 0.5}}\n"
         "controller:\n  type: " + type + "\n" + extra +
         "  thrust_law: modified-nonnegative\n  attitude_error: sphere\n  virtual_control: dynamic\n"
         "  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 4, d2: 4}\n"
         "  reference: {type: step, position: {x: 1, y: 0, z: 0}, to: {x: 0, y: 2, z: 1}, time: 0.5}\n"
         "initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0}\nsimulation: {duration: 1}\n";
}

std::vector<double> random_state(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  RigidBodyState<double> s;
  s.position = Vec3<double>(n(rng), n(rng), n(rng)) * 2.0;
  s.velocity = Vec3<double>(n(rng), n(rng), n(rng)) * 3.0;
  const double a = 0.6 * std::abs(n(rng));
  const Vec3<double> axis = Vec3<double>(n(rng), n(rng), n(rng)).normalized();
  s.attitude = Quaternion<double>{std::cos(a / 2), axis.x() * std::sin(a / 2), axis.y() * std::sin(a / 2),
                                  axis.z() * std::sin(a / 2)};
  s.body_rate = Vec3<double>(n(rng), n(rng), 0.2 * n(rng));
  return state_vector(s);
}

std::vector<double> random_memory(std::mt19937_64& rng, std::size_t n) {
  std::normal_distribution<double> d(0.0, 0.3);
  std::vector<double> m(n);
  for (double& x : m) x = d(rng);
  return m;
}

std::size_t column(const std::vector<std::string>& names, const std::string& n) {
  return std::size_t(std::find(names.begin(), names.end(), n) - names.begin());
}

TEST(AeroCascadeRegistry, WithoutItsDragModelItIsTheRegistrysCascadeBitForBit) {
  const auto k0 = make_controller(load_scenario_text(scenario("cascade", ""), "free.yaml"));
  const auto k1 = make_controller(load_scenario_text(scenario("aero-cascade", "  aero_model: none\n"), "aero.yaml"));
  ASSERT_EQ(k0->memory_size(), k1->memory_size());
  std::mt19937_64 rng(5);
  for (int i = 0; i < 300; ++i) {
    const auto x = random_state(rng);
    const auto m = random_memory(rng, k0->memory_size());
    const double t = 0.25 * (i % 5);  // both sides of the reference step
    const ControllerEvaluation a = k0->evaluate(t, x, m), b = k1->evaluate(t, x, m);
    ASSERT_EQ(a.input, b.input) << "state " << i;
    ASSERT_EQ(a.memory_rate, b.memory_rate) << "state " << i;
  }
}

TEST(AeroCascadeRegistry, ItsDragModelIsThePlantsAndTheFloatTwinAgrees) {
  for (const std::string inversion : {"numerical", "approximate"}) {
    const Scenario s = load_scenario_text(scenario("aero-cascade", "  inversion: " + inversion + "\n"), "aero.yaml");
    const auto k = make_controller(s);
    const RigidBodyAppPlant plant = make_rigid_body_plant(s);
    ASSERT_TRUE(plant.aero_enabled);
    const auto names = k->diagnostic_names();
    const std::size_t dx = column(names, "model_drag_x"), conv = column(names, "inversion_converged");
    ASSERT_LT(dx + 2, names.size());
    ASSERT_LT(conv, names.size());
    std::mt19937_64 rng(7);
    double worst_drag = 0, worst_float = 0, largest_drag = 0;
    for (int i = 0; i < 300; ++i) {
      const auto x = random_state(rng);
      const auto m = random_memory(rng, k->memory_size());
      const ControllerEvaluation e = k->evaluate(0.0, x, m);
      ASSERT_TRUE(e.finite);
      const RigidBodyState<double> st = RigidBodyState<double>::read(x.data());
      const Vec3<double> A = plant.aero_force(st, rotation_matrix(st.attitude));
      const Vec3<double> model(e.diagnostics[dx], e.diagnostics[dx + 1], e.diagnostics[dx + 2]);
      worst_drag = std::max(worst_drag, (model - A).norm());
      largest_drag = std::max(largest_drag, A.norm());
      ASSERT_LT((model - A).norm(), 1e-12 * (1 + A.norm())) << "state " << i;
      if (e.diagnostics[conv] != 1.0 || e.singular) continue;
      const auto f = k->evaluate_float(0.0, x, m);
      ASSERT_EQ(f.size(), e.input.size());
      for (std::size_t j = 0; j < f.size(); ++j) {
        const double err = std::abs(f[j] - e.input[j]) / (1 + std::abs(e.input[j]));
        worst_float = std::max(worst_float, err);
        EXPECT_LT(err, 1e-3) << inversion << " state " << i << " input " << j;
      }
    }
    EXPECT_GT(largest_drag, 2.0);  // the wind is felt: drag of a few newtons
    std::printf("[ registry ] %s: max |model drag - plant drag| %.1e N (largest drag %.1f N), max rel float error %.1e\n",
                inversion.c_str(), worst_drag, largest_drag, worst_float);
  }
}

// ---- the planar vehicle (docs/chapter6.md sections 11-12) ------------------------------------

std::string planar_scenario(const std::string& type, const std::string& extra, const std::string& vc = "dynamic",
                            const std::string& gains = "c11: 1, c12: 2, c21: 1, c22: 2, d1: 4, d2: 4") {
  return "model:\n  type: pvtol\n  gravity: 9.81\n  epsilon: 0.05\n  mass: 2.0\n"
         "  aero: {type: first-order, table: fit-a, wind: {x: 6.0, y: -0.5}}\n"
         "controller:\n  type: " + type + "\n" + extra + "  virtual_control: " + vc + "\n"
         "  gains: {" + gains + "}\n"
         "initial_state: {x: 0, y: 0}\nsimulation: {duration: 1}\n";
}

std::vector<double> random_planar_state(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return {2 * n(rng), 6 * n(rng), 2 * n(rng), 2 * n(rng), 0.4 * n(rng), n(rng)};
}

TEST(AeroCascadeRegistry, PlanarWithoutItsDragModelIsTheRegistrysPvtolCascadeBitForBit) {
  const auto k0 = make_controller(load_scenario_text(planar_scenario("cascade", ""), "free.yaml"));
  const auto k1 = make_controller(load_scenario_text(planar_scenario("aero-cascade", "  aero_model: none\n"), "aero.yaml"));
  ASSERT_EQ(k0->memory_size(), k1->memory_size());
  std::mt19937_64 rng(9);
  for (int i = 0; i < 300; ++i) {
    const auto x = random_planar_state(rng);
    const auto m = random_memory(rng, k0->memory_size());
    const ControllerEvaluation a = k0->evaluate(0.0, x, m), b = k1->evaluate(0.0, x, m);
    ASSERT_EQ(a.input, b.input) << "state " << i;
    ASSERT_EQ(a.memory_rate, b.memory_rate) << "state " << i;
  }
}

TEST(AeroCascadeRegistry, PlanarDragModelIsThePlantsAndTheFloatTwinAgrees) {
  for (const std::string extra : {"  inversion: numerical\n", "  inversion: approximate\n",
                                  "  tracking: velocity\n  reference_velocity: {x: 10, y: 1}\n"}) {
    const bool velocity = extra.find("velocity") != std::string::npos;
    const Scenario s = load_scenario_text(planar_scenario("aero-cascade", extra, velocity ? "plain" : "dynamic",
                                                          velocity ? "c12: 2, c22: 2, d1: 4, d2: 4"
                                                                   : "c11: 1, c12: 2, c21: 1, c22: 2, d1: 4, d2: 4"),
                                          "a.yaml");
    const auto k = make_controller(s);
    const PvtolAppPlant plant = make_pvtol_plant(s);
    ASSERT_TRUE(plant.aero_enabled);
    ASSERT_EQ(plant.mass, 2.0);
    const auto names = k->diagnostic_names();
    const std::size_t dx = column(names, "model_drag_x"), conv = column(names, "inversion_converged");
    ASSERT_LT(dx + 1, names.size());
    std::mt19937_64 rng(13);
    double worst_float = 0, largest_drag = 0;
    for (int i = 0; i < 300; ++i) {
      const auto x = random_planar_state(rng);
      const auto m = random_memory(rng, k->memory_size());
      const ControllerEvaluation e = k->evaluate(0.0, x, m);
      ASSERT_TRUE(e.finite);
      const PvtolState<double> st = PvtolAppPlant::read_state(x.data());
      const Vec2<double> A = plant.aero_force(st, std::cos(st.theta), std::sin(st.theta));
      largest_drag = std::max(largest_drag, A.norm());
      ASSERT_LT(std::hypot(e.diagnostics[dx] - A.x(), e.diagnostics[dx + 1] - A.y()), 1e-12 * (1 + A.norm())) << i;
      if (e.diagnostics[conv] != 1.0 || e.singular) continue;
      const auto f = k->evaluate_float(0.0, x, m);
      for (std::size_t j = 0; j < f.size(); ++j) {
        const double err = std::abs(f[j] - e.input[j]) / (1 + std::abs(e.input[j]));
        worst_float = std::max(worst_float, err);
        EXPECT_LT(err, 1e-3) << extra << " state " << i << " input " << j;
      }
    }
    EXPECT_GT(largest_drag, 2.0);
    std::printf("[ registry ] planar, %s: largest drag %.1f N, max rel float error %.1e\n",
                velocity ? "velocity tracking" : extra.substr(extra.find(':') + 2, extra.size() - extra.find(':') - 3).c_str(),
                largest_drag, worst_float);
  }
}

TEST(AeroCascadeRegistry, PlanarKeysAreChecked) {
  auto fails = [](const std::string& text, const std::string& key) {
    try {
      load_scenario_text(text, "bad.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what()).find(key) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(fails(planar_scenario("aero-cascade", "  tracking: velocity\n"), "controller.virtual_control"));
  EXPECT_TRUE(fails(planar_scenario("aero-cascade", "  tracking: velocity\n", "plain"), "controller.gains.c11"));
  EXPECT_TRUE(fails("model: {type: pvtol, gravity: 9.81, aero: {type: first-order, wind: {z: 1}}}\n"
                    "controller: {type: aero-cascade}\ninitial_state: {}\nsimulation: {duration: 1}\n",
                    "model.aero.wind.z"));
  EXPECT_TRUE(fails("model: {type: pvtol, mass: 2}\ncontroller: {type: cascade}\ninitial_state: {}\n"
                    "simulation: {duration: 1}\n",
                    "model.mass"));
}

}  // namespace
