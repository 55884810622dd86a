name: realism_turbulence
description: >
  The aero-aware cascade of Chapter 6 (docs/chapter6.md) holding the cylindrical vehicle
  (D = 0.25 m, L = 0.5 m) at its set-point in a 6 m/s mean wind along Ex, with Dryden turbulence
  of moderate intensity (W20 = 15.4 m/s, 30 kt) at 10 m, carried past the hovering vehicle by
  the mean wind (turbulence.speed = 6 m/s), and a 1-cosine gust of 3 m/s along Ey
  from t = 5 s (docs/wind.md). The controller inverts the drag in the mean wind only: the gust and
  the turbulence are disturbances it is not told about. The run's wind_* columns hold the wind the
  plant felt. The turbulence is keyed by sensors.seed (and, in a campaign, the run index). With
  these slow gains the vehicle wanders by metres (|mu| about 4.5 at 10 s); without the turbulence
  (--set model.aero.turbulence.w20=0) the gust moves it 0.66 m and it comes back.
model:
  type: symmetric-vtol
  mass: 2.0
  inertia: {xx: 0.05, zz: 0.03}
  eccentricity: 0.2
  aero:
    type: first-order
    table: fit-a
    wind: {x: 6.0}
    gust: {y: 3.0, start: 5.0, rise_time: 1.0, shape: pulse}
    turbulence: {w20: 15.4, altitude: 10, speed: 6.0}
controller:
  type: aero-cascade
  inversion: numerical
  thrust_law: modified-nonnegative
  attitude_error: sphere
  gains: {c11: 1, c12: 2, c21: 1, c22: 2, d1: 4, d2: 4}
initial_state: {lambda_x: 0, lambda_y: 0, lambda_z: 0}
simulation: {duration: 10, sample_period: 0.05, rtol: 1.0e-7, atol: 1.0e-7}
sensors: {seed: 1}
