// Registration of the LQR hover baseline (include/vtolkit/control/lqr_hover.hpp;
// docs/baselines.md#lqr) on the PVTOL and the 6DOF models. The design (autodiff linearisation of
// the scenario's model, Riccati solution) runs once per controller built, in double; the float twin
// carries the same gain.
#include <algorithm>
#include <string>

#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/lqr_hover.hpp"

namespace vtolkit::app {
namespace {

using namespace param;
const std::vector<std::string> k6dof = {"vtol6", "symmetric-vtol"};

template <int N>
Eigen::Matrix<double, N, 1> state_weights(const ControllerConfig& c) {
  // per block of the error state: position, velocity, attitude, rate (N = 6: one of each per axis
  // of the PVTOL's (x, vx, y, vy, theta, omega); N = 12: three of each)
  Eigen::Matrix<double, N, 1> q;
  const double qp = c.number("weights.position"), qv = c.number("weights.velocity"),
               qa = c.number("weights.attitude"), qr = c.number("weights.rate");
  if constexpr (N == 6) q << qp, qv, qp, qv, qa, qr;
  else q << qp, qp, qp, qv, qv, qv, qa, qa, qa, qr, qr, qr;
  return q;
}

LqrDesign<6, 2> pvtol_design(const Scenario& s) {
  PvtolParams<double> p;
  p.gravity = s.model.gravity;
  p.epsilon = s.model.epsilon;
  const ControllerConfig& c = s.controller;
  return lqr_design<6, 2>(pvtol_hover_linearisation(p), state_weights<6>(c),
                          Eigen::Matrix<double, 2, 1>(c.number("weights.thrust"), c.number("weights.torque")));
}

LqrDesign<12, 4> vtol6_design(const Scenario& s) {
  const ControllerConfig& c = s.controller;
  const double rt = c.number("weights.torque");
  return lqr_design<12, 4>(vtol6_hover_linearisation(make_vtol6_params(s.model), c.number("target.yaw")),
                           state_weights<12>(c), Eigen::Matrix<double, 4, 1>(c.number("weights.thrust"), rt, rt, rt));
}

template <class T>
PvtolLqrHover<T> make2(const Scenario& s) {
  const auto d = pvtol_design(s);
  PvtolLqrHover<T> k;
  k.gravity = T(s.model.gravity);
  k.target = Vec2<T>(T(s.controller.number("target.x")), T(s.controller.number("target.y")));
  k.K = d.K.cast<T>();
  k.P = d.care.P.cast<T>();
  return k;
}

template <class T>
Vtol6LqrHover<T> make6(const Scenario& s) {
  const auto d = vtol6_design(s);
  const ControllerConfig& c = s.controller;
  const Vtol6Params<double> p = make_vtol6_params(s.model);
  Vtol6LqrHover<T> k;
  k.hover_thrust = T(p.mass * p.gravity);
  k.target = Vec3<T>(T(c.number("target.x")), T(c.number("target.y")), T(c.number("target.z")));
  k.yaw = T(c.number("target.yaw"));
  k.K = d.K.cast<T>();
  k.P = d.care.P.cast<T>();
  return k;
}

template <class Output>
std::vector<double> diagnostics(const Output& o) {
  return {o.value};
}

void finalize(Scenario& sc, const std::vector<std::string>&, const FailAt& fail) {
  const bool converged =
      is_rigid_body_model(sc.model.type) ? vtol6_design(sc).care.converged : pvtol_design(sc).care.converged;
  if (!converged)
    fail("weights.position", "the Riccati equation of this linearisation and these weights has no stabilising "
                             "solution the sign-function method finds");
}

}  // namespace

ControllerEntry lqr_hover_entry() {
  ControllerEntry e;
  e.name = "lqr-hover";
  e.summary =
      "LQR about hover (not from the thesis; local): u = u_hover - K e, K = R^-1 B^T P, P the "
      "stabilising Riccati solution for the model's linearisation at hover (autodiff of its "
      "right-hand side; the 6DOF coupling E included), Q, R diagonal. PVTOL e = (x - x_r, vx, "
      "y - y_r, vy, theta, omega); 6DOF e = (x - x_r, v, 2 vec(q_e), Omega), q_e = conj(Rz(yaw_r)) q.";
  e.thesis = "none (a baseline; docs/baselines.md#lqr)";
  e.plants = {"pvtol", "vtol6", "symmetric-vtol"};
  e.params = {num("target.x", "0", "m", "set-point of x"),
              num("target.y", "0", "m", "set-point of y (PVTOL: the vertical)"),
              only_for(num("target.z", "0", "m", "set-point of z (6DOF)"), k6dof),
              only_for(num("target.yaw", "0", "rad", "heading of the hover attitude (6DOF)"), k6dof),
              positive("weights.position", "1", "1/m^2", "Q entry of each position error"),
              positive("weights.velocity", "1", "s^2/m^2", "Q entry of each velocity"),
              positive("weights.attitude", "1", "1/rad^2", "Q entry of the roll (PVTOL) / each attitude error (6DOF)"),
              positive("weights.rate", "1", "s^2/rad^2", "Q entry of each body rate"),
              positive("weights.thrust", "1", "1/input^2", "R entry of u1 [m/s^2] (PVTOL) / Tz [N] (6DOF)"),
              positive("weights.torque", "1", "1/input^2", "R entry of u2 [rad/s^2] (PVTOL) / each tau_i [N m] (6DOF)")};
  e.finalize = finalize;
  e.diagnostic_columns = [](const Scenario&) { return std::vector<std::string>{"lqr_value"}; };
  e.run = [](const Scenario& s, bool record, const RowSink* sink) {
    auto diag = [](std::vector<double>& row, double, const auto&, const auto&, const auto& out) {
      row.push_back(out.value);
    };
    if (is_rigid_body_model(s.model.type)) return run_closed_loop<RigidBodyAppPlant>(s, make6<double>(s), record, diag, sink);
    return run_closed_loop<PvtolAppPlant>(s, make2<double>(s), record, diag, sink);
  };
  e.make = [](const Scenario& s) {
    auto diag = [](const auto& o, const auto&, const auto&) { return diagnostics(o); };
    if (is_rigid_body_model(s.model.type))
      return make_instance<RigidBodyAppPlant>(s, make6<double>(s), make6<float>(s), {"lqr_value"}, diag);
    return make_instance<PvtolAppPlant>(s, make2<double>(s), make2<float>(s), {"lqr_value"}, diag);
  };
  return e;
}

}  // namespace vtolkit::app
