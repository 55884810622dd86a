name: recovery_symmetric_vtol
description: >
  Global recovery on the symmetric ducted fan (docs/recovery.md): starts uniform over the whole
  attitude sphere (the thrust axis uniform on the sphere, inverted included; yaw uniform), body rates
  (wx, wy) uniform in the disc of 10 rad/s and wz uniform in [-5, 5] rad/s, the control point
  uniform in the ball of 5 m and its velocity in the ball of 2 m/s; hover at the origin. The
  thesis's Chapter 5 cascades (plain, saturated and dynamic virtual control; conventional, modified
  non-negative and weighted non-negative thrust; all poles at -1) against the geometric SE(3)
  tracker (Lee et al. 2010), LQR about hover and the PX4-style cascade with their default gains, and
  the Chapter 7 laws (full backstepping with dynamic extension, filter-based backstepping) with theirs. Paired: every
  controller flies the same starts. Recovered: inside the hover set (simulation.recovery_*) from
  then to the end of the 30 s run.
scenario: symmetric_vtol.yaml
controllers:
  cascade/plain-conventional: {virtual_control: plain, attitude_error: sphere, thrust_law: conventional, yaw_damping: 0.02, gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}
  cascade/plain-modified-nonnegative: {virtual_control: plain, attitude_error: sphere, thrust_law: modified-nonnegative, yaw_damping: 0.02, gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}
  cascade/saturated-modified-nonnegative: {virtual_control: saturated, attitude_error: sphere, thrust_law: modified-nonnegative, yaw_damping: 0.02, gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}
  cascade/dynamic-weighted-nonnegative: {virtual_control: dynamic, attitude_error: sphere, thrust_law: weighted-nonnegative, weight_ratio: 4, yaw_damping: 0.02, gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}
  se3-geometric: {type: se3-geometric}
  lqr-hover: {type: lqr-hover}
  px4-cascade: {type: px4-cascade}
  full-backstepping: {type: full-backstepping}
  filter-backstepping: {type: filter-backstepping}
runs: 200
seed: 2026
sampling:
  - {type: thesis-3.64-6dof, reading: area, position_radius: 5, velocity_radius: 2, tilt_max: 3.141592653589793, yaw_max: 3.141592653589793, omega_max: 10, omega_z_max: 5}
metrics: [recovery_time, altitude_loss, peak_u1, peak_abs_u2, final_error_cg, cost_thrust, cost_torque]
