name: cylinder_gust
description: >
  The cylindrical vehicle of thesis section 2.4.5 (D = 0.25 m, L = 0.5 m, S = D L, the geometry of
  include/vtolkit/aero/cylinder_vehicle.hpp) as a symmetric VTOL vehicle in a constant 8 m/s wind,
  with the first-order normal-drag model (2.55) on the cylinder's cross-flow CD(Re) (fit A). The
  controller is the Chapter 2 feedback linearisation of the CG, which knows nothing of the drag:
  the run shows the plant's aerodynamics as a disturbance (drag ~ 5.5 N at the start, pushing the
  CG downwind), the testbed for the Chapter 6-7 controllers. Short: feedback linearisation of the
  CG leaves the attitude on its unstable zero dynamics (Fig. 2.7).
model:
  type: symmetric-vtol
  mass: 2.0            # kg
  inertia: {xx: 0.05, zz: 0.03}   # kg m^2 (Iyy = Ixx)
  eccentricity: 0.2    # m
  aero:
    type: first-order  # CN = CD(Re) cos^2 alpha (2.55), CD of data/aero/cylinder_cross_flow_cd.csv
    table: fit-a
    wind: {x: 8.0, y: 0.0, z: 0.0}   # m/s, inertial frame
controller:
  type: feedback-linearisation
  yaw: damp
  yaw_damping: 0
  target: {x: 0, y: 0, z: 0}
  gains: {kp: 1, kd: 2}
initial_state: {x: 0, y: 0, z: 0}
simulation: {duration: 0.5, sample_period: 0.01, integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-10}
