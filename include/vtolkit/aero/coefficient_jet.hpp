// A normal-drag coefficient CN(Re, sin alpha) with its first and second partial derivatives
// (thesis section 2.4.4; parameterised by sin alpha, not alpha, as the thesis argues after (2.57)).
//
// Every coefficient model of the aero/ room (FirstOrderAeroModel, RbfNetwork) provides
//   template <class T> T normal(const T& re, const T& sin_alpha) const;   // any scalar (AD too)
//   CoefficientJet<S> normal_jet(S re, S sin_alpha, JetOrder order) const; // analytic partials
// and NormalDrag (normal_drag.hpp) composes them with the chain rule.
#pragma once

namespace vtolkit::aero {

/// How many derivatives to compute: value only, value + gradient, or value + gradient + Hessian.
enum class JetOrder { value = 0, first = 1, second = 2 };

/// CN and its partials with respect to the Reynolds number Re and s = sin alpha. Entries above the
/// requested JetOrder are zero.
template <class S>
struct CoefficientJet {
  S value{0};
  S d_re{0}, d_s{0};                  ///< dCN/dRe, dCN/ds
  S d_re_re{0}, d_re_s{0}, d_s_s{0};  ///< d2CN/dRe2, d2CN/dRe ds, d2CN/ds2
};

/// The jet of (1 - s^2) K(Re, s) from the jet of K: the cos^2 alpha factor of (2.54)-(2.55),
/// cos^2 alpha = 1 - sin^2 alpha.
template <class S>
CoefficientJet<S> times_cos_squared(const CoefficientJet<S>& k, S s) noexcept {
  const S c2 = S(1) - s * s;
  CoefficientJet<S> r;
  r.value = c2 * k.value;
  r.d_re = c2 * k.d_re;
  r.d_s = c2 * k.d_s - S(2) * s * k.value;
  r.d_re_re = c2 * k.d_re_re;
  r.d_re_s = c2 * k.d_re_s - S(2) * s * k.d_re;
  r.d_s_s = c2 * k.d_s_s - S(4) * s * k.d_s - S(2) * k.value;
  return r;
}

}  // namespace vtolkit::aero
