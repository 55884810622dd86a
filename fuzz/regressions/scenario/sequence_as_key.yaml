? [a, b]
: 1
model:
  type: pvtol
