name: chapter6_compare_template
description: >
  The template of the Chapter 6 comparison campaign (compare.yaml, docs/chapter6.md section 10): the
  cylindrical vehicle of cylinder_wind.yaml (m = 2 kg, D = 0.25 m, L = 0.5 m) with the plant's
  first-order normal drag (2.55), the aero-aware cascade (numerical inverse), modified non-negative
  thrust, sphere attitude error; the campaign sets the reference, the wind and the initial state.
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero: {type: first-order, table: fit-a, wind: {x: 0.0, y: 0.0, z: 0.0}}
controller:
  type: aero-cascade
  inversion: numerical
  thrust_law: modified-nonnegative
  attitude_error: sphere
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 4, d2: 4}
initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0}
simulation: {duration: 40, sample_period: 0.05, rtol: 1.0e-8, atol: 1.0e-8, settle_tolerance: 0.1, max_steps: 200000}
