name: hsm_pvtol_hover
description: >
  Hauser-Sastry-Meyer approximate linearisation (docs/baselines.md#hsm) on the normalised PVTOL with
  input coupling eps = 0.1, which the law ignores: u1 extended by two integrators, the eps = 0
  model linearised to x'''' = v_x, y'''' = v_y with the poles of (s + 1)^4. A displacement of
  (1, -0.5) at rest.
model: {type: pvtol, gravity: 1.0, epsilon: 0.1}
controller: {type: approximate-linearisation, target: {x: 0, y: 0}}
initial_state: {x: 1.0, y: -0.5}
simulation: {duration: 30, sample_period: 0.05}
