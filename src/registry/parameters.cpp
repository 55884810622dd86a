#include "registry/parameters.hpp"

#include "aero/aero_config.hpp"
#include "registry/registry.hpp"

namespace vtolkit::app {
namespace {
/// model.plant_error (6DOF models; docs/realism.md#plant-error): the plant's parameters as multiples of
/// the model's, which the controllers keep.
std::vector<ParamSpec> plant_error_specs() {
  using param::num;
  return {num("plant_error.mass", "1", "-",
              "factor on the plant's mass (the controllers keep model.mass): parameter error", 0.0, true, 10.0),
          num("plant_error.inertia", "1", "-",
              "factor on the plant's principal moments (the controllers keep model.inertia.*)", 0.0, true, 10.0),
          num("plant_error.lever", "1", "-",
              "factor on the plant's lever l of the lateral force (the controllers keep model.eccentricity)", 0.0,
              true, 10.0)};
}
}  // namespace
namespace param {

ParamSpec num(std::string key, std::string def, std::string units, std::string meaning,
              double min, bool min_exclusive, double max) {
  ParamSpec p;
  p.key = std::move(key);
  p.kind = ParamKind::number;
  p.default_text = std::move(def);
  p.units = std::move(units);
  p.meaning = std::move(meaning);
  p.min = min;
  p.min_exclusive = min_exclusive;
  p.max = max;
  p.required = p.default_text.empty();
  return p;
}
ParamSpec positive(std::string key, std::string def, std::string units, std::string meaning) {
  return num(std::move(key), std::move(def), std::move(units), std::move(meaning), 0.0, true);
}
ParamSpec nonnegative(std::string key, std::string def, std::string units, std::string meaning) {
  return num(std::move(key), std::move(def), std::move(units), std::move(meaning), 0.0, false);
}
ParamSpec choice(std::string key, std::string def, std::vector<std::string> choices,
                 std::string meaning) {
  ParamSpec p;
  p.key = std::move(key);
  p.kind = ParamKind::choice;
  p.default_text = std::move(def);
  p.choices = std::move(choices);
  p.meaning = std::move(meaning);
  p.required = p.default_text.empty();
  return p;
}
ParamSpec text(std::string key, std::string meaning) {
  ParamSpec p;
  p.key = std::move(key);
  p.kind = ParamKind::text;
  p.default_text = "\"\"";
  p.meaning = std::move(meaning);
  return p;
}

ParamSpec only_for(ParamSpec p, std::vector<std::string> plants) {
  p.plants = std::move(plants);
  return p;
}
}  // namespace param

namespace {
using namespace param;

/// A required top-level section of a scenario file.
ParamSpec section(std::string key, std::string meaning) {
  ParamSpec p;
  p.key = std::move(key);
  p.kind = ParamKind::text;
  p.meaning = std::move(meaning);
  p.required = true;
  return p;
}

std::vector<ComponentSpec> build() {
  std::vector<ComponentSpec> v;
  v.push_back({"scenario", "", "Top-level keys of a scenario file.", "",
               {text("name", "short name of the scenario"),
                text("description", "what the scenario shows"),
                section("model", "the plant (section)"),
                section("controller", "the controller (section)"),
                section("initial_state", "the initial state (section)"),
                section("simulation", "integration and output (section)"),
                [] {
                  ParamSpec p = section("actuators", "actuator limits and lag (section, optional; docs/realism.md)");
                  p.required = false;
                  return p;
                }(),
                [] {
                  ParamSpec p = section("sensors", "sensor noise and bias, sampled-data mode (section, optional)");
                  p.required = false;
                  return p;
                }()}});
  v.push_back({"model", "pvtol",
               "Planar VTOL rigid body in CG coordinates with input coupling eps. State: x, y [m], "
               "vx, vy [m/s], theta [rad], omega [rad/s]; inputs u1 [m/s^2] (thrust per unit "
               "mass), u2 [rad/s^2].",
               "(2.24); control point (2.25)-(2.26), corrected signs",
               {positive("gravity", "1.0", "m/s^2", "gravitational acceleration g (1 = normalised)"),
                nonnegative("epsilon", "0.0", "m",
                            "input coupling eps: lateral force per unit roll control"),
                positive("mass", "1.0", "kg",
                         "vehicle mass m: with model.aero only (the drag enters as A/m; the inputs are per "
                         "unit mass)")}});
  // model.aero on the plane (docs/chapter6.md section 11): x horizontal, y up, so no wind.z, gust.z
  for (const ParamSpec& p : aero_param_specs())
    if (p.key != "aero.wind.z" && p.key != "aero.gust.z") v.back().params.push_back(p);
  v.push_back({"model", "vtol6",
               "General 6DOF VTOL rigid body: primary thrust Tz along the body z axis, control torque "
               "tau, body force E tau of a lateral force acting a distance l below the CG. State: "
               "x, y, z [m], vx, vy, vz [m/s], attitude (quaternion; roll, pitch, yaw [rad] of Rx Ry Rz), "
               "body rates omega_x, omega_y, omega_z [rad/s]; inputs Tz [N], tau [N m].",
               "(2.30) with the weight m g Ez, I (2.35), E (2.38) (the force below the CG, as (2.43))",
               {choice("preset", "none", {"none", "crazyflie"},
                       "a named vehicle whose mass, inertia and eccentricity replace the defaults below (keys "
                       "given still win): none | crazyflie: m = 0.03 kg, J = diag(1.43e-5, 1.43e-5, 2.89e-5) "
                       "kg m^2, eccentricity 0, arm 0.046 m, total thrust <= 0.6 N (docs/baselines.md#crazyflie)"),
                positive("mass", "1.0", "kg", "vehicle mass m (preset: its value)"),
                positive("gravity", "9.81", "m/s^2", "gravitational acceleration g"),
                positive("inertia.xx", "0.02", "kg m^2", "principal moment Ixx"),
                positive("inertia.yy", "0.02", "kg m^2", "principal moment Iyy"),
                positive("inertia.zz", "0.01", "kg m^2", "principal moment Izz"),
                num("eccentricity", "0.1", "m",
                    "l of E (2.38): the lateral force acts l below the CG (< 0: above, as (2.36); 0: "
                    "no coupling)"),
                nonnegative("quaternion_gain", "1.0", "1/s",
                            "re-normalisation gain k of q' = q (0, Omega)/2 + k (1 - |q|^2) q")}});
  for (const ParamSpec& p : plant_error_specs()) v.back().params.push_back(p);   // model.plant_error
  for (const ParamSpec& p : aero_param_specs()) v.back().params.push_back(p);  // model.aero (2.49)-(2.57)
  v.push_back({"model", "symmetric-vtol",
               "Symmetric (ducted-fan) VTOL: Ixx = Iyy, lateral thrusts Tx, Ty a distance l below the "
               "CG, primary thrust Tz, yaw torque tau_z. State as vtol6; inputs Tx, Ty, Tz [N], tau_z "
               "[N m]. Control point c = Ixx/(m l) ahead of the CG on the thrust axis.",
               "(2.43)-(2.44) (E corrected), control point (2.46)-(2.48) (T_bar = Tz - m c (wx^2+wy^2))",
               {positive("mass", "1.0", "kg", "vehicle mass m"),
                positive("gravity", "9.81", "m/s^2", "gravitational acceleration g"),
                positive("inertia.xx", "0.02", "kg m^2", "principal moment Ixx = Iyy"),
                positive("inertia.zz", "0.01", "kg m^2", "principal moment Izz"),
                positive("eccentricity", "0.1", "m", "l: Tx, Ty act a distance l below the CG"),
                nonnegative("quaternion_gain", "1.0", "1/s",
                            "re-normalisation gain k of q' = q (0, Omega)/2 + k (1 - |q|^2) q")}});
  for (const ParamSpec& p : plant_error_specs()) v.back().params.push_back(p);   // model.plant_error
  for (const ParamSpec& p : aero_param_specs()) v.back().params.push_back(p);  // model.aero (2.49)-(2.57)
  v.push_back({"initial_state", "",
               "Initial state, in control-point coordinates (lambda_*, sigma_*) or CG coordinates "
               "(x, vx, y, vy), not both; theta and omega are shared. Unset entries are 0.",
               "(2.24)-(2.25)",
               {num("lambda_x", "0", "m", "control-point horizontal position"),
                num("sigma_x", "0", "m/s", "control-point horizontal velocity"),
                num("lambda_y", "0", "m", "control-point vertical position"),
                num("sigma_y", "0", "m/s", "control-point vertical velocity"),
                num("x", "0", "m", "CG horizontal position"),
                num("vx", "0", "m/s", "CG horizontal velocity"),
                num("y", "0", "m", "CG vertical position"),
                num("vy", "0", "m/s", "CG vertical velocity"),
                num("theta", "0", "rad", "roll angle (0 = upright)"),
                num("omega", "0", "rad/s", "roll rate")}});
  v.back().models = {"pvtol"};
  v.push_back({"initial_state", "rigid-body",
               "Initial state of a 6DOF model (vtol6, symmetric-vtol): the CG (x, y, z, vx, vy, vz) or "
               "the control point (lambda_*, sigma_*; c = Ixx/(m l)), not both; the attitude as "
               "roll/pitch/yaw of R = Rx(roll) Ry(pitch) Rz(yaw) or as a quaternion (qw, qx, qy, qz, "
               "normalised), not both; body rates. Unset entries are 0 (upright, at rest).",
               "(2.27), (2.30), (2.46)",
               {num("x", "0", "m", "CG position, inertial x"),
                num("y", "0", "m", "CG position, inertial y"),
                num("z", "0", "m", "CG position, inertial z (up)"),
                num("vx", "0", "m/s", "CG velocity x"),
                num("vy", "0", "m/s", "CG velocity y"),
                num("vz", "0", "m/s", "CG velocity z"),
                num("lambda_x", "0", "m", "control-point position x"),
                num("lambda_y", "0", "m", "control-point position y"),
                num("lambda_z", "0", "m", "control-point position z"),
                num("sigma_x", "0", "m/s", "control-point velocity x"),
                num("sigma_y", "0", "m/s", "control-point velocity y"),
                num("sigma_z", "0", "m/s", "control-point velocity z"),
                num("roll", "0", "rad", "phi (applied first, about x)"),
                num("pitch", "0", "rad", "theta (about y)"),
                num("yaw", "0", "rad", "psi (applied last, about z)"),
                num("qw", "1", "-", "attitude quaternion, scalar part"),
                num("qx", "0", "-", "attitude quaternion x"),
                num("qy", "0", "-", "attitude quaternion y"),
                num("qz", "0", "-", "attitude quaternion z"),
                num("omega_x", "0", "rad/s", "body rate about ex"),
                num("omega_y", "0", "rad/s", "body rate about ey"),
                num("omega_z", "0", "rad/s", "body rate about ez")}});
  v.back().models = {"vtol6", "symmetric-vtol"};
  {
    ComponentSpec s{"simulation", "", "Integration and output.", "", {}};
    s.params = {
        positive("duration", "", "s", "simulated time (required)"),
        positive("sample_period", "0.01", "s", "output period of the CSV"),
        choice("integrator", "dopri5", {"dopri5", "rk4"},
               "adaptive Dormand-Prince 5(4) with dense output | fixed-step RK4"),
        positive("rtol", "1.0e-9", "-", "dopri5 relative tolerance"),
        positive("atol", "1.0e-9", "-", "dopri5 absolute tolerance"),
        positive("initial_step", "1.0e-3", "s", "dopri5 first trial step"),
        nonnegative("max_step", "0", "s", "dopri5 largest step (0 = unbounded)"),
        positive("fixed_step", "1.0e-3", "s", "rk4 step"),
        nonnegative("control_rate", "0", "Hz",
                    "sampled-data control: controller rate with inputs held (0 = continuous)"),
        nonnegative("control_delay", "0", "s",
                    "sampled-data computation delay: the command of sample t_k acts from t_k + delay (< 1/control_rate)"),
        [] {
          ParamSpec p = positive("max_steps", "10000000", "-", "accepted steps before max_steps");
          p.kind = ParamKind::integer;
          return p;
        }(),
        [] {
          ParamSpec p;
          p.key = "locate_events";
          p.kind = ParamKind::boolean;
          p.default_text = "true";
          p.meaning = "dopri5: locate switches of the control law (clamp, Ch. 4 force) as events";
          return p;
        }(),
        positive("divergence_threshold", "1.0e8", "-",
                 "|state| beyond this ends the run as diverged"),
        positive("settle_tolerance", "0.05", "-", "|mu| band for the settling time"),
        // the hover set of recovery_time (docs/metrics.md#recovery)
        positive("recovery_position", "0.5", "m, m/s", "recovery_time: bound on |CG error|"),
        positive("recovery_speed", "0.1", "m/s", "recovery_time: bound on the CG speed"),
        positive("recovery_tilt", "0.1", "rad", "recovery_time: bound on the tilt from upright"),
        positive("recovery_rate", "0.1", "rad/s", "recovery_time: bound on |body rate|")};
    v.push_back(std::move(s));
  }
  v.push_back({"actuators", "",
               "Actuator limits and first-order lag between the controller's command and the plant's "
               "input, for every controller (optional section; absent keys are off). Units are the plant's "
               "input units: pvtol u1 [m/s^2], u2 [rad/s^2]; vtol6 Tz [N], tau [N m]; symmetric-vtol "
               "Tz, Tx, Ty [N], tau_z [N m]. See docs/realism.md#actuators.",
               "",
               {num("thrust_min", "-inf", "m/s^2 | N", "lower limit of the primary thrust (u1 or Tz)"),
                num("thrust_max", "inf", "m/s^2 | N", "upper limit of the primary thrust (u1 or Tz)"),
                num("torque_max", "inf", "rad/s^2 | N m",
                    "limit of |u2| (pvtol), of each |tau_i| (vtol6), of |tau_z| (symmetric-vtol)", 0, true),
                only_for(num("lateral_max", "inf", "N", "limit of |Tx| and |Ty| (symmetric-vtol)", 0, true),
                         {"symmetric-vtol"}),
                num("thrust_rate_max", "inf", "m/s^3 | N/s",
                    "limit of the rate of the applied thrust (needs time_constant > 0)", 0, true),
                nonnegative("time_constant", "0", "s",
                            "first-order lag tau of every channel, a' = (sat(u) - a)/tau (0 = none)")}});
  v.push_back({"sensors", "",
               "Sensor noise and bias of the sampled-data mode (needs simulation.control_rate > 0): the "
               "controller sees the state plus std * N(0, 1) + bias on every component, drawn per controller "
               "sample from the Random123 stream keyed by (seed, run, sample); a campaign keys it by its seed "
               "and the run index. 6DOF attitude: a small body-frame rotation of that size. See docs/realism.md#sensors.",
               "",
               {nonnegative("position_std", "0", "m", "position noise std"),
                nonnegative("velocity_std", "0", "m/s", "velocity noise std"),
                nonnegative("attitude_std", "0", "rad", "attitude noise std (pvtol: theta; 6DOF: per body axis)"),
                nonnegative("rate_std", "0", "rad/s", "body-rate noise std"),
                num("position_bias", "0", "m", "position bias (every component)"),
                num("velocity_bias", "0", "m/s", "velocity bias (every component)"),
                num("attitude_bias", "0", "rad", "attitude bias (pvtol: theta; 6DOF: every body axis)"),
                num("rate_bias", "0", "rad/s", "body-rate bias (every component)"),
                [] {
                  ParamSpec p = nonnegative("seed", "0", "-", "noise seed of a single run (a campaign uses its own)");
                  p.kind = ParamKind::integer;
                  return p;
                }()}});
  return v;
}

}  // namespace

const std::vector<ComponentSpec>& component_specs() {
  static const std::vector<ComponentSpec> specs = [] {
    std::vector<ComponentSpec> v = build();
    // one component per registered controller, after the models (the order `vtolkit list` prints)
    std::size_t at = 0;
    while (at < v.size() && (v[at].section == "scenario" || v[at].section == "model")) ++at;
    std::vector<ComponentSpec> controllers;
    for (const ControllerEntry& e : controller_registry())
      controllers.push_back({"controller", e.name, e.summary, e.thesis, e.params, e.plants});
    v.insert(v.begin() + static_cast<std::ptrdiff_t>(at), controllers.begin(), controllers.end());
    return v;
  }();
  return specs;
}

const ComponentSpec* find_component(const std::string& section, const std::string& name) {
  for (const auto& c : component_specs())
    if (c.section == section && c.name == name) return &c;
  return nullptr;
}

std::vector<std::string> component_names(const std::string& section) {
  std::vector<std::string> out;
  for (const auto& c : component_specs())
    if (c.section == section && !c.name.empty()) out.push_back(c.name);
  return out;
}

std::vector<std::string> component_names(const std::string& section, const std::string& model) {
  std::vector<std::string> out;
  for (const auto& c : component_specs())
    if (c.section == section && !c.name.empty() && c.applies_to(model)) out.push_back(c.name);
  return out;
}

const ComponentSpec* find_component_for_model(const std::string& section, const std::string& model) {
  for (const auto& c : component_specs())
    if (c.section == section && c.applies_to(model)) return &c;
  return nullptr;
}

bool is_rigid_body_model(const std::string& model_type) {
  return model_type == "vtol6" || model_type == "symmetric-vtol";
}

}  // namespace vtolkit::app
