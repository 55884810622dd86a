name: realistic_hover
description: >
  LQR about hover (docs/baselines.md#lqr) on the general 6DOF vehicle under the realistic conditions
  of docs/realism.md: collective thrust 2..15 N, torques within 0.2 N m, a 20 ms first-order actuator
  lag with a thrust rate limit, control at 250 Hz with a 2 ms computation delay, and noisy position,
  velocity, attitude and rate measurements (biases: the *_bias keys). A 1 m displacement with a small tilt.
  With torque_max 0.05 N m the LQR law saturates for the whole run and loses the vehicle (final CG error
  ~250 m after 10 s): the limits matter.
model: {type: vtol6, mass: 1.0, inertia: {xx: 0.02, yy: 0.02, zz: 0.01}, eccentricity: 0.1}
controller:
  type: lqr-hover
  target: {x: 1, y: 0, z: 0.5}
initial_state: {roll: 0.1, pitch: -0.1}
actuators: {thrust_min: 2, thrust_max: 15, torque_max: 0.2, thrust_rate_max: 100, time_constant: 0.02}
sensors:
  position_std: 0.002
  velocity_std: 0.005
  attitude_std: 0.002
  rate_std: 0.01
  seed: 1
simulation: {duration: 10, sample_period: 0.02, control_rate: 250, control_delay: 0.002}
