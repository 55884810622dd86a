name: chapter5_cylinder_wind
description: >
  The Chapter 5 cascade (sphere attitude error, modified non-negative thrust) flying the cylindrical
  vehicle of section 2.4.5 (D = 0.25 m, L = 0.5 m) in a constant 8 m/s wind along Ex, with the
  first-order normal drag (2.55) in the plant only: the controller knows nothing of the drag. With
  no integral action it settles downwind and above the set-point (lambda = (7.67, 0, 2.10) m), at a
  plant equilibrium (Tz/m) r3 + A/m = g Ez (checked in tests/cli/test_chapter5_cli.py), with a
  standing attitude error of 0.52 rad: the unmodelled drag also corrupts the feed-forward a_d' =
  -C1 sigma - C2 a, computed with the modelled a = (T/m) r3 - g Ez = -A/m != 0. This is the gap that
  Chapter 6's tracking with aerodynamics closes.
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero: {type: first-order, table: fit-a, wind: {x: 8.0, y: 0.0, z: 0.0}}
controller:
  type: cascade
  thrust_law: modified-nonnegative
  attitude_error: sphere
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 4, d2: 4}
initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0}
simulation: {duration: 30, sample_period: 0.05, rtol: 1.0e-9, atol: 1.0e-9}
