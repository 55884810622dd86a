// Virtual controls of the 6DOF control point (Chapter 5; docs/chapter5.md#sec-2.1, #sec-5, #sec-6): the
// desired acceleration a_d of lambda and its first two derivatives along the closed loop, for
// set-point and reference tracking.
//
//   plain      a_d = lambda_r'' - C1 e - C2 e'                            (4.2) in 3D, tracking form
//   saturated  a_d_bar = [a_dx, a_dy, b0 phi(a_dz)]                       (4.14) in 3D
// with e = lambda - lambda_r, C1 = diag(c1h, c1h, c1v), C2 = diag(c2h, c2h, c2v): the horizontal
// axes take the PVTOL's x gains (c11, c12) and the vertical axis its y gains (c21, c22), so that in
// a vertical plane the 6DOF law is the PVTOL law (planar-consistency tests).
//
// The derivatives use the control-point acceleration a = sigma' produced by the thrust law in
// use and its rate a' (see Cascade6Controller): a_d' = lambda_r''' - C1 e' - C2 (a - lambda_r''),
// a_d'' = lambda_r'''' - C1 (a - lambda_r'') - C2 (a' - lambda_r''').
// The added-dynamics cure (controller C in 3D) is in dynamic_virtual_control6.hpp.
#pragma once

#include "vtolkit/control/reference_trajectory.hpp"
#include "vtolkit/control/translational_gains.hpp"
#include "vtolkit/math/saturation.hpp"
#include "vtolkit/math/vec3.hpp"

namespace vtolkit {

template <class S>
struct TranslationalGains6 {
  S c1h = S(1), c2h = S(2);  ///< horizontal (Ex, Ey) position [1/s^2] and velocity [1/s] gains
  S c1v = S(1), c2v = S(2);  ///< vertical (Ez) gains

  /// -C1 p - C2 v (the linear map shared by a_d and its derivatives).
  Vec3<S> apply(const Vec3<S>& p, const Vec3<S>& v) const noexcept {
    return Vec3<S>(-c1h * p.x() - c2h * v.x(), -c1h * p.y() - c2h * v.y(), -c1v * p.z() - c2v * v.z());
  }
};

/// The translational quantities a virtual control needs, relative to the reference:
/// e = lambda - lambda_r, e' = sigma - lambda_r', and the reference jet itself.
template <class S>
struct TrackingError6 {
  Vec3<S> e = Vec3<S>::Zero();
  Vec3<S> e_dot = Vec3<S>::Zero();
  ReferenceJet<S> ref{};
};

/// a_d, a_d', a_d'' of the tracking law (4.2) in 3D (helpers shared by all virtual controls).
template <class S>
struct PlainJet6 {
  static Vec3<S> value(const TranslationalGains6<S>& g, const TrackingError6<S>& x) noexcept {
    return x.ref.a + g.apply(x.e, x.e_dot);
  }
  static Vec3<S> rate(const TranslationalGains6<S>& g, const TrackingError6<S>& x, const Vec3<S>& a) noexcept {
    return x.ref.j + g.apply(x.e_dot, a - x.ref.a);
  }
  static Vec3<S> accel(const TranslationalGains6<S>& g, const TrackingError6<S>& x, const Vec3<S>& a,
                       const Vec3<S>& a_dot) noexcept {
    return x.ref.s + g.apply(a - x.ref.a, a_dot - x.ref.j);
  }
};

/// Controller A in 3D: no singularity avoidance.
template <class S>
struct PlainVirtualControl6 {
  using Memory = NoMemory<S>;
  TranslationalGains6<S> gains;

  Vec3<S> value(const TrackingError6<S>& x, const Memory&) const noexcept {
    return PlainJet6<S>::value(gains, x);
  }
  Vec3<S> rate(const TrackingError6<S>& x, const Vec3<S>& a, const Vec3<S>&, const Memory&) const noexcept {
    return PlainJet6<S>::rate(gains, x, a);
  }
  Vec3<S> accel(const TrackingError6<S>& x, const Vec3<S>& a, const Vec3<S>& a_dot, const Vec3<S>&,
                const Vec3<S>&, const Memory&) const noexcept {
    return PlainJet6<S>::accel(gains, x, a, a_dot);
  }
  Memory memory_rate(const TrackingError6<S>&, const Vec3<S>&, const Vec3<S>&, const Vec3<S>&,
                     const Vec3<S>&, const Memory&) const noexcept {
    return {};
  }
};

/// Controller B in 3D (4.14): the vertical component saturated to (-b0, b0), 0 < b0 < g, so that
/// a_d_bar + g Ez has a positive vertical component and never vanishes. The horizontal components
/// are left as they are (as in (4.14)). Derivatives by the chain rule through phi.
template <class S>
struct SaturatedVirtualControl6 {
  using Memory = NoMemory<S>;
  TranslationalGains6<S> gains;
  /// vertical bound, 0 < b0 < g [m/s^2]; g/2 by default (the thesis's b0 = 0.5 at g = 1). As in
  /// (4.14) phi takes a_dz unscaled, so b0 is also the small-signal slope: it scales the vertical
  /// gains near hover (b0 = 4.9: vertical poles -0.53 and -9.28 instead of -1, -1).
  S b0 = S(4.905);
  SaturationKind saturation = SaturationKind::tanh;

  Vec3<S> value(const TrackingError6<S>& x, const Memory&) const noexcept {
    Vec3<S> v = PlainJet6<S>::value(gains, x);
    v.z() = b0 * saturation_jet(saturation, S(v.z())).value;  // (4.14)
    return v;
  }
  Vec3<S> rate(const TrackingError6<S>& x, const Vec3<S>& a, const Vec3<S>&, const Memory&) const noexcept {
    const Vec3<S> v = PlainJet6<S>::value(gains, x);
    Vec3<S> vd = PlainJet6<S>::rate(gains, x, a);
    vd.z() = b0 * saturation_jet(saturation, S(v.z())).d1 * vd.z();
    return vd;
  }
  Vec3<S> accel(const TrackingError6<S>& x, const Vec3<S>& a, const Vec3<S>& a_dot, const Vec3<S>&,
                const Vec3<S>&, const Memory&) const noexcept {
    const Vec3<S> v = PlainJet6<S>::value(gains, x);
    const Vec3<S> vd = PlainJet6<S>::rate(gains, x, a);
    Vec3<S> vdd = PlainJet6<S>::accel(gains, x, a, a_dot);
    const SaturationJet<S> j = saturation_jet(saturation, S(v.z()));
    vdd.z() = b0 * (j.d2 * vd.z() * vd.z() + j.d1 * vdd.z());
    return vdd;
  }
  Memory memory_rate(const TrackingError6<S>&, const Vec3<S>&, const Vec3<S>&, const Vec3<S>&,
                     const Vec3<S>&, const Memory&) const noexcept {
    return {};
  }
};

}  // namespace vtolkit
