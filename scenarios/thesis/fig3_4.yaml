name: fig3_4
description: >
  Thesis Fig. 3.4: upright, stationary vehicle displaced to lambda = (1, -1); conventional vs
  modified (non-negative thrust) cascade, g = 1, eps = 0, all poles at -1.
model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
controller:
  type: cascade
  thrust_law: modified-nonnegative   # run again with --set controller.thrust_law=conventional
  virtual_control: plain
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}
initial_state: {lambda_x: 1, sigma_x: 0, lambda_y: -1, sigma_y: 0, theta: 0, omega: 0}
simulation: {duration: 10, sample_period: 0.01, integrator: dopri5, rtol: 1.0e-9, atol: 1.0e-9}
