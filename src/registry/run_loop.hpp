// The one runner every registration uses: a closed loop (vtolkit/sim/closed_loop.hpp) integrated
// by simulate(), the plant's columns and metrics, and the controller's diagnostic columns.
#pragma once

#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "aero/aero_config.hpp"
#include "campaign/random_stream.hpp"
#include "registry/registry.hpp"
#include "vtolkit/math/rotation.hpp"
#include "vtolkit/sim/closed_loop.hpp"
#include "vtolkit/sim/simulate.hpp"

namespace vtolkit::app {

/// The plants the registry builds: the PVTOL and the 6DOF rigid body, each with its optional
/// aerodynamics (model.aero: the plant feels the drag; only aero-cascade models it).
using PvtolAppPlant = PvtolPlantOf<AppAeroPvtol>;
using RigidBodyAppPlant = RigidBodyPlant<AppAeroVtol6>;

PvtolAppPlant make_pvtol_plant(const Scenario& s);
RigidBodyAppPlant make_rigid_body_plant(const Scenario& s);

/// The run's turbulence (model.aero.turbulence, docs/wind.md#dryden) into the plant's wind field:
/// the record is written into `buffer`, which must outlive the plant's use of it.
void configure_turbulence(PvtolAppPlant& plant, const Scenario& s, std::vector<double>& buffer);
void configure_turbulence(RigidBodyAppPlant& plant, const Scenario& s, std::vector<double>& buffer);

/// The plant's columns of a run of this scenario (state, inputs, reference, errors[, drag]).
std::vector<std::string> plant_columns(const Scenario& s);

/// Append the plant's values of one CSV row.
void append_plant_row(std::vector<double>& data, const PvtolAppPlant& plant, double t,
                      const PvtolAppPlant::Kinematics& k, const PvtolAppPlant::Input& u,
                      const PvtolAppPlant::Reference& r);
void append_plant_row(std::vector<double>& data, const RigidBodyAppPlant& plant, double t,
                      const RigidBodyAppPlant::Kinematics& k, const RigidBodyAppPlant::Input& u,
                      const RigidBodyAppPlant::Reference& r);

/// The scenario's actuators (section `actuators`) as channel limits of the plant's input.
Actuators<2> scenario_actuators(const Scenario& s, const PvtolAppPlant*);
Actuators<4> scenario_actuators(const Scenario& s, const RigidBodyAppPlant*);

/// The sensor noise source of the application: Random123's Philox keyed by (seed, run), sample k
/// reading the stream kSensorStream from block 12 k (12 normals per sample: one block each; the
/// campaign's samplers use the streams 0, 1, ... of the same key, docs/realism.md#sensors).
struct PhiloxSensorNoise final : NoiseSource {
  static constexpr std::uint32_t kSensorStream = 0x80000000u;
  std::uint64_t seed = 0, run = 0;
  PhiloxSensorNoise(std::uint64_t s, std::uint64_t r) : seed(s), run(r) {}
  void standard_normals(std::uint64_t k, double* out, int n) const noexcept override {
    RandomStream rs(seed, run, kSensorStream, static_cast<std::uint32_t>(12 * k));
    for (int i = 0; i < n; ++i) out[i] = rs.normal();
  }
};
/// The scenario's sensors (section `sensors`) reading `source`.
SensorNoise scenario_sensors(const Scenario& s, const NoiseSource* source);

/// The initial plant state of a scenario, per plant.
inline PvtolState<double> scenario_state(const Scenario& s, const PvtolAppPlant*) { return initial_cg_state(s); }
inline RigidBodyState<double> scenario_state(const Scenario& s, const RigidBodyAppPlant*) {
  return initial_rigid_body_state(s);
}
inline PvtolAppPlant scenario_plant(const Scenario& s, const PvtolAppPlant*) { return make_pvtol_plant(s); }
inline RigidBodyAppPlant scenario_plant(const Scenario& s, const RigidBodyAppPlant*) { return make_rigid_body_plant(s); }

/// Run `controller` on the scenario's plant. `diagnostics(data, t, loop, x, out)` appends the values of
/// the controller's diagnostic columns (ControllerEntry::diagnostic_columns) to a CSV row.
template <class Plant, class Controller, class Diagnostics>
RunResult run_closed_loop(const Scenario& s, const Controller& controller, bool record_series,
                          Diagnostics&& diagnostics, const RowSink* sink = nullptr) {
  using Loop = ClosedLoop<Plant, Controller>;
  Loop loop{scenario_plant(s, static_cast<const Plant*>(nullptr)), controller};
  loop.actuators = scenario_actuators(s, static_cast<const Plant*>(nullptr));
  std::vector<double> turbulence;  // the run's turbulence record, read by the plant's wind field
  configure_turbulence(loop.plant, s, turbulence);
  const PhiloxSensorNoise noise{s.sensors.seed, s.sensors.run};
  loop.sensors = scenario_sensors(s, &noise);
  typename Loop::State x = loop.initial_state(scenario_state(s, static_cast<const Plant*>(nullptr)));
  RunResult r;
  r.plant = &plant_entry(s.model.type);
  if (record_series) r.series.columns = run_columns(s);
  MetricsAccumulator acc(s.simulation.settle_tolerance, s.simulation.hover);
  auto& data = r.series.data;
  auto on_sample = [&](double t, const typename Loop::State& xs, const typename Loop::Output& out) {
    const auto k = loop.kinematics(xs);
    const auto u = loop.applied_input(xs, out.plant_input());  // the plant's input (actuators.hpp)
    const auto ref = loop.reference(t);
    acc.sample(t, loop.sample(t, xs, out));
    if (!record_series) return;
    append_plant_row(data, loop.plant, t, k, u, ref);
    diagnostics(data, t, loop, xs, out);
    if (sink) {  // streamed: hand the row on and keep nothing
      (*sink)(data.data(), data.size());
      data.clear();
    }
  };
  auto on_step = [&](double t, const typename Loop::State& xs, const typename Loop::Output& out) {
    acc.point(loop.sample(t, xs, out));
  };
  r.report = simulate(loop, x, s.simulation.options, on_sample, on_step);
  r.metrics = acc.finish(x.data() + Loop::cost_offset, Loop::cost_size, r.report.status == RunStatus::ok);
  return r;
}

// ---- the step-by-step interface, generic over plant x controller -----------------------------

std::vector<std::string> plant_state_names(const PvtolAppPlant*);
std::vector<std::string> plant_state_names(const RigidBodyAppPlant*);
std::vector<std::string> plant_input_names(const PvtolAppPlant*);
std::vector<std::string> plant_input_names(const RigidBodyAppPlant*);
inline std::vector<double> input_vector(const PvtolInput<double>& u) { return {u.u1, u.u2}; }
inline std::vector<double> input_vector(const Vtol6Input<double>& u) {
  return {u.thrust, u.torque.x(), u.torque.y(), u.torque.z()};
}
inline std::vector<double> state_vector(const PvtolState<double>& x) { return {x.x, x.vx, x.y, x.vy, x.theta, x.omega}; }
inline std::vector<double> state_vector(const RigidBodyState<double>& x) {
  std::vector<double> v(13);
  x.write(v.begin());
  return v;
}

/// ControllerInstance of a controller type `Controller` (double) with its float twin built by
/// `to_float` (what firmware runs). `diag_values(out, memory, kinematics)` returns the diagnostic row.
template <class Plant, class Controller, class FloatController, class DiagValues>
class TypedControllerInstance final : public ControllerInstance {
 public:
  TypedControllerInstance(const Scenario& s, Controller c, FloatController f, std::vector<std::string> diag_names,
                          DiagValues diag, std::vector<std::string> memory_names)
      : plant_(scenario_plant(s, static_cast<const Plant*>(nullptr))), c_(std::move(c)), f_(std::move(f)),
        names_(std::move(diag_names)), diag_(std::move(diag)),
        x0_(state_vector(scenario_state(s, static_cast<const Plant*>(nullptr)))),
        memory_names_(std::move(memory_names)) {
    if (memory_names_.size() != std::size_t(Controller::Memory::size)) {  // unnamed: memory_0, ...
      memory_names_.clear();
      for (int i = 0; i < Controller::Memory::size; ++i) memory_names_.push_back("memory_" + std::to_string(i));
    }
  }
  std::vector<std::string> memory_names() const override { return memory_names_; }
  std::vector<std::string> state_names() const override { return plant_state_names(static_cast<const Plant*>(nullptr)); }
  std::vector<std::string> input_names() const override { return plant_input_names(static_cast<const Plant*>(nullptr)); }
  std::vector<std::string> diagnostic_names() const override { return names_; }
  std::size_t memory_size() const override { return Controller::Memory::size; }
  std::vector<double> initial_memory(double t, const std::vector<double>& x) const override {
    std::vector<double> m(Controller::Memory::size);
    c_.initial_memory(t, plant_.kinematics(read(x))).write(m.begin());
    return m;
  }
  ControllerEvaluation evaluate(double t, const std::vector<double>& x, const std::vector<double>& mem) const override {
    check(x, mem);
    const auto m = Controller::Memory::read(mem.begin());
    const auto k = plant_.kinematics(read(x));
    const auto out = c_.compute(t, k, m);
    ControllerEvaluation e;
    e.input = input_vector(out.plant_input());
    e.memory_rate.resize(Controller::Memory::size);
    out.memory_rate.write(e.memory_rate.begin());
    e.diagnostics = diag_(out, m, k);
    e.singular = out.singular;
    e.finite = out.finite();
    return e;
  }
  std::vector<double> evaluate_float(double t, const std::vector<double>& x, const std::vector<double>& mem) const override {
    check(x, mem);
    using FS = typename FloatController::Memory;
    std::vector<float> mf(mem.begin(), mem.end());
    const FS m = FS::read(mf.begin());
    const auto k = float_kinematics(read(x));
    const auto out = f_.compute(float(t), k, m);
    const auto u = out.plant_input();
    if constexpr (requires { u.u1; }) return {double(u.u1), double(u.u2)};
    else return {double(u.thrust), double(u.torque.x()), double(u.torque.y()), double(u.torque.z())};
  }
  std::vector<double> scenario_initial_state() const override { return x0_; }

 private:
  void check(const std::vector<double>& x, const std::vector<double>& mem) const {
    if (x.size() != std::size_t(Plant::state_size))
      throw std::invalid_argument("expected a state of " + std::to_string(Plant::state_size) + " numbers, got " +
                                  std::to_string(x.size()));
    if (mem.size() != std::size_t(Controller::Memory::size))
      throw std::invalid_argument("expected a memory of " + std::to_string(Controller::Memory::size) +
                                  " numbers, got " + std::to_string(mem.size()));
  }
  static typename Plant::State read(const std::vector<double>& x) { return Plant::read_state(x.data()); }
  static PvtolKinematics<float> float_kinematics(const PvtolState<double>& s) {
    return pvtol_kinematics(PvtolState<float>{float(s.x), float(s.vx), float(s.y), float(s.vy), float(s.theta), float(s.omega)});
  }
  static RigidBodyKinematics<float> float_kinematics(const RigidBodyState<double>& s) {
    RigidBodyState<float> f;
    f.position = s.position.cast<float>();
    f.velocity = s.velocity.cast<float>();
    f.attitude = {float(s.attitude.w), float(s.attitude.x), float(s.attitude.y), float(s.attitude.z)};
    f.body_rate = s.body_rate.cast<float>();
    return rigid_body_kinematics(f);
  }
  Plant plant_;
  Controller c_;
  FloatController f_;
  std::vector<std::string> names_;
  DiagValues diag_;
  std::vector<double> x0_;
  std::vector<std::string> memory_names_;
};

template <class Plant, class Controller, class FloatController, class DiagValues>
std::unique_ptr<ControllerInstance> make_instance(const Scenario& s, Controller c, FloatController f,
                                                  std::vector<std::string> names, DiagValues diag,
                                                  std::vector<std::string> memory_names = {}) {
  return std::make_unique<TypedControllerInstance<Plant, Controller, FloatController, DiagValues>>(
      s, std::move(c), std::move(f), std::move(names), std::move(diag), std::move(memory_names));
}

}  // namespace vtolkit::app
