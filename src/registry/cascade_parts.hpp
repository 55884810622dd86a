// The parts of the cascade registrations (cascade_registration.cpp: Chapters 3-5;
// aero_cascade_registration.cpp: Chapter 6) that both build from a scenario's parameters: the
// type lists the virtual control and attitude error are dispatched over (Boost.Mp11), the thrust
// law, the 6DOF reference and virtual control. One definition for both registrations.
#pragma once

#include <algorithm>
#include <cstddef>
#include <map>
#include <vector>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <boost/mp11/algorithm.hpp>
#include <boost/mp11/list.hpp>

#include "registry/parameters.hpp"
#include "registry/registry.hpp"
#include "scenario/scenario.hpp"
#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/any_virtual_control.hpp"
#include "vtolkit/control/attitude_backstepping6.hpp"
#include "vtolkit/control/dynamic_virtual_control6.hpp"
#include "vtolkit/control/reference_trajectory.hpp"
#include "vtolkit/control/virtual_control6.hpp"
#include "vtolkit/models/control_point.hpp"

namespace vtolkit::app::cascade_parts {

namespace mp = boost::mp11;

/// The scalar of a part template (PlainVirtualControl<float> -> float).
template <class P>
struct scalar_of;

template <template <class> class X, class T>
struct scalar_of<X<T>> {
  using type = T;
};

template <class P>
using scalar_of_t = typename scalar_of<P>::type;

template <class T>
using VirtualControls2 = mp::mp_list<PlainVirtualControl<T>, SaturatedVirtualControl<T>, DynamicVirtualControl<T>>;

template <class T>
using VirtualControls6 = mp::mp_list<PlainVirtualControl6<T>, SaturatedVirtualControl6<T>, DynamicVirtualControl6<T>>;

template <class T>
using Attitudes6 = mp::mp_list<EulerAttitudeBackstepping<T>, SphereAttitudeBackstepping<T>>;

/// The choices in the order of the type lists above.
inline constexpr const char* kVirtualControls[] = {"plain", "saturated", "dynamic"};
inline constexpr const char* kAttitudes[] = {"angles", "sphere"};

inline std::size_t index_of(const std::string& v, const char* const* names, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (v == names[i]) return i;
  throw std::invalid_argument("unknown choice " + v);
}

inline std::size_t virtual_index(const Scenario& s) { return index_of(s.controller.text("virtual_control"), kVirtualControls, 3); }

inline std::size_t attitude_index(const Scenario& s) { return index_of(s.controller.text("attitude_error"), kAttitudes, 2); }

inline double controller_gravity(const Scenario& s) { return s.controller.number("gravity"); }

template <class T>
AnyThrustLaw<T> make_thrust_law(const ControllerConfig& c) {
  AnyThrustLaw<T> t;
  WeightedThrustLaw<T> w;
  w.weight_ratio = T(c.number("weight_ratio"));
  const std::string& law = c.text("thrust_law");
  if (law == "conventional") t.law = ConventionalThrustLaw<T>{};
  else if (law == "modified") t.law = ModifiedThrustLaw<T>{};
  else if (law == "modified-nonnegative") t.law = NonNegativeThrustLaw<T, ModifiedThrustLaw<T>>{};
  else if (law == "weighted") t.law = w;
  else if (law == "weighted-nonnegative") t.law = NonNegativeThrustLaw<T, WeightedThrustLaw<T>>{w};
  else throw std::invalid_argument("unknown thrust law " + law);
  return t;
}

inline SaturationKind saturation_of(const std::string& s) {
  return s == "algebraic" ? SaturationKind::algebraic : s == "arctan" ? SaturationKind::arctan : SaturationKind::tanh;
}

inline RepulsionProfile repulsion_of(const std::string& s) {
  return s == "inverse" ? RepulsionProfile::inverse : RepulsionProfile::thesis;
}

template <class T>
ReferenceTrajectory<T> make_reference(const ControllerConfig& c) {
  ReferenceTrajectory<T> r;
  const std::string& kind = c.text("reference.type");
  r.kind = kind == "step"           ? ReferenceKind::step
           : kind == "helix"        ? ReferenceKind::helix
           : kind == "figure-eight" ? ReferenceKind::figure_eight
           : kind == "velocity"     ? ReferenceKind::velocity
           : kind == "speed-step"   ? ReferenceKind::speed_step
                                    : ReferenceKind::constant;
  auto v3 = [&](const std::string& k) {
    return Vec3<T>(T(c.number(k + ".x")), T(c.number(k + ".y")), T(c.number(k + ".z")));
  };
  r.p0 = v3("reference.position");
  r.p1 = v3("reference.to");
  r.t_step = T(c.number("reference.time"));
  r.centre = v3("reference.centre");
  r.radius = T(c.number("reference.radius"));
  r.rate = T(c.number("reference.rate"));
  r.phase = T(c.number("reference.phase"));
  r.climb = T(c.number("reference.climb"));
  r.v0 = v3("reference.velocity");
  r.v1 = v3("reference.velocity_to");
  r.ramp = T(c.number("reference.ramp"));
  return r;
}

/// The PVTOL virtual control of a scenario (Chapters 3-4).
template <class VC>
VC make_virtual2(const ControllerConfig& c, double gravity) {
  using T = scalar_of_t<VC>;
  const TranslationalGains<T> gains{T(c.number("gains.c11")), T(c.number("gains.c12")), T(c.number("gains.c21")),
                                    T(c.number("gains.c22"))};
  VC v;
  v.gains = gains;
  if constexpr (requires { v.b0; v.saturation; }) {
    v.b0 = T(c.number("b0"));
    v.saturation = saturation_of(c.text("saturation"));
  }
  if constexpr (requires { v.D1; }) {
    v.gravity = T(gravity);
    v.c0 = T(c.number("c0"));
    v.D1 = T(c.number("D1"));
    v.D2 = T(c.number("D2"));
    v.K = T(c.number("K"));
    v.repulsion = repulsion_of(c.text("repulsion"));
    const std::string& d = c.text("deflection");
    v.deflection = d == "none" ? DeflectionProfile::none : d == "thesis-raw" ? DeflectionProfile::thesis_raw
                                                                            : DeflectionProfile::thesis;
  }
  return v;
}

/// The PVTOL cascade's diagnostic columns (the cured parts add the uncured a_d, the dynamic part its
/// memory) and their values at one output (`p`: the control point of the controller's epsilon).
inline std::vector<std::string> columns2(const Scenario& s) {
  std::vector<std::string> cols = {"u1_bar", "k1", "k2", "k2_dot", "k2_ddot", "zeta1", "zeta2", "psi_norm", "ad_x", "ad_y"};
  const std::string& vc = s.controller.text("virtual_control");
  if (vc != "plain") cols.insert(cols.end(), {"ad_plain_x", "ad_plain_y"});
  if (vc == "dynamic") cols.insert(cols.end(), {"delta_x", "delta_y", "delta_dot_x", "delta_dot_y"});
  return cols;
}

/// The diagnostic row of a PVTOL cascade output: the uncured -C1 lambda - C2 sigma at the control
/// point `p` (cured parts) and the added dynamics' memory (dynamic part).
template <class VC, class Out, class Mem>
void diag2(std::vector<double>& row, const VC& vc, const Out& out, const Mem& mem, const ControlPointState<double>& p) {
  const auto& d = out.diag;
  const double v[] = {d.u1_bar, d.k1, d.k2, d.k2_dot, d.k2_ddot, d.zeta1, d.zeta2, d.psi_norm, d.a_d.x(), d.a_d.y()};
  row.insert(row.end(), std::begin(v), std::end(v));
  if constexpr (!std::is_same_v<VC, PlainVirtualControl<double>>) {
    const Vec2<double> a = vc.gains.apply(Vec2<double>(p.lambda_x, p.lambda_y), Vec2<double>(p.sigma_x, p.sigma_y));
    row.insert(row.end(), {a.x(), a.y()});
  }
  if constexpr (std::is_same_v<VC, DynamicVirtualControl<double>>) {
    const auto& m = mem.virtual_control;
    row.insert(row.end(), {m.delta.x(), m.delta.y(), m.delta_dot.x(), m.delta_dot.y()});
  }
}

inline std::vector<std::string> memory_names2(const Scenario& s) {
  std::vector<std::string> n = {"k2_ref"};
  if (s.controller.text("virtual_control") == "dynamic") n.insert(n.end(), {"delta_x", "delta_y", "delta_dot_x", "delta_dot_y"});
  return n;
}
template <class VC>
VC make_virtual6(const ControllerConfig& c, double gravity) {
  using T = scalar_of_t<VC>;
  VC v;
  v.gains.c1h = T(c.number("gains.c11"));
  v.gains.c2h = T(c.number("gains.c12"));
  v.gains.c1v = T(c.number("gains.c21"));
  v.gains.c2v = T(c.number("gains.c22"));
  if constexpr (std::is_same_v<VC, SaturatedVirtualControl6<T>>) {
    v.b0 = T(c.number("b0"));
    v.saturation = saturation_of(c.text("saturation"));
  }
  if constexpr (std::is_same_v<VC, DynamicVirtualControl6<T>>) {
    v.gravity = T(gravity);
    v.c0 = T(c.number("c0"));
    v.D1 = T(c.number("D1"));
    v.D2 = T(c.number("D2"));
    v.K = T(c.number("K"));
    v.repulsion = repulsion_of(c.text("repulsion"));
    v.deflect = c.text("deflection") != "none";
  }
  return v;
}



/// The keys of the 6DOF reference lambda_r(t) (ReferenceTrajectory, make_reference): shared by the
/// cascade registrations (the control point follows it) and the 6DOF baselines (the CG follows it).
inline std::vector<ParamSpec> reference_params() {
  using namespace param;
  return {choice("reference.type", "constant", {"constant", "step", "helix", "figure-eight", "velocity", "speed-step"},
                 "6DOF reference lambda_r(t) (cascade: of the control point; baselines: of the CG): "
                 "position | position, then `to` from `time` | centre + radius (cos, sin)(rate t + phase) "
                 "+ climb t Ez | the lemniscate of Gerono centre + radius (sin th, sin(2 th)/2) + climb t Ez, "
                 "th = rate t + phase | position + velocity t | velocity, then velocity_to from time + ramp, "
                 "a C^4 septic smoothstep in between (include/vtolkit/control/reference_trajectory.hpp)"),
          num("reference.position.x", "0", "m", "6DOF reference: constant / step-before x"),
          num("reference.position.y", "0", "m", "6DOF reference: constant / step-before y"),
          num("reference.position.z", "0", "m", "6DOF reference: constant / step-before z"),
          num("reference.to.x", "0", "m", "6DOF step reference: x from `time` on"),
          num("reference.to.y", "0", "m", "6DOF step reference: y from `time` on"),
          num("reference.to.z", "0", "m", "6DOF step reference: z from `time` on"),
          nonnegative("reference.time", "1.0", "s", "6DOF step reference: step time"),
          num("reference.centre.x", "0", "m", "6DOF helix: centre x"),
          num("reference.centre.y", "0", "m", "6DOF helix: centre y"),
          num("reference.centre.z", "0", "m", "6DOF helix: centre z at t = 0"),
          nonnegative("reference.radius", "1.0", "m", "6DOF helix: radius"),
          num("reference.rate", "0.5", "rad/s", "6DOF helix: angular rate"),
          num("reference.phase", "0", "rad", "6DOF helix: phase at t = 0"),
          num("reference.climb", "0", "m/s", "6DOF helix, figure-eight: vertical speed (0 = level)"),
          num("reference.velocity.x", "0", "m/s", "6DOF velocity / speed-step (before `time`) reference: x"),
          num("reference.velocity.y", "0", "m/s", "6DOF velocity / speed-step (before `time`) reference: y"),
          num("reference.velocity.z", "0", "m/s", "6DOF velocity / speed-step (before `time`) reference: z"),
          num("reference.velocity_to.x", "0", "m/s", "6DOF speed-step: x velocity from time + ramp on"),
          num("reference.velocity_to.y", "0", "m/s", "6DOF speed-step: y velocity from time + ramp on"),
          num("reference.velocity_to.z", "0", "m/s", "6DOF speed-step: z velocity from time + ramp on"),
          num("reference.ramp", "2.0", "s", "6DOF speed-step: duration of the velocity change", 0.0, true)};
}

/// Refuses a reference key that the chosen reference.type does not read.
inline void check_reference_keys(const ControllerConfig& c, const std::vector<std::string>& given, const FailAt& fail) {
  const std::vector<std::string> position = {"reference.position.x", "reference.position.y", "reference.position.z"};
  const std::vector<std::string> curve = {"reference.centre.x", "reference.centre.y", "reference.centre.z",
                                          "reference.radius",   "reference.rate",     "reference.phase",
                                          "reference.climb"};
  const std::vector<std::string> velocity = {"reference.velocity.x", "reference.velocity.y", "reference.velocity.z"};
  auto cat = [](std::vector<std::vector<std::string>> parts) {
    std::vector<std::string> all;
    for (auto& p : parts) all.insert(all.end(), p.begin(), p.end());
    return all;
  };
  // the reference keys each reference.type reads; any other reference.* key given is an error
  const std::map<std::string, std::vector<std::string>> reads = {
      {"constant", position},
      {"step", cat({position, {"reference.to.x", "reference.to.y", "reference.to.z", "reference.time"}})},
      {"helix", curve},
      {"figure-eight", curve},
      {"velocity", cat({position, velocity})},
      {"speed-step", cat({position, velocity,
                          {"reference.velocity_to.x", "reference.velocity_to.y", "reference.velocity_to.z",
                           "reference.time", "reference.ramp"}})}};
  const std::string& kind = c.text("reference.type");
  const std::vector<std::string>& applies = reads.at(kind);
  for (const auto& k : given)
    if (k.rfind("reference.", 0) == 0 && k != "reference.type" &&
        std::find(applies.begin(), applies.end(), k) == applies.end())
      fail(k, "does not apply to reference.type " + kind);
}

}  // namespace vtolkit::app::cascade_parts
