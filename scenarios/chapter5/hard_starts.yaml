name: hard_starts
description: >
  Chapter 5 recovery from hard starts (the issue's "inverted, large lateral offset, high rates"),
  every cure x attitude error with the conventional, modified non-negative and weighted
  non-negative (rho = 4) thrust laws: nearly inverted, exactly inverted at rest, an offset of
  (12, -9, 4) m moving at 3.9 m/s, body rates (8, -6, 0) rad/s, and a yaw spin of 5 rad/s. The
  symmetric ducted fan of hard_start.yaml (SI, g = 9.81), 40 s. Settle times (|mu| < 0.05 from then
  on) and statuses in summary.json; tests/unit/cascade6_test.cpp (Cascade6HardStarts) runs all 11
  thrust laws.
scenario: hard_start.yaml
set:
  simulation: {duration: 40, sample_period: 0.05, max_steps: 20000}
controllers:
  plain-sphere-conventional: {virtual_control: plain, attitude_error: sphere, thrust_law: conventional}
  plain-sphere-modified-nonnegative: {virtual_control: plain, attitude_error: sphere, thrust_law: modified-nonnegative}
  plain-sphere-weighted-nonnegative: {virtual_control: plain, attitude_error: sphere, thrust_law: weighted-nonnegative, weight_ratio: 4}
  plain-angles-conventional: {virtual_control: plain, attitude_error: angles, thrust_law: conventional}
  plain-angles-modified-nonnegative: {virtual_control: plain, attitude_error: angles, thrust_law: modified-nonnegative}
  plain-angles-weighted-nonnegative: {virtual_control: plain, attitude_error: angles, thrust_law: weighted-nonnegative, weight_ratio: 4}
  saturated-sphere-conventional: {virtual_control: saturated, attitude_error: sphere, thrust_law: conventional}
  saturated-sphere-modified-nonnegative: {virtual_control: saturated, attitude_error: sphere, thrust_law: modified-nonnegative}
  saturated-sphere-weighted-nonnegative: {virtual_control: saturated, attitude_error: sphere, thrust_law: weighted-nonnegative, weight_ratio: 4}
  saturated-angles-conventional: {virtual_control: saturated, attitude_error: angles, thrust_law: conventional}
  saturated-angles-modified-nonnegative: {virtual_control: saturated, attitude_error: angles, thrust_law: modified-nonnegative}
  saturated-angles-weighted-nonnegative: {virtual_control: saturated, attitude_error: angles, thrust_law: weighted-nonnegative, weight_ratio: 4}
  dynamic-sphere-conventional: {virtual_control: dynamic, attitude_error: sphere, thrust_law: conventional}
  dynamic-sphere-modified-nonnegative: {virtual_control: dynamic, attitude_error: sphere, thrust_law: modified-nonnegative}
  dynamic-sphere-weighted-nonnegative: {virtual_control: dynamic, attitude_error: sphere, thrust_law: weighted-nonnegative, weight_ratio: 4}
  dynamic-angles-conventional: {virtual_control: dynamic, attitude_error: angles, thrust_law: conventional}
  dynamic-angles-modified-nonnegative: {virtual_control: dynamic, attitude_error: angles, thrust_law: modified-nonnegative}
  dynamic-angles-weighted-nonnegative: {virtual_control: dynamic, attitude_error: angles, thrust_law: weighted-nonnegative, weight_ratio: 4}
sampling:
  - type: states
    values:
      - {lambda_x: 0.3, lambda_y: -0.2, lambda_z: -1.0, roll: 3.1, pitch: 0.02, yaw: 0}
      - {lambda_x: 0, lambda_y: 0, lambda_z: -1.0, roll: 3.141592653589793, pitch: 0, yaw: 0}
      - {lambda_x: 12, lambda_y: -9, lambda_z: 4, sigma_x: -3, sigma_y: 2, sigma_z: 1}
      - {lambda_x: 0.5, lambda_y: 0.5, sigma_x: 1, sigma_y: -1, sigma_z: 0.5, roll: 0.4, pitch: -0.2, yaw: 1.0, omega_x: 8, omega_y: -6}
      - {lambda_x: 0.5, lambda_y: -0.5, lambda_z: 0.5, roll: 1.0, pitch: 0.5, omega_x: 1, omega_y: 1, omega_z: 5}
runs: 5
metrics: [settle_time, cost_mu, cost_u1, cost_u2, peak_abs_u2, final_mu]
