// The first-order normal-drag model of thesis section 2.4.4.2, eqs. (2.53)-(2.55):
//   CN(Re, alpha) = CN(Re, 0) cos^2 alpha                                            (2.55)
// (the printed "cos(v)^2" is cos^2 alpha), where CN(Re, 0) is the drag coefficient of the body
// with the flow normal to its axis. With alpha from (2.56) (alpha = 0 when v is normal to the body
// axis) that is *cross* flow, not the "axial flow" of the section 2.4.5 prose: for the cylinder it
// is the classic CD(Re) of a long cylinder in cross flow (cylinder_cross_flow_data.hpp).
//
// Substituted in (2.49)-(2.52) the model gives A = -1/2 rho S CN(Re, 0) |P v| P v with P the
// projection normal to the axis: Hoerner's cross-flow principle (the drag of the normal velocity
// component alone).
//
// CN(Re, 0) is tabulated and interpolated in x = ln Re by the C2 monotone quintic spline, so the
// model is C2 in Re > 0 and exactly follows the table's monotone stretches and extrema (drag crisis
// included) without overshoot; beyond the table it continues linearly in ln Re.
#pragma once

#include <cmath>

#include "vtolkit/aero/coefficient_jet.hpp"
#include "vtolkit/aero/cylinder_cross_flow_data.hpp"
#include "vtolkit/aero/monotone_quintic_spline.hpp"

namespace vtolkit::aero {

template <class S>
struct FirstOrderAeroModel {
  using Spline = MonotoneQuinticSpline<S, 64>;
  Spline cross_flow_cd;  ///< CN(Re, 0) against x = ln Re

  /// CN(Re, 0), the cross-flow coefficient at alpha = 0 (2.53). Re > 0.
  template <class T>
  T cross_flow(const T& re) const noexcept {
    using std::log;
    return cross_flow_cd(T(log(re)));
  }

  /// CN(Re, s) = CN(Re, 0) (1 - s^2), s = sin alpha (2.55). Any scalar type.
  template <class T>
  T normal(const T& re, const T& s) const noexcept {
    return cross_flow(re) * (T(1) - s * s);  // (2.55)
  }

  /// CN and its partials in (Re, s).
  CoefficientJet<S> normal_jet(S re, S s, JetOrder order = JetOrder::second) const noexcept {
    using std::log;
    const SplineJet<S> y = cross_flow_cd.jet(S(log(re)));
    CoefficientJet<S> k;  // K(Re) = CN(Re, 0); d/dRe = (1/Re) d/dx
    k.value = y.value;
    if (order != JetOrder::value) k.d_re = y.d1 / re;
    if (order == JetOrder::second) k.d_re_re = (y.d2 - y.d1) / (re * re);
    CoefficientJet<S> cn = times_cos_squared(k, s);  // (2.55)
    if (order == JetOrder::value) cn.d_re = cn.d_s = S(0);
    if (order != JetOrder::second) cn.d_re_re = cn.d_re_s = cn.d_s_s = S(0);
    return cn;
  }
};

/// The first-order model on a table of CN(Re, 0) at increasing Re > 0 (n <= 64 points).
/// Returns the spline status; on failure the model is empty.
template <class S>
typename FirstOrderAeroModel<S>::Spline::Status make_first_order_model(
    FirstOrderAeroModel<S>& model, const S* reynolds, const S* cd, int n) noexcept {
  using std::log;
  using Status = typename FirstOrderAeroModel<S>::Spline::Status;
  if (n > FirstOrderAeroModel<S>::Spline::max_knots) return Status::too_many_knots;
  S x[FirstOrderAeroModel<S>::Spline::max_knots];
  for (int i = 0; i < n; ++i) {
    if (!(reynolds[i] > S(0))) return Status::not_finite;
    x[i] = log(reynolds[i]);
  }
  return model.cross_flow_cd.fit(x, cd, n);
}

/// The cylinder of thesis section 2.4.5: first-order model on the cross-flow CD(Re) fit A
/// (default) or B of data/aero/cylinder_cross_flow_cd.csv.
template <class S>
FirstOrderAeroModel<S> cylinder_first_order_model(
    CylinderCrossFlowFit fit = CylinderCrossFlowFit::fit_a) noexcept {
  using Table = CylinderCrossFlowTable;
  S re[Table::size], cd[Table::size];
  for (int i = 0; i < Table::size; ++i) {
    re[i] = S(Table::reynolds[i]);
    cd[i] = S(Table::cd(fit)[i]);
  }
  FirstOrderAeroModel<S> m;
  make_first_order_model(m, re, cd, Table::size);
  return m;
}

}  // namespace vtolkit::aero
