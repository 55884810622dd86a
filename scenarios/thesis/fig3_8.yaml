name: fig3_8
description: >
  Thesis Fig. 3.8: unit horizontal displacement, weighted modified cascade (3.69) with penalty
  ratio wx^2/wy^2 = 0 (vertical linearisation, 3.70), 1 (the modified law) and a third value lost
  from the thesis legend (docs/thesis-errata.md#fig3.8: about 15-20 matches the plotted axes; 2 does not).
model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
controller:
  type: cascade
  thrust_law: weighted
  weight_ratio: 0.0                  # run again with --set controller.weight_ratio=1 and =16
  virtual_control: plain
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}
initial_state: {lambda_x: 1, sigma_x: 0, lambda_y: 0, sigma_y: 0, theta: 0, omega: 0}
simulation: {duration: 10, sample_period: 0.01, integrator: dopri5, rtol: 1.0e-9, atol: 1.0e-9}
