name: se3_crazyflie_helix
description: >
  Geometric SE(3) tracking (Lee, Leok, McClamroch 2010; docs/baselines.md#se3) on a Crazyflie-class
  vehicle (m = 0.03 kg, J = diag(1.43e-5, 1.43e-5, 2.89e-5) kg m^2, no input coupling: a pure-torque
  vehicle) following a climbing helix from a 2.6 rad roll (attitude error Psi(0) about 1.9 < 2, inside
  the paper's almost-global region). Gains: the paper's, scaled to this vehicle by m/4.34 and
  Ixx/0.0820 (the defaults); Omega_d, Omega_d' computed from the reference's jerk and snap.
model: {type: vtol6, mass: 0.03, inertia: {xx: 1.43e-5, yy: 1.43e-5, zz: 2.89e-5}, eccentricity: 0}
controller:
  type: se3-geometric
  reference: {type: helix, centre: {x: 0, y: 0, z: 0}, radius: 0.5, rate: 1.0, climb: 0.1}
  desired_rates: compute
initial_state: {x: 0.5, roll: 2.6, pitch: 0.2, omega_x: 3}
simulation: {duration: 20, sample_period: 0.01}
