name: table5_template
description: >
  Template of the 6DOF Monte Carlo (scenarios/chapter5/table5_1.yaml): the Table 3.1 setting carried
  to 6DOF - normalised gravity g = 1 and unit mass as the thesis's PVTOL, all poles at -1, no yaw
  rate at t = 0, costs over 40 s.
model: {type: symmetric-vtol, mass: 1.0, gravity: 1.0, inertia: {xx: 0.02, zz: 0.01}, eccentricity: 0.1}
controller:
  type: cascade
  thrust_law: modified-nonnegative
  attitude_error: sphere
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}
initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0}
simulation: {duration: 40, sample_period: 0.2, rtol: 1.0e-9, atol: 1.0e-9}
