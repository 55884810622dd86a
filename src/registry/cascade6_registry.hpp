// Registry entries of Chapter 5: the 6DOF cascade (controller.type cascade on model.type
// symmetric-vtol), built from the same scenario keys as the PVTOL cascade plus attitude_error,
// yaw_damping and the reference block, and its runner. run_scenario (registry.hpp) dispatches here.
#pragma once

#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "vtolkit/control/cascade6_controller.hpp"
#include "vtolkit/control/dynamic_virtual_control6.hpp"

namespace vtolkit::app {

/// Whether run_scenario hands this scenario to run_cascade6.
bool is_cascade6_run(const Scenario& s);

/// The reference lambda_r(t) of a 6DOF cascade scenario.
ReferenceTrajectory<double> make_reference(const ControllerConfig::Cascade6& c);

/// CSV columns of a 6DOF cascade run: t; CG x..vz; lambda_*, sigma_*; qw..qz; roll, pitch, yaw;
/// omega_*; inputs T_z, T_x, T_y, tau_z [N, N m]; T_bar (2.47); k1 = m|F|; r3d_*; ad_*; psi_norm;
/// error_angle (r3 to r3d); zeta1, zeta2 (angles: roll/pitch errors; sphere: e on r1, r2); lyapunov
/// (the attitude V); tilt; ref_x, ref_y, ref_z; mu_norm; then delta_*, delta_dot_* (dynamic) and the
/// drag columns (model.aero).
std::vector<std::string> cascade6_columns(const Scenario& s);

/// Run a 6DOF cascade scenario. Metrics: mu = |[lambda - lambda_r; sigma - lambda_r']|, u1 = Tz/m
/// [m/s^2] (the PVTOL's specific thrust), u2 = |(l Ty, l Tx)|/Ixx (the lateral angular
/// acceleration commanded, the PVTOL's u2), psi = |psi|, final_theta/turns of the tilt; costs
/// int mu, int (|Tz|/m - g), int u2 (vtol6_cascade_closed_loop.hpp).
RunResult run_cascade6(const Scenario& s, bool record_series);

/// One evaluation of a 6DOF cascade scenario's controller (the object run_cascade6 integrates), for
/// the Python module: the inputs and diagnostics at CG state `state` (x, v, q, Omega), time t and
/// memory (delta, delta' of the added dynamics; ignored, and reported empty, for the others).
struct Cascade6Evaluation {
  Cascade6Output<double, DynamicMemory6<double>> out;  ///< memory_rate: (delta', delta'') if dynamic
  int memory_size = 0;                                   ///< 6 for the added dynamics, else 0
};
Cascade6Evaluation evaluate_cascade6(const Scenario& s, const RigidBodyState<double>& state,
                                     const DynamicMemory6<double>& memory, double t);

}  // namespace vtolkit::app
