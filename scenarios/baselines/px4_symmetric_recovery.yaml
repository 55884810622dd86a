name: px4_symmetric_recovery
description: >
  The PX4-style cascade (docs/baselines.md#px4) with PX4's default gains on the thesis's symmetric
  ducted fan (m = 1 kg, Ixx = Iyy = 0.02, Izz = 0.01 kg m^2, l = 0.1 m; the torque is realised by the
  lateral thrusts, whose body force the cascade does not model), sampled at 250 Hz, from a 2.5 rad
  roll with a 4 rad/s pitch rate 1 m off the set-point at the origin. The last approach is slow: PX4's
  velocity integrator (0.4 1/s^2 against P gains 0.95 and 1.8) leaves a closed-loop pole near -0.2 1/s.
model: {type: symmetric-vtol, mass: 1.0, inertia: {xx: 0.02, zz: 0.01}, eccentricity: 0.1}
controller: {type: px4-cascade}
initial_state: {x: 1, y: -0.5, roll: 2.5, omega_y: 4}
simulation: {duration: 40, sample_period: 0.02, control_rate: 250}
