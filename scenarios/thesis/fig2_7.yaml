name: fig2_7
description: >
  Thesis Fig. 2.7 (section 2.4.3.2): a symmetric VTOL vehicle stabilised by feedback linearisation
  of its CG (2.32)-(2.33) from non-zero initial conditions, with tau_z = 0 (yaw decoupled by
  symmetry, section 2.4.3.3). The CG follows x'' = -kp x - kd x' exactly while the attitude follows
  the zero dynamics (2.41): it falls away from upright (a saddle for the force below the CG, as in
  (2.43)), tumbles through inverted, and the primary thrust Tz goes negative; Tx and Ty reach the
  size of the weight. The thesis gives no vehicle data: m, I, l are those of a small ducted fan
  (l m g / Ixx = 78.5 s^-2, an e-folding time of 0.11 s, so the 0.1 s snapshots of the figure each
  show a visibly different attitude).
model:
  type: symmetric-vtol
  mass: 2.0            # kg
  gravity: 9.81        # m/s^2
  inertia: {xx: 0.05, zz: 0.03}   # kg m^2 (Iyy = Ixx)
  eccentricity: 0.2    # m: Tx, Ty act 0.2 m below the CG
controller:
  type: feedback-linearisation
  yaw: damp            # outputs x, y, z; tau_z = -k wz with k = 0, as in the thesis
  yaw_damping: 0
  target: {x: 0, y: 0, z: 0}
  gains: {kp: 1, kd: 2}   # all poles at -1, the thesis's convention
initial_state: {x: 0.5, y: -0.3, z: 0.2, roll: 0.1, pitch: -0.05, yaw: 0}
simulation: {duration: 1.5, sample_period: 0.01, integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-10}
