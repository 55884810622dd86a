name: recovery_symmetric_vtol
description: >
  The global-recovery benchmark's 6DOF vehicle (docs/recovery.md): the thesis's symmetric ducted
  fan of Chapter 5 (m = 1 kg, Ixx = Iyy = 0.02, Izz = 0.01 kg m^2, l = 0.1 m, so the control point
  sits c = Ixx/(m l) = 0.2 m above the CG), SI, g = 9.81, hovering at the origin. The campaign
  (symmetric_vtol_recovery.yaml) sets each controller and samples the start; this file alone is the
  Chapter 5 cascade from rest at the origin.
model:
  type: symmetric-vtol
  mass: 1.0
  gravity: 9.81
  inertia: {xx: 0.02, zz: 0.01}
  eccentricity: 0.1
controller: {type: cascade}
initial_state: {}
simulation: {duration: 30, sample_period: 0.05, rtol: 1.0e-8, atol: 1.0e-8, max_steps: 200000}
