name: chapter6_pvtol_velocity_tracking
description: >
  The planar cylindrical vehicle (docs/chapter6.md section 11: the PVTOL in SI units, g = 9.81 m/s^2,
  m = 2 kg, with the first-order normal drag of the D = 0.25 m, L = 0.5 m cylinder) tracking a
  velocity only (section 12): from hover, v_r blends (C3) to 12 m/s forward and 1 m/s climb over
  2-8 s, into a 3 m/s headwind. At the 15 m/s airspeed the drag is 0.58 of the weight; the
  controller inverts it (numerical inverse) and the velocity error decays as e_v' = -C2 e_v. With
  --set controller.aero_model=none (the drag-free cascade's inversion) a standing velocity error
  remains. Checked by tests/cli/test_chapter6_planar_cli.py.
model:
  type: pvtol
  gravity: 9.81
  mass: 2.0
  aero: {type: first-order, table: fit-a, wind: {x: -3.0, y: 0.0}}
controller:
  type: aero-cascade
  tracking: velocity
  inversion: numerical
  reference_velocity: {x: 0.0, y: 0.0}
  reference_velocity_to: {x: 12.0, y: 1.0}
  reference_velocity_time: 2.0
  reference_velocity_ramp: 6.0
  gains: {c12: 1.0, c22: 2.0, d1: 4.0, d2: 4.0}
initial_state: {x: 0, vx: 0, y: 0, vy: 0}
simulation: {duration: 20, sample_period: 0.05, rtol: 1.0e-9, atol: 1.0e-9}
