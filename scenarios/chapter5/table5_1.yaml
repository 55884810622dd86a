name: table5_1
description: >
  The open question of docs/chapter5.md#results: does the modified non-negative thrust law
  beat the conventional one in 6DOF as Table 3.1 says it does in 3DOF? 10^3 initial states from
  the 6DOF analogue of (3.64) (thesis-3.64-6dof: |lambda| <= 1, |sigma| <= 1 in balls, thrust-axis
  tilt uniform in [0, pi] with uniform azimuth and yaw, |(wx, wy)| <= 1, wz = 0; radius-angle
  reading), paired over four controllers: {conventional, modified-nonnegative} x {sphere, angles}
  attitude errors. Costs as Table 3.1: int |mu|, int (|Tz|/m - g), int |u2| (u2 = lateral angular
  acceleration), g = 1. Results and their explanation: docs/chapter5.md "Results".
scenario: table5_template.yaml
controllers:
  conventional-sphere: {thrust_law: conventional, attitude_error: sphere}
  modified-nonnegative-sphere: {thrust_law: modified-nonnegative, attitude_error: sphere}
  conventional-angles: {thrust_law: conventional, attitude_error: angles}
  modified-nonnegative-angles: {thrust_law: modified-nonnegative, attitude_error: angles}
runs: 1000
seed: 2007
sampling:
  - {type: thesis-3.64-6dof, reading: radius-angle}
metrics: [cost_mu, cost_u1, cost_u2, cost_total, peak_abs_u2, settle_time]
