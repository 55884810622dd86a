name: px4_crazyflie_step
description: >
  The PX4-style cascade (docs/baselines.md#px4) with PX4's default gains on the Crazyflie-class
  preset (m = 0.03 kg, J = diag(1.43e-5, 1.43e-5, 2.89e-5) kg m^2, no input coupling;
  docs/baselines.md#crazyflie), sampled at 250 Hz with the thrust limited to the vehicle's 0.6 N
  (thrust.full defaults to it: hover at 0.49) and the torque to the rotors' roll/pitch authority
  (2 x 0.15 N at 0.046/sqrt(2) m, about 0.0098 N m). From a tilted, rolling start at 0.5 m it steps to
  (1, 0.5, 1) m at t = 2 s.
model: {type: vtol6, preset: crazyflie}
controller:
  type: px4-cascade
  reference: {type: step, position: {x: 0, y: 0, z: 0.5}, to: {x: 1, y: 0.5, z: 1}, time: 2}
actuators: {thrust_min: 0, thrust_max: 0.6, torque_max: 0.0098}
initial_state: {z: 0.5, roll: 0.6, pitch: -0.3, omega_x: 3}
simulation: {duration: 25, sample_period: 0.01, control_rate: 250}
