model:
  type: pvtol
controller:
  type: cascade
initial_state:
  lambda_x: 1
simulation:
  duration: 1
  sample_period: 1.0e-300
