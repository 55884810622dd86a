#include "aero/aero_config.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "aero/aero_model_file.hpp"
#include "campaign/random_stream.hpp"
#include "scenario/config_error.hpp"
#include "vtolkit/aero/cylinder_vehicle.hpp"

namespace vtolkit::app {
namespace {

ParamSpec spec(std::string key, ParamKind kind, std::string def, std::string units, std::string meaning,
               double min = -1e300, bool min_exclusive = false, double max = 1e300) {
  ParamSpec p;
  p.key = std::move(key);
  p.kind = kind;
  p.default_text = std::move(def);
  p.units = std::move(units);
  p.meaning = std::move(meaning);
  p.min = min;
  p.min_exclusive = min_exclusive;
  p.max = max;
  return p;
}

ParamSpec choice(std::string key, std::string def, std::vector<std::string> choices, std::string meaning) {
  ParamSpec p = spec(std::move(key), ParamKind::choice, std::move(def), "", std::move(meaning));
  p.choices = std::move(choices);
  return p;
}

}  // namespace

std::vector<ParamSpec> aero_param_specs() {
  const aero::CylinderVehicle cyl;
  const aero::NormalDragParams<double> d;
  auto fmt = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  return {
      choice("aero.type", "none", {"none", "first-order", "rbf"},
             "normal aerodynamic drag (2.49)-(2.52) at the CG: none | first-order (2.55) on the cylinder's "
             "cross-flow CD(Re) | rbf: a network from `vtolkit aero fit` (aero.file)"),
      choice("aero.table", "fit-a", {"fit-a", "fit-b"},
             "first-order: CD(Re) fit of data/aero/cylinder_cross_flow_cd.csv"),
      spec("aero.file", ParamKind::text, "\"\"", "",
           "rbf: model YAML written by `vtolkit aero fit -o` (relative to the scenario file)"),
      spec("aero.density", ParamKind::number, fmt(d.density), "kg/m^3", "air density rho", 0.0, true),
      spec("aero.viscosity", ParamKind::number, fmt(d.viscosity), "Pa s", "air dynamic viscosity mu (2.57)", 0.0, true),
      spec("aero.area", ParamKind::number, fmt(cyl.reference_area()), "m^2",
           "reference area S of P_D (2.52); default: the cylinder of 2.4.5, D L", 0.0, true),
      spec("aero.length", ParamKind::number, fmt(cyl.reference_length()), "m",
           "reference length D of Re (2.57); default: the cylinder's diameter", 0.0, true),
      spec("aero.smoothing_speed", ParamKind::number, fmt(d.smoothing_speed), "m/s",
           "eps of the smoothed |v| and |w| that make the drag C2 at v = 0 and in axial flow", 0.0, true),
      choice("aero.reynolds", "speed", {"speed", "normal"},
             "Re from the airspeed (2.57) | from the speed normal to the body axis"),
      spec("aero.wind.x", ParamKind::number, "0", "m/s", "constant wind, inertial x (0: still air)"),
      spec("aero.wind.y", ParamKind::number, "0", "m/s", "constant wind, inertial y"),
      spec("aero.wind.z", ParamKind::number, "0", "m/s", "constant wind, inertial z"),
      // the plant's high-frequency CN error (7f.1), docs/chapter7_filter.md section 1
      spec("aero.cn_error.epsilon", ParamKind::number, "0", "-",
           "plant only: CN_true = CN (1 + epsilon sin(k Re/re_ref) sin(k_alpha alpha)), 0 <= epsilon < 1 "
           "(0: no error; controllers keep the unperturbed CN)", 0.0, false, 0.999),
      spec("aero.cn_error.k", ParamKind::number, "10", "rad", "CN error: wavenumber in Re/re_ref", 0.0),
      spec("aero.cn_error.k_alpha", ParamKind::number, "4", "1/rad", "CN error: wavenumber in the angle of attack alpha",
           0.0),
      spec("aero.cn_error.re_ref", ParamKind::number, "1e5", "-", "CN error: reference Reynolds number", 0.0, true),
      // the time-varying wind (docs/wind.md): plant only, controllers assume the constant wind
      spec("aero.gust.x", ParamKind::number, "0", "m/s",
           "1-cosine gust: amplitude Vm times its direction, x (all zero: no gust; plant only)"),
      spec("aero.gust.y", ParamKind::number, "0", "m/s", "1-cosine gust: amplitude, y (PVTOL: up)"),
      spec("aero.gust.z", ParamKind::number, "0", "m/s", "1-cosine gust: amplitude, z (up)"),
      spec("aero.gust.start", ParamKind::number, "0", "s", "1-cosine gust: time t0 it starts", 0.0),
      spec("aero.gust.rise_time", ParamKind::number, "1", "s",
           "1-cosine gust: time T = dm/V it takes to build up to Vm", 0.0, true),
      choice("aero.gust.shape", "ramp", {"ramp", "pulse"},
             "1-cosine gust: ramp (MIL-F-8785C: builds up over T, then holds Vm) | pulse (the full 1-cosine: "
             "back to zero after 2 T)"),
      spec("aero.turbulence.w20", ParamKind::number, "0", "m/s",
           "Dryden turbulence (MIL-F-8785C low altitude): wind speed at 20 ft, sets sigma_w = 0.1 w20 (light 7.7, "
           "moderate 15.4, severe 23.1; 0: no turbulence; plant only)", 0.0, false, 100.0),
      spec("aero.turbulence.altitude", ParamKind::number, "10", "m",
           "Dryden turbulence: altitude h of the scale lengths and intensities (10 ft to 1000 ft)", 3.048, false,
           304.8),
      spec("aero.turbulence.speed", ParamKind::number, "0", "m/s",
           "Dryden turbulence: speed V at which the frozen field passes the vehicle (0: w20)", 0.0, false, 1000.0),
      spec("aero.turbulence.sample_rate", ParamKind::number, "100", "Hz",
           "Dryden turbulence: rate of the exactly discretised filters (linear between samples)", 0.0, true, 1000.0),
      spec("aero.turbulence.realisation", ParamKind::integer, "0", "-",
           "Dryden turbulence: realisation index; the noise is keyed by (sensors.seed, run, realisation, sample)",
           0.0, false, 16777215.0),
  };
}

AeroModelConfig parse_aero_config(const std::map<std::string, YAML::Node>& v, const std::string& source,
                                  const AeroFail& fail) {
  AeroModelConfig c;
  auto num = [&](const char* key, double def) {
    auto it = v.find(key);
    return it == v.end() ? def : it->second.as<double>();
  };
  auto text = [&](const char* key, const std::string& def) {
    auto it = v.find(key);
    return it == v.end() ? def : it->second.Scalar();
  };
  c.type = text("aero.type", "none");
  const bool any = std::any_of(v.begin(), v.end(), [](const auto& e) {
    return e.first.rfind("aero.", 0) == 0 && e.first != "aero.type";
  });
  if (c.type == "none") {
    if (any)
      for (const auto& [k, node] : v)
        if (k.rfind("aero.", 0) == 0 && k != "aero.type")
          fail(node, "model." + k, "has no effect with aero.type none (set aero.type first-order or rbf)");
    return c;
  }
  if (c.type == "rbf" && v.count("aero.table"))
    fail(v.at("aero.table"), "model.aero.table", "applies to aero.type first-order only");
  if (c.type == "first-order" && v.count("aero.file"))
    fail(v.at("aero.file"), "model.aero.file", "applies to aero.type rbf only");
  c.table = text("aero.table", "fit-a");
  c.drag.density = num("aero.density", c.drag.density);
  c.drag.viscosity = num("aero.viscosity", c.drag.viscosity);
  c.drag.reference_area = num("aero.area", c.drag.reference_area);
  c.drag.reference_length = num("aero.length", c.drag.reference_length);
  c.drag.smoothing_speed = num("aero.smoothing_speed", c.drag.smoothing_speed);
  c.drag.reynolds = text("aero.reynolds", "speed") == "normal" ? aero::ReynoldsVelocity::normal
                                                                : aero::ReynoldsVelocity::speed;
  c.wind = {num("aero.wind.x", 0), num("aero.wind.y", 0), num("aero.wind.z", 0)};
  c.cn_error.epsilon = num("aero.cn_error.epsilon", 0.0);
  c.cn_error.k = num("aero.cn_error.k", 10.0);
  c.cn_error.k_alpha = num("aero.cn_error.k_alpha", 4.0);
  c.cn_error.re_ref = num("aero.cn_error.re_ref", 1e5);
  c.gust.amplitude = {num("aero.gust.x", 0), num("aero.gust.y", 0), num("aero.gust.z", 0)};
  c.gust.start = num("aero.gust.start", 0);
  c.gust.rise_time = num("aero.gust.rise_time", 1);
  c.gust.shape = text("aero.gust.shape", "ramp") == "pulse" ? GustShape::pulse : GustShape::ramp;
  c.turbulence.w20 = num("aero.turbulence.w20", 0);
  c.turbulence.altitude = num("aero.turbulence.altitude", 10);
  c.turbulence.speed = num("aero.turbulence.speed", 0);
  c.turbulence.sample_rate = num("aero.turbulence.sample_rate", 100);
  c.turbulence.realisation = static_cast<std::uint32_t>(num("aero.turbulence.realisation", 0));
  if (c.type == "rbf") {
    namespace fs = std::filesystem;
    const auto it = v.find("aero.file");
    if (it == v.end() || it->second.Scalar().empty()) {
      const YAML::Node at = v.count("aero.type") ? v.at("aero.type") : YAML::Node();
      fail(at, "model.aero.file", "missing required field for aero.type rbf (a model file from `vtolkit aero fit -o`)");
      throw std::logic_error("unreachable");
    }
    fs::path p(it->second.Scalar());
    std::error_code ec;
    if (p.is_relative() && fs::is_regular_file(source, ec)) p = fs::path(source).parent_path() / p;
    c.file = p.string();
    if (!fs::is_regular_file(p, ec))
      fail(it->second, "model.aero.file", "cannot open the aero model file " + c.file);
    c.network = std::make_shared<const AppRbfNetwork>(load_rbf_model_file(c.file));
  }
  return c;
}

void configure_aero(AppAeroVtol6& plant, const AeroModelConfig* c) {
  plant.aero_enabled = c != nullptr && c->enabled();
  if (!plant.aero_enabled) return;
  plant.drag = c->drag;
  plant.wind = Vec3<double>(c->wind[0], c->wind[1], c->wind[2]);
  plant.cn_error = c->cn_error;  // the plant's only: controllers copy `coefficient`, never this
  if (c->type == "rbf") {
    plant.coefficient.model = c->network;
  } else {
    plant.coefficient.model = aero::cylinder_first_order_model<double>(
        c->table == "fit-b" ? aero::CylinderCrossFlowFit::fit_b : aero::CylinderCrossFlowFit::fit_a);
  }
}

void configure_aero(AppAeroPvtol& plant, const AeroModelConfig* c) {
  plant.aero_enabled = c != nullptr && c->enabled();
  if (!plant.aero_enabled) return;
  AppAeroVtol6 space;  // the coefficient model and air, configured once (the 6DOF code)
  configure_aero(space, c);
  plant.drag = space.drag;
  plant.coefficient = space.coefficient;
  plant.wind = Vec2<double>(c->wind[0], c->wind[1]);
  plant.cn_error = c->cn_error;
}

OneMinusCosineGust<double> scenario_gust(const AeroModelConfig& c, bool planar) {
  OneMinusCosineGust<double> g;
  const auto& a = c.gust.amplitude;
  g.amplitude = planar ? Vec3<double>(a[0], 0.0, a[1]) : Vec3<double>(a[0], a[1], a[2]);
  g.start = c.gust.start;
  g.rise_time = c.gust.rise_time;
  g.shape = c.gust.shape;
  return g;
}

TurbulenceRecord<double> scenario_turbulence(const AeroModelConfig& c, bool planar, double duration,
                                             std::uint64_t seed, std::uint64_t run, std::vector<double>& buffer) {
  TurbulenceRecord<double> r;
  const TurbulenceConfig& t = c.turbulence;
  if (!c.enabled() || !t.enabled()) return r;
  r.period = 1.0 / t.sample_rate;
  // the record covers [0, duration + one period] (the integrator may look just past the end);
  // the parse bounds duration x rate (kMaxTurbulenceSamples); beyond the record it is held
  const double wanted = std::floor(std::max(duration, 0.0) * t.sample_rate) + 2;
  const auto count = static_cast<std::size_t>(std::min(wanted, kMaxTurbulenceSamples));
  buffer.assign(3 * count, 0.0);
  const DrydenFilter<double> f(dryden_low_altitude(t.altitude, t.w20), t.advection_speed(), r.period);
  // sample k reads 8 blocks from 8 k (5 normals, one block each) of its own stream
  const std::uint32_t stream = kTurbulenceStream | t.realisation;
  dryden_record(
      f,
      [&](std::uint64_t k, double* n) {
        RandomStream rs(seed, run, stream, static_cast<std::uint32_t>(8 * k));
        for (int i = 0; i < 5; ++i) n[i] = rs.normal();
      },
      buffer.data(), count);
  r.samples = buffer.data();
  r.count = count;
  // u along the constant wind's horizontal direction (Ex in still air or in a vertical wind)
  const double wx = c.wind[0], wy = planar ? 0.0 : c.wind[1], h = std::hypot(wx, wy);
  r.along = h > 0 ? Vec3<double>(wx / h, wy / h, 0.0) : unit_x<double>();
  r.up = unit_z<double>();
  r.lateral = cross(r.up, r.along);
  return r;
}

std::vector<std::string> planar_aero_columns() {
  return {"airspeed", "reynolds", "sin_alpha", "cn", "drag_x", "drag_y"};
}

std::array<double, 6> planar_aero_row(const AppAeroPvtol& plant, const PvtolKinematics<double>& k,
                                      const Vec2<double>& gust) {
  const Vec3<double> va = aero::plane_to_space(plant.air_velocity(k.cg, gust));
  const aero::NormalDragJet<double> j = aero::normal_drag_jet(plant.drag, plant.coefficient, va,
                                                              aero::planar_thrust_axis(k.c, k.s), aero::JetOrder::value);
  if (plant.cn_error.active()) {  // the CN and force the plant feels (7f.1)
    const Vec3<double> f = aero::plane_to_space(plant.aero_force(k.cg, k.c, k.s, gust));
    return {va.norm(), j.reynolds, j.sin_alpha, j.cn * plant.cn_error.factor(j.reynolds, j.sin_alpha), f.x(), f.z()};
  }
  return {va.norm(), j.reynolds, j.sin_alpha, j.cn, j.force.x(), j.force.z()};
}

std::vector<std::string> aero_columns() {
  return {"airspeed", "reynolds", "sin_alpha", "cn", "drag_x", "drag_y", "drag_z"};
}

std::array<double, 7> aero_row(const AppAeroVtol6& plant, const RigidBodyState<double>& s, const Mat3<double>& r,
                               const Vec3<double>& gust) {
  const Vec3<double> va = plant.air_velocity(s, gust);
  const aero::NormalDragJet<double> j =
      aero::normal_drag_jet(plant.drag, plant.coefficient, va, Vec3<double>(r.col(2)), aero::JetOrder::value);
  if (plant.cn_error.active()) {  // the CN and force the plant feels (7f.1)
    const Vec3<double> f = plant.aero_force(s, r, gust);
    return {va.norm(), j.reynolds, j.sin_alpha, j.cn * plant.cn_error.factor(j.reynolds, j.sin_alpha), f.x(), f.y(), f.z()};
  }
  return {va.norm(), j.reynolds, j.sin_alpha, j.cn, j.force.x(), j.force.y(), j.force.z()};
}

ControllerAeroCoefficient controller_aero_coefficient(const AnyAeroCoefficient& plant_model,
                                                      const std::string& rbf_file, double scale) {
  ControllerAeroCoefficient c{plant_model, scale};
  if (!rbf_file.empty()) c.model.model = std::make_shared<const AppRbfNetwork>(load_rbf_model_file(rbf_file));
  return c;
}

}  // namespace vtolkit::app
