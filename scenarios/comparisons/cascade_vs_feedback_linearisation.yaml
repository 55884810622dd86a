name: cascade_vs_feedback_linearisation
description: >
  A paired comparison on one vehicle: the Chapter 5 cascade (modified non-negative thrust, sphere
  attitude error) against input-output feedback linearisation at the CG with yaw damped (the
  thesis's Fig. 2.7 baseline), from the same initial states of the 6DOF analogue of (3.64) near
  hover (tilt up to 0.6 rad). Both are measured by the symmetric vehicle's metrics
  (docs/metrics.md): the same definitions and units whichever controller flies.
scenario:
  model: {type: symmetric-vtol, mass: 1.0, gravity: 9.81, inertia: {xx: 0.02, zz: 0.01}, eccentricity: 0.1}
  controller: {type: cascade}
  initial_state: {}
  simulation: {duration: 10, sample_period: 0.1, rtol: 1.0e-9, atol: 1.0e-9}
controllers:
  cascade: {type: cascade, thrust_law: modified-nonnegative, attitude_error: sphere}
  feedback-linearisation: {type: feedback-linearisation, yaw: damp, yaw_damping: 0.02}
runs: 100
seed: 2026
sampling:
  - {type: thesis-3.64-6dof, reading: radius-angle, tilt_max: 0.6}
metrics: [cost_mu, cost_thrust, cost_torque, peak_error_cg, final_error_cg, settle_time]
