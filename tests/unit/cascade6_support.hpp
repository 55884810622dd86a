// Test scaffolding for the 6DOF cascade of Chapter 5: a factory over every virtual control x
// attitude error (x thrust law, from test_support.hpp), vehicle constants and closed-loop helpers.
#pragma once

#include <cmath>
#include <string>

#include "test_support.hpp"
#include "vtolkit/control/cascade6_controller.hpp"
#include "vtolkit/control/dynamic_virtual_control6.hpp"
#include "vtolkit/sim/closed_loop.hpp"

namespace vtolkit::test {

/// A small ducted-fan vehicle (SI): c = Ixx/(m l) = 0.2 m.
struct Vehicle6 {
  double mass = 1.0, gravity = 9.81, Ixx = 0.02, Izz = 0.01, l = 0.1;
  SymmetricVtolParams<double> params() const {
    SymmetricVtolParams<double> p;
    p.mass = mass;
    p.gravity = gravity;
    p.Ixx = Ixx;
    p.Izz = Izz;
    p.eccentricity = l;
    return p;
  }
};

template <class VC, class Att>
using Controller6 = Cascade6Controller<double, VC, AnyThrustLaw<double>, Att>;
template <class VC, class Att>
using Loop6 = Vtol6ClosedLoop<Controller6<VC, Att>>;

/// The three virtual controls: plain, saturated (tanh, b0), added dynamics (thesis constants).
/// `deflect` = false gives the purely radial added dynamics (comparable with the PVTOL's
/// DeflectionProfile::none).
template <class VC>
VC make_virtual6(double gravity, double b0, bool deflect = true) {
  VC v;
  if constexpr (requires { v.b0; }) v.b0 = b0;
  if constexpr (requires { v.deflect; }) {
    v.gravity = gravity;
    v.deflect = deflect;
  }
  return v;
}

template <class VC, class Att>
Loop6<VC, Att> make_loop6(const LawSpec& law, const Vehicle6& veh = {}, double b0 = -1, bool deflect = true) {
  Loop6<VC, Att> loop;
  loop.plant.params = general_params(veh.params());
  auto& k = loop.controller;
  k.vehicle = veh.params();
  k.thrust_law = make_law<double>(law);
  k.virtual_control = make_virtual6<VC>(veh.gravity, b0 > 0 ? b0 : 0.5 * veh.gravity, deflect);
  k.yaw_damping = 0.02;
  return loop;
}

inline const char* virtual6_name(int i) { return i == 0 ? "plain" : i == 1 ? "saturated" : "dynamic"; }
inline const char* attitude6_name(int i) { return i == 0 ? "angles" : "sphere"; }

/// Call f.template operator()<VC, Att>(vc_index, att_index) for every combination.
template <class F>
void for_each_cascade6(F&& f) {
  f.template operator()<PlainVirtualControl6<double>, EulerAttitudeBackstepping<double>>(0, 0);
  f.template operator()<PlainVirtualControl6<double>, SphereAttitudeBackstepping<double>>(0, 1);
  f.template operator()<SaturatedVirtualControl6<double>, EulerAttitudeBackstepping<double>>(1, 0);
  f.template operator()<SaturatedVirtualControl6<double>, SphereAttitudeBackstepping<double>>(1, 1);
  f.template operator()<DynamicVirtualControl6<double>, EulerAttitudeBackstepping<double>>(2, 0);
  f.template operator()<DynamicVirtualControl6<double>, SphereAttitudeBackstepping<double>>(2, 1);
}

/// A CG state from control-point position/velocity, roll/pitch/yaw and body rate.
inline RigidBodyState<double> state6(const Vec3<double>& lambda, const Vec3<double>& sigma, double roll, double pitch,
                                     double yaw, const Vec3<double>& w, double c) {
  const Quaternion<double> q = quaternion_from_euler(EulerAngles<double>{roll, pitch, yaw});
  return cg_from_control_point(ControlPoint6<double>{lambda, sigma}, q, w, c);
}

}  // namespace vtolkit::test
