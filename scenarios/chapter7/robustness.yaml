name: chapter7_robustness
description: >
  Robustness to the plant's high-frequency CN error (docs/chapter7_filter.md sections 1 and 7; `vtolkit
  reproduce chapter7`): paired runs of filter-based backstepping (omega_n = 20 and 80 rad/s), full
  backstepping with dynamic extension (docs/chapter7.md, its default gains k = 1, 1.5, 2, 2.5) and the
  Chapter 6 aero-aware cascade with the
  numerical inverse (attitude gains d1 = 16, d2 = 8, the filter design's inner-loop gains), both with
  the plant's nominal first-order drag as their model (all three), on the Chapter 6 climbing helix (radius 20 m,
  0.5 rad/s: 10 m/s, Re ~ 1.7e5) in a 3 m/s crosswind. The plant's CN carries
  (1 + eps sin(k Re/1e5) sin(4 alpha)): run i takes eps = [0, 0.1, 0.3][i mod 3] and
  k = [5, 50][i mod 2], so each block of 6 runs is the 6 combinations (8 runs each), and a random start within
  1 m of the helix in each axis, at its velocity. The plant's mass, inertia and lever factors
  (model.plant_error) are sampled too, at 1 here; the reproduction's further blocks widen them to
  U(0.9, 1.1) and add sensor noise, actuator lag and sampled control (docs/chapter7.md#robustness).
scenario:
  model:
    type: symmetric-vtol
    mass: 2.0
    inertia: {xx: 0.05, zz: 0.03}
    eccentricity: 0.2
    aero:
      type: first-order
      table: fit-a
      wind: {x: 0.0, y: 3.0, z: 0.0}
      cn_error: {epsilon: 0.1, k: 5, k_alpha: 4, re_ref: 1.0e5}
  controller: {type: filter-backstepping}
  initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0, sigma_x: 0, sigma_y: 10, sigma_z: 0.5}
  simulation: {duration: 20, sample_period: 0.05, rtol: 1.0e-8, atol: 1.0e-8, max_steps: 400000}
controllers:
  filter-wn20:
    type: filter-backstepping
    gains: {c11: 1, c12: 2, c21: 1, c22: 2, k1: 16, k2: 8}
    filter: {omega_n: 20, zeta: 1.0}
    reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}
  filter-wn80:
    type: filter-backstepping
    gains: {c11: 1, c12: 2, c21: 1, c22: 2, k1: 16, k2: 8}
    filter: {omega_n: 80, zeta: 1.0}
    reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}
  full-backstepping:
    type: full-backstepping
    gains: {k1: 1.0, k2: 1.5, k3: 2.0, k4: 2.5}
    reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}
  aero-cascade:
    type: aero-cascade
    inversion: numerical
    thrust_law: modified-nonnegative
    attitude_error: sphere
    gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 16, d2: 8}
    reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}
runs: 48
seed: 2007
sampling:
  - {type: list, key: model.aero.cn_error.epsilon, values: [0, 0.1, 0.3]}
  - {type: list, key: model.aero.cn_error.k, values: [5, 50]}
  - {type: uniform, key: initial_state.lambda_x, low: -1, high: 1}
  - {type: uniform, key: initial_state.lambda_y, low: -1, high: 1}
  - {type: uniform, key: initial_state.lambda_z, low: -1, high: 1}
  # the plant's parameter error (docs/realism.md#plant-error): 1 here (none); `vtolkit reproduce chapter7`
  # widens these three to U(0.9, 1.1) in its second and third blocks (sampling.5-7.low/high)
  - {type: uniform, key: model.plant_error.mass, low: 1, high: 1}
  - {type: uniform, key: model.plant_error.inertia, low: 1, high: 1}
  - {type: uniform, key: model.plant_error.lever, low: 1, high: 1}
metrics: [cost_mu, peak_mu, final_mu, cost_thrust, cost_torque, cost_u2]
