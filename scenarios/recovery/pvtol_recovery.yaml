name: recovery_pvtol
description: >
  Global recovery of the normalised PVTOL (docs/recovery.md): roll uniform over the whole circle
  (inverted included), roll rate uniform in [-3, 3], the control point uniform in the disc of
  radius 5 and its velocity in the disc of radius 2 (area reading); hover at the origin. The
  thesis's Chapter 3 and 4 cascades (plain, saturated (B) and dynamic (C) virtual control;
  conventional and modified non-negative thrust; all poles at -1) against exact feedback
  linearisation, Hauser-Sastry-Meyer approximate linearisation and LQR about hover. Paired.
scenario: pvtol.yaml
controllers:
  cascade/plain-conventional: {virtual_control: plain, thrust_law: conventional, gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}
  cascade/plain-modified-nonnegative: {virtual_control: plain, thrust_law: modified-nonnegative, gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}
  cascade/saturated-modified-nonnegative: {virtual_control: saturated, thrust_law: modified-nonnegative, gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}
  cascade/dynamic-modified-nonnegative: {virtual_control: dynamic, thrust_law: modified-nonnegative, gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 1, d2: 2}}
  feedback-linearisation: {type: feedback-linearisation}
  approximate-linearisation: {type: approximate-linearisation}
  lqr-hover: {type: lqr-hover}
runs: 200
seed: 2026
sampling:
  - {type: thesis-3.64, reading: area, position_radius: 5, velocity_radius: 2, theta_max: 3.141592653589793, omega_max: 3}
metrics: [recovery_time, altitude_loss, peak_u1, peak_abs_u2, final_error_cg, cost_u1, cost_u2]
