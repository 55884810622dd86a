name: check6
description: >
  The small check "check6" made before the implementation (docs/derivations.md#check6) rerun at
  scale: initial states with the control point uniform in the cube |lambda_i| <= 1, at rest, roll
  uniform in [-2.5, 2.5] and pitch in [-1, 1] rad, yaw 0, costs over 15 s, roll/pitch-angle attitude
  error. That independent script found the modified law better in 10 of 30 runs on int |[lambda; sigma]| dt; this campaign
  measures the same comparison over 10^3 paired runs (g = 1 by the template; rerun with
  --set set.model.gravity=9.81 for SI gravity). Results: docs/chapter5.md "Results".
scenario: table5_template.yaml
set:
  simulation: {duration: 15}
controllers:
  conventional-angles: {thrust_law: conventional, attitude_error: angles}
  modified-angles: {thrust_law: modified, attitude_error: angles}
  modified-nonnegative-angles: {thrust_law: modified-nonnegative, attitude_error: angles}
  modified-nonnegative-sphere: {thrust_law: modified-nonnegative, attitude_error: sphere}
runs: 1000
seed: 6
sampling:
  - {type: uniform, key: initial_state.lambda_x, low: -1, high: 1}
  - {type: uniform, key: initial_state.lambda_y, low: -1, high: 1}
  - {type: uniform, key: initial_state.lambda_z, low: -1, high: 1}
  - {type: uniform, key: initial_state.roll, low: -2.5, high: 2.5}
  - {type: uniform, key: initial_state.pitch, low: -1, high: 1}
metrics: [cost_mu, cost_u1, cost_u2, cost_total]
