name: chapter5_hard_start
description: >
  Chapter 5: the 6DOF cascade (approximate backstepping, docs/chapter5.md) of a
  symmetric ducted-fan vehicle recovering from a nearly inverted hover 1 m below and beside the
  set-point, with the modified non-negative thrust law (the 3D analogue of (3.62)) and the
  geometric attitude error on the sphere (docs/chapter5.md). All poles at -1 (thesis convention);
  c = Ixx/(m l) = 0.2 m; tau_z = -k wz.
model:
  type: symmetric-vtol
  mass: 1.0
  gravity: 9.81
  inertia: {xx: 0.02, zz: 0.01}
  eccentricity: 0.1
controller:
  type: cascade
  thrust_law: modified-nonnegative
  virtual_control: plain
  attitude_error: sphere
  yaw_damping: 0.02
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}
  reference: {type: constant, position: {x: 0, y: 0, z: 0}}
initial_state: {lambda_x: 0.6, lambda_y: -0.4, lambda_z: -1.0, roll: 3.0, pitch: 0.1, yaw: 0.5}
simulation: {duration: 20, sample_period: 0.02, rtol: 1.0e-9, atol: 1.0e-9}
