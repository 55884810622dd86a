name: chapter4_random
description: >
  Chapter 4 comparison on 200 initial states drawn from the set (3.64) (radius-angle reading):
  virtual controls A (plain), B (saturated), C (dynamic) x thrust laws, paired.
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
runs: 200
seed: 4
sampling:
  - {type: thesis-3.64, reading: radius-angle}
metrics: [cost_mu, peak_abs_u2, cost_u2, cost_u1, settle_time]
