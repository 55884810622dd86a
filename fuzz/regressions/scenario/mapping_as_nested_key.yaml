model:
  type: pvtol
  {x: 1}: 2
