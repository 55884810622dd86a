name: chapter6_compare
description: >
  Chapter 6 comparison (docs/chapter6.md section 10): the numerical inverse (Newton), the
  approximate inverse (2 fixed-point passes), the drag-free Chapter 5 cascade (aero_model none),
  and the numerical inverse with the controller's CN scaled by 0.8 and 1.2, or replaced by an RBF
  network fitted to noisy samples of the plant's model (cylinder_rbf_noisy.yaml; model mismatch), on
  four references that need real airspeed (labels REFERENCE/CONTROLLER): constant velocity 10 m/s
  along Ex; a climbing helix of radius 20 m at 0.5 rad/s (10 m/s, climb 0.5 m/s); a figure eight
  (lemniscate of Gerono, half-width 30 m, 0.3 rad/s: 12.7 m/s at the crossing, 9 m/s at the ends);
  a speed step from 2 to 12 m/s along Ex at t = 10 s over 3 s (C^4 smoothstep). Paired over
  3 winds (still air; -6 m/s along Ex, a headwind for the x-bound references; 5 m/s along Ey, a
  crosswind) x 2 initial states (on the reference at rest; 3 m off with 0.5 rad of roll, moving):
  run i takes wind i mod 3 and state i mod 2, so the 6 runs are the 6 combinations.
scenario: compare_template.yaml
controllers:
  velocity/numerical: {reference: {type: velocity, velocity: {x: 10, y: 0, z: 0}}}
  velocity/approximate: {reference: {type: velocity, velocity: {x: 10, y: 0, z: 0}}, inversion: approximate}
  velocity/drag-free: {reference: {type: velocity, velocity: {x: 10, y: 0, z: 0}}, aero_model: none}
  velocity/numerical-CN0.8: {reference: {type: velocity, velocity: {x: 10, y: 0, z: 0}}, aero_model_scale: 0.8}
  velocity/numerical-CN1.2: {reference: {type: velocity, velocity: {x: 10, y: 0, z: 0}}, aero_model_scale: 1.2}
  velocity/numerical-RBF: {reference: {type: velocity, velocity: {x: 10, y: 0, z: 0}}, aero_model_file: cylinder_rbf_noisy.yaml}
  helix/numerical: {reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}}
  helix/approximate: {reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}, inversion: approximate}
  helix/drag-free: {reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}, aero_model: none}
  helix/numerical-CN0.8: {reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}, aero_model_scale: 0.8}
  helix/numerical-CN1.2: {reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}, aero_model_scale: 1.2}
  helix/numerical-RBF: {reference: {type: helix, centre: {x: -20, y: 0, z: 0}, radius: 20, rate: 0.5, climb: 0.5}, aero_model_file: cylinder_rbf_noisy.yaml}
  figure-eight/numerical: {reference: {type: figure-eight, radius: 30, rate: 0.3}}
  figure-eight/approximate: {reference: {type: figure-eight, radius: 30, rate: 0.3}, inversion: approximate}
  figure-eight/drag-free: {reference: {type: figure-eight, radius: 30, rate: 0.3}, aero_model: none}
  figure-eight/numerical-CN0.8: {reference: {type: figure-eight, radius: 30, rate: 0.3}, aero_model_scale: 0.8}
  figure-eight/numerical-CN1.2: {reference: {type: figure-eight, radius: 30, rate: 0.3}, aero_model_scale: 1.2}
  figure-eight/numerical-RBF: {reference: {type: figure-eight, radius: 30, rate: 0.3}, aero_model_file: cylinder_rbf_noisy.yaml}
  speed-step/numerical: {reference: {type: speed-step, velocity: {x: 2, y: 0, z: 0}, velocity_to: {x: 12, y: 0, z: 0}, time: 10, ramp: 3}}
  speed-step/approximate: {reference: {type: speed-step, velocity: {x: 2, y: 0, z: 0}, velocity_to: {x: 12, y: 0, z: 0}, time: 10, ramp: 3}, inversion: approximate}
  speed-step/drag-free: {reference: {type: speed-step, velocity: {x: 2, y: 0, z: 0}, velocity_to: {x: 12, y: 0, z: 0}, time: 10, ramp: 3}, aero_model: none}
  speed-step/numerical-CN0.8: {reference: {type: speed-step, velocity: {x: 2, y: 0, z: 0}, velocity_to: {x: 12, y: 0, z: 0}, time: 10, ramp: 3}, aero_model_scale: 0.8}
  speed-step/numerical-CN1.2: {reference: {type: speed-step, velocity: {x: 2, y: 0, z: 0}, velocity_to: {x: 12, y: 0, z: 0}, time: 10, ramp: 3}, aero_model_scale: 1.2}
  speed-step/numerical-RBF: {reference: {type: speed-step, velocity: {x: 2, y: 0, z: 0}, velocity_to: {x: 12, y: 0, z: 0}, time: 10, ramp: 3}, aero_model_file: cylinder_rbf_noisy.yaml}
runs: 6
seed: 2007
sampling:
  - {type: list, key: model.aero.wind.x, values: [0, -6, 0]}
  - {type: list, key: model.aero.wind.y, values: [0, 0, 5]}
  - type: states
    values:
      - {lambda_x: 0, lambda_y: 0, lambda_z: 0}
      - {lambda_x: 3, lambda_y: -2, lambda_z: 1, sigma_x: 1, sigma_y: 1, sigma_z: 0, roll: 0.5, pitch: 0, yaw: 0}
metrics: [cost_mu, peak_mu, final_mu, settle_time, cost_thrust, inversion_iterations_mean, inversion_iterations_max, inversion_failures, inversion_residual_max]
