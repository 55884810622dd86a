// Registration of the feedback-linearisation baseline (section 2.4.2.2): the 6DOF models and the
// PVTOL with eps > 0.
#include <algorithm>
#include <cmath>

#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/feedback_linearisation.hpp"

namespace vtolkit::app {
namespace {

using namespace param;
const std::vector<std::string> k6dof = {"vtol6", "symmetric-vtol"};

template <class T>
Vtol6FeedbackLinearisation<T> make_fl6(const Scenario& s) {
  const ControllerConfig& c = s.controller;
  const Vtol6Params<double> p = make_vtol6_params(s.model);  // exact inversion of the plant
  Vtol6FeedbackLinearisation<T> k;
  k.model.mass = T(p.mass);
  k.model.gravity = T(p.gravity);
  k.model.inertia = p.inertia.cast<T>();
  k.model.coupling = p.coupling.cast<T>();
  k.model.quaternion_gain = T(p.quaternion_gain);
  k.target_position = Vec3<T>(T(c.number("target.x")), T(c.number("target.y")), T(c.number("target.z")));
  k.target_yaw = T(c.number("target.yaw"));
  k.kp = T(c.number("gains.kp"));
  k.kd = T(c.number("gains.kd"));
  k.yaw_kp = T(c.number("gains.yaw_kp"));
  k.yaw_kd = T(c.number("gains.yaw_kd"));
  k.yaw_channel = c.text("yaw") == "damp" ? YawChannel::damp : YawChannel::linearise;
  k.yaw_damping = T(c.number("yaw_damping"));
  return k;
}

template <class T>
PvtolFeedbackLinearisation<T> make_fl2(const Scenario& s) {
  const ControllerConfig& c = s.controller;
  PvtolFeedbackLinearisation<T> k;
  k.gravity = T(s.model.gravity);
  k.epsilon = T(s.model.epsilon);
  k.target = Vec2<T>(T(c.number("target.x")), T(c.number("target.y")));
  k.kp = T(c.number("gains.kp"));
  k.kd = T(c.number("gains.kd"));
  return k;
}

std::vector<std::string> diagnostic_columns(const Scenario& s) {
  if (is_rigid_body_model(s.model.type)) return {"ax_cmd", "ay_cmd", "az_cmd", "yaw_error"};
  return {"ax_cmd", "ay_cmd"};
}

std::vector<double> diag6(const Vtol6FeedbackOutput<double>& o) {
  return {o.diag.acceleration.x(), o.diag.acceleration.y(), o.diag.acceleration.z(), o.diag.yaw_error};
}
std::vector<double> diag2(const PvtolFeedbackOutput<double>& o) {
  return {o.diag.acceleration.x(), o.diag.acceleration.y()};
}

RunResult run(const Scenario& s, bool record, const RowSink* sink) {
  if (is_rigid_body_model(s.model.type))
    return run_closed_loop<RigidBodyAppPlant>(s, make_fl6<double>(s), record,
                                              [](std::vector<double>& d, double, const auto&, const auto&, const auto& out) {
                                                const auto v = diag6(out);
                                                d.insert(d.end(), v.begin(), v.end());
                                              },
                                              sink);
  return run_closed_loop<PvtolAppPlant>(s, make_fl2<double>(s), record,
                                        [](std::vector<double>& d, double, const auto&, const auto&, const auto& out) {
                                          const auto v = diag2(out);
                                          d.insert(d.end(), v.begin(), v.end());
                                        },
                                        sink);
}

std::unique_ptr<ControllerInstance> make(const Scenario& s) {
  if (is_rigid_body_model(s.model.type))
    return make_instance<RigidBodyAppPlant>(s, make_fl6<double>(s), make_fl6<float>(s), diagnostic_columns(s),
                                            [](const auto& o, const auto&, const auto&) { return diag6(o); });
  return make_instance<PvtolAppPlant>(s, make_fl2<double>(s), make_fl2<float>(s), diagnostic_columns(s),
                                      [](const auto& o, const auto&, const auto&) { return diag2(o); });
}

void finalize(Scenario& sc, const std::vector<std::string>& given, const FailAt& fail) {
  auto has = [&](const char* k) { return std::find(given.begin(), given.end(), k) != given.end(); };
  if (sc.model.type == "pvtol") {
    if (!(sc.model.epsilon > 0))
      fail("model.epsilon",
           "feedback linearisation of the PVTOL needs epsilon > 0 (at epsilon = 0 its decoupling "
           "matrix is singular; a dynamic extension would be needed)");
  } else if (sc.model.rigid_body && sc.model.rigid_body->eccentricity == 0.0) {
    fail("model.eccentricity",
         "feedback linearisation needs eccentricity != 0 (with E = 0 the torques do not reach x'' "
         "and the decoupling matrix (2.32) is singular; a dynamic extension would be needed)");
  } else if (sc.controller.text("yaw") == "damp" && has("target.yaw")) {
    fail("target.yaw", "yaw is not an output with yaw: damp");
  }
}

}  // namespace

ControllerEntry feedback_linearisation_entry() {
  ControllerEntry e;
  e.name = "feedback-linearisation";
  e.summary =
      "Input-output feedback linearisation at the CG, the non-minimum-phase baseline: outputs "
      "(x, y, z, yaw) [6DOF] or (x, y) [PVTOL, eps > 0] follow x'' = -kp (x - target) - kd x' "
      "exactly; the attitude follows the unstable zero dynamics. Inverts the model exactly. "
      "6DOF yaw: linearise (psi is an output; singular at pitch +-pi/2) | damp (tau_z = -k wz, "
      "outputs x, y, z only, regular everywhere: Fig. 2.7).";
  e.thesis = "(2.31)-(2.34), zero dynamics (2.39)-(2.42) corrected; PVTOL: static, det = -eps";
  e.plants = {"pvtol", "vtol6", "symmetric-vtol"};
  e.params = {num("target.x", "0", "m", "set-point of x"),
              num("target.y", "0", "m", "set-point of y (PVTOL: the vertical)"),
              only_for(num("target.z", "0", "m", "set-point of z (6DOF)"), k6dof),
              only_for(num("target.yaw", "0", "rad", "set-point of yaw psi (6DOF, yaw: linearise)"), k6dof),
              positive("gains.kp", "1.0", "1/s^2", "position gain of the linear design (2.34)"),
              positive("gains.kd", "2.0", "1/s", "velocity gain of the linear design (2.34)"),
              only_for(positive("gains.yaw_kp", "1.0", "1/s^2", "yaw gain (6DOF, yaw: linearise)"), k6dof),
              only_for(positive("gains.yaw_kd", "2.0", "1/s", "yaw-rate gain (6DOF, yaw: linearise)"), k6dof),
              only_for(choice("yaw", "linearise", {"linearise", "damp"},
                              "6DOF yaw channel: psi as the fourth output (2.32) | tau_z = -k wz (2.45)"),
                       k6dof),
              only_for(nonnegative("yaw_damping", "0", "N m s", "k of tau_z = -k wz (6DOF, yaw: damp)"), k6dof)};
  e.finalize = finalize;
  e.diagnostic_columns = diagnostic_columns;
  e.run = run;
  e.make = make;
  return e;
}

}  // namespace vtolkit::app
