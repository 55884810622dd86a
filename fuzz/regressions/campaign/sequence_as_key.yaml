scenario: fig3_6.yaml
controllers:
  a: {}
sampling:
  - {type: thesis-3.64}
? [x]
: 1
