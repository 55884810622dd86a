// A high-frequency multiplicative error on the normal-force coefficient, for the plant only
// (docs/chapter7_filter.md section 1, the robustness experiment): the plant feels
//   CN_true(Re, alpha) = CN(Re, alpha) (1 + eps sin(k Re / Re_ref) sin(k_alpha alpha))      (7f.1)
// while a controller keeps its own CN. alpha = asin(s), s the smoothed sin alpha of normal_drag.hpp
// (2.56); Re the Reynolds number the drag uses (2.57). With eps = 0 the wrapper is not applied at all
// (AeroVtol6 / AeroPvtol test `active()`), so the plant is bit-identical to the unperturbed one.
#pragma once

#include <cmath>

namespace vtolkit::aero {

template <class S>
struct CoefficientError {
  S epsilon{0};      ///< amplitude eps, 0 <= eps < 1 (so CN_true keeps the sign of CN)
  S k{0};            ///< wavenumber in Re / Re_ref [rad]
  S k_alpha{0};      ///< wavenumber in alpha [1/rad]
  S re_ref{1};       ///< reference Reynolds number Re_ref > 0
  bool active() const noexcept { return epsilon != S(0); }

  /// 1 + eps sin(k Re/Re_ref) sin(k_alpha alpha), alpha = asin(s)   (7f.1)
  template <class T>
  T factor(const T& re, const T& s) const noexcept {
    using std::asin;
    using std::sin;
    return T(1) + T(epsilon) * sin(T(k) * re / T(re_ref)) * sin(T(k_alpha) * asin(s));  // (7f.1)
  }
};

/// A coefficient model times the error factor (7f.1): `normal<T>(Re, s)` only (the plant needs no
/// derivatives of its own coefficient).
template <class S, class Coefficient>
struct PerturbedCoefficient {
  const Coefficient& model;
  CoefficientError<S> error;
  template <class T>
  T normal(const T& re, const T& s) const noexcept {
    return model.normal(re, s) * error.factor(re, s);  // (7f.1)
  }
};

}  // namespace vtolkit::aero
