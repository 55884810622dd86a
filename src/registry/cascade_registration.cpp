// Registration of the cascade (Chapters 3-5): the PVTOL cascade of Chapters 3-4 and the 6DOF
// cascade of Chapter 5 on the symmetric vehicle, the same pipeline (virtual control -> inversion
// -> thrust law -> attitude backstepping) with the same keys. The virtual control (and in 6DOF the
// attitude error) is dispatched statically once per run, over type lists (Boost.Mp11), so the
// closed loop's right-hand side has no per-stage dispatch for it; only the thrust law is a runtime
// variant (AnyThrustLaw).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include <boost/mp11/algorithm.hpp>
#include <boost/mp11/list.hpp>

#include "registry/cascade_parts.hpp"
#include "registry/cascade_registration.hpp"
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/any_virtual_control.hpp"
#include "vtolkit/control/cascade6_controller.hpp"
#include "vtolkit/control/cascade_controller.hpp"
#include "vtolkit/control/dynamic_virtual_control6.hpp"

namespace vtolkit::app {
namespace {

namespace mp = boost::mp11;
using namespace cascade_parts;

using namespace param;
const std::vector<std::string> k6dof = {"symmetric-vtol"};
const std::vector<std::string> k2d = {"pvtol"};

// ---- PVTOL (Chapters 3-4) --------------------------------------------------------------------

template <class VC>
CascadeController<scalar_of_t<VC>, VC, AnyThrustLaw<scalar_of_t<VC>>> make_cascade2(const Scenario& s) {
  using T = scalar_of_t<VC>;
  const ControllerConfig& c = s.controller;
  CascadeController<T, VC, AnyThrustLaw<T>> k;
  k.virtual_control = make_virtual2<VC>(c, controller_gravity(s));
  k.thrust_law = make_thrust_law<T>(c);
  k.attitude.gains = {T(c.number("gains.d1")), T(c.number("gains.d2"))};
  k.gravity = T(controller_gravity(s));
  k.epsilon = T(c.number("epsilon"));
  return k;
}

std::vector<std::string> memory_names6(const Scenario& s) {
  if (s.controller.text("virtual_control") != "dynamic") return {};
  return {"delta_x", "delta_y", "delta_z", "delta_dot_x", "delta_dot_y", "delta_dot_z"};
}

RunResult run2(const Scenario& s, bool record, const RowSink* sink) {
  return mp::mp_with_index<3>(virtual_index(s), [&](auto i) {
    using VC = mp::mp_at_c<VirtualControls2<double>, i>;
    const auto k = make_cascade2<VC>(s);
    return run_closed_loop<PvtolAppPlant>(s, k, record, [](std::vector<double>& row, double, const auto& loop,
                                                            const auto& xs, const auto& out) {
      diag2(row, loop.controller.virtual_control, out, loop.memory(xs), loop.plant.control_point(loop.kinematics(xs)));
    }, sink);
  });
}

std::unique_ptr<ControllerInstance> make2(const Scenario& s) {
  return mp::mp_with_index<3>(virtual_index(s), [&](auto i) {
    using VC = mp::mp_at_c<VirtualControls2<double>, i>;
    using VCf = mp::mp_at_c<VirtualControls2<float>, i>;
    const auto k = make_cascade2<VC>(s);
    return make_instance<PvtolAppPlant>(s, k, make_cascade2<VCf>(s), columns2(s),
                                        [k](const auto& out, const auto& mem, const PvtolKinematics<double>& kin) {
                                          std::vector<double> row;
                                          // ad_plain at the control point of the controller's epsilon
                                          diag2(row, k.virtual_control, out, mem,
                                                to_control_point(kin.cg, k.epsilon, kin.c, kin.s));
                                          return row;
                                        },
                                        memory_names2(s));
  });
}

// ---- 6DOF (Chapter 5) ------------------------------------------------------------------------


/// The controller of a 6DOF cascade scenario (the model's parameters: exact knowledge).
template <class VC, class Att>
auto make_cascade6(const Scenario& s) {
  using T = scalar_of_t<VC>;
  const ControllerConfig& cc = s.controller;
  const RigidBodyModelConfig& rb = *s.model.rigid_body;
  Cascade6Controller<T, VC, AnyThrustLaw<T>, Att> k;
  const double g = controller_gravity(s);
  k.vehicle.mass = T(rb.mass);
  k.vehicle.gravity = T(g);
  k.vehicle.Ixx = T(rb.Ixx);
  k.vehicle.Izz = T(rb.Izz);
  k.vehicle.eccentricity = T(rb.eccentricity);
  k.virtual_control = make_virtual6<VC>(cc, g);
  k.thrust_law = make_thrust_law<T>(cc);
  k.attitude.d1 = T(cc.number("gains.d1"));
  k.attitude.d2 = T(cc.number("gains.d2"));
  k.yaw_damping = T(cc.number("yaw_damping"));
  k.reference = make_reference<T>(cc);
  return k;
}

std::vector<std::string> columns6(const Scenario& s) {
  std::vector<std::string> cols = {"T_bar_cmd", "k1",       "r3d_x", "r3d_y", "r3d_z",   "ad_x", "ad_y",
                                   "ad_z",      "psi_norm", "error_angle", "zeta1", "zeta2", "lyapunov"};
  if (s.controller.text("virtual_control") == "dynamic")
    cols.insert(cols.end(), {"delta_x", "delta_y", "delta_z", "delta_dot_x", "delta_dot_y", "delta_dot_z"});
  return cols;
}

template <class VC, class Out, class Mem>
void diag6(std::vector<double>& row, const Out& out, const Mem& mem) {
  const auto& d = out.diag;
  const double v[] = {d.T_bar,     d.k1,       d.r3d.x(), d.r3d.y(), d.r3d.z(), d.a_d.x(), d.a_d.y(),
                      d.a_d.z(),   d.psi_norm, d.attitude.error_angle, d.attitude.zeta1, d.attitude.zeta2,
                      d.attitude.lyapunov};
  row.insert(row.end(), std::begin(v), std::end(v));
  if constexpr (std::is_same_v<VC, DynamicVirtualControl6<double>>) {
    const auto& vm = mem.template get<0>();  // the virtual control's part of the memory
    for (int i = 0; i < 3; ++i) row.push_back(vm.delta[i]);
    for (int i = 0; i < 3; ++i) row.push_back(vm.delta_dot[i]);
  }
}

template <class F>
auto with_cascade6_types(const Scenario& s, F&& f) {
  return mp::mp_with_index<3>(virtual_index(s), [&](auto i) {
    return mp::mp_with_index<2>(attitude_index(s), [&](auto j) {
      return f(mp::mp_list<mp::mp_at_c<VirtualControls6<double>, i>, mp::mp_at_c<Attitudes6<double>, j>,
                           mp::mp_at_c<VirtualControls6<float>, i>, mp::mp_at_c<Attitudes6<float>, j>>{});
    });
  });
}

RunResult run6(const Scenario& s, bool record, const RowSink* sink) {
  return with_cascade6_types(s, [&](auto types) {
    using Types = decltype(types);
    using VC = mp::mp_at_c<Types, 0>;
    using Att = mp::mp_at_c<Types, 1>;
    return run_closed_loop<RigidBodyAppPlant>(s, make_cascade6<VC, Att>(s), record,
                                              [](std::vector<double>& row, double, const auto& loop, const auto& xs,
                                                 const auto& out) { diag6<VC>(row, out, loop.memory(xs)); },
                                              sink);
  });
}

std::unique_ptr<ControllerInstance> make6(const Scenario& s) {
  return with_cascade6_types(s, [&](auto types) {
    using Types = decltype(types);
    using VC = mp::mp_at_c<Types, 0>;
    using Att = mp::mp_at_c<Types, 1>;
    using VCf = mp::mp_at_c<Types, 2>;
    using Attf = mp::mp_at_c<Types, 3>;
    return make_instance<RigidBodyAppPlant>(s, make_cascade6<VC, Att>(s), make_cascade6<VCf, Attf>(s), columns6(s),
                                            [](const auto& out, const auto& mem, const auto&) {
                                              std::vector<double> row;
                                              diag6<VC>(row, out, mem);
                                              return row;
                                            },
                                            memory_names6(s));
  });
}

void finalize(Scenario& sc, const std::vector<std::string>& given, const FailAt& fail) {
  auto has = [&](const std::string& k) { return std::find(given.begin(), given.end(), k) != given.end(); };
  ControllerConfig& c = sc.controller;
  const double g = c.number("gravity");
  if (!has("b0")) c.values["b0"].number = 0.5 * g;  // b0 = g/2 (the thesis's 0.5 at g = 1)
  if (!(c.number("b0") < g))
    fail("b0", "expected a number < g = " + std::to_string(g) + " (0 < b0 < g keeps a_d off the singular point)");
  if (!is_rigid_body_model(sc.model.type)) return;
  if (c.text("deflection") == "thesis-raw")
    fail("deflection", "thesis-raw is the 2D law (4.45); the 3D h2 is continuous: expected one of: thesis, none");
  cascade_parts::check_reference_keys(c, given, fail);
}

}  // namespace

PvtolCascade make_pvtol_cascade(const Scenario& s) {
  if (s.controller.type != "cascade" || s.model.type != "pvtol")
    throw std::invalid_argument("not a PVTOL cascade scenario (controller.type cascade on model.type pvtol)");
  PvtolCascade k;
  mp::mp_with_index<3>(virtual_index(s), [&](auto i) {
    using VC = mp::mp_at_c<VirtualControls2<double>, i>;
    const auto typed = make_cascade2<VC>(s);
    k.virtual_control.part = typed.virtual_control;
    k.thrust_law = typed.thrust_law;
    k.attitude = typed.attitude;
    k.gravity = typed.gravity;
    k.epsilon = typed.epsilon;
  });
  return k;
}

ControllerEntry cascade_entry() {
  ControllerEntry e;
  e.name = "cascade";
  e.summary =
      "Cascade: virtual control -> inversion (k1, k2) -> thrust law -> roll backstepping. "
      "6DOF (symmetric-vtol, Chapter 5): inversion to thrust and thrust direction r3d, attitude "
      "backstepping of r3 (angles or sphere), tau_z = -k wz; horizontal axes take the c11/c12 "
      "gains, the vertical axis c21/c22; b0 defaults to g/2.";
  e.thesis =
      "Ch. 3 (3.17)-(3.37), (3.56), (3.62), (3.69)-(3.70); Ch. 4 (4.2), (4.14)-(4.17), (4.18)-(4.24), "
      "(4.44)-(4.45); Ch. 5 (derived: docs/chapter5.md, docs/derivations.md#chapter5)";
  e.plants = {"pvtol", "symmetric-vtol"};
  e.params = {
choice("thrust_law", "modified-nonnegative",
               {"conventional", "modified", "modified-nonnegative", "weighted",
                "weighted-nonnegative"},
               "u1 law: k1 (3.23) | k1 cos zeta1 (3.56) | max(0, k1 cos zeta1) (3.62) | "
               "min |W psi| (3.69) | its non-negative clamp"),
        nonnegative("weight_ratio", "1.0", "-",
                    "wx^2/wy^2 of the weighted law (3.66); 0 = vertical linearisation (3.70)"),
        choice("virtual_control", "plain", {"plain", "saturated", "dynamic"},
               "a_d: -C1 lambda - C2 sigma (4.2, controller A) | [a_dx, b0 phi(a_dy)] (4.14, "
               "controller B) | a_d + delta with added dynamics (4.18-4.23, controller C)"),
        num("b0", "g/2", "m/s^2", "saturated: vertical bound of a_d, 0 < b0 < g (4.14)", 0.0, true),
        choice("saturation", "tanh", {"tanh", "algebraic", "arctan"},
               "saturated: phi = tanh s | s/sqrt(1+s^2) | (2/pi) atan(pi s/2)"),
        num("c0", "0.8", "-", "dynamic: radius of the active region |a_d - g| < c0 g, 0 < c0 < 1",
            0.0, true, 1.0),
        positive("D1", "100", "1/s^2", "dynamic: delta stiffness (4.22)"),
        positive("D2", "20", "1/s", "dynamic: delta damping (4.22)"),
        nonnegative("K", "50", "-", "dynamic: deflection gain of h2 (4.45)"),
        choice("repulsion", "thesis", {"thesis", "inverse"},
               "dynamic: f(s) = 1/s + s/(c0 g)^2 - 2/(c0 g) (4.44) | 1/s - 1/(c0 g)"),
        choice("deflection", "thesis", {"thesis", "thesis-raw", "none"},
               "dynamic: h2 of (4.45), sliding (Filippov) where its switching surface attracts | "
               "(4.45) with the literal sign() (chatters there) | h2 = 0 (radial repulsion only)"),
        positive("gains.c11", "1.0", "1/s^2", "horizontal position gain (3.17)"),
        positive("gains.c12", "2.0", "1/s", "horizontal velocity gain (3.17)"),
        positive("gains.c21", "1.0", "1/s^2", "vertical position gain (3.17)"),
        positive("gains.c22", "2.0", "1/s", "vertical velocity gain (3.17)"),
        positive("gains.d1", "1.0", "1/s^2", "roll-error stiffness (3.25)"),
        positive("gains.d2", "2.0", "1/s", "roll-error damping (3.25)"),
        only_for(nonnegative("epsilon", "model.epsilon", "m",
                    "coupling assumed by the controller (model mismatch studies; PVTOL only)"), k2d),
        positive("gravity", "model.gravity", "m/s^2", "g assumed by the controller"),
        only_for(choice("attitude_error", "sphere", {"angles", "sphere"},
               "6DOF: roll/pitch errors with exact linear dynamics (singular at pitch +-pi/2) | "
               "geometric error on S^2, V' = -d2 |e_w|^2 (docs/chapter5.md)"), k6dof),
        only_for(nonnegative("yaw_damping", "0.02", "N m s", "6DOF: k of tau_z = -k wz (2.45)"), k6dof)};
  for (ParamSpec& p : cascade_parts::reference_params()) e.params.push_back(only_for(std::move(p), k6dof));

  e.finalize = finalize;
  e.diagnostic_columns = [](const Scenario& s) { return is_rigid_body_model(s.model.type) ? columns6(s) : columns2(s); };
  e.run = [](const Scenario& s, bool record, const RowSink* sink) {
    return is_rigid_body_model(s.model.type) ? run6(s, record, sink) : run2(s, record, sink);
  };
  e.make = [](const Scenario& s) { return is_rigid_body_model(s.model.type) ? make6(s) : make2(s); };
  return e;
}

}  // namespace vtolkit::app
