// The 6DOF rigid body (2.30) with the normal aerodynamic drag of section 2.4.4 acting at the CG:
//   m v' = Tz R ez + R E tau - m g Ez + A(v - w, r3),   r3 = R ez                   (2.30), (2.49)
// w is a constant wind in the inertial frame (w = 0: still air), so the drag sees the air-relative
// velocity v - w; the overloads with a `gust` argument add a time-varying part, w + gust (the
// closed loop's wind field, vtolkit/sim/wind.hpp, evaluated at the right-hand side's time). Only the normal force is modelled, at the CG, with no aerodynamic moment: the
// thesis (section 2.4.4) leaves the axial drag and the pitching moment out because they enter as the
// inputs Tz and tau do, and treats the force as acting at the CG ((2.71) neglects the rotation's
// contribution at the control point). The attitude and rate equations are those of Vtol6.
#pragma once

#include "vtolkit/aero/coefficient_error.hpp"
#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/math/vec3.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace vtolkit::aero {

/// Coefficient: any model with `normal<T>(Re, sin alpha)` (FirstOrderAeroModel, RbfNetwork or a
/// run-time wrapper of them).
template <class S, class Coefficient>
struct AeroVtol6 {
  using Scalar = S;
  using Params = Vtol6Params<S>;
  using State = RigidBodyState<S>;
  using Input = Vtol6Input<S>;

  Params params;                     ///< the rigid body (2.30)
  bool aero_enabled = false;         ///< false: exactly Vtol6
  NormalDragParams<S> drag{};        ///< air and geometry (2.51)-(2.52), (2.57), smoothing
  Coefficient coefficient{};         ///< CN(Re, sin alpha)
  Vec3<S> wind = Vec3<S>::Zero();    ///< w [m/s], inertial frame
  CoefficientError<S> cn_error{};    ///< the plant's CN error (7f.1); inactive by default

  /// Air-relative velocity v - w.
  Vec3<S> air_velocity(const State& s) const noexcept { return s.velocity - wind; }

  /// Air-relative velocity v - w - gust with a time-varying part `gust` of the wind [m/s].
  Vec3<S> air_velocity(const State& s, const Vec3<S>& gust) const noexcept { return s.velocity - wind - gust; }

  /// The normal drag A(v - w, R ez) [N] (inertial frame); zero when aero is off.
  Vec3<S> aero_force(const State& s, const Mat3<S>& r) const noexcept {
    if (!aero_enabled) return Vec3<S>::Zero();
    return drag_at(air_velocity(s), r);
  }
  /// The same in the wind w + gust.
  Vec3<S> aero_force(const State& s, const Mat3<S>& r, const Vec3<S>& gust) const noexcept {
    if (!aero_enabled) return Vec3<S>::Zero();
    return drag_at(air_velocity(s, gust), r);
  }
  /// The normal drag at air-relative velocity va (aero on).
  Vec3<S> drag_at(const Vec3<S>& va, const Mat3<S>& r) const noexcept {
    if (cn_error.active())
      return normal_drag(drag, PerturbedCoefficient<S, Coefficient>{coefficient, cn_error}, va,
                         Vec3<S>(r.col(2)));  // (2.49), (7f.1)
    return normal_drag(drag, coefficient, va, Vec3<S>(r.col(2)));  // (2.49)
  }

  State derivative(const State& s, const Input& u, const Mat3<S>& r) const noexcept {
    State d = Vtol6<S>{params}.derivative(s, u, r);  // (2.30)
    if (aero_enabled) d.velocity += aero_force(s, r) / params.mass;
    return d;
  }
  State derivative(const State& s, const Input& u) const noexcept {
    return derivative(s, u, rotation_matrix(s.attitude));
  }
  /// (2.30), (2.49) in the wind w + gust.
  State derivative(const State& s, const Input& u, const Mat3<S>& r, const Vec3<S>& gust) const noexcept {
    State d = Vtol6<S>{params}.derivative(s, u, r);  // (2.30)
    if (aero_enabled) d.velocity += aero_force(s, r, gust) / params.mass;
    return d;
  }
};

}  // namespace vtolkit::aero
