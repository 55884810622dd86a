name: lqr_pvtol_hover
description: >
  LQR about hover (docs/baselines.md#lqr) on the normalised PVTOL (g = 1) with input coupling
  eps = 0.2: the design linearises (2.24) by autodiff and solves the Riccati equation; Q = R = I
  (the defaults). A displacement of (1, -0.5) from the set-point with a small roll: inside the
  region where the linear design holds.
model: {type: pvtol, gravity: 1.0, epsilon: 0.2}
controller: {type: lqr-hover, target: {x: 0, y: 0}}
initial_state: {x: 1.0, y: -0.5, theta: 0.1}
simulation: {duration: 20, sample_period: 0.05}
