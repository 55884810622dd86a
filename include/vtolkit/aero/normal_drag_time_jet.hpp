// The normal drag A(v, r3) of normal_drag.hpp and its first two time derivatives along a motion
// (v(t), r3(t)), written out term by term (docs/chapter7.md section 2). Full backstepping (Chapter 7)
// differentiates the modelled force twice; this is that differentiation, explicitly:
//
//   A = -q phi w,  phi = CN(Re, s) P,  P = E / n                                   (2.49)-(2.52)
//   E = |v|^2 + eps^2, V = sqrt(E), a = v.r3, s = a / V, w = v - a r3, n = sqrt(|w|^2 + eps^2)
//   Re = k V (or k n, ReynoldsVelocity::normal)                                    (2.56)-(2.57)
//
// Each intermediate x gets its rate x' and acceleration x'' from the one before it (the product and
// quotient rules, with x = y/z differentiated as x z = y so no power of z appears):
//
//   E' = 2 v.v',            E'' = 2 (v'.v' + v.v'')                                 (7.1)
//   V' = E'/(2V),           V'' = (E''/2 - V'^2) / V                                (7.2)
//   a' = v'.r3 + v.r3',     a'' = v''.r3 + 2 v'.r3' + v.r3''                        (7.3)
//   s' = (a' - s V')/V,     s'' = (a'' - 2 s' V' - s V'') / V                       (7.4)
//   w' = v' - a' r3 - a r3',  w'' = v'' - a'' r3 - 2 a' r3' - a r3''                (7.5)
//   n' = w.w'/n,            n'' = (w'.w' + w.w'' - n'^2) / n                        (7.6)
//   CN' = CN_Re Re' + CN_s s'                                                       (7.7)
//   CN'' = CN_ReRe Re'^2 + 2 CN_Res Re' s' + CN_ss s'^2 + CN_Re Re'' + CN_s s''     (7.7)
//   P' = (E' - P n')/n,     P'' = (E'' - 2 P' n' - P n'') / n                       (7.8)
//   phi' = CN' P + CN P',   phi'' = CN'' P + 2 CN' P' + CN P''                      (7.9)
//   A' = -q (phi' w + phi w'),  A'' = -q (phi'' w + 2 phi' w' + phi w'')            (7.10)
//
// r3 is used as an argument in R^3, exactly as normal_drag does (the derivatives are those of the
// same formula), so with r3(t) on the unit sphere they are the intrinsic ones. With a constant wind
// w_air the airspeed of a point moving with velocity sigma is v = sigma - w_air, v' = sigma',
// v'' = sigma'' (drag_along_motion below). Allocation-free; templated on the scalar.
#pragma once

#include <cmath>

#include "vtolkit/aero/coefficient_jet.hpp"
#include "vtolkit/aero/normal_drag.hpp"

namespace vtolkit::aero {

/// A and its time derivatives [N, N/s, N/s^2]; entries above the requested order are zero.
template <class S>
struct NormalDragTimeJet {
  Vec3<S> force = Vec3<S>::Zero();  ///< A
  Vec3<S> rate = Vec3<S>::Zero();   ///< A'
  Vec3<S> accel = Vec3<S>::Zero();  ///< A''
};

/// (7.1)-(7.10) in stages, for a caller whose v' needs A and whose v'' needs A' (full backstepping:
/// v' = sigma' = (T r3 + A)/m - g Ez): `value` at (v, r3) (one coefficient evaluation), then `rate`
/// along (v', r3'), then `accel` along (v'', r3''). `directional(dv, dr3)` is dA.(dv, dr3), the
/// Jacobian's action: A'' is affine in (v'', r3'') with exactly this coefficient, which is how the
/// inputs (in r3'') are separated from the rest.
template <class S>
struct NormalDragMotion {
  // the value stage
  Vec3<S> v = Vec3<S>::Zero(), r3 = Vec3<S>::UnitZ(), w = Vec3<S>::Zero(), force = Vec3<S>::Zero();
  S q{0}, k{0}, E{0}, V{1}, a{0}, s{0}, n{1}, P{0}, phi{0};
  CoefficientJet<S> c{};
  bool re_from_speed = true;
  // the rate stage (7.1)-(7.10), first derivatives
  struct Rate {
    Vec3<S> v_dot = Vec3<S>::Zero(), r3_dot = Vec3<S>::Zero(), w = Vec3<S>::Zero(), force = Vec3<S>::Zero();
    S E{0}, V{0}, a{0}, s{0}, n{0}, re{0}, c{0}, P{0}, phi{0};
  } d1{};

  /// The first-order stage along (dv, dr3): w', n', ..., A' of (7.1)-(7.10).
  Rate first_order(const Vec3<S>& dv, const Vec3<S>& dr3) const noexcept {
    Rate r;
    r.v_dot = dv;
    r.r3_dot = dr3;
    r.E = S(2) * v.dot(dv);                              // (7.1)
    r.V = r.E / (S(2) * V);                              // (7.2)
    r.a = dv.dot(r3) + v.dot(dr3);                       // (7.3)
    r.s = (r.a - s * r.V) / V;                           // (7.4)
    r.w = dv - r.a * r3 - a * dr3;                       // (7.5)
    r.n = w.dot(r.w) / n;                                // (7.6)
    r.re = k * (re_from_speed ? r.V : r.n);              // (2.57)
    r.c = c.d_re * r.re + c.d_s * r.s;                   // (7.7)
    r.P = (r.E - P * r.n) / n;                           // (7.8)
    r.phi = r.c * P + c.value * r.P;                     // (7.9)
    r.force = -q * (r.phi * w + phi * r.w);              // (7.10)
    return r;
  }
  /// dA.(dv, dr3) [N per unit of the direction].
  Vec3<S> directional(const Vec3<S>& dv, const Vec3<S>& dr3) const noexcept { return first_order(dv, dr3).force; }

  /// A' along (v', r3'); kept for `accel`.
  Vec3<S> rate(const Vec3<S>& v_dot, const Vec3<S>& r3_dot) noexcept {
    d1 = first_order(v_dot, r3_dot);
    return d1.force;
  }

  /// A'' along (v'', r3''), after `rate` (needs the coefficient's second partials: value(.., second)).
  Vec3<S> accel(const Vec3<S>& v_ddot, const Vec3<S>& r3_ddot) const noexcept {
    const Rate& r = d1;
    const S E2 = S(2) * (r.v_dot.dot(r.v_dot) + v.dot(v_ddot));                 // (7.1)
    const S V2 = (E2 / S(2) - r.V * r.V) / V;                                    // (7.2)
    const S a2 = v_ddot.dot(r3) + S(2) * r.v_dot.dot(r.r3_dot) + v.dot(r3_ddot);  // (7.3)
    const S s2 = (a2 - S(2) * r.s * r.V - s * V2) / V;                           // (7.4)
    const Vec3<S> w2 = v_ddot - a2 * r3 - S(2) * r.a * r.r3_dot - a * r3_ddot;   // (7.5)
    const S n2 = (r.w.dot(r.w) + w.dot(w2) - r.n * r.n) / n;                     // (7.6)
    const S re2 = k * (re_from_speed ? V2 : n2);                                 // (2.57)
    const S c2 = c.d_re_re * r.re * r.re + S(2) * c.d_re_s * r.re * r.s + c.d_s_s * r.s * r.s +
                 c.d_re * re2 + c.d_s * s2;                                      // (7.7)
    const S P2 = (E2 - S(2) * r.P * r.n - P * n2) / n;                           // (7.8)
    const S phi2 = c2 * P + S(2) * r.c * r.P + c.value * P2;                     // (7.9)
    return -q * (phi2 * w + S(2) * r.phi * r.w + phi * w2);                      // (7.10)
  }
};

/// The value stage of NormalDragMotion at (v, r3): A of (2.49)-(2.52) and the coefficient's jet to
/// `order` (first: enough for rate and directional; second: also accel).
template <class S, class Model>
NormalDragMotion<S> normal_drag_motion(const NormalDragParams<S>& p, const Model& model, const Vec3<S>& v,
                                       const Vec3<S>& r3, JetOrder order = JetOrder::second) noexcept {
  using std::sqrt;
  NormalDragMotion<S> m;
  m.v = v;
  m.r3 = r3;
  m.q = p.pressure_factor();
  m.k = p.reynolds_per_speed();
  m.re_from_speed = p.reynolds == ReynoldsVelocity::speed;
  const S eps2 = p.smoothing_speed * p.smoothing_speed;
  m.E = v.dot(v) + eps2;
  m.V = sqrt(m.E);
  m.a = v.dot(r3);
  m.s = m.a / m.V;                                        // (2.56)
  m.w = v - m.a * r3;
  m.n = sqrt(m.w.dot(m.w) + eps2);
  const S re = m.k * (m.re_from_speed ? m.V : m.n);       // (2.57)
  m.c = model.normal_jet(re, m.s, order);
  m.P = m.E / m.n;
  m.phi = m.c.value * m.P;
  m.force = -m.q * m.phi * m.w;                           // (2.49)-(2.52)
  return m;
}

/// A(v, r3), A' and (order second) A'' along (v, v', v''), (r3, r3', r3''), by (7.1)-(7.10).
/// `model` provides normal_jet(Re, s, order) (CoefficientJet). order value: A only.
template <class S, class Model>
NormalDragTimeJet<S> normal_drag_time_jet(const NormalDragParams<S>& p, const Model& model, const Vec3<S>& v,
                                          const Vec3<S>& v_dot, const Vec3<S>& v_ddot, const Vec3<S>& r3,
                                          const Vec3<S>& r3_dot, const Vec3<S>& r3_ddot,
                                          JetOrder order = JetOrder::second) noexcept {
  NormalDragMotion<S> m = normal_drag_motion(p, model, v, r3, order);
  NormalDragTimeJet<S> j;
  j.force = m.force;
  if (order == JetOrder::value) return j;
  j.rate = m.rate(v_dot, r3_dot);
  if (order == JetOrder::second) j.accel = m.accel(v_ddot, r3_ddot);
  return j;
}

/// The drag on a point moving with velocity sigma (acceleration sigma', jerk sigma'') through a
/// constant wind: A(sigma - wind, r3) and its time derivatives (v = sigma - wind, v' = sigma',
/// v'' = sigma''). Full backstepping evaluates the drag at the control point (docs/chapter7.md).
template <class S, class Model>
NormalDragTimeJet<S> drag_along_motion(const NormalDragParams<S>& p, const Model& model, const Vec3<S>& sigma,
                                       const Vec3<S>& sigma_dot, const Vec3<S>& sigma_ddot, const Vec3<S>& wind,
                                       const Vec3<S>& r3, const Vec3<S>& r3_dot, const Vec3<S>& r3_ddot,
                                       JetOrder order = JetOrder::second) noexcept {
  return normal_drag_time_jet(p, model, Vec3<S>(sigma - wind), sigma_dot, sigma_ddot, r3, r3_dot, r3_ddot, order);
}

}  // namespace vtolkit::aero
