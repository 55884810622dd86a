name: chapter6_hard_starts
description: >
  "Still global?" (docs/chapter6.md section 10): the five hard starts of
  scenarios/chapter5/hard_starts.yaml (nearly inverted; exactly inverted at rest; 15 m off moving at
  3.9 m/s; body rates (8, -6, 0) rad/s; a 5 rad/s yaw spin) on the cylinder vehicle of
  cylinder_wind.yaml in its 8 m/s wind, with the drag on in the plant: the numerical and the
  approximate inverse and the drag-free Chapter 5 cascade; plain virtual control, sphere attitude
  error, modified non-negative thrust, 40 s. Reported run by run by vtolkit reproduce chapter6.
scenario: cylinder_wind.yaml
set:
  simulation: {duration: 40, sample_period: 0.05, max_steps: 200000, settle_tolerance: 0.05}
controllers:
  numerical: {inversion: numerical}
  approximate: {inversion: approximate}
  drag-free: {aero_model: none}
sampling:
  - type: states
    values:
      - {lambda_x: 0.3, lambda_y: -0.2, lambda_z: -1.0, roll: 3.1, pitch: 0.02, yaw: 0}
      - {lambda_x: 0, lambda_y: 0, lambda_z: -1.0, roll: 3.141592653589793, pitch: 0, yaw: 0}
      - {lambda_x: 12, lambda_y: -9, lambda_z: 4, sigma_x: -3, sigma_y: 2, sigma_z: 1}
      - {lambda_x: 0.5, lambda_y: 0.5, sigma_x: 1, sigma_y: -1, sigma_z: 0.5, roll: 0.4, pitch: -0.2, yaw: 1.0, omega_x: 8, omega_y: -6}
      - {lambda_x: 0.5, lambda_y: -0.5, lambda_z: 0.5, roll: 1.0, pitch: 0.5, omega_x: 1, omega_y: 1, omega_z: 5}
runs: 5
metrics: [final_mu, settle_time, cost_mu, cost_thrust, inversion_iterations_mean, inversion_failures]
