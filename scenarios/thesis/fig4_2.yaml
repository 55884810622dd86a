name: fig4_2
description: >
  Thesis Figs 4.2-4.6 (sections 4.2.3, 4.3.3): lambda(0) = (-1.285, 1.285), at rest, upright,
  chosen so that the virtual control of the plain cascade (controller A) passes close to the
  singular point g = (0, -g) near t = 1.3 s. Conventional thrust law, g = 1, eps = 0, gains of
  section 4.3.3.1. Controllers: A virtual_control=plain, B saturated (b0 = 0.5, tanh),
  C dynamic (c0 = 0.8, D1 = 100, D2 = 20, K = 50, f of (4.44), h2 of (4.45)).
model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
controller:
  type: cascade
  thrust_law: conventional
  virtual_control: plain            # A; run again with --set controller.virtual_control=saturated | dynamic
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}
  b0: 0.5
  saturation: tanh
  c0: 0.8
  D1: 100
  D2: 20
  K: 50
initial_state: {lambda_x: -1.285, sigma_x: 0, lambda_y: 1.285, sigma_y: 0, theta: 0, omega: 0}
simulation: {duration: 15, sample_period: 0.01, integrator: dopri5, rtol: 1.0e-9, atol: 1.0e-9}
