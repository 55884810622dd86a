name: chapter6_cylinder_wind
description: >
  scenarios/chapter5/cylinder_wind.yaml with the aero-aware cascade of Chapter 6 (docs/chapter6.md):
  the same cylindrical vehicle (D = 0.25 m, L = 0.5 m), gains, thrust law and sphere attitude error
  in the same constant 8 m/s wind along Ex, but the controller inverts the plant's first-order normal
  drag (2.55) (numerical inverse: Newton with implicit-function rates). With the drag in the outer
  loop psi = 0 at the equilibrium and the control point settles on the set-point (|mu| below 1e-3
  at 30 s, checked in tests/cli/test_chapter6_cli.py), where the drag-free cascade stands 7.96 m off.
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero: {type: first-order, table: fit-a, wind: {x: 8.0, y: 0.0, z: 0.0}}
controller:
  type: aero-cascade
  inversion: numerical
  thrust_law: modified-nonnegative
  attitude_error: sphere
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 4, d2: 4}
initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0}
simulation: {duration: 30, sample_period: 0.05, rtol: 1.0e-9, atol: 1.0e-9}
