name: chapter4_aimed
description: >
  Chapter 4 comparison on initial states aimed at the singularity: the Fig. 4.2 initial position
  lambda(0) = (-1.285, 1.285) scaled by 0.8-1.4 and rotated by -0.05, 0, +0.05 rad (24 states, at
  rest, upright). Virtual controls A (plain), B (saturated), C (dynamic) x thrust laws.
scenario: fig4_2.yaml
set:
  simulation: {duration: 20, sample_period: 0.02, rtol: 1.0e-9, atol: 1.0e-9}
controllers:
  A-conventional: {virtual_control: plain, thrust_law: conventional}
  A-modified: {virtual_control: plain, thrust_law: modified}
  A-modified-nonnegative: {virtual_control: plain, thrust_law: modified-nonnegative}
  A-weighted: {virtual_control: plain, thrust_law: weighted, weight_ratio: 16}
  B-conventional: {virtual_control: saturated, thrust_law: conventional}
  B-modified: {virtual_control: saturated, thrust_law: modified}
  B-modified-nonnegative: {virtual_control: saturated, thrust_law: modified-nonnegative}
  B-weighted: {virtual_control: saturated, thrust_law: weighted, weight_ratio: 16}
  C-conventional: {virtual_control: dynamic, thrust_law: conventional}
  C-modified: {virtual_control: dynamic, thrust_law: modified}
  C-modified-nonnegative: {virtual_control: dynamic, thrust_law: modified-nonnegative}
  C-weighted: {virtual_control: dynamic, thrust_law: weighted, weight_ratio: 16}
sampling:
  - type: states
    values:
      - {lambda_x: -0.9753, lambda_y: 1.0781}
      - {lambda_x: -1.028, lambda_y: 1.028}
      - {lambda_x: -1.0781, lambda_y: 0.9753}
      - {lambda_x: -1.0973, lambda_y: 1.2129}
      - {lambda_x: -1.1565, lambda_y: 1.1565}
      - {lambda_x: -1.2129, lambda_y: 1.0973}
      - {lambda_x: -1.1582, lambda_y: 1.2802}
      - {lambda_x: -1.2207, lambda_y: 1.2207}
      - {lambda_x: -1.2802, lambda_y: 1.1582}
      - {lambda_x: -1.2192, lambda_y: 1.3476}
      - {lambda_x: -1.285, lambda_y: 1.285}
      - {lambda_x: -1.3476, lambda_y: 1.2192}
      - {lambda_x: -1.2801, lambda_y: 1.415}
      - {lambda_x: -1.3493, lambda_y: 1.3493}
      - {lambda_x: -1.415, lambda_y: 1.2801}
      - {lambda_x: -1.3411, lambda_y: 1.4824}
      - {lambda_x: -1.4135, lambda_y: 1.4135}
      - {lambda_x: -1.4824, lambda_y: 1.3411}
      - {lambda_x: -1.463, lambda_y: 1.6171}
      - {lambda_x: -1.542, lambda_y: 1.542}
      - {lambda_x: -1.6171, lambda_y: 1.463}
      - {lambda_x: -1.7068, lambda_y: 1.8867}
      - {lambda_x: -1.799, lambda_y: 1.799}
      - {lambda_x: -1.8867, lambda_y: 1.7068}
metrics: [cost_mu, peak_abs_u2, cost_u2, cost_u1, settle_time]
