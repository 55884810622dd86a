model:
  type: pvtol
controller:
  type: cascade
initial_state:
  lambda_x: 1
simulation:
  duration: 1
  max_steps: 1.0e20
