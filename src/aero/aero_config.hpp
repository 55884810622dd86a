// model.aero of the 6DOF scenarios: which normal-drag model the plant feels (none, the first-order
// model (2.55) on the cylinder's cross-flow CD(Re), or an RBF network from `vtolkit aero fit`), the
// air and the reference geometry, and a constant wind. The keys live in the parameter table
// (aero_param_specs(), appended to the vtol6 and symmetric-vtol components), so `vtolkit list`
// prints them and the scenario parser validates them.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "aero/rbf_fit.hpp"
#include "registry/parameters.hpp"
#include "vtolkit/aero/aero_pvtol.hpp"
#include "vtolkit/aero/aero_vtol6.hpp"
#include "vtolkit/aero/coefficient_error.hpp"
#include "vtolkit/aero/first_order_model.hpp"
#include "vtolkit/aero/normal_drag.hpp"
#include "vtolkit/sim/wind.hpp"

namespace vtolkit::app {

/// A coefficient model chosen at run time (the network is shared, not copied: 32 KB).
struct AnyAeroCoefficient {
  std::variant<aero::FirstOrderAeroModel<double>, std::shared_ptr<const AppRbfNetwork>> model;

  template <class T>
  T normal(const T& re, const T& s) const noexcept {
    if (const auto* f = std::get_if<0>(&model)) return f->normal(re, s);
    return (*std::get<1>(model)).normal(re, s);
  }
  aero::CoefficientJet<double> normal_jet(double re, double s,
                                          aero::JetOrder order = aero::JetOrder::second) const noexcept {
    if (const auto* f = std::get_if<0>(&model)) return f->normal_jet(re, s, order);
    return (*std::get<1>(model)).normal_jet(re, s, order);
  }
};

using AppAeroVtol6 = aero::AeroVtol6<double, AnyAeroCoefficient>;
using AppAeroPvtol = aero::AeroPvtol<double, AnyAeroCoefficient>;

/// A controller's coefficient model: a coefficient model (the plant's model.aero, or an RBF file's)
/// times a factor (aero-cascade's aero_model_scale: 1 is exact knowledge bit for bit, as multiplying
/// by 1.0 is exact; 0.8, 1.2 are the model-mismatch rows of docs/chapter6.md).
struct ControllerAeroCoefficient {
  AnyAeroCoefficient model;
  double scale = 1.0;
  template <class T>
  T normal(const T& re, const T& s) const noexcept {
    return model.normal(re, s) * T(scale);
  }
  aero::CoefficientJet<double> normal_jet(double re, double s, aero::JetOrder order = aero::JetOrder::second) const noexcept {
    aero::CoefficientJet<double> j = model.normal_jet(re, s, order);
    for (double* x : {&j.value, &j.d_re, &j.d_s, &j.d_re_re, &j.d_re_s, &j.d_s_s}) *x *= scale;
    return j;
  }
};

/// The controller's coefficient model from its keys: the plant's model, or the RBF network of
/// `rbf_file` when not empty (`vtolkit aero fit -o`), times `scale`.
ControllerAeroCoefficient controller_aero_coefficient(const AnyAeroCoefficient& plant_model,
                                                      const std::string& rbf_file, double scale);

/// The same for a float twin (the registry's step-by-step object): evaluated in double, rounded to
/// float (the run-time model is a variant of double models).
struct FloatAeroCoefficient {
  ControllerAeroCoefficient model;
  template <class T>
  T normal(const T& re, const T& s) const noexcept {
    return T(model.normal(double(re), double(s)));
  }
  aero::CoefficientJet<float> normal_jet(float re, float s, aero::JetOrder order = aero::JetOrder::second) const noexcept {
    const aero::CoefficientJet<double> j = model.normal_jet(double(re), double(s), order);
    return {float(j.value), float(j.d_re), float(j.d_s), float(j.d_re_re), float(j.d_re_s), float(j.d_s_s)};
  }
};

/// The coefficient model of a controller in scalar T (float: FloatAeroCoefficient).
template <class T>
using AeroCoefficientOf = std::conditional_t<std::is_same_v<T, float>, FloatAeroCoefficient, ControllerAeroCoefficient>;

/// model.aero.gust: a discrete 1-cosine gust (docs/wind.md#gust), in the model's own axes (the
/// PVTOL's x horizontal, y up).
struct GustConfig {
  std::array<double, 3> amplitude{};  ///< Vm times its direction [m/s]; zero: no gust
  double start = 0;                   ///< t0 [s]
  double rise_time = 1;               ///< T = dm/V [s]
  GustShape shape = GustShape::ramp;
  bool enabled() const noexcept { return amplitude[0] != 0 || amplitude[1] != 0 || amplitude[2] != 0; }
};

/// model.aero.turbulence: Dryden low-altitude turbulence (docs/wind.md#dryden).
struct TurbulenceConfig {
  double w20 = 0;           ///< wind speed at 20 ft [m/s]; 0: no turbulence
  double altitude = 10;     ///< h [m]
  double speed = 0;         ///< V [m/s] the frozen field passes the vehicle at; 0: w20
  double sample_rate = 100; ///< [Hz]
  std::uint32_t realisation = 0;  ///< which realisation of the run's key (seed, run)
  bool enabled() const noexcept { return w20 > 0; }
  double advection_speed() const noexcept { return speed > 0 ? speed : w20; }
};

/// The Philox stream of the turbulence (its low 24 bits: the realisation); the sensor noise reads
/// 0x80000000, the campaign's samplers 0, 1, ... of the same key (seed, run).
inline constexpr std::uint32_t kTurbulenceStream = 0x81000000u;

/// The largest turbulence record a run holds (samples of (u, v, w); 48 MB).
inline constexpr double kMaxTurbulenceSamples = 2.0e6;

struct AeroModelConfig {
  std::string type = "none";   ///< none | first-order | rbf
  std::string table = "fit-a"; ///< first-order: fit-a | fit-b of data/aero/cylinder_cross_flow_cd.csv
  std::string file;            ///< rbf: the model file (resolved against the scenario's directory)
  aero::NormalDragParams<double> drag{};
  std::array<double, 3> wind{};  ///< [m/s], inertial frame
  aero::CoefficientError<double> cn_error{};  ///< the plant's CN error (7f.1), aero.cn_error.*; eps 0: none
  GustConfig gust{};                          ///< model.aero.gust.*
  TurbulenceConfig turbulence{};              ///< model.aero.turbulence.*
  std::shared_ptr<const AppRbfNetwork> network;  ///< rbf: loaded and validated at parse time
  bool enabled() const noexcept { return type != "none"; }
};

/// The model.aero.* parameters (keys relative to the model section, e.g. "aero.type").
std::vector<ParamSpec> aero_param_specs();

/// Reports a bad value at a node and key; must not return (the scenario parser's fail).
using AeroFail = std::function<void(const YAML::Node&, const std::string&, const std::string&)>;

/// model.aero from the model section's validated entries (key -> node, keys "aero.*"); `source`
/// is the scenario file (relative model files are resolved against its directory). The RBF model
/// file is loaded here, so its errors are reported when the scenario is read.
AeroModelConfig parse_aero_config(const std::map<std::string, YAML::Node>& values,
                                  const std::string& source, const AeroFail& fail);

/// Configure a 6DOF plant's aerodynamics (config null or type none: off).
void configure_aero(AppAeroVtol6& plant, const AeroModelConfig* config);
/// Configure the planar plant's aerodynamics (wind.x, wind.y; null or none: off; the mass is the model's).
void configure_aero(AppAeroPvtol& plant, const AeroModelConfig* config);

/// The gust of model.aero in space coordinates (planar: the plane's (x, y) as space's (x, z)).
OneMinusCosineGust<double> scenario_gust(const AeroModelConfig& c, bool planar);

/// The turbulence record of one run (docs/wind.md#dryden): (u, v, w) sampled at
/// turbulence.sample_rate over [0, duration + one period], written into `buffer` (which the run
/// owns and the record reads), from Philox keyed by (seed, run) on the stream of
/// turbulence.realisation; u along the constant wind's horizontal direction (Ex in still air), w
/// up. Planar: u along the plane's x (v, out of the plane, is not felt). Off: an inactive record.
TurbulenceRecord<double> scenario_turbulence(const AeroModelConfig& c, bool planar, double duration,
                                             std::uint64_t seed, std::uint64_t run, std::vector<double>& buffer);

/// CSV columns added to a 6DOF run with aerodynamics: airspeed |v - w|, Re (2.57), sin alpha (2.56),
/// CN, and the drag A (inertial frame, 2.49).
std::vector<std::string> aero_columns();

/// The values of aero_columns() at a state.
/// `gust`: the time-varying part of the wind at the row's time (plants.hpp's wind field).
std::array<double, 7> aero_row(const AppAeroVtol6& plant, const RigidBodyState<double>& s,
                               const Mat3<double>& r, const Vec3<double>& gust = Vec3<double>::Zero());

/// The PVTOL's: airspeed, Re, sin alpha, CN, drag_x, drag_y (in the plane, [N]).
std::vector<std::string> planar_aero_columns();
std::array<double, 6> planar_aero_row(const AppAeroPvtol& plant, const PvtolKinematics<double>& k,
                                      const Vec2<double>& gust = Vec2<double>::Zero());

}  // namespace vtolkit::app
