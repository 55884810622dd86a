name: recovery_pvtol
description: >
  The global-recovery benchmark's planar vehicle (docs/recovery.md): the normalised PVTOL (2.24)
  with g = 1 and input coupling eps = 0.1, hovering at the origin (the control point is then
  the CG shifted by eps along the body axis). The campaign (pvtol_recovery.yaml) sets each
  controller and samples the start.
model: {type: pvtol, gravity: 1.0, epsilon: 0.1}
controller: {type: cascade}
initial_state: {}
simulation: {duration: 30, sample_period: 0.05, rtol: 1.0e-8, atol: 1.0e-8, max_steps: 200000}
