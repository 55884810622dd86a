// The cylindrical VTOL vehicle of thesis section 2.4.5 (Figure 2.10), the case study of
// Chapters 6 and 7, as a named example.
//
// The thesis gives no dimensions in the text we have (Fig. 2.10 did not survive extraction, and
// "the exact accuracy of this model is of little concern, as its purpose is to act as an example"),
// so these are ours, chosen for a small ducted-fan-sized body:
//   diameter D = 0.25 m, length L = 0.5 m (L/D = 2)
//   reference area S = D L = 0.125 m^2: the projected side area, the area of Hoerner's cross-flow
//     principle F_N = CD(Re) (1/2) rho v_N^2 D L, which the first-order model (2.55) becomes
//   Reynolds length D (2.57), the diameter, as for the cross-flow CD(Re) table
//   air: ISA sea level, rho = 1.225 kg/m^3, mu = 1.7894e-5 Pa s
// Then Re = 1.711e4 per m/s of speed: the table's Re = 1 ... 1e7 spans 6e-5 ... 584 m/s, and the drag
// crisis (Re = 2e5 ... 5e5) lies at 12 ... 29 m/s, inside a plausible flight envelope -- the
// sensitivity d CN / d Re that Chapter 7's filtered design is meant to avoid differentiating.
// The CD(Re) data are for an infinitely long cylinder; end effects (a finite L/D = 2 cylinder has
// roughly 0.6-0.7 of that CD) are not modelled, as in the thesis.
#pragma once

#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/aero/normal_drag.hpp"

namespace vtolkit::aero {

struct CylinderVehicle {
  static constexpr const char* name = "cylinder";
  double diameter = 0.25;        ///< D [m]
  double length = 0.5;           ///< L [m]
  double air_density = 1.225;    ///< rho [kg/m^3]
  double air_viscosity = 1.7894e-5;  ///< mu [Pa s]

  constexpr double reference_area() const noexcept { return diameter * length; }  ///< S [m^2]
  constexpr double reference_length() const noexcept { return diameter; }        ///< D [m]
};

/// Drag parameters of the cylinder vehicle with smoothing speed eps [m/s].
template <class S>
NormalDragParams<S> cylinder_drag_params(const CylinderVehicle& c = {}, S eps = S(0.01)) noexcept {
  NormalDragParams<S> p;
  p.density = S(c.air_density);
  p.viscosity = S(c.air_viscosity);
  p.reference_area = S(c.reference_area());
  p.reference_length = S(c.reference_length());
  p.smoothing_speed = eps;
  return p;
}

}  // namespace vtolkit::aero
