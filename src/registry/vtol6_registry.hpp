// Registry entries of section 2.4: the 6DOF models (vtol6, symmetric-vtol) and the feedback-
// linearisation baseline (for them and for the PVTOL with eps > 0), and their runners.
// run_scenario (registry.hpp) dispatches here for these model and controller types.
#pragma once

#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "vtolkit/control/feedback_linearisation.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit::app {

/// The general-model parameters (2.30) of a vtol6 or symmetric-vtol model section (a symmetric
/// vehicle as (2.44): I = diag(Ixx, Ixx, Izz), E of (2.38)).
Vtol6Params<double> make_vtol6_params(const ModelConfig& m);

/// Offset c of the control point along the thrust axis, Ixx / (m l) (2.47); 0 when l = 0.
double control_point_offset(const ModelConfig& m);

/// The initial CG state of a 6DOF scenario (converting from the control point if needed).
RigidBodyState<double> initial_rigid_body_state(const Scenario& s);

/// The linearising controller of a 6DOF scenario.
Vtol6FeedbackLinearisation<double> make_vtol6_feedback_linearisation(const Scenario& s);
PvtolFeedbackLinearisation<double> make_pvtol_feedback_linearisation(const Scenario& s);

/// CSV columns of a 6DOF run: t; CG x, y, z, vx, vy, vz; control point lambda_*, sigma_*;
/// quaternion qw..qz; roll, pitch, yaw; omega_x, omega_y, omega_z; inputs T_z, tau_x, tau_y, tau_z,
/// T_x, T_y (the body force E tau: the lateral thrusts of the symmetric vehicle), T_z_bar (2.47);
/// tilt (angle of the thrust axis from Ez); error_norm |[x - x_r; v]|.
std::vector<std::string> vtol6_columns();

/// The rigid-body state part shared by every 6DOF CSV row, in vtol6_columns() order up to omega_z:
/// t; x, y, z, vx, vy, vz; lambda_*, sigma_* (offset c); qw..qz (normalised); roll, pitch, yaw;
/// omega_x, omega_y, omega_z (23 values, appended to `data`).
void append_rigid_body_row(std::vector<double>& data, double t, const RigidBodyState<double>& s,
                           const Mat3<double>& rot, double c);

/// CSV columns of a PVTOL feedback-linearisation run.
std::vector<std::string> pvtol_feedback_columns();

/// The CSV columns of a run of this scenario, whatever its model and controller.
std::vector<std::string> run_columns(const Scenario& s);

/// Whether run_scenario hands this scenario to run_feedback_linearisation.
bool is_feedback_linearisation_run(const Scenario& s);

/// Run a 6DOF or PVTOL feedback-linearisation scenario. Metrics: mu is the output error
/// |[x - x_r; v]| at the CG (6DOF; PVTOL: at the control point, as for every PVTOL run), u1 is Tz [N]
/// (6DOF) and u2 is |tau| [N m]; the costs are the integrals of vtol6_closed_loop.hpp;
/// final_theta and turns are of the tilt (6DOF) or the roll (PVTOL).
RunResult run_feedback_linearisation(const Scenario& s, bool record_series);

}  // namespace vtolkit::app
