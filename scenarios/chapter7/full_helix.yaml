name: chapter7_full_helix
description: >
  Full backstepping with dynamic extension (Chapter 7, docs/chapter7.md) on the cylindrical vehicle of
  scenarios/chapter6/cylinder_wind.yaml (D = 0.25 m, L = 0.5 m, first-order normal drag) in a 4 m/s wind
  along Ex: a climbing helix of radius 20 m at 0.5 rad/s (10 m/s along the circle, 0.5 m/s up), the
  control point starting 2 m inside the circle and 1 m low, at rest. The law's states are the thrust T and
  its rate (columns T_ext, T_ext_dot); V = sum 1/2 |z_i|^2 is the column lyapunov. The plant applies the
  drag with the CG's airspeed and the law models it with the control point's (docs/chapter7.md section
  1), so V' = -sum k_i |z_i|^2 holds here only up to that difference.
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero: {type: first-order, table: fit-a, wind: {x: 4.0, y: 0.0, z: 0.0}}
controller:
  type: full-backstepping
  gains: {k1: 1.0, k2: 1.5, k3: 2.0, k4: 2.5}
  reference: {type: helix, radius: 20.0, rate: 0.5, climb: 0.5}
initial_state: {lambda_x: 18.0, lambda_y: 0.0, lambda_z: -1.0}
simulation: {duration: 30, sample_period: 0.05, rtol: 1.0e-9, atol: 1.0e-9}
