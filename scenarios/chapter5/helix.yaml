name: chapter5_helix
description: >
  Chapter 5: the 6DOF cascade tracking a climbing helix lambda_r(t) (radius 2 m, 0.8 rad/s, climb
  0.3 m/s) from rest at the origin, roll/pitch-angle attitude error (exact linear zeta dynamics),
  modified non-negative thrust. The tracking error decays with the poles of the linear design.
model: {type: symmetric-vtol, mass: 1.0, inertia: {xx: 0.02, zz: 0.01}, eccentricity: 0.1}
controller:
  type: cascade
  thrust_law: modified-nonnegative
  attitude_error: angles
  reference: {type: helix, centre: {x: 0, y: 0, z: 1}, radius: 2, rate: 0.8, climb: 0.3}
initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0}
simulation: {duration: 30, sample_period: 0.05}
