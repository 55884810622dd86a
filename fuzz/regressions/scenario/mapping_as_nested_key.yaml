model:
  type: pvtol
  {x: 1}: 2
controller:
  type: cascade
initial_state:
  lambda_x: 1
simulation:
  duration: 1
