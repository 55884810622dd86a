scenario: fig3_6.yaml
controllers:
  a: {}
runs: 5
sampling:
  - {type: uniform, key: simulation.max_steps, low: 1, high: 1e30}
