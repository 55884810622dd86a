// Definitions behind fw_controllers.hpp, included by the four controller translation units.
// Parameter slots that are NaN keep the library's default (e.g. the thesis constants of (4.44)).
#pragma once

#include <cmath>
#include <type_traits>

#include "fw_controllers.hpp"

namespace vtolkit::fw {

inline void set_if(float& field, const float* p, int i) noexcept {
  if (!std::isnan(p[i])) field = p[i];
}

inline SaturationKind saturation_of(float v) noexcept {
  return v == 1.0f ? SaturationKind::algebraic : v == 2.0f ? SaturationKind::arctan : SaturationKind::tanh;
}

template <class Law>
Law make_law(float rho) noexcept {
  if constexpr (std::is_same_v<Law, LawWeighted>) return LawWeighted{rho};
  else if constexpr (std::is_same_v<Law, LawWeightedNonneg>) return LawWeightedNonneg{LawWeighted{rho}};
  else return Law{};
}

template <class VC, class Law>
CascadeController<float, VC, Law> make_pvtol(const float* p) noexcept {
  CascadeController<float, VC, Law> k;
  k.virtual_control.gains = {p[p_c11], p[p_c12], p[p_c21], p[p_c22]};
  k.attitude.gains = {p[p_d1], p[p_d2]};
  k.gravity = p[p_gravity];
  k.epsilon = p[p_epsilon];
  k.thrust_law = make_law<Law>(std::isnan(p[p_weight_ratio]) ? 1.0f : p[p_weight_ratio]);
  if constexpr (std::is_same_v<VC, SaturatedVirtualControl<float>>) {
    if (!std::isnan(p[p_saturation])) k.virtual_control.saturation = saturation_of(p[p_saturation]);
    set_if(k.virtual_control.b0, p, p_b0);
  }
  if constexpr (std::is_same_v<VC, DynamicVirtualControl<float>>) {
    k.virtual_control.gravity = p[p_gravity];
    set_if(k.virtual_control.c0, p, p_c0);
    set_if(k.virtual_control.D1, p, p_D1);
    set_if(k.virtual_control.D2, p, p_D2);
    set_if(k.virtual_control.K, p, p_K);
  }
  return k;
}

template <class VC, class Law>
using Cascade6 = Cascade6Controller<float, VC, Law, SphereAttitudeBackstepping<float>>;

template <class VC, class Law>
Cascade6<VC, Law> make_cascade6(const float* p) noexcept {
  Cascade6<VC, Law> k;
  k.virtual_control.gains = {p[q_c1h], p[q_c2h], p[q_c1v], p[q_c2v]};
  k.attitude.d1 = p[q_d1];
  k.attitude.d2 = p[q_d2];
  k.vehicle.mass = p[q_mass];
  k.vehicle.gravity = p[q_gravity];
  k.vehicle.Ixx = p[q_Ixx];
  k.vehicle.Izz = p[q_Izz];
  k.vehicle.eccentricity = p[q_eccentricity];
  k.thrust_law = make_law<Law>(std::isnan(p[q_weight_ratio]) ? 1.0f : p[q_weight_ratio]);
  set_if(k.yaw_damping, p, q_yaw_damping);
  k.reference.kind = ReferenceKind::constant;
  k.reference.p0 = Vec3<float>(p[q_ref_x], p[q_ref_y], p[q_ref_z]);
  if constexpr (std::is_same_v<VC, SaturatedVirtualControl6<float>>) {
    if (!std::isnan(p[q_saturation])) k.virtual_control.saturation = saturation_of(p[q_saturation]);
    set_if(k.virtual_control.b0, p, q_b0);
  }
  if constexpr (std::is_same_v<VC, DynamicVirtualControl6<float>>) {
    k.virtual_control.gravity = p[q_gravity];
    set_if(k.virtual_control.c0, p, q_c0);
    set_if(k.virtual_control.D1, p, q_D1);
    set_if(k.virtual_control.D2, p, q_D2);
    set_if(k.virtual_control.K, p, q_K);
  }
  return k;
}

inline PvtolState<float> pvtol_state(const float* s) noexcept { return {s[0], s[1], s[2], s[3], s[4], s[5]}; }

inline RigidBodyState<float> rigid_body_state(const float* s) noexcept {
  RigidBodyState<float> r;
  r.position = Vec3<float>(s[0], s[1], s[2]);
  r.velocity = Vec3<float>(s[3], s[4], s[5]);
  r.attitude = Quaternion<float>{s[6], s[7], s[8], s[9]};
  r.body_rate = Vec3<float>(s[10], s[11], s[12]);
  return r;
}

template <class Sampled>
bool pvtol_update(Sampled& k, const float* s, float dt, float* out) noexcept {
  typename Sampled::Output o;
  const bool ok = static_cast<bool>(k.update(pvtol_state(s), dt, o));
  out[0] = o.u1;
  out[1] = o.u2;
  out[2] = 0.0f;
  out[3] = 0.0f;
  return ok;
}

template <class Sampled>
bool cascade6_update(Sampled& k, const float* s, float dt, float* out) noexcept {
  typename Sampled::Output o;
  const bool ok = static_cast<bool>(k.update(rigid_body_state(s), dt, o));
  out[0] = o.input.thrust;
  out[1] = o.input.torque.x();
  out[2] = o.input.torque.y();
  out[3] = o.input.torque.z();
  return ok;
}

}  // namespace vtolkit::fw

// One statically allocated controller (vtk_fw_instance_<name>, its RAM) and its three functions.
#define VTOLKIT_FW_DEFINE_PVTOL(name, law, vc)                                                    \
  namespace vtolkit::fw {                                                                         \
  SampledController<CascadeController<float, vc, law>> vtk_fw_instance_##name{                    \
      CascadeController<float, vc, law>{}};                                                        \
  }                                                                                               \
  extern "C" void vtk_fw_configure_##name(const float* p) noexcept {                              \
    using namespace vtolkit::fw;                                                                   \
    vtk_fw_instance_##name = decltype(vtk_fw_instance_##name)(make_pvtol<vc, law>(p));             \
  }                                                                                               \
  extern "C" void vtk_fw_reset_##name(const float* s) noexcept {                                  \
    vtolkit::fw::vtk_fw_instance_##name.reset(vtolkit::fw::pvtol_state(s));                         \
  }                                                                                               \
  extern "C" bool vtk_fw_update_##name(const float* s, float dt, float* out) noexcept {            \
    return vtolkit::fw::pvtol_update(vtolkit::fw::vtk_fw_instance_##name, s, dt, out);              \
  }

#define VTOLKIT_FW_DEFINE_CASCADE6(name, law, vc)                                                  \
  namespace vtolkit::fw {                                                                         \
  SampledCascade6<Cascade6<vc, law>> vtk_fw_instance_##name{Cascade6<vc, law>{}};                  \
  }                                                                                               \
  extern "C" void vtk_fw_configure_##name(const float* p) noexcept {                              \
    using namespace vtolkit::fw;                                                                   \
    vtk_fw_instance_##name = decltype(vtk_fw_instance_##name)(make_cascade6<vc, law>(p));          \
  }                                                                                               \
  extern "C" void vtk_fw_reset_##name(const float*) noexcept { vtolkit::fw::vtk_fw_instance_##name.reset(0.0f); } \
  extern "C" bool vtk_fw_update_##name(const float* s, float dt, float* out) noexcept {            \
    return vtolkit::fw::cascade6_update(vtolkit::fw::vtk_fw_instance_##name, s, dt, out);           \
  }
