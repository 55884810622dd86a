name: lqr_vtol6_hover
description: >
  LQR about hover (docs/baselines.md#lqr) on the general 6DOF vehicle with the input coupling E of
  (2.38) (l = 0.1 m), which the design includes: a 1 m displacement, a small tilt and heading error.
model: {type: vtol6, mass: 1.0, inertia: {xx: 0.02, yy: 0.02, zz: 0.01}, eccentricity: 0.1}
controller:
  type: lqr-hover
  target: {x: 1, y: 0, z: 0.5, yaw: 0.2}
  weights: {position: 1, velocity: 1, attitude: 1, rate: 0.1, thrust: 1, torque: 1}
initial_state: {roll: 0.1, pitch: -0.1}
simulation: {duration: 20, sample_period: 0.05}
