// CD(Re) of a long circular cylinder in cross flow: the two public fits of
// data/aero/cylinder_cross_flow_cd.csv (provenance there; a unit test checks that this table and
// the CSV agree). Compiled in so that flight code needs no file system.
//   fit A: Sharpe, CylinderDragFits (data: Panton, Incompressible Flow) -- the default
//   fit B: Dusling, CrossFlowCylinder notes (data: Wieselsberger 1922, Tritton 1959, ...)
#pragma once

#include <array>

namespace vtolkit::aero {

enum class CylinderCrossFlowFit { fit_a, fit_b };

struct CylinderCrossFlowTable {
  static constexpr int size = 26;
  static constexpr std::array<double, size> reynolds = {
      1,   2,   5,   10,  20,  50,  100, 200, 500,   1e3, 2e3, 5e3, 1e4,
      2e4, 5e4, 1e5, 2e5, 3e5, 4e5, 5e5, 7e5, 1e6, 2e6, 3.5e6, 5e6, 1e7};
  static constexpr std::array<double, size> cd_fit_a = {
      11.835, 7.587, 4.377, 3.015, 2.186, 1.571, 1.319, 1.173, 1.077, 1.047, 1.039, 1.046, 1.061,
      1.079,  1.108, 1.131, 1.152, 1.007, 0.415, 0.280, 0.303, 0.356, 0.488, 0.626, 0.719, 0.816};
  static constexpr std::array<double, size> cd_fit_b = {
      11.903, 7.446, 4.200, 2.873, 2.090, 1.535, 1.329, 1.229, 1.114, 0.984, 0.910, 0.973, 1.088,
      1.180,  1.216, 1.211, 1.206, 0.872, 0.446, 0.317, 0.331, 0.347, 0.377, 0.401, 0.417, 0.447};

  static constexpr const std::array<double, size>& cd(CylinderCrossFlowFit fit) noexcept {
    return fit == CylinderCrossFlowFit::fit_a ? cd_fit_a : cd_fit_b;
  }
};

}  // namespace vtolkit::aero
