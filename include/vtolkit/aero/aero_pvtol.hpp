// The PVTOL (2.24) with the normal aerodynamic drag of section 2.4.4 acting at the CG: the planar
// cylindrical vehicle (docs/chapter6.md section 11).
//   x'' = -u1 sin(theta) + eps u2 cos(theta) + A_x / m
//   y'' =  u1 cos(theta) + eps u2 sin(theta) - g + A_y / m,       theta'' = u2
// A = A(v - w, r) is the smoothed normal drag of normal_drag.hpp [N], evaluated on the plane embedded
// in space: (x, y) -> (x, 0, y) (y up = Ez), thrust axis r = (-sin theta, cos theta) ->
// (-sin theta, 0, cos theta). A lies in span(v, r) (normal_drag.hpp), so the embedded drag has no
// out-of-plane component and the planar model is the 6DOF drag restricted to the plane, exactly.
// w is a constant wind in the plane (w = 0: still air); the overloads with a `gust` argument add a
// time-varying part (the closed loop's wind field, vtolkit/sim/wind.hpp). No aerodynamic moment (as
// aero_vtol6.hpp).
//
// Units: the drag model is SI (rho in kg/m^3, S in m^2, Re from m/s), so a PVTOL with model.aero is an
// SI vehicle: lengths in m, time in s, g in m/s^2 (9.81, not the normalised 1), u1 in m/s^2; m [kg]
// enters only through A/m.
#pragma once

#include <cmath>

#include "vtolkit/aero/coefficient_error.hpp"
#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/math/vec2.hpp"
#include "vtolkit/models/pvtol.hpp"

namespace vtolkit::aero {

/// The plane embedded in space: (x, y) -> (x, 0, y).
template <class T>
Vec3<T> plane_to_space(const Vec2<T>& p) noexcept {
  return Vec3<T>(p.x(), T(0), p.y());
}
/// The in-plane part of a vector of space: (x, y, z) -> (x, z).
template <class T>
Vec2<T> space_to_plane(const Vec3<T>& p) noexcept {
  return Vec2<T>(p.x(), p.z());
}
/// The thrust axis r(theta) = (-sin theta, cos theta) in space, from c = cos, s = sin of theta.
template <class T>
Vec3<T> planar_thrust_axis(const T& c, const T& s) noexcept {
  return Vec3<T>(-s, T(0), c);
}

/// Coefficient: any model with `normal<T>(Re, sin alpha)` (as AeroVtol6).
template <class S, class Coefficient>
struct AeroPvtol {
  using Scalar = S;
  using Params = PvtolParams<S>;
  using State = PvtolState<S>;
  using Input = PvtolInput<S>;

  Params params;                  ///< g, eps (2.24)
  bool aero_enabled = false;      ///< false: exactly Pvtol
  S mass{1};                      ///< m [kg]: the drag enters as A/m
  NormalDragParams<S> drag{};     ///< air and geometry (2.51)-(2.52), (2.57), smoothing
  Coefficient coefficient{};      ///< CN(Re, sin alpha)
  Vec2<S> wind = Vec2<S>::Zero(); ///< w [m/s] in the plane (x horizontal, y up)
  CoefficientError<S> cn_error{}; ///< the plant's CN error (7f.1); inactive by default

  /// Air-relative velocity of the CG, v - w.
  Vec2<S> air_velocity(const State& x) const noexcept { return Vec2<S>(x.vx - wind.x(), x.vy - wind.y()); }

  /// Air-relative velocity v - w - gust with a time-varying part `gust` of the wind [m/s].
  Vec2<S> air_velocity(const State& x, const Vec2<S>& gust) const noexcept {
    return Vec2<S>(x.vx - wind.x() - gust.x(), x.vy - wind.y() - gust.y());
  }

  /// The normal drag A(v - w, r(theta)) [N] in the plane; zero when aero is off. c, sn: cos, sin theta.
  Vec2<S> aero_force(const State& x, S c, S sn) const noexcept {
    if (!aero_enabled) return Vec2<S>::Zero();
    return drag_at(air_velocity(x), c, sn);
  }
  /// The same in the wind w + gust.
  Vec2<S> aero_force(const State& x, S c, S sn, const Vec2<S>& gust) const noexcept {
    if (!aero_enabled) return Vec2<S>::Zero();
    return drag_at(air_velocity(x, gust), c, sn);
  }
  /// The normal drag at the in-plane air-relative velocity va (aero on).
  Vec2<S> drag_at(const Vec2<S>& va, S c, S sn) const noexcept {
    if (cn_error.active())
      return space_to_plane(Vec3<S>(normal_drag(drag, PerturbedCoefficient<S, Coefficient>{coefficient, cn_error},
                                                plane_to_space(va), planar_thrust_axis(c, sn))));  // (7f.1)
    return space_to_plane(
        Vec3<S>(normal_drag(drag, coefficient, plane_to_space(va), planar_thrust_axis(c, sn))));  // (2.49)
  }

  State derivative(const State& x, const Input& u, S c, S sn) const noexcept {
    State d = Pvtol<S>{params}.derivative(x, u, c, sn);  // (2.24)
    if (aero_enabled) {
      const Vec2<S> A = aero_force(x, c, sn);
      d.vx += A.x() / mass;
      d.vy += A.y() / mass;
    }
    return d;
  }
  /// (2.24) with the drag in the wind w + gust.
  State derivative(const State& x, const Input& u, S c, S sn, const Vec2<S>& gust) const noexcept {
    State d = Pvtol<S>{params}.derivative(x, u, c, sn);  // (2.24)
    if (aero_enabled) {
      const Vec2<S> A = aero_force(x, c, sn, gust);
      d.vx += A.x() / mass;
      d.vy += A.y() / mass;
    }
    return d;
  }
  State derivative(const State& x, const Input& u) const noexcept {
    using std::cos;
    using std::sin;
    return derivative(x, u, S(cos(x.theta)), S(sin(x.theta)));
  }
};

}  // namespace vtolkit::aero
