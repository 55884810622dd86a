name: chapter7_filter_helix
description: >
  Filter-based backstepping (docs/chapter7_filter.md) on the cylindrical vehicle of Chapter 6
  (D = 0.25 m, L = 0.5 m) tracking a climbing helix (radius 2 m, 0.5 rad/s, 0.2 m/s climb) in a
  constant 5 m/s wind along Ex, with the plant's CN perturbed by the high-frequency error
  eps = 0.1, k = 10, k_alpha = 4 (section 1) that the controller does not know. Only the drag model
  itself is evaluated (no derivative of A); the command filter runs at omega_n = 20 rad/s.
  The control point starts 1 m off the helix; the error converges to a small residual (final |mu|
  0.038 at 20 s, 0.030 without the CN error: the filter lag and the unmodelled drag, sections 4 and 7).
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero:
    type: first-order
    table: fit-a
    wind: {x: 5.0, y: 0.0, z: 0.0}
    cn_error: {epsilon: 0.1, k: 10, k_alpha: 4, re_ref: 1.0e5}
controller:
  type: filter-backstepping
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, k1: 16, k2: 8}
  filter: {omega_n: 20, zeta: 1.0}
  reference: {type: helix, radius: 2.0, rate: 0.5, climb: 0.2}
initial_state: {lambda_x: 1.0, lambda_y: 0, lambda_z: 0}
simulation: {duration: 20, sample_period: 0.05, rtol: 1.0e-9, atol: 1.0e-9}
