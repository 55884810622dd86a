// The float controllers of the firmware build (docs/firmware.md): every PVTOL cascade (five thrust
// laws x plain / saturated / dynamic virtual control) as SampledController, and the 6DOF cascade
// with the sphere attitude error as SampledCascade6, each a statically allocated instance behind
// three C functions with stable symbol names (the budget script finds update's call graph by name):
//   vtk_fw_configure_<name>(params)   build the controller from a parameter vector (layout below)
//   vtk_fw_reset_<name>(state)        reset its memory (PVTOL: for this CG state; 6DOF: clock 0)
//   vtk_fw_update_<name>(state, dt, out)   one sampled-data step, false if the command is unusable
// The same sources are compiled for the Cortex-M4F target and by the host compiler (host vs target).
#pragma once

#include <cstdint>

#include "vtolkit/control/dynamic_virtual_control.hpp"
#include "vtolkit/control/dynamic_virtual_control6.hpp"
#include "vtolkit/control/plain_virtual_control.hpp"
#include "vtolkit/control/sampled_cascade6.hpp"
#include "vtolkit/control/sampled_controller.hpp"
#include "vtolkit/control/saturated_virtual_control.hpp"
#include "vtolkit/control/thrust_law.hpp"
#include "vtolkit/control/virtual_control6.hpp"

namespace vtolkit::fw {

/// Words of a state in the command stream: PVTOL uses the first 6 (x vx y vy theta omega),
/// the 6DOF cascade all 13 (position, velocity, quaternion w x y z, body rate).
constexpr int kStateWords = 13;
constexpr int kParamWords = 24;
constexpr int kOutputWords = 4;  ///< PVTOL: u1, u2; 6DOF: thrust Tz, torque x y z

/// Parameter vector of a PVTOL controller (defaults of the library where a slot is NaN).
enum PvtolParam : int {
  p_c11, p_c12, p_c21, p_c22, p_d1, p_d2, p_gravity, p_epsilon, p_weight_ratio,
  p_saturation,  ///< 0 tanh, 1 algebraic, 2 arctan
  p_b0, p_c0, p_D1, p_D2, p_K,
};
/// Parameter vector of a 6DOF cascade controller.
enum Cascade6Param : int {
  q_c1h, q_c2h, q_c1v, q_c2v, q_d1, q_d2, q_gravity, q_mass, q_Ixx, q_Izz, q_eccentricity,
  q_weight_ratio, q_saturation, q_b0, q_c0, q_D1, q_D2, q_K, q_yaw_damping, q_ref_x, q_ref_y, q_ref_z,
};

using LawConventional = ConventionalThrustLaw<float>;
using LawModified = ModifiedThrustLaw<float>;
using LawModifiedNonneg = NonNegativeThrustLaw<float, ModifiedThrustLaw<float>>;
using LawWeighted = WeightedThrustLaw<float>;
using LawWeightedNonneg = NonNegativeThrustLaw<float, WeightedThrustLaw<float>>;

// X(name, law, virtual control): one list per translation unit, so the build can run in parallel.
#define VTOLKIT_FW_PVTOL_PLAIN(X)                                    \
  X(pvtol_conventional_plain, LawConventional, PlainVirtualControl<float>) \
  X(pvtol_modified_plain, LawModified, PlainVirtualControl<float>)         \
  X(pvtol_modified_nonneg_plain, LawModifiedNonneg, PlainVirtualControl<float>) \
  X(pvtol_weighted_plain, LawWeighted, PlainVirtualControl<float>)         \
  X(pvtol_weighted_nonneg_plain, LawWeightedNonneg, PlainVirtualControl<float>)
#define VTOLKIT_FW_PVTOL_SATURATED(X)                                        \
  X(pvtol_conventional_saturated, LawConventional, SaturatedVirtualControl<float>) \
  X(pvtol_modified_saturated, LawModified, SaturatedVirtualControl<float>)         \
  X(pvtol_modified_nonneg_saturated, LawModifiedNonneg, SaturatedVirtualControl<float>) \
  X(pvtol_weighted_saturated, LawWeighted, SaturatedVirtualControl<float>)         \
  X(pvtol_weighted_nonneg_saturated, LawWeightedNonneg, SaturatedVirtualControl<float>)
#define VTOLKIT_FW_PVTOL_DYNAMIC(X)                                      \
  X(pvtol_conventional_dynamic, LawConventional, DynamicVirtualControl<float>) \
  X(pvtol_modified_dynamic, LawModified, DynamicVirtualControl<float>)         \
  X(pvtol_modified_nonneg_dynamic, LawModifiedNonneg, DynamicVirtualControl<float>) \
  X(pvtol_weighted_dynamic, LawWeighted, DynamicVirtualControl<float>)         \
  X(pvtol_weighted_nonneg_dynamic, LawWeightedNonneg, DynamicVirtualControl<float>)
#define VTOLKIT_FW_CASCADE6(X)                                                    \
  X(cascade6_conventional_plain, LawConventional, PlainVirtualControl6<float>)         \
  X(cascade6_modified_plain, LawModified, PlainVirtualControl6<float>)                 \
  X(cascade6_modified_nonneg_plain, LawModifiedNonneg, PlainVirtualControl6<float>)    \
  X(cascade6_weighted_plain, LawWeighted, PlainVirtualControl6<float>)                 \
  X(cascade6_weighted_nonneg_plain, LawWeightedNonneg, PlainVirtualControl6<float>)    \
  X(cascade6_modified_nonneg_saturated, LawModifiedNonneg, SaturatedVirtualControl6<float>) \
  X(cascade6_modified_nonneg_dynamic, LawModifiedNonneg, DynamicVirtualControl6<float>)
#define VTOLKIT_FW_PVTOL(X) VTOLKIT_FW_PVTOL_PLAIN(X) VTOLKIT_FW_PVTOL_SATURATED(X) VTOLKIT_FW_PVTOL_DYNAMIC(X)
#define VTOLKIT_FW_ALL(X) VTOLKIT_FW_PVTOL(X) VTOLKIT_FW_CASCADE6(X)

enum ControllerId : std::int32_t {
#define VTOLKIT_FW_ENUM(name, law, vc) id_##name,
  VTOLKIT_FW_ALL(VTOLKIT_FW_ENUM)
#undef VTOLKIT_FW_ENUM
  controller_count
};

}  // namespace vtolkit::fw

extern "C" {
#define VTOLKIT_FW_DECLARE(name, law, vc)                                   \
  void vtk_fw_configure_##name(const float* params) noexcept;               \
  void vtk_fw_reset_##name(const float* state) noexcept;                    \
  bool vtk_fw_update_##name(const float* state, float dt, float* out) noexcept;
VTOLKIT_FW_ALL(VTOLKIT_FW_DECLARE)
#undef VTOLKIT_FW_DECLARE
}
