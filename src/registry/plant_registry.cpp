// The plants of the registry: their metrics (defined once, identical for every controller run on
// them; docs/metrics.md), their CSV columns and the model helpers the registrations share.
#include <cmath>
#include <stdexcept>

#include "aero/aero_config.hpp"
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/models/control_point.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"

namespace vtolkit::app {
namespace {

MetricSpec cost(std::string name, int index, std::string unit, std::string definition) {
  return {std::move(name), std::move(unit), std::move(definition),
          [index](const RunMetrics& m) -> std::optional<double> { return m.costs[index]; }};
}
MetricSpec feature(std::string name, std::string unit, std::string definition, double RunMetrics::*field) {
  return {std::move(name), std::move(unit), std::move(definition),
          [field](const RunMetrics& m) -> std::optional<double> { return m.*field; }};
}
MetricSpec settle() {
  return {"settle_time", "s",
          "time the control-point error |mu - mu_r| last fell below simulation.settle_tolerance "
          "(undefined if the run did not end inside it)",
          [](const RunMetrics& m) { return m.settle_time; }};
}

// The recovery metrics (docs/metrics.md#recovery), the same on every plant.
void add_recovery_metrics(std::vector<MetricSpec>& v) {
  v.push_back({"recovery_time", "s",
               "first output sample from which the vehicle stays in the hover set to the end: |CG error| < "
               "simulation.recovery_position, speed < recovery_speed, tilt < recovery_tilt, |body rate| < "
               "recovery_rate (undefined if it did not end inside it)",
               [](const RunMetrics& m) { return m.recovery_time; }});
  v.push_back(feature("altitude_loss", "m", "max(0, altitude of the CG at t = 0 - its lowest altitude)",
                      &RunMetrics::altitude_loss));
}

MetricSpec time_saturated() {
  return feature("time_saturated", "s",
                 "time the command lay outside the actuator limits (section actuators): output-sample intervals "
                 "whose left sample is saturated, summed (0 without limits)",
                 &RunMetrics::time_saturated);
}

std::vector<MetricSpec> pvtol_metrics() {
  std::vector<MetricSpec> v = {cost("cost_mu", 0, "(m + m/s) s",
               "int |mu - mu_r| dt, mu = (lambda_x, sigma_x, lambda_y, sigma_y) at the control point of the "
               "plant's epsilon (Table 3.1 row 1)"),
          cost("cost_u1", 1, "m/s", "int (|u1| - g) dt (Table 3.1 row 2)"),
          cost("cost_u2", 2, "rad/s", "int |u2| dt (Table 3.1 row 3)"),
          {"cost_total", "-", "cost_mu + cost_u1 + cost_u2 (Table 3.1 row 4)",
           [](const RunMetrics& m) -> std::optional<double> { return m.costs[0] + m.costs[1] + m.costs[2]; }},
          feature("peak_mu", "m, m/s", "max |mu - mu_r| (samples and accepted steps)", &RunMetrics::peak_mu),
          feature("final_mu", "m, m/s", "|mu - mu_r| at the end", &RunMetrics::final_mu),
          settle(),
          feature("peak_error_cg", "m, m/s", "max |(x, vx, y, vy) - reference| at the CG", &RunMetrics::peak_error_cg),
          feature("final_error_cg", "m, m/s", "|(x, vx, y, vy) - reference| at the CG at the end",
                  &RunMetrics::final_error_cg),
          feature("peak_u1", "m/s^2", "max u1", &RunMetrics::peak_u1),
          feature("min_u1", "m/s^2", "min u1", &RunMetrics::min_u1),
          feature("initial_u1", "m/s^2", "u1 at t = 0", &RunMetrics::initial_u1),
          feature("peak_abs_u2", "rad/s^2", "max |u2|", &RunMetrics::peak_abs_u2),
          feature("final_theta", "rad", "roll angle theta at the end", &RunMetrics::final_angle),
          feature("turns", "-", "(theta_end - theta_0) / 2 pi: net roll rotation in turns", &RunMetrics::turns),
          time_saturated()};
  add_recovery_metrics(v);
  return v;
}

std::vector<MetricSpec> rigid_body_metrics() {
  std::vector<MetricSpec> v = {cost("cost_mu", 0, "(m + m/s) s",
               "int |[lambda - lambda_r; sigma - lambda_r']| dt at the control point c = Ixx/(m l) (2.46) "
               "(the 6DOF form of Table 3.1 row 1; the CG when l = 0)"),
          cost("cost_u1", 1, "m/s", "int (|Tz|/m - g) dt (the 6DOF form of Table 3.1 row 2)"),
          cost("cost_u2", 2, "rad/s",
               "int |(tau_x, tau_y)|/Ixx dt: lateral angular acceleration (the 6DOF form of Table 3.1 row 3)"),
          {"cost_total", "-", "cost_mu + cost_u1 + cost_u2",
           [](const RunMetrics& m) -> std::optional<double> { return m.costs[0] + m.costs[1] + m.costs[2]; }},
          cost("cost_thrust", 3, "N s", "int |Tz - m g| dt: thrust effort about hover"),
          cost("cost_torque", 4, "N m s", "int |tau| dt: torque effort (symmetric-vtol: tau = (l Ty, -l Tx, tau_z))"),
          feature("peak_mu", "m, m/s", "max error at the control point", &RunMetrics::peak_mu),
          feature("final_mu", "m, m/s", "error at the control point at the end", &RunMetrics::final_mu),
          settle(),
          feature("peak_error_cg", "m, m/s", "max |[x - x_r; v - x_r']| at the CG", &RunMetrics::peak_error_cg),
          feature("final_error_cg", "m, m/s", "|[x - x_r; v - x_r']| at the CG at the end", &RunMetrics::final_error_cg),
          feature("peak_u1", "m/s^2", "max Tz/m", &RunMetrics::peak_u1),
          feature("min_u1", "m/s^2", "min Tz/m", &RunMetrics::min_u1),
          feature("initial_u1", "m/s^2", "Tz/m at t = 0", &RunMetrics::initial_u1),
          feature("peak_abs_u2", "rad/s^2", "max |(tau_x, tau_y)|/Ixx", &RunMetrics::peak_abs_u2),
          feature("final_tilt", "rad", "angle of the thrust axis from Ez at the end", &RunMetrics::final_angle),
          feature("peak_thrust", "N", "max Tz applied (after the actuators)", &RunMetrics::peak_thrust),
          feature("peak_torque", "N m", "max |tau| applied (after the actuators)", &RunMetrics::peak_torque),
          time_saturated()};
  add_recovery_metrics(v);
  return v;
}

const std::vector<std::string>& pvtol_state_columns() {
  static const std::vector<std::string> c = {"t", "lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega",
                                             "x", "vx",       "y",       "vy",       "u1",      "u2",    "mu_norm",
                                             "error_norm"};
  return c;
}
const std::vector<std::string>& rigid_body_state_columns() {
  static const std::vector<std::string> c = {
      "t",       "x",       "y",       "z",       "vx",       "vy",      "vz",      "lambda_x", "lambda_y",
      "lambda_z", "sigma_x", "sigma_y", "sigma_z", "qw",      "qx",       "qy",      "qz",      "roll",
      "pitch",   "yaw",     "omega_x", "omega_y", "omega_z", "T_z",      "tau_x",   "tau_y",   "tau_z",
      "T_x",     "T_y",     "T_bar",   "tilt",    "ref_x",   "ref_y",    "ref_z",   "mu_norm", "error_norm"};
  return c;
}

}  // namespace

const MetricSpec* PlantEntry::find_metric(const std::string& n) const {
  for (const auto& m : metrics)
    if (m.name == n) return &m;
  return nullptr;
}
std::vector<std::string> PlantEntry::metric_names() const {
  std::vector<std::string> v;
  for (const auto& m : metrics) v.push_back(m.name);
  return v;
}

const std::vector<PlantEntry>& plant_registry() {
  static const std::vector<PlantEntry> plants = [] {
    std::vector<PlantEntry> v = {{"pvtol", pvtol_metrics(), pvtol_state_columns(), {}},
                                 {"vtol6", rigid_body_metrics(), rigid_body_state_columns(), {}},
                                 {"symmetric-vtol", rigid_body_metrics(), rigid_body_state_columns(), {}}};
    for (auto& p : v) p.names_ = p.metric_names();
    return v;
  }();
  return plants;
}

const PlantEntry& plant_entry(const std::string& model_type) {
  for (const auto& p : plant_registry())
    if (p.name == model_type) return p;
  throw std::invalid_argument("no plant " + model_type);
}

std::optional<double> RunResult::metric(const std::string& name) const {
  if (!plant) throw std::out_of_range("run has no plant");
  const MetricSpec* m = plant->find_metric(name);
  if (!m) throw std::out_of_range("model " + plant->name + " has no metric " + name);
  return m->value(metrics);
}
double RunResult::metric_or_nan(const std::string& name) const {
  const auto v = metric(name);
  return v ? *v : std::nan("");
}

std::size_t TimeSeries::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw std::out_of_range("no column " + name);
}

// ---- models -------------------------------------------------------------------------------------

Pvtol<double> make_pvtol(const ModelConfig& m) {
  Pvtol<double> p;
  p.params.gravity = m.gravity;
  p.params.epsilon = m.epsilon;
  return p;
}

PvtolState<double> initial_cg_state(const Scenario& s) {
  const auto& v = s.initial_state.values;
  if (s.initial_state.coordinates == Coordinates::centre_of_gravity) return {v[0], v[1], v[2], v[3], v[4], v[5]};
  ControlPointState<double> p{v[0], v[1], v[2], v[3], v[4], v[5]};
  return to_centre_of_gravity(p, s.model.epsilon);
}

namespace {
const RigidBodyModelConfig& rigid_body_of(const ModelConfig& m) {
  if (!m.rigid_body) throw std::invalid_argument("model " + m.type + " has no rigid-body parameters");
  return *m.rigid_body;
}
}  // namespace

Vtol6Params<double> make_vtol6_params(const ModelConfig& m) {
  const RigidBodyModelConfig& rb = rigid_body_of(m);
  if (m.type == "symmetric-vtol") {
    SymmetricVtolParams<double> p;
    p.mass = rb.mass;
    p.gravity = m.gravity;
    p.Ixx = rb.Ixx;
    p.Izz = rb.Izz;
    p.eccentricity = rb.eccentricity;
    p.quaternion_gain = rb.quaternion_gain;
    return general_params(p);  // (2.44), corrected
  }
  Vtol6Params<double> p;
  p.mass = rb.mass;
  p.gravity = m.gravity;
  p.inertia = Vec3<double>(rb.Ixx, rb.Iyy, rb.Izz);
  p.coupling = coupling_matrix(rb.eccentricity);  // (2.38)
  p.quaternion_gain = rb.quaternion_gain;
  return p;
}

double control_point_offset(const ModelConfig& m) {
  const RigidBodyModelConfig& rb = rigid_body_of(m);
  return rb.eccentricity == 0.0 ? 0.0 : rb.Ixx / (rb.mass * rb.eccentricity);  // (2.47)
}

RigidBodyState<double> initial_rigid_body_state(const Scenario& s) {
  if (!s.initial_state.rigid_body) throw std::invalid_argument("scenario has no 6DOF initial state");
  const RigidBodyInitialState& is = *s.initial_state.rigid_body;
  const Quaternion<double> q =
      is.quaternion_given
          ? Quaternion<double>{is.quaternion[0], is.quaternion[1], is.quaternion[2], is.quaternion[3]}
          : quaternion_from_euler(EulerAngles<double>{is.euler[0], is.euler[1], is.euler[2]});
  const Vec3<double> w(is.body_rate[0], is.body_rate[1], is.body_rate[2]);
  const Vec3<double> pos(is.position[0], is.position[1], is.position[2]);
  const Vec3<double> vel(is.velocity[0], is.velocity[1], is.velocity[2]);
  if (is.coordinates == Coordinates::control_point)
    return cg_from_control_point(ControlPoint6<double>{pos, vel}, q, w, control_point_offset(s.model));
  RigidBodyState<double> st;
  st.position = pos;
  st.velocity = vel;
  st.attitude = q;
  st.body_rate = w;
  return st;
}

PvtolAppPlant make_pvtol_plant(const Scenario& s) {
  PvtolAppPlant p;
  p.params = make_pvtol(s.model).params;
  configure_aero(p, s.model.aero.get());
  p.mass = s.model.mass;
  if (p.aero_enabled) p.wind_field.gust = scenario_gust(*s.model.aero, true);
  return p;
}

RigidBodyAppPlant make_rigid_body_plant(const Scenario& s) {
  RigidBodyAppPlant p;
  // the plant's own parameters: the model's times model.plant_error (docs/realism.md#plant-error; the
  // controllers read the model's). The control point stays the model's c: the body point the reference
  // and the metrics are about, and the one every controller tracks.
  ModelConfig truth = s.model;
  (void)rigid_body_of(truth);  // throws without rigid-body parameters
  RigidBodyModelConfig& rb = *truth.rigid_body;
  rb.mass *= rb.plant_error.mass;
  rb.Ixx *= rb.plant_error.inertia;
  rb.Iyy *= rb.plant_error.inertia;
  rb.Izz *= rb.plant_error.inertia;
  rb.eccentricity *= rb.plant_error.lever;
  p.params = make_vtol6_params(truth);
  configure_aero(p, s.model.aero.get());
  p.control_point_offset = control_point_offset(s.model);
  if (p.aero_enabled) p.wind_field.gust = scenario_gust(*s.model.aero, false);
  return p;
}

Actuators<2> scenario_actuators(const Scenario& s, const PvtolAppPlant*) {
  const ActuatorConfig& c = s.actuators;
  Actuators<2> a;
  a.lower = {c.thrust_min, -c.torque_max};  // (u1, u2)
  a.upper = {c.thrust_max, c.torque_max};
  a.rate_max[0] = c.thrust_rate_max;
  a.time_constant = c.time_constant;
  return a;
}

Actuators<4> scenario_actuators(const Scenario& s, const RigidBodyAppPlant*) {
  const ActuatorConfig& c = s.actuators;
  Actuators<4> a;
  a.lower[0] = c.thrust_min;  // (Tz, tau_x, tau_y, tau_z)
  a.upper[0] = c.thrust_max;
  for (int i = 1; i < 4; ++i) a.upper[i] = c.torque_max;
  if (s.model.type == "symmetric-vtol") {  // tau = (l Ty, -l Tx, tau_z): |Tx|, |Ty| <= lateral_max
    const double l = std::abs(rigid_body_of(s.model).eccentricity);
    a.upper[1] = a.upper[2] = c.lateral_max < ActuatorConfig::inf ? l * c.lateral_max : ActuatorConfig::inf;
  }
  for (int i = 1; i < 4; ++i) a.lower[i] = -a.upper[i];
  a.rate_max[0] = c.thrust_rate_max;
  a.time_constant = c.time_constant;
  return a;
}

SensorNoise scenario_sensors(const Scenario& s, const NoiseSource* source) {
  const SensorConfig& c = s.sensors;
  SensorNoise n;
  n.position_std = c.position_std, n.velocity_std = c.velocity_std;
  n.attitude_std = c.attitude_std, n.rate_std = c.rate_std;
  n.position_bias = c.position_bias, n.velocity_bias = c.velocity_bias;
  n.attitude_bias = c.attitude_bias, n.rate_bias = c.rate_bias;
  n.source = source;
  return n;
}

void configure_turbulence(PvtolAppPlant& plant, const Scenario& s, std::vector<double>& buffer) {
  if (plant.aero_enabled)
    plant.wind_field.turbulence = scenario_turbulence(*s.model.aero, true, s.simulation.options.duration,
                                                      s.sensors.seed, s.sensors.run, buffer);
}
void configure_turbulence(RigidBodyAppPlant& plant, const Scenario& s, std::vector<double>& buffer) {
  if (plant.aero_enabled)
    plant.wind_field.turbulence = scenario_turbulence(*s.model.aero, false, s.simulation.options.duration,
                                                      s.sensors.seed, s.sensors.run, buffer);
}

namespace {
/// Whether the scenario's plant feels a time-varying wind (then the rows carry the wind).
bool time_varying_wind(const Scenario& s) {
  return s.model.aero && s.model.aero->enabled() && (s.model.aero->gust.enabled() || s.model.aero->turbulence.enabled());
}
}  // namespace

std::vector<std::string> plant_columns(const Scenario& s) {
  std::vector<std::string> c = plant_entry(s.model.type).state_columns;
  if (s.model.aero && s.model.aero->enabled())
    for (const auto& a : is_rigid_body_model(s.model.type) ? aero_columns() : planar_aero_columns()) c.push_back(a);
  if (time_varying_wind(s)) {  // the whole wind the plant feels, constant part included
    c.push_back("wind_x");
    c.push_back("wind_y");
    if (is_rigid_body_model(s.model.type)) c.push_back("wind_z");
  }
  return c;
}

void append_plant_row(std::vector<double>& data, const PvtolAppPlant& plant, double t, const PvtolAppPlant::Kinematics& k,
                      const PvtolAppPlant::Input& u, const PvtolAppPlant::Reference& r) {
  const ControlPointState<double> p = plant.control_point(k);
  const PlantSample q = plant.sample(k, u, r);
  const auto& cg = k.cg;
  const double row[] = {t,     p.lambda_x, p.sigma_x, p.lambda_y, p.sigma_y, p.theta, p.omega, cg.x,
                        cg.vx, cg.y,       cg.vy,     u.u1,       u.u2,      q.mu,    q.error_cg};
  data.insert(data.end(), std::begin(row), std::end(row));
  if (plant.aero_enabled) {
    const Vec3<double> w = plant.wind_field.velocity(t);
    const Vec2<double> gust(w.x(), w.z());
    const auto a = planar_aero_row(plant, k, gust);
    data.insert(data.end(), a.begin(), a.end());
    if (plant.wind_field.active()) {
      data.push_back(plant.wind.x() + gust.x());
      data.push_back(plant.wind.y() + gust.y());
    }
  }
}

void append_plant_row(std::vector<double>& data, const RigidBodyAppPlant& plant, double t,
                      const RigidBodyAppPlant::Kinematics& k, const RigidBodyAppPlant::Input& u,
                      const RigidBodyAppPlant::Reference& r) {
  const RigidBodyState<double>& st = k.state;
  const double c = plant.control_point_offset;
  const ControlPoint6<double> p = to_control_point(st, c, k.R);
  const EulerAngles<double> e = euler_from_rotation(k.R);
  const Quaternion<double> q = normalised(st.attitude);
  const Vec3<double> fc = plant.params.coupling * u.torque;  // E tau: the body force (Tx, Ty, 0)
  const PlantSample smp = plant.sample(k, u, r);
  const double row[] = {t,
                        st.position.x(), st.position.y(), st.position.z(),
                        st.velocity.x(), st.velocity.y(), st.velocity.z(),
                        p.lambda.x(), p.lambda.y(), p.lambda.z(),
                        p.sigma.x(), p.sigma.y(), p.sigma.z(),
                        q.w, q.x, q.y, q.z,
                        e.roll, e.pitch, e.yaw,
                        st.body_rate.x(), st.body_rate.y(), st.body_rate.z(),
                        u.thrust, u.torque.x(), u.torque.y(), u.torque.z(), fc.x(), fc.y(),
                        control_point_thrust(u.thrust, st.body_rate, plant.params.mass, c),  // (2.47)
                        smp.angle, r.p.x(), r.p.y(), r.p.z(), smp.mu, smp.error_cg};
  data.insert(data.end(), std::begin(row), std::end(row));
  if (plant.aero_enabled) {
    const Vec3<double> gust = plant.wind_field.velocity(t);
    const auto a = aero_row(plant, st, k.R, gust);
    data.insert(data.end(), a.begin(), a.end());
    if (plant.wind_field.active())
      for (int i = 0; i < 3; ++i) data.push_back(plant.wind[i] + gust[i]);
  }
}

std::vector<std::string> plant_state_names(const PvtolAppPlant*) { return {"x", "vx", "y", "vy", "theta", "omega"}; }
std::vector<std::string> plant_state_names(const RigidBodyAppPlant*) {
  return {"x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "omega_x", "omega_y", "omega_z"};
}
std::vector<std::string> plant_input_names(const PvtolAppPlant*) { return {"u1", "u2"}; }
std::vector<std::string> plant_input_names(const RigidBodyAppPlant*) { return {"T_z", "tau_x", "tau_y", "tau_z"}; }

}  // namespace vtolkit::app
