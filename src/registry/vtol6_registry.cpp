#include "registry/vtol6_registry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aero/aero_config.hpp"
#include "registry/cascade6_registry.hpp"
#include "registry/parameters.hpp"
#include "vtolkit/sim/metrics.hpp"
#include "vtolkit/sim/pvtol_closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"
#include "vtolkit/sim/vtol6_closed_loop.hpp"

namespace vtolkit::app {
namespace {

const RigidBodyModelConfig& rigid_body_of(const ModelConfig& m) {
  if (!m.rigid_body) throw std::invalid_argument("model " + m.type + " has no rigid-body parameters");
  return *m.rigid_body;
}

const ControllerConfig::FeedbackLinearisation& feedback_of(const Scenario& s) {
  if (!s.controller.feedback_linearisation)
    throw std::invalid_argument("controller " + s.controller.type + " is not feedback-linearisation");
  return *s.controller.feedback_linearisation;
}

RunResult run_vtol6(const Scenario& s, bool record_series) {
  using Loop = Vtol6ClosedLoop<Vtol6FeedbackLinearisation<double>, AppAeroVtol6>;
  Loop loop;
  loop.plant.params = make_vtol6_params(s.model);
  configure_aero(loop.plant, s.model.aero.get());  // model.aero: the plant feels the drag, the controller does not
  loop.controller = make_vtol6_feedback_linearisation(s);
  Loop::State x = loop.initial_state(initial_rigid_body_state(s));
  const double c = control_point_offset(s.model);
  const double m = loop.plant.params.mass;

  RunResult r;
  if (record_series) r.series.columns = run_columns(s);
  MetricsAccumulator acc(s.simulation.settle_tolerance);
  auto tilt_of = [](const Mat3<double>& rot) { return std::acos(std::clamp(rot(2, 2), -1.0, 1.0)); };
  auto& data = r.series.data;
  auto on_sample = [&](double t, const Loop::State& xs, const Loop::Output& out) {
    const RigidBodyState<double> st = Loop::plant_state(xs);
    const Mat3<double> rot = rotation_matrix(st.attitude);
    const double err = loop.error_norm(st), tau = out.input.torque.norm(), tilt = tilt_of(rot);
    acc.sample(t, err, out.input.thrust, tau, 0.0, tilt);
    if (!record_series) return;
    const Vec3<double> fc = loop.plant.params.coupling * out.input.torque;  // E tau: (Tx, Ty, 0)
    append_rigid_body_row(data, t, st, rot, c);
    const double row[] = {out.input.thrust, out.input.torque.x(), out.input.torque.y(), out.input.torque.z(),
                          fc.x(), fc.y(),
                          control_point_thrust(out.input.thrust, st.body_rate, m, c),
                          tilt, err};
    data.insert(data.end(), std::begin(row), std::end(row));
    if (loop.plant.aero_enabled) {
      const auto a = aero_row(loop.plant, st, rot);
      data.insert(data.end(), a.begin(), a.end());
    }
  };
  auto on_step = [&](double, const Loop::State& xs, const Loop::Output& out) {
    acc.point(loop.error_norm(Loop::plant_state(xs)), out.input.thrust, out.input.torque.norm(), 0.0);
  };
  r.report = simulate(loop, x, s.simulation.options, on_sample, on_step);
  const int k = Loop::cost_offset;
  r.metrics = acc.finish(x[k], x[k + 1], x[k + 2], r.report.status == RunStatus::ok);
  return r;
}

RunResult run_pvtol(const Scenario& s, bool record_series) {
  using Loop = PvtolClosedLoop<PvtolFeedbackLinearisation<double>>;
  Loop loop{make_pvtol(s.model), make_pvtol_feedback_linearisation(s)};
  Loop::State x = loop.initial_state(initial_cg_state(s));
  RunResult r;
  if (record_series) r.series.columns = pvtol_feedback_columns();
  MetricsAccumulator acc(s.simulation.settle_tolerance);
  auto& data = r.series.data;
  auto on_sample = [&](double t, const Loop::State& xs, const Loop::Output& out) {
    const PvtolState<double> cg = Loop::plant_state(xs);
    const ControlPointState<double> p = loop.control_point(xs);
    const double mu = Loop::mu_norm(p);
    acc.sample(t, mu, out.u1, out.u2, 0.0, cg.theta);
    if (!record_series) return;
    const auto& d = out.diag;
    const double err = std::sqrt(d.position_error.squaredNorm() + cg.vx * cg.vx + cg.vy * cg.vy);
    const double row[] = {t,         cg.x,       cg.vx,     cg.y,       cg.vy,     cg.theta,
                          cg.omega,  p.lambda_x, p.sigma_x, p.lambda_y, p.sigma_y, out.u1,
                          out.u2,    d.acceleration.x(), d.acceleration.y(),  err, mu};
    data.insert(data.end(), std::begin(row), std::end(row));
  };
  auto on_step = [&](double, const Loop::State& xs, const Loop::Output& out) {
    acc.point(Loop::mu_norm(loop.control_point(xs)), out.u1, out.u2, 0.0);
  };
  r.report = simulate(loop, x, s.simulation.options, on_sample, on_step);
  const int k = Loop::cost_offset;
  r.metrics = acc.finish(x[k], x[k + 1], x[k + 2], r.report.status == RunStatus::ok);
  return r;
}

}  // namespace

void append_rigid_body_row(std::vector<double>& data, double t, const RigidBodyState<double>& st,
                           const Mat3<double>& rot, double c) {
  const ControlPoint6<double> p = to_control_point(st, c, rot);
  const EulerAngles<double> e = euler_from_rotation(rot);
  const Quaternion<double> q = normalised(st.attitude);
  const double row[] = {t,
                        st.position.x(), st.position.y(), st.position.z(),
                        st.velocity.x(), st.velocity.y(), st.velocity.z(),
                        p.lambda.x(), p.lambda.y(), p.lambda.z(),
                        p.sigma.x(), p.sigma.y(), p.sigma.z(),
                        q.w, q.x, q.y, q.z,
                        e.roll, e.pitch, e.yaw,
                        st.body_rate.x(), st.body_rate.y(), st.body_rate.z()};
  data.insert(data.end(), std::begin(row), std::end(row));
}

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

Vtol6FeedbackLinearisation<double> make_vtol6_feedback_linearisation(const Scenario& s) {
  const auto& f = feedback_of(s);
  Vtol6FeedbackLinearisation<double> c;
  c.model = make_vtol6_params(s.model);  // exact inversion of the plant
  c.target_position = Vec3<double>(f.target[0], f.target[1], f.target[2]);
  c.target_yaw = f.target_yaw;
  c.kp = f.kp;
  c.kd = f.kd;
  c.yaw_kp = f.yaw_kp;
  c.yaw_kd = f.yaw_kd;
  c.yaw_channel = f.yaw == "damp" ? YawChannel::damp : YawChannel::linearise;
  c.yaw_damping = f.yaw_damping;
  return c;
}

PvtolFeedbackLinearisation<double> make_pvtol_feedback_linearisation(const Scenario& s) {
  const auto& f = feedback_of(s);
  PvtolFeedbackLinearisation<double> c;
  c.gravity = s.model.gravity;
  c.epsilon = s.model.epsilon;
  c.target = Vec2<double>(f.target[0], f.target[1]);
  c.kp = f.kp;
  c.kd = f.kd;
  return c;
}

std::vector<std::string> vtol6_columns() {
  return {"t",       "x",       "y",       "z",       "vx",      "vy",       "vz",
          "lambda_x", "lambda_y", "lambda_z", "sigma_x", "sigma_y", "sigma_z",  "qw",
          "qx",      "qy",      "qz",      "roll",    "pitch",   "yaw",      "omega_x",
          "omega_y", "omega_z", "T_z",     "tau_x",   "tau_y",   "tau_z",    "T_x",
          "T_y",     "T_z_bar", "tilt",    "error_norm"};
}

std::vector<std::string> pvtol_feedback_columns() {
  return {"t",        "x",       "vx",      "y",        "vy",    "theta", "omega", "lambda_x", "sigma_x",
          "lambda_y", "sigma_y", "u1",      "u2",       "ax_cmd", "ay_cmd", "error_norm", "mu_norm"};
}

bool is_feedback_linearisation_run(const Scenario& s) {
  return s.controller.type == "feedback-linearisation";
}

std::vector<std::string> run_columns(const Scenario& s) {
  if (is_cascade6_run(s)) return cascade6_columns(s);
  if (is_rigid_body_model(s.model.type)) {
    std::vector<std::string> c = vtol6_columns();
    if (s.model.aero && s.model.aero->enabled())
      for (const auto& a : aero_columns()) c.push_back(a);
    return c;
  }
  if (s.controller.type == "feedback-linearisation") return pvtol_feedback_columns();
  return pvtol_columns(s.controller);
}

RunResult run_feedback_linearisation(const Scenario& s, bool record_series) {
  if (s.controller.type != "feedback-linearisation")
    throw std::invalid_argument("no runner for model " + s.model.type + " with controller " +
                                s.controller.type);
  if (is_rigid_body_model(s.model.type)) return run_vtol6(s, record_series);
  return run_pvtol(s, record_series);
}

}  // namespace vtolkit::app
