// The plants as the closed loop sees them (the Plant concept of concepts.hpp): a model of
// models/ plus its state layout in the augmented ODE state, its shared kinematics, and the metrics,
// which belong to the plant so that every controller run on it is measured the same way
// (docs/metrics.md lists every metric with its definition and unit).
//
// Integrated metrics (cost_rates, integrated with the plant so that they carry its error control):
//   PVTOL (2.24)          cost_mu    = int |mu - mu_r| dt, mu = (lambda_x, sigma_x, lambda_y, sigma_y) at
//                                      the true control point (the plant's epsilon)      Table 3.1 row 1
//                         cost_u1    = int (|u1| - g) dt                                 Table 3.1 row 2
//                         cost_u2    = int |u2| dt                                       Table 3.1 row 3
//                         (no more: every extra integral joins the step-size control and costs
//                         steps; the PVTOL's thrust effort is Table 3.1's cost_u1)
//   rigid body (2.30)     cost_mu    = int |[lambda - lambda_r; sigma - lambda_r']| dt at the control point
//                                      c = Ixx/(m l) (2.46) (c = 0: the CG)
//                         cost_u1    = int (|Tz|/m - g) dt   (the 6DOF form of Table 3.1 row 2)
//                         cost_u2    = int |(tau_x, tau_y)|/Ixx dt  (lateral angular acceleration)
//                         cost_thrust = int |Tz - m g| dt [N s]
//                         cost_torque = int |tau| dt [N m s]
// Sampled metrics read PlantSample at the output samples and accepted steps (metrics.hpp).
#pragma once

#include <algorithm>
#include <cmath>

#include "vtolkit/math/vec2.hpp"
#include "vtolkit/models/control_point.hpp"
#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"
#include "vtolkit/sim/wind.hpp"

namespace vtolkit {

/// What the sampled metrics read at one point of a trajectory, in the plant's units.
struct PlantSample {
  double mu = 0;        ///< error at the control point against the reference
  double error_cg = 0;  ///< error at the centre of gravity against the reference
  double u1 = 0;        ///< primary thrust per unit mass [m/s^2] (PVTOL: u1)
  double u2 = 0;        ///< PVTOL: u2 [rad/s^2]; rigid body: |(tau_x, tau_y)|/Ixx [rad/s^2]
  double angle = 0;     ///< PVTOL: roll theta [rad]; rigid body: tilt of the thrust axis from Ez [rad]
  double thrust = 0;    ///< PVTOL: u1 [m/s^2]; rigid body: Tz [N]
  double torque = 0;    ///< PVTOL: |u2| [rad/s^2]; rigid body: |tau| [N m]
  bool saturated = false;  ///< the command lies outside the actuator limits (closed_loop.hpp)
  // what the recovery metrics read (docs/metrics.md#recovery)
  double altitude = 0;  ///< height of the CG [m] (PVTOL: y; rigid body: z; both along -gravity)
  double speed = 0;     ///< |velocity of the CG| [m/s]
  double tilt = 0;      ///< angle of the thrust axis from upright, in [0, pi] [rad]
  double rate = 0;      ///< |body rate| [rad/s] (PVTOL: |omega|)
};

/// The PVTOL (2.24) with input coupling epsilon: Pvtol, or a model with its interface
/// (aero::AeroPvtol: with the normal drag at the CG, docs/chapter6.md section 11).
template <class Dynamics = Pvtol<double>>
struct PvtolPlantOf : Dynamics {
  using S = double;
  using State = PvtolState<S>;
  using Input = PvtolInput<S>;
  using Kinematics = PvtolKinematics<S>;
  using Reference = PlanarReference<S>;
  static constexpr int state_size = 6;
  static constexpr int cost_size = 3;

  static State read_state(const double* it) noexcept { return {it[0], it[1], it[2], it[3], it[4], it[5]}; }
  static void write_state(const State& x, double* it) noexcept {
    it[0] = x.x; it[1] = x.vx; it[2] = x.y; it[3] = x.vy; it[4] = x.theta; it[5] = x.omega;
  }
  Kinematics kinematics(const State& x) const noexcept { return pvtol_kinematics(x); }

  /// The time-varying wind (docs/wind.md) in space coordinates, the plane's (x, y) = space's (x, z);
  /// felt by a Dynamics with drag (aero::AeroPvtol), off by default.
  WindField<S> wind_field{};

  void rates(const Kinematics& k, const Input& u, double* dx) const noexcept {
    const State d = this->derivative(k.cg, u, k.c, k.s);  // (2.24)
    write_state(d, dx);
  }
  /// The rates at time t: in the wind field when it is on (else exactly rates(k, u, dx)).
  void rates(S t, const Kinematics& k, const Input& u, double* dx) const noexcept {
    if constexpr (requires(const Vec2<S>& g) { this->derivative(k.cg, u, k.c, k.s, g); }) {
      if (wind_field.active()) {
        const Vec3<S> w = wind_field.velocity(t);
        write_state(this->derivative(k.cg, u, k.c, k.s, Vec2<S>(w.x(), w.z())), dx);  // (2.24), (2.49)
        return;
      }
    }
    rates(k, u, dx);
  }

  /// Control-point state of the true plant (the model's epsilon), (2.25) corrected.
  ControlPointState<S> control_point(const Kinematics& k) const noexcept {
    return to_control_point(k.cg, this->params.epsilon, k.c, k.s);
  }
  ControlPointState<S> control_point(const State& x) const noexcept { return control_point(kinematics(x)); }

  static S mu_norm(const ControlPointState<S>& p, const Reference& r = {}) noexcept {
    using std::sqrt;
    const S ex = p.lambda_x - r.x, evx = p.sigma_x - r.vx, ey = p.lambda_y - r.y, evy = p.sigma_y - r.vy;
    return sqrt(ex * ex + evx * evx + ey * ey + evy * evy);
  }

  void cost_rates(const Kinematics& k, const Input& u, const Reference& r, double* dc) const noexcept {
    using std::abs;
    dc[0] = mu_norm(control_point(k), r);
    dc[1] = abs(u.u1) - this->params.gravity;
    dc[2] = abs(u.u2);
  }

  PlantSample sample(const Kinematics& k, const Input& u, const Reference& r) const noexcept {
    using std::sqrt;
    const ControlPointState<S> p = control_point(k);
    using std::abs;
    const S ex = k.cg.x - r.x, evx = k.cg.vx - r.vx, ey = k.cg.y - r.y, evy = k.cg.vy - r.vy;
    return {mu_norm(p, r), sqrt(ex * ex + evx * evx + ey * ey + evy * evy), u.u1, u.u2, p.theta, u.u1, abs(u.u2),
            false,         k.cg.y, std::hypot(k.cg.vx, k.cg.vy),
            abs(std::remainder(p.theta, 6.283185307179586476925286766559)), abs(k.cg.omega)};
  }
};

using PvtolPlant = PvtolPlantOf<>;

/// A 6DOF rigid body (2.30): Vtol6, or a plant with its interface (aero::AeroVtol6: with the
/// normal drag). The control point offset c = Ixx/(m l) (2.47) is where cost_mu is measured.
template <class Dynamics = Vtol6<double>>
struct RigidBodyPlant : Dynamics {
  using S = double;
  using State = RigidBodyState<S>;
  using Input = Vtol6Input<S>;
  using Kinematics = RigidBodyKinematics<S>;
  using Reference = PointReference<S>;
  static constexpr int state_size = RigidBodyState<S>::size;
  static constexpr int cost_size = 5;

  S control_point_offset = 0;  ///< c [m] (2.47); 0 measures at the CG

  static State read_state(const double* it) noexcept { return State::read(it); }
  static void write_state(const State& x, double* it) noexcept { x.write(it); }
  Kinematics kinematics(const State& x) const noexcept { return rigid_body_kinematics(x); }

  /// The time-varying wind (docs/wind.md), inertial frame; felt by a Dynamics with drag
  /// (aero::AeroVtol6), off by default.
  WindField<S> wind_field{};

  void rates(const Kinematics& k, const Input& u, double* dx) const noexcept {
    this->derivative(k.state, u, k.R).write(dx);  // (2.30)
  }
  /// The rates at time t: in the wind field when it is on (else exactly rates(k, u, dx)).
  void rates(S t, const Kinematics& k, const Input& u, double* dx) const noexcept {
    if constexpr (requires(const Vec3<S>& g) { this->derivative(k.state, u, k.R, g); }) {
      if (wind_field.active()) {
        this->derivative(k.state, u, k.R, wind_field.velocity(t)).write(dx);  // (2.30), (2.49)
        return;
      }
    }
    rates(k, u, dx);
  }

  S mu_norm(const Kinematics& k, const Reference& r) const noexcept {
    using std::sqrt;
    const ControlPoint6<S> p = to_control_point(k.state, control_point_offset, k.R);  // (2.46)
    const Vec3<S> e = p.lambda - r.p, e_dot = p.sigma - r.v;
    return sqrt(e.squaredNorm() + e_dot.squaredNorm());
  }

  void cost_rates(const Kinematics& k, const Input& u, const Reference& r, double* dc) const noexcept {
    using std::abs;
    using std::sqrt;
    const auto& p = this->params;
    dc[0] = mu_norm(k, r);
    dc[1] = abs(u.thrust) / p.mass - p.gravity;
    dc[2] = sqrt(u.torque.x() * u.torque.x() + u.torque.y() * u.torque.y()) / p.inertia.x();
    dc[3] = abs(u.thrust - p.mass * p.gravity);
    dc[4] = sqrt(u.torque.squaredNorm());
  }

  PlantSample sample(const Kinematics& k, const Input& u, const Reference& r) const noexcept {
    using std::sqrt;
    const auto& p = this->params;
    const Vec3<S> e = k.state.position - r.p, e_dot = k.state.velocity - r.v;
    const S tilt = std::acos(std::clamp(k.R(2, 2), -1.0, 1.0));
    return {mu_norm(k, r), sqrt(e.squaredNorm() + e_dot.squaredNorm()), u.thrust / p.mass,
            std::hypot(u.torque.x(), u.torque.y()) / p.inertia.x(), tilt, u.thrust, sqrt(u.torque.squaredNorm()),
            false, k.state.position.z(), k.state.velocity.norm(), tilt, k.state.body_rate.norm()};
  }
};

}  // namespace vtolkit
