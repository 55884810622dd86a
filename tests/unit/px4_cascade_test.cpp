// The PX4-style cascade (control/px4_cascade.hpp, docs/baselines.md#px4), each stage against its
// rule evaluated independently here:
//   * thrust priority and tilt limit over every combination of vertical saturation (inside, at
//     T_max, at T_min) x horizontal saturation x tilt limit: the flags and the vector equal the rule
//     written in angles (tilt, azimuth); the three combinations the rule excludes never occur;
//   * the attitude error against a direct quaternion computation with Eigen (FromTwoVectors for
//     the reduced attitude, the yaw about the reduced frame's z axis scaled by the weight): w = 1 is
//     the full error conj(q) qd, w = 0 the reduced one (no z component);
//   * anti-windup: the vertical velocity integrator and the rate integrator stop growing while
//     their stage is saturated in the direction of the error, and grow otherwise; the horizontal
//     one follows the tracking rule; the sampled-data clamps hold;
//   * the tail of a small horizontal step decays at the slow pole of the linearised translational
//     loop (the root computed here from the gains);
//   * the closed loop settles from moderate starts on the thesis vehicle and the Crazyflie preset
//     (continuous and sampled at 250 Hz), and SE(3) flies the preset too.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <string>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/control/px4_cascade.hpp"

namespace {
using namespace vtolkit;
using V3 = Eigen::Vector3d;
using Qd = Eigen::Quaterniond;

constexpr double g0 = 9.81;

// ---- thrust priority and tilt limit -------------------------------------------------------------

struct Rule {
  V3 T;
  int vertical;  // +1 at T_max, -1 at T_min, 0 inside
  bool horizontal, tilt;
};
/// The rule in angles: azimuth phi and tilt of (a_x, a_y, g); tilt cut to tilt_max; the collective
/// that gives the asked vertical thrust h (1 + a_z/g) at that tilt, not below T_min; then the
/// vertical component clamped, the horizontal one to what T_max leaves.
Rule rule(const V3& a, const Px4CascadeGains<double>& k) {
  Rule r{};
  const double axy = std::hypot(a.x(), a.y());
  const double phi = std::atan2(a.y(), a.x());
  double tilt = std::atan2(axy, g0);
  r.tilt = tilt > k.tilt_max;
  tilt = std::min(tilt, k.tilt_max);
  const double asked = k.hover_thrust * (1 + a.z() / g0);
  double c = asked / std::cos(tilt);
  if (c < k.thrust_min) c = k.thrust_min, r.vertical = -1;
  double tz = c * std::cos(tilt);
  if (tz > k.thrust_max) tz = k.thrust_max, r.vertical = 1;
  if (tz < k.thrust_min) tz = k.thrust_min, r.vertical = -1;
  double txy = c * std::sin(tilt);
  const double room = std::sqrt(std::max(0.0, k.thrust_max * k.thrust_max - tz * tz));
  if (txy > room) txy = room, r.horizontal = true;
  r.T = V3(txy * std::cos(phi), txy * std::sin(phi), tz);
  return r;
}

TEST(Px4Cascade, ThrustPriorityAndTiltLimitOverEveryCombination) {
  const Px4CascadeGains<double> k;  // h = 0.5, T in [0.12, 1], 45 deg
  struct Case {
    const char* name;
    V3 a;
    int vertical;
    bool horizontal, tilt;
  };
  // T_z = h (1 + a_z/g): a_z = 0.8 g gives 0.9 (room sqrt(0.19) = 0.44 for the horizontal)
  const double az9 = 0.8 * g0;
  const Case cases[] = {
      {"inside, free, upright", {1.0, 0.5, 0.0}, 0, false, false},
      {"inside, free, tilt limited", {15.0, -3.0, 0.0}, 0, false, true},
      {"inside, horizontal cut, upright", {6.54 * 0.8, 6.54 * 0.6, az9}, 0, true, false},
      {"inside, horizontal cut, tilt limited", {-15.0, 2.0, az9}, 0, true, true},
      {"T_max, no horizontal", {0.0, 0.0, 15.0}, 1, false, false},
      {"T_max, horizontal cut, upright", {2.0, 1.0, 15.0}, 1, true, false},
      {"T_max, horizontal cut, tilt limited", {12.0, 9.0, 15.0}, 1, true, true},
      {"T_min, upright", {0.5, 0.2, -12.0}, -1, false, false},
      {"T_min, tilt limited", {-20.0, 5.0, -12.0}, -1, false, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Px4ThrustSetpoint<double> t = px4_thrust_setpoint(Vec3<double>(c.a), g0, k);
    const Rule r = rule(c.a, k);
    ASSERT_EQ(r.vertical, c.vertical);  // the case is what its name says (under the independent rule)
    ASSERT_EQ(r.horizontal, c.horizontal);
    ASSERT_EQ(r.tilt, c.tilt);
    EXPECT_EQ(t.vertical_saturation, c.vertical);
    EXPECT_EQ(t.horizontal_saturated, c.horizontal);
    EXPECT_EQ(t.tilt_limited, c.tilt);
    EXPECT_LT((t.thrust - r.T).norm(), 1e-12) << t.thrust.transpose() << " vs " << r.T.transpose();
    EXPECT_LE(t.thrust.norm(), k.thrust_max + 1e-12);  // never more than the maximum
    const double tilt = std::acos(t.thrust.z() / t.thrust.norm());
    EXPECT_LE(tilt, k.tilt_max + 1e-12);
  }
  // The other three combinations cannot occur: at T_max no thrust is left for the horizontal (so any
  // horizontal demand, the tilt-limited one included, is cut), and at T_min the horizontal part is at
  // most T_min sin(tilt_max) < sqrt(T_max^2 - T_min^2). Random demands agree with the rule and never
  // show them.
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  int seen[3][2][2] = {};
  for (int i = 0; i < 20000; ++i) {
    const V3 a(u(rng), u(rng), u(rng));
    const Px4ThrustSetpoint<double> t = px4_thrust_setpoint(Vec3<double>(a), g0, k);
    const Rule r = rule(a, k);
    ASSERT_LT((t.thrust - r.T).norm(), 1e-12) << a.transpose();
    ASSERT_EQ(t.vertical_saturation, r.vertical) << a.transpose();
    ASSERT_EQ(t.horizontal_saturated, r.horizontal) << a.transpose();
    ASSERT_EQ(t.tilt_limited, r.tilt) << a.transpose();
    ++seen[t.vertical_saturation + 1][t.horizontal_saturated][t.tilt_limited];
  }
  EXPECT_EQ(seen[2][0][1], 0);  // T_max, horizontal free, tilt limited
  EXPECT_EQ(seen[0][1][0], 0);  // T_min, horizontal cut
  EXPECT_EQ(seen[0][1][1], 0);
  EXPECT_GT(seen[1][1][1], 0);
  EXPECT_GT(seen[2][1][1], 0);
  EXPECT_GT(seen[0][0][1], 0);
}

// ---- attitude error -----------------------------------------------------------------------------

Quaternion<double> ours(const Qd& q) { return {q.w(), q.x(), q.y(), q.z()}; }
V3 error_of(const Qd& qe_in) {
  Qd qe = qe_in;
  if (qe.w() < 0) qe.coeffs() *= -1;
  return 2 * qe.vec();
}

TEST(Px4Cascade, AttitudeErrorEqualsTheDirectQuaternionComputation) {
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const Qd q = Qd::UnitRandom(), qd = Qd::UnitRandom();
    const V3 z = q * V3::UnitZ(), zd = qd * V3::UnitZ();
    if (z.dot(zd) < -0.99) continue;  // the reduced attitude's singular set (tested below)
    const Qd q_red = Qd::FromTwoVectors(z, zd) * q;  // shortest turn of the thrust axis, inertial frame
    Qd mix = q_red.conjugate() * qd;                  // the rest: a turn about the body z axis
    ASSERT_LT(std::hypot(mix.x(), mix.y()), 1e-9);
    const double beta = 2 * std::atan2(mix.z(), mix.w());  // (-2 pi, 2 pi]: the shorter way below
    const double yaw = std::remainder(beta, 2 * M_PI);
    for (const double w : {0.0, 0.4, 1.0}) {
      const Px4AttitudeError<double> e = px4_attitude_error(ours(q), ours(qd), w);
      const Qd cmd = q_red * Qd(Eigen::AngleAxisd(w * yaw, V3::UnitZ()));
      const V3 expected = error_of(q.conjugate() * cmd);
      EXPECT_LT((V3(e.error) - expected).norm(), 1e-9) << "w = " << w;
      if (w == 1.0) {
        EXPECT_LT((V3(e.error) - error_of(q.conjugate() * qd)).norm(), 1e-9);  // full error
      }
      if (w == 0.0) {
        EXPECT_LT(std::abs(e.error.z()), 1e-9);  // reduced: the thrust axis only
        const double alpha = std::acos(std::clamp(z.dot(zd), -1.0, 1.0));
        EXPECT_NEAR(e.error.norm(), 2 * std::sin(alpha / 2), 1e-9);
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 400);
  // thrust axes opposite: the full attitude error is used
  const Qd q = Qd::Identity(), qd(Eigen::AngleAxisd(M_PI, V3(1, 1, 0).normalized()));
  const auto e = px4_attitude_error(ours(q), ours(qd), 0.4);
  EXPECT_LT((V3(e.error) - error_of(q.conjugate() * qd)).norm(), 1e-9);
}

// ---- anti-windup --------------------------------------------------------------------------------

Px4CascadeController<double> vehicle_controller() {
  Px4CascadeController<double> c;
  c.thrust_full = 2 * 9.81;  // m = 1: hover at 0.5
  c.torque_full = Vec3<double>(2.8, 2.8, 0.3);
  return c;
}

TEST(Px4Cascade, VerticalIntegratorStopsWhileTheThrustIsSaturated) {
  const Px4CascadeController<double> c = vehicle_controller();
  auto integrate = [&](double z0, double vz) {  // the vehicle held at a state; 200 samples of 4 ms
    RigidBodyKinematics<double> k;
    k.state.position = Vec3<double>(0, 0, z0);
    k.state.velocity = Vec3<double>(0, 0, vz);
    Px4CascadeMemory<double> m = c.initial_memory(0, k);
    int saturated = 0;
    for (int i = 0; i < 200; ++i) {
      const auto out = c.compute(0, k, m);
      saturated += out.thrust.vertical_saturation != 0;
      m = c.advanced_memory(m, out, 0.004);
    }
    return std::pair{m.velocity_integral.z(), saturated};
  };
  // 10 m below and sinking at 2 m/s: e_v,z = 3 + 2 = 5 m/s, a_z = 20: T_z asked 1.5 > 1 -> held
  const auto [i_sat, n_sat] = integrate(-10, -2);
  EXPECT_EQ(n_sat, 200);
  EXPECT_EQ(i_sat, 0.0);
  // 10 cm below, at rest: e_v,z = 0.1, unsaturated: the integrator grows as Ki e dt
  const auto [i_free, n_free] = integrate(-0.1, 0);
  EXPECT_EQ(n_free, 0);
  EXPECT_NEAR(i_free, 2.0 * 0.1 * 0.8, 1e-12);  // i_z' = Ki_z e_v,z for 0.8 s
  // the clamp |i_z| <= g of the sampled rule
  Px4CascadeMemory<double> m;
  m.velocity_integral.z() = 9.8;
  Px4CascadeOutput<double> out;
  out.memory_rate.velocity_integral.z() = 100;
  EXPECT_EQ(c.advanced_memory(m, out, 0.01).velocity_integral.z(), 9.81);
}

TEST(Px4Cascade, HorizontalIntegratorTracksTheProducedAcceleration) {
  const Px4CascadeController<double> c = vehicle_controller();
  RigidBodyKinematics<double> k;
  k.state.position = Vec3<double>(-20, 5, 0);  // far: v_sp = 0.95 (20, -5), a_xy = 1.8 v_sp beyond 45 deg
  const auto m = c.initial_memory(0, k);
  const auto out = c.compute(0, k, m);
  ASSERT_TRUE(out.thrust.tilt_limited);
  const V3 e = V3(out.velocity_setpoint) - V3(k.state.velocity);
  const V3 a = out.acceleration_setpoint;
  const V3 produced = V3(out.thrust.thrust) * (9.81 / 0.5);
  ASSERT_GT(a.head<2>().norm(), produced.head<2>().norm());
  for (int i = 0; i < 2; ++i) {
    const double expected = 0.4 * (e[i] - 2.0 / 1.8 * (a[i] - produced[i]));
    EXPECT_NEAR(out.memory_rate.velocity_integral[i], expected, 1e-12);
    EXPECT_LT(std::abs(out.memory_rate.velocity_integral[i]), 0.4 * std::abs(e[i]));  // slower than plain I
  }
}

TEST(Px4Cascade, RateIntegratorStopsInTheDirectionOfTorqueSaturation) {
  const Px4CascadeController<double> c = vehicle_controller();
  RigidBodyKinematics<double> k;
  k.state.body_rate = Vec3<double>(-12, 0.1, 0);  // e_w,x = +12 - ... : u_x = 0.15 e > 1
  Px4CascadeMemory<double> m = c.initial_memory(0, k);
  for (int i = 0; i < 100; ++i) m = c.advanced_memory(m, c.compute(0, k, m), 0.004);
  const auto out = c.compute(0, k, m);
  EXPECT_GT(out.torque_unclamped.x(), 1.0);
  EXPECT_EQ(out.torque_setpoint.x(), 1.0);
  EXPECT_EQ(m.rate_integral.x(), 0.0);  // never grew
  EXPECT_LT(m.rate_integral.y(), 0.0);  // the unsaturated axis integrates its error
  EXPECT_GE(m.rate_integral.y(), -0.3);
  // the limit |i| <= 0.3 of the sampled rule
  Px4CascadeMemory<double> big;
  big.rate_integral.y() = 0.29;
  Px4CascadeOutput<double> o;
  o.memory_rate.rate_integral.y() = 10;
  EXPECT_EQ(c.advanced_memory(big, o, 0.01).rate_integral.y(), 0.3);
}

// ---- closed loop --------------------------------------------------------------------------------

app::RunResult run(const std::string& model, const std::string& controller, const std::string& start,
                   const std::string& sim = "") {
  const app::Scenario s = app::load_scenario_text("model: " + model + "\ncontroller: " + controller +
                                                      "\ninitial_state: " + start +
                                                      "\nsimulation: {duration: 12, sample_period: 0.02" + sim + "}\n",
                                                  "<px4>");
  return app::run_scenario(s, false);
}

TEST(Px4Cascade, SettlesFromModerateStartsOnTheThesisVehicleAndTheCrazyflie) {
  const std::string px4 = "{type: px4-cascade, reference: {type: constant, position: {x: 0.5, y: -0.3, z: 1}}}";
  for (const std::string model : {"{type: symmetric-vtol}", "{type: vtol6}", "{type: vtol6, preset: crazyflie}"})
    for (const std::string start : {"{x: 1, y: -0.5, z: 0.3, roll: 0.5, omega_x: 2}", "{roll: 2.0, pitch: 0.5, yaw: 1}"})
      for (const std::string sim : {"", ", control_rate: 250"}) {
        SCOPED_TRACE(model + " " + start + sim);
        const app::RunResult r = run(model, px4, start, sim);
        ASSERT_EQ(r.report.status, RunStatus::ok);
        EXPECT_LT(r.metric_or_nan("final_error_cg"), 0.05);  // from peaks of 1.4 to 6.8 m, m/s
        EXPECT_LT(r.metric_or_nan("final_tilt"), 0.01);
      }
}

TEST(Px4Cascade, TheTailOfAHorizontalStepDecaysAtTheSlowPoleOfTheLinearisedLoop) {
  // Ideal attitude, about hover: x'' = a, a = Kpv (Kpp (-x) - x') + i - Kdv x''' (D of the velocity),
  // i' = Kiv (Kpp (-x) - x'): (1 + Kdv) s^3 + Kpv s^2 + (Kpv Kpp + Kiv) s + Kiv Kpp = 0
  const double kpp = 0.95, kpv = 1.8, kiv = 0.4, kdv = 0.2;
  auto p = [&](double s) { return (1 + kdv) * s * s * s + kpv * s * s + (kpv * kpp + kiv) * s + kiv * kpp; };
  double lo = -1, hi = 0;  // p(-1) < 0 < p(0): the real root by bisection
  for (int i = 0; i < 100; ++i) (p(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  const double pole = 0.5 * (lo + hi);  // -0.213
  const app::Scenario s = app::load_scenario_text(
      "model: {type: vtol6, eccentricity: 0}\ncontroller: {type: px4-cascade}\ninitial_state: {x: 0.2}\n"
      "simulation: {duration: 30, sample_period: 0.5}\n",
      "<px4-pole>");
  const app::RunResult r = app::run_scenario(s, true);
  ASSERT_EQ(r.report.status, RunStatus::ok);
  const std::size_t x = r.series.column("x");
  const double x20 = r.series.at(40, x), x30 = r.series.at(60, x);
  ASSERT_GT(x20, 0);
  ASSERT_GT(x30, 0);
  EXPECT_NEAR(std::log(x30 / x20) / 10, pole, 0.01 * std::abs(pole));  // the attitude loop's lag: < 1%
}

TEST(Px4Cascade, CrazyfliePresetAndSe3HoversOnIt) {
  const app::Scenario s = app::load_scenario_text(
      "model: {type: vtol6, preset: crazyflie, inertia: {zz: 3e-5}}\ncontroller: {type: px4-cascade}\n"
      "initial_state: {}\nsimulation: {duration: 1}\n",
      "<cf>");
  ASSERT_TRUE(s.model.rigid_body);
  EXPECT_EQ(s.model.rigid_body->mass, 0.03);
  EXPECT_EQ(s.model.rigid_body->Ixx, 1.43e-5);
  EXPECT_EQ(s.model.rigid_body->Iyy, 1.43e-5);
  EXPECT_EQ(s.model.rigid_body->Izz, 3e-5);  // a key given wins over the preset
  EXPECT_EQ(s.model.rigid_body->eccentricity, 0.0);
  EXPECT_EQ(s.controller.number("thrust.full"), 0.6);  // the preset's thrust: hover at 0.49
  const app::RunResult r = run("{type: vtol6, preset: crazyflie}",
                               "{type: se3-geometric, reference: {type: constant, position: {z: 1}}}",
                               "{x: 0.3, roll: 0.8, omega_y: 3}");
  ASSERT_EQ(r.report.status, RunStatus::ok);
  EXPECT_LT(r.metric_or_nan("final_error_cg"), 1e-2);  // 1.6e-3 after 12 s
}

TEST(Px4Cascade, FloatInstantiates) {
  Px4CascadeController<float> c;
  RigidBodyKinematics<float> k;
  k.state.position = Vec3<float>(0.3f, -0.2f, 0.1f);
  const auto m = c.initial_memory(0.0f, k);
  const auto out = c.compute(0.0f, k, m);
  EXPECT_TRUE(out.finite());
  EXPECT_TRUE(std::isfinite(c.advanced_memory(m, out, 0.004f).velocity_integral.x()));
}

}  // namespace
