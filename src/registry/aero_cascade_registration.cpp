// Registration of the aero-aware 6DOF cascade (Chapter 6: include/vtolkit/control/aero_cascade6_controller.hpp,
// docs/chapter6.md) on the symmetric vehicle: the Chapter 5 cascade's keys and checks (taken from the
// cascade's own entry, so the two cannot drift apart), plus the inversion through the drag model.
// The controller's drag model is the plant's model.aero (exact knowledge) unless aero_model: none,
// which gives the drag-free cascade exactly. As in cascade_registration.cpp the virtual control and
// the attitude error are dispatched statically once per run (Boost.Mp11), the thrust law at run time.
#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

#include <boost/mp11/algorithm.hpp>
#include <boost/mp11/list.hpp>

#include "aero/aero_config.hpp"
#include "aero/aero_model_file.hpp"
#include "registry/cascade_parts.hpp"
#include "registry/controller_aero.hpp"
#include "registry/registry.hpp"
#include "registry/run_loop.hpp"
#include "vtolkit/control/aero_cascade6_controller.hpp"
#include "vtolkit/control/any_thrust_law.hpp"
#include "vtolkit/control/dynamic_virtual_control6.hpp"

namespace vtolkit::app {

ControllerEntry cascade_entry();  // cascade_registration.cpp: the cascade's keys and checks
// aero_cascade_pvtol_registration.cpp: the planar vehicle
std::vector<std::string> aero_cascade_pvtol_columns(const Scenario& s);
RunResult run_aero_cascade_pvtol(const Scenario& s, bool record, const RowSink* sink);
std::unique_ptr<ControllerInstance> make_aero_cascade_pvtol(const Scenario& s);
std::vector<ParamSpec> aero_cascade_pvtol_params();
void aero_cascade_pvtol_finalize(Scenario& sc, const std::vector<std::string>& given, const FailAt& fail);

namespace {

namespace mp = boost::mp11;
using namespace cascade_parts;
using namespace param;


/// The controller of an aero-cascade scenario: the model's vehicle and (by default) its drag model.
template <class VC, class Att>
auto make_aero_cascade(const Scenario& s) {
  using T = scalar_of_t<VC>;
  using Coefficient = AeroCoefficientOf<T>;
  const ControllerConfig& cc = s.controller;
  const RigidBodyModelConfig& rb = *s.model.rigid_body;
  AeroCascade6Controller<T, VC, AnyThrustLaw<T>, Att, Coefficient> k;
  const double g = cc.number("gravity");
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
  set_controller_aero<T>(s, k.aero, k.wind);  // the plant's model.aero, aero_model*
  k.method = cc.text("inversion") == "approximate" ? AeroInversionMethod::approximate : AeroInversionMethod::numerical;
  k.passes = int(cc.number("passes"));
  k.newton.max_iterations = int(cc.number("max_iterations"));
  k.newton.gravity = T(g);
  return k;
}

std::vector<std::string> columns(const Scenario& s) {
  std::vector<std::string> cols = {"T_bar_cmd", "k1",       "r3d_x",       "r3d_y",  "r3d_z",  "ad_x",     "ad_y",
                                   "ad_z",      "psi_norm", "error_angle", "zeta1",  "zeta2",  "lyapunov",
                                   "inversion_converged", "inversion_iterations", "inversion_residual",
                                   "model_drag_x", "model_drag_y", "model_drag_z"};
  if (s.controller.text("virtual_control") == "dynamic")
    cols.insert(cols.end(), {"delta_x", "delta_y", "delta_z", "delta_dot_x", "delta_dot_y", "delta_dot_z"});
  return cols;
}

std::vector<std::string> memory_names(const Scenario& s) {
  if (s.controller.text("virtual_control") != "dynamic") return {};
  return {"delta_x", "delta_y", "delta_z", "delta_dot_x", "delta_dot_y", "delta_dot_z"};
}

template <class VC, class Out, class Mem>
void diagnostics(std::vector<double>& row, const Out& out, const Mem& mem) {
  const auto& d = out.diag;
  const double v[] = {d.T_bar,     d.k1,       d.r3d.x(), d.r3d.y(), d.r3d.z(), d.a_d.x(), d.a_d.y(),
                      d.a_d.z(),   d.psi_norm, d.attitude.error_angle, d.attitude.zeta1, d.attitude.zeta2,
                      d.attitude.lyapunov,
                      out.inversion_status == AeroInversionStatus::converged ? 1.0 : 0.0,
                      double(out.inversion_iterations), out.inversion_residual,
                      out.drag.x(), out.drag.y(), out.drag.z()};
  row.insert(row.end(), std::begin(v), std::end(v));
  if constexpr (std::is_same_v<VC, DynamicVirtualControl6<double>>) {
    const auto& vm = mem.template get<0>();  // the virtual control's part of the memory
    for (int i = 0; i < 3; ++i) row.push_back(vm.delta[i]);
    for (int i = 0; i < 3; ++i) row.push_back(vm.delta_dot[i]);
  }
}

template <class F>
auto with_types(const Scenario& s, F&& f) {
  const std::size_t vc = index_of(s.controller.text("virtual_control"), kVirtualControls, 3);
  const std::size_t att = index_of(s.controller.text("attitude_error"), kAttitudes, 2);
  return mp::mp_with_index<3>(vc, [&](auto i) {
    return mp::mp_with_index<2>(att, [&](auto j) {
      return f(mp::mp_list<mp::mp_at_c<VirtualControls6<double>, i>, mp::mp_at_c<Attitudes6<double>, j>,
                           mp::mp_at_c<VirtualControls6<float>, i>, mp::mp_at_c<Attitudes6<float>, j>>{});
    });
  });
}

RunResult run(const Scenario& s, bool record, const RowSink* sink) {
  return with_types(s, [&](auto types) {
    using Types = decltype(types);
    using VC = mp::mp_at_c<Types, 0>;
    using Att = mp::mp_at_c<Types, 1>;
    return run_closed_loop<RigidBodyAppPlant>(s, make_aero_cascade<VC, Att>(s), record,
                                              [](std::vector<double>& row, double, const auto& loop, const auto& xs,
                                                 const auto& out) { diagnostics<VC>(row, out, loop.memory(xs)); },
                                              sink);
  });
}

std::unique_ptr<ControllerInstance> make(const Scenario& s) {
  return with_types(s, [&](auto types) {
    using Types = decltype(types);
    using VC = mp::mp_at_c<Types, 0>;
    using Att = mp::mp_at_c<Types, 1>;
    using VCf = mp::mp_at_c<Types, 2>;
    using Attf = mp::mp_at_c<Types, 3>;
    return make_instance<RigidBodyAppPlant>(s, make_aero_cascade<VC, Att>(s), make_aero_cascade<VCf, Attf>(s),
                                            columns(s),
                                            [](const auto& out, const auto& mem, const auto&) {
                                              std::vector<double> row;
                                              diagnostics<VC>(row, out, mem);
                                              return row;
                                            },
                                            memory_names(s));
  });
}

ParamSpec integer(ParamSpec p) {
  p.kind = ParamKind::integer;
  return p;
}

}  // namespace

ControllerEntry aero_cascade_entry() {
  const ControllerEntry cascade = cascade_entry();
  ControllerEntry e;
  e.name = "aero-cascade";
  e.summary =
      "The cascade (every key of controller.type cascade; the PVTOL's of Chapters 3-4 on pvtol, the 6DOF "
      "one of Chapter 5 on symmetric-vtol) with the "
      "normal drag in the outer loop (Chapter 6): the closed-loop acceleration and its rate include "
      "the modelled drag A(v - wind, r3), and the inversion solves k r3d + A(v, r3d)/m = F for the "
      "thrust direction, numerically (Newton, implicit-function rates) or approximately (fixed-point "
      "passes). The drag model is the plant's model.aero; with model.aero.type none (or aero_model: "
      "none) it is the drag-free cascade exactly. On pvtol also velocity tracking (tracking: velocity).";
  e.thesis = "Ch. 6 (section 1.1: numerical vs approximate inverse; derived: docs/chapter6.md), on Ch. 5";
  e.plants = {"pvtol", "symmetric-vtol"};
  e.params = cascade.params;  // with their plants (the PVTOL's epsilon, the 6DOF reference and attitude error)
  e.params.push_back(choice("inversion", "numerical", {"numerical", "approximate"},
                            "the thrust-direction inverse with the drag: Newton on the root of (6.4), "
                            "safeguarded by bisection (docs/chapter6.md section 5) | fixed-point passes "
                            "(section 4)"));
  e.params.push_back(integer(num("passes", "2", "-", "approximate: fixed-point passes (1-20)", 1.0, false, 20.0)));
  e.params.push_back(integer(num("max_iterations", "30", "-",
                                 "numerical: Newton iterations before the fallback (1-200)", 1.0, false, 200.0)));
  e.params.push_back(choice("aero_model", "plant", {"plant", "none"},
                            "the drag model the controller inverts: the plant's model.aero (exact "
                            "knowledge) | none (the drag-free cascade)"));
  for (const ParamSpec& p : aero_cascade_pvtol_params()) e.params.push_back(p);
  e.params.push_back(num("aero_model_scale", "1", "-",
                          "factor on the controller's normal-force coefficient CN against the plant's "
                          "(1: exact knowledge; 0.8, 1.2: model mismatch)", 0.0, false, 10.0));
  e.params.push_back(text("aero_model_file",
                           "an RBF model file (`vtolkit aero fit -o`; relative to the scenario file) whose "
                           "CN the controller inverts instead of the plant's model.aero coefficient (model "
                           "mismatch; needs model.aero); empty: the plant's"));
  e.finalize = [cascade_finalize = cascade.finalize](Scenario& sc, const std::vector<std::string>& given,
                                                     const FailAt& fail) {
    cascade_finalize(sc, given, fail);  // b0 < g, the 3D deflection, the reference keys
    if (sc.model.type == "pvtol") aero_cascade_pvtol_finalize(sc, given, fail);
    check_controller_aero_keys(sc, given, fail);
  };
  e.diagnostic_columns = [](const Scenario& s) { return s.model.type == "pvtol" ? aero_cascade_pvtol_columns(s) : columns(s); };
  using Reduce = RunQuantitySpec::Reduce;
  e.run_quantities = {
      {"inversion_iterations_mean", "-",
       "mean over the sampled rows of the inversion's iterations (numerical: Newton iterates incl. the "
       "accepting one; approximate: the passes; 0 without a drag model)",
       "inversion_iterations", Reduce::mean},
      {"inversion_iterations_max", "-", "max over the sampled rows of the inversion's iterations",
       "inversion_iterations", Reduce::max},
      {"inversion_failures", "samples",
       "sampled rows at which the numerical inverse did not converge (iteration_cap, no_bracket, "
       "singular; the law then uses one approximate pass)",
       "inversion_converged", Reduce::count_below, 0.5},
      {"inversion_residual_max", "m/s^2", "max over the sampled rows of |k r3d + A(v, r3d)/m - F|",
       "inversion_residual", Reduce::max}};
  e.run = [](const Scenario& s, bool record, const RowSink* sink) {
    return s.model.type == "pvtol" ? run_aero_cascade_pvtol(s, record, sink) : run(s, record, sink);
  };
  e.make = [](const Scenario& s) { return s.model.type == "pvtol" ? make_aero_cascade_pvtol(s) : make(s); };
  return e;
}

}  // namespace vtolkit::app
