name: table3_1
description: >
  Thesis Table 3.1 (section 3.3.5.3): 10^3 initial states drawn uniformly from the set (3.64),
  conventional cascade (3.23) vs modified cascade with non-negative thrust (3.62), paired, g = 1,
  eps = 0, all poles at -1. Costs int |mu| dt, int (|u1| - 1) dt, int |u2| dt and their sum over a
  40 s horizon (see README: the costs have converged by then), dopri5 at rtol = atol = 1e-9,
  k2 on the principal branch of atan2 at t = 0.
scenario: fig3_6.yaml
set:
  # sample_period only affects peaks and settling times (read on this grid and at the accepted
  # steps); the costs are integrated with the plant and do not depend on it (tests/regression).
  simulation: {duration: 40, sample_period: 0.2, rtol: 1.0e-9, atol: 1.0e-9}
controllers:
  conventional: {thrust_law: conventional}
  modified-nonnegative: {thrust_law: modified-nonnegative}
runs: 1000
seed: 2007
sampling:
  # (3.64): |lambda(0)| <= 1, |sigma(0)| <= 1, |theta(0)| <= pi, |omega(0)| <= 1.
  # reading: radius-angle = uniform in radius and in angle (denser near the origin): the default,
  #          because it reproduces the thesis's table (README, "Table 3.1");
  #          area = uniform over the discs' area (the literal "uniform over the set").
  # `vtolkit reproduce table-3.1` runs both.
  - {type: thesis-3.64, reading: radius-angle}
metrics: [cost_mu, cost_u1, cost_u2, cost_total, peak_abs_u2, settle_time]
