name: se3_symmetric_step
description: >
  Geometric SE(3) tracking (docs/baselines.md#se3) on the thesis's symmetric (ducted-fan) vehicle:
  the moment is realised by the lateral thrusts (Tx, Ty) = (-tau_y, tau_x)/l, whose body force the
  law does not model. A step of the CG set-point from the origin to (1, -0.5, 0.5) m at t = 1 s.
model: {type: symmetric-vtol, mass: 1.0, inertia: {xx: 0.02, zz: 0.01}, eccentricity: 0.1}
controller:
  type: se3-geometric
  reference: {type: step, position: {x: 0, y: 0, z: 0}, to: {x: 1, y: -0.5, z: 0.5}, time: 1.0}
initial_state: {roll: 0.5}
simulation: {duration: 15, sample_period: 0.02}
