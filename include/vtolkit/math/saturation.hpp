// Smooth saturation functions phi: strictly increasing, phi(s) in (-1, 1), phi(0) = 0, phi'(0) = 1,
// with their first two derivatives (for the backstepping feed-forward through (4.14)).
#pragma once

#include <cmath>

#include "vtolkit/math/angle.hpp"

namespace vtolkit {

enum class SaturationKind { tanh, algebraic, arctan };

template <class S>
struct SaturationJet {
  S value, d1, d2;  ///< phi(s), phi'(s), phi''(s)
};

/// phi and its derivatives at s.
///   tanh:      phi = tanh s,                    phi' = 1 - phi^2,      phi'' = -2 phi phi'
///   algebraic: phi = s / sqrt(1 + s^2),         phi' = (1 + s^2)^-3/2, phi'' = -3 s (1 + s^2)^-5/2
///   arctan:    phi = (2/pi) atan(pi s / 2),     phi' = 1 / (1 + (pi s/2)^2),
///              phi'' = -(pi^2 s / 2) / (1 + (pi s/2)^2)^2
template <class S>
SaturationJet<S> saturation_jet(SaturationKind kind, S s) noexcept {
  using std::atan;
  using std::sqrt;
  using std::tanh;
  switch (kind) {
    case SaturationKind::tanh: {
      const S p = tanh(s);
      const S d = S(1) - p * p;
      return {p, d, S(-2) * p * d};
    }
    case SaturationKind::algebraic: {
      const S q = S(1) + s * s;
      const S r = S(1) / sqrt(q);
      return {s * r, r * r * r, S(-3) * s * r * r * r * r * r};
    }
    case SaturationKind::arctan: {
      const S h = kPi<S> / S(2);
      const S q = S(1) + h * h * s * s;
      return {S(atan(h * s)) / h, S(1) / q, S(-2) * h * h * s / (q * q)};
    }
  }
  return {s, S(1), S(0)};
}

}  // namespace vtolkit
