// Registration of the PX4-style multicopter cascade (include/vtolkit/control/px4_cascade.hpp;
// docs/baselines.md#px4) on the 6DOF models: the torque input of vtol6, and on symmetric-vtol the
// same torque realised by the lateral thrusts, as for se3-geometric.
#include <algorithm>
#include <cmath>

#include "registry/cascade_parts.hpp"
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/px4_cascade.hpp"

namespace vtolkit::app {
namespace {

using namespace param;

template <class T>
Px4CascadeController<T> make(const Scenario& s) {
  const ControllerConfig& c = s.controller;
  const Vtol6Params<double> p = make_vtol6_params(s.model);
  auto n = [&](const char* k) { return T(c.number(k)); };
  Px4CascadeController<T> k;
  k.gravity = T(p.gravity);
  k.thrust_full = n("thrust.full");
  k.torque_full = Vec3<T>(T(p.inertia.x() * c.number("torque.authority_xy")),
                          T(p.inertia.y() * c.number("torque.authority_xy")),
                          T(p.inertia.z() * c.number("torque.authority_z")));
  Px4CascadeGains<T>& g = k.gains;
  g.position_p = Vec3<T>(n("position.p_xy"), n("position.p_xy"), n("position.p_z"));
  g.velocity_max_xy = n("velocity.max_xy");
  g.velocity_max_up = n("velocity.max_up");
  g.velocity_max_down = n("velocity.max_down");
  g.velocity_p = Vec3<T>(n("velocity.p_xy"), n("velocity.p_xy"), n("velocity.p_z"));
  g.velocity_i = Vec3<T>(n("velocity.i_xy"), n("velocity.i_xy"), n("velocity.i_z"));
  g.velocity_d = Vec3<T>(n("velocity.d_xy"), n("velocity.d_xy"), n("velocity.d_z"));
  g.velocity_d_cutoff = n("velocity.d_cutoff");
  g.tilt_max = n("tilt_max");
  g.thrust_min = n("thrust.min");
  g.thrust_max = n("thrust.max");
  g.hover_thrust = T(p.mass * p.gravity / c.number("thrust.full"));  // known exactly (PX4 estimates it)
  g.attitude_p = Vec3<T>(n("attitude.p_roll"), n("attitude.p_pitch"), n("attitude.p_yaw"));
  g.yaw_weight = n("attitude.yaw_weight");
  g.rate_max = Vec3<T>(n("rate.max_xy"), n("rate.max_xy"), n("rate.max_z"));
  g.rate_p = Vec3<T>(n("rate.p_xy"), n("rate.p_xy"), n("rate.p_z"));
  g.rate_i = Vec3<T>(n("rate.i_xy"), n("rate.i_xy"), n("rate.i_z"));
  g.rate_d = Vec3<T>(n("rate.d_xy"), n("rate.d_xy"), n("rate.d_z"));
  g.rate_i_limit = Vec3<T>(n("rate.i_limit"), n("rate.i_limit"), n("rate.i_limit"));
  g.rate_d_cutoff = n("rate.d_cutoff");
  k.reference = cascade_parts::make_reference<T>(c);
  k.yaw = n("reference.yaw");
  return k;
}

const std::vector<std::string>& columns() {
  static const std::vector<std::string> c = {
      "thrust_sp_x",  "thrust_sp_y",  "thrust_sp_z",  "tilt_limited", "vertical_saturation", "horizontal_saturated",
      "att_error_x",  "att_error_y",  "att_error_z",  "rate_sp_x",    "rate_sp_y",           "rate_sp_z",
      "torque_sp_x",  "torque_sp_y",  "torque_sp_z",  "vel_int_x",    "vel_int_y",           "vel_int_z"};
  return c;
}

std::vector<double> diagnostics(const Px4CascadeOutput<double>& o, const Px4CascadeMemory<double>& m) {
  const auto& T = o.thrust;
  const auto& e = o.attitude.error;
  return {T.thrust.x(),          T.thrust.y(),          T.thrust.z(),
          T.tilt_limited ? 1.0 : 0.0, double(T.vertical_saturation), T.horizontal_saturated ? 1.0 : 0.0,
          e.x(),                 e.y(),                 e.z(),
          o.rate_setpoint.x(),   o.rate_setpoint.y(),   o.rate_setpoint.z(),
          o.torque_setpoint.x(), o.torque_setpoint.y(), o.torque_setpoint.z(),
          m.velocity_integral.x(), m.velocity_integral.y(), m.velocity_integral.z()};
}

const std::vector<std::string>& memory_names() {
  static const std::vector<std::string> c = {"vel_int_x",    "vel_int_y",    "vel_int_z",   "vel_filter_x",
                                             "vel_filter_y", "vel_filter_z", "rate_int_x",  "rate_int_y",
                                             "rate_int_z",   "rate_filter_x", "rate_filter_y", "rate_filter_z"};
  return c;
}

void finalize(Scenario& sc, const std::vector<std::string>& given, const FailAt& fail) {
  auto has = [&](const char* k) { return std::find(given.begin(), given.end(), k) != given.end(); };
  ControllerConfig& c = sc.controller;
  const Vtol6Params<double> p = make_vtol6_params(sc.model);
  // thrust.full: the preset vehicle's thrust limit, else 2 m g (hover at 0.5, MPC_THR_HOVER)
  const double preset_thrust = sc.model.rigid_body ? sc.model.rigid_body->thrust_max : INFINITY;
  if (!has("thrust.full")) c.values["thrust.full"].number = std::isfinite(preset_thrust) ? preset_thrust : 2.0 * p.mass * p.gravity;
  const double hover = p.mass * p.gravity / c.number("thrust.full");
  if (!(c.number("thrust.min") < c.number("thrust.max")))
    fail("thrust.min", "expected thrust.min < thrust.max (normalised thrust limits)");
  if (!(hover < c.number("thrust.max")))
    fail("thrust.full", "the hover thrust m g / thrust.full = " + std::to_string(hover) +
                            " is not below thrust.max: the vehicle cannot hover; expected thrust.full > m g / thrust.max");
  std::vector<std::string> path_keys;
  for (const auto& k : given)
    if (k.rfind("reference.", 0) == 0 && k != "reference.yaw") path_keys.push_back(k);
  cascade_parts::check_reference_keys(c, path_keys, fail);
}

}  // namespace

ControllerEntry px4_cascade_entry() {
  ControllerEntry e;
  e.name = "px4-cascade";
  e.summary =
      "PX4-style multicopter cascade (the structure and defaults of PX4's mc_pos_control, mc_att_control "
      "and rate control; not from the thesis, not PX4's code): position P -> velocity PID with anti-windup "
      "-> acceleration -> thrust vector with tilt limit and thrust priority (vertical first) -> quaternion "
      "attitude P with the reduced attitude and yaw weight (Brescianini et al. 2013) -> body-rate PID -> "
      "torque. One rate (the control rate, or continuous); the CG follows the reference.";
  e.thesis = "none (a baseline; docs/baselines.md#px4)";
  e.plants = {"vtol6", "symmetric-vtol"};
  const double deg = 3.14159265358979323846 / 180.0;
  auto bounded = [](const char* k, const char* def, const char* unit, const char* meaning, double lo, double hi) {
    return num(k, def, unit, meaning, lo, false, hi);
  };
  e.params = {
      positive("position.p_xy", "0.95", "1/s", "horizontal position gain (MPC_XY_P)"),
      positive("position.p_z", "1.0", "1/s", "vertical position gain (MPC_Z_P)"),
      positive("velocity.max_xy", "12", "m/s", "horizontal velocity setpoint limit (MPC_XY_VEL_MAX)"),
      positive("velocity.max_up", "3", "m/s", "climb rate limit (MPC_Z_VEL_MAX_UP)"),
      positive("velocity.max_down", "1.5", "m/s", "descent rate limit (MPC_Z_VEL_MAX_DN)"),
      positive("velocity.p_xy", "1.8", "1/s", "horizontal velocity P, to acceleration (MPC_XY_VEL_P_ACC)"),
      positive("velocity.p_z", "4.0", "1/s", "vertical velocity P (MPC_Z_VEL_P_ACC)"),
      nonnegative("velocity.i_xy", "0.4", "1/s^2", "horizontal velocity I (MPC_XY_VEL_I_ACC)"),
      nonnegative("velocity.i_z", "2.0", "1/s^2", "vertical velocity I (MPC_Z_VEL_I_ACC)"),
      nonnegative("velocity.d_xy", "0.2", "-", "horizontal velocity D (MPC_XY_VEL_D_ACC)"),
      nonnegative("velocity.d_z", "0.0", "-", "vertical velocity D (MPC_Z_VEL_D_ACC)"),
      positive("velocity.d_cutoff", "5", "Hz", "low-pass cutoff of the velocity derivative (MPC_VELD_LP)"),
      num("tilt_max", "0.7853981633974483", "rad", "tilt limit of the thrust vector, 45 deg (MPC_TILTMAX_AIR)", 0.0,
          true, 1.5707963267948966),
      bounded("thrust.min", "0.12", "-", "minimum normalised thrust (MPC_THR_MIN)", 0.0, 1.0),
      num("thrust.max", "1.0", "-", "maximum normalised thrust (MPC_THR_MAX)", 0.0, true, 1.0),
      positive("thrust.full", "2 m g", "N",
               "thrust at normalised 1 (model.preset: the vehicle's total thrust, crazyflie 0.6 N); the hover "
               "thrust m g / thrust.full is 0.5 by default (MPC_THR_HOVER)"),
      positive("attitude.p_roll", "6.5", "1/s", "roll attitude gain (MC_ROLL_P)"),
      positive("attitude.p_pitch", "6.5", "1/s", "pitch attitude gain (MC_PITCH_P)"),
      nonnegative("attitude.p_yaw", "2.8", "1/s", "yaw attitude gain (MC_YAW_P)"),
      bounded("attitude.yaw_weight", "0.4", "-",
              "yaw weight of the attitude error: 1 full attitude, 0 reduced (thrust axis only) (MC_YAW_WEIGHT)", 0.0,
              1.0),
      positive("rate.max_xy", std::to_string(220 * deg), "rad/s", "roll and pitch rate limit, 220 deg/s (MC_ROLLRATE_MAX)"),
      positive("rate.max_z", std::to_string(200 * deg), "rad/s", "yaw rate limit, 200 deg/s (MC_YAWRATE_MAX)"),
      nonnegative("rate.p_xy", "0.15", "s", "roll and pitch rate P, normalised torque per rad/s (MC_ROLLRATE_P)"),
      nonnegative("rate.p_z", "0.2", "s", "yaw rate P (MC_YAWRATE_P)"),
      nonnegative("rate.i_xy", "0.2", "-", "roll and pitch rate I (MC_ROLLRATE_I)"),
      nonnegative("rate.i_z", "0.1", "-", "yaw rate I (MC_YAWRATE_I)"),
      nonnegative("rate.d_xy", "0.003", "s^2", "roll and pitch rate D (MC_ROLLRATE_D)"),
      nonnegative("rate.d_z", "0.0", "s^2", "yaw rate D (MC_YAWRATE_D)"),
      nonnegative("rate.i_limit", "0.3", "-", "rate integrator limit, normalised torque (MC_RR_INT_LIM)"),
      positive("rate.d_cutoff", "30", "Hz", "low-pass cutoff of the rate derivative (IMU_DGYRO_CUTOFF)"),
      positive("torque.authority_xy", "140", "rad/s^2",
               "roll/pitch angular acceleration at normalised torque 1: tau = J A u (vtolkit's mapping for PX4's "
               "mixer; 140 is about an x500-class quadrotor)"),
      positive("torque.authority_z", "30", "rad/s^2", "yaw angular acceleration at normalised torque 1"),
      num("reference.yaw", "0", "rad", "heading setpoint")};
  for (ParamSpec& p : cascade_parts::reference_params()) e.params.push_back(std::move(p));
  e.finalize = finalize;
  e.diagnostic_columns = [](const Scenario&) { return columns(); };
  e.run = [](const Scenario& s, bool record, const RowSink* sink) {
    return run_closed_loop<RigidBodyAppPlant>(
        s, make<double>(s), record,
        [](std::vector<double>& row, double, const auto& loop, const auto& xs, const auto& out) {
          const auto v = diagnostics(out, loop.memory(xs));
          row.insert(row.end(), v.begin(), v.end());
        },
        sink);
  };
  e.make = [](const Scenario& s) {
    return make_instance<RigidBodyAppPlant>(
        s, make<double>(s), make<float>(s), columns(),
        [](const auto& o, const auto& mem, const auto&) { return diagnostics(o, mem); }, memory_names());
  };
  return e;
}

}  // namespace vtolkit::app
