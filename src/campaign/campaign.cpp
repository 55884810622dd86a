#include "campaign/campaign.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_pipeline.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "campaign/random_stream.hpp"
#include "campaign/statistics.hpp"
#include "io/atomic_file.hpp"
#include "registry/parameters.hpp"
#include "registry/registry.hpp"
#include "vtolkit/math/rotation.hpp"

namespace vtolkit::app {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& file, const YAML::Node& node, const std::string& key,
                       const std::string& message) {
  int line = 1, col = 1;
  if (node.IsDefined() && node.Mark().line >= 0) {
    line = node.Mark().line + 1;
    col = node.Mark().column + 1;
  }
  throw ConfigError(file, line, col, key, message);
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

double number(const std::string& file, const YAML::Node& n, const std::string& key,
              double min = -1e300, bool min_exclusive = false) {
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v))
    fail(file, n, key, "expected a number" + (n.IsScalar() ? ", got \"" + n.Scalar() + "\"" : std::string()));
  if (!std::isfinite(v)) fail(file, n, key, "expected a finite number, got " + n.Scalar());
  if (min_exclusive ? !(v > min) : !(v >= min)) {
    std::ostringstream o;
    o << "expected a number " << (min_exclusive ? "> " : ">= ") << min << ", got " << n.Scalar();
    fail(file, n, key, o.str());
  }
  return v;
}

std::uint64_t integer(const std::string& file, const YAML::Node& n, const std::string& key,
                      double min) {
  const double v = number(file, n, key, min);
  if (std::floor(v) != v || v > 9.0e15) fail(file, n, key, "expected an integer, got " + n.Scalar());
  return static_cast<std::uint64_t>(v);
}

/// A scenario fragment (mapping) as overrides "prefix.key" with their positions in the file.
void fragment_overrides(const std::string& file, const YAML::Node& map, const std::string& prefix,
                        std::vector<Override>& out) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string k = prefix + "." + it->first.as<std::string>();
    if (it->second.IsMap()) {
      fragment_overrides(file, it->second, k, out);
      continue;
    }
    if (!it->second.IsScalar()) fail(file, it->second, k, "expected a scalar value");
    const YAML::Mark m = it->second.Mark();
    Override o{k, it->second.Scalar(), file, m.line + 1, m.column + 1};
    // keep strings that YAML would read as something else quoted
    if (it->second.Tag() == "!") o.value = "'" + it->second.Scalar() + "'";
    out.push_back(o);
  }
}

const std::vector<std::string> kThesisKeys = {"initial_state.lambda_x", "initial_state.sigma_x",
                                              "initial_state.lambda_y", "initial_state.sigma_y",
                                              "initial_state.theta", "initial_state.omega"};

const std::vector<std::string> kThesis6dofKeys = {
    "initial_state.lambda_x", "initial_state.lambda_y", "initial_state.lambda_z",
    "initial_state.sigma_x",  "initial_state.sigma_y",  "initial_state.sigma_z",
    "initial_state.qw",       "initial_state.qx",       "initial_state.qy",
    "initial_state.qz",       "initial_state.omega_x",  "initial_state.omega_y",
    "initial_state.omega_z"};

constexpr const char* kSamplerTypes = "thesis-3.64, thesis-3.64-6dof, uniform, normal, list, states";

bool is_quaternion_key(const std::string& k) {
  return k == "initial_state.qw" || k == "initial_state.qx" || k == "initial_state.qy" ||
         k == "initial_state.qz";
}

}  // namespace

std::vector<std::string> SamplerSpec::keys() const {
  switch (kind) {
    case Kind::thesis_3_64: return kThesisKeys;
    case Kind::thesis_3_64_6dof: return kThesis6dofKeys;
    case Kind::uniform:
    case Kind::normal:
    case Kind::list: return {key};
    case Kind::states: {
      std::vector<std::string> k;
      std::set<std::string> seen;
      for (const auto& st : states)
        for (const auto& [name, v] : st)
          if (seen.insert(name).second) k.push_back(name);
      return k;
    }
  }
  return {};
}

std::vector<std::string> CampaignSpec::sampled_keys() const {
  std::vector<std::string> k;
  for (const auto& s : sampling)
    for (const auto& key_name : s.keys()) k.push_back(key_name);
  return k;
}

const std::vector<std::string>& campaign_metric_names(const CampaignSpec& c) {
  return plant_entry(c.model_type).metric_names_ref();
}

namespace {

/// Whether an error on scenario/campaign key `key` is about the value a command-line override at
/// `path` put there: the same key, a key below it or above it, the scenario key a `set.` override
/// reaches, or the controller key a `controllers.LABEL.` override reaches.
bool override_reaches(std::string path, std::string key) {
  std::string k;  // list indices as the override spells them: sampling[0].reading -> sampling.0.reading
  for (char ch : key) {
    if (ch == '[') k += '.';
    else if (ch != ']') k += ch;
  }
  key = k;
  if (path.rfind("set.", 0) == 0) path = path.substr(4);
  if (path.rfind("controllers.", 0) == 0) {
    const auto dot = path.find('.', 12);
    if (dot != std::string::npos) path = "controller." + path.substr(dot + 1);
  }
  auto below = [](const std::string& a, const std::string& b) { return a.size() > b.size() && a.rfind(b + ".", 0) == 0; };
  return path == key || below(key, path) || below(path, key);
}

CampaignSpec load_campaign_impl(const std::string& path, const std::vector<Override>& overrides);

}  // namespace

CampaignSpec load_campaign_file(const std::string& path, const std::vector<Override>& overrides) {
  try {
    return load_campaign_impl(path, overrides);
  } catch (const ConfigError& e) {
    // A value that came from `--set` carries no position in the file (its node was parsed from the
    // argument): name the command line instead of the file's 1:1.
    if (e.file() == path && e.line() == 1 && e.column() == 1)
      for (const auto& o : overrides)
        if (o.origin_file.empty() && override_reaches(o.path, e.key()))
          throw ConfigError("<command line --set>", 1, 1, e.key(), e.message());
    throw;
  }
}

namespace {

CampaignSpec load_campaign_impl(const std::string& path, const std::vector<Override>& overrides) {
  std::string text;
  {
    std::ifstream in(path);
    if (!in) throw ConfigError(path, 1, 1, "", "cannot open the campaign file");
    std::stringstream b;
    b << in.rdbuf();
    text = b.str();
  }
  auto load_root = [&] {
    YAML::Node r;
    try {
      r = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw ConfigError(path, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
    }
    if (!r.IsMap()) throw ConfigError(path, 1, 1, "", "a campaign must be a YAML mapping");
    apply_overrides(r, overrides);
    return r;
  };
  YAML::Node root = load_root();
  CampaignSpec c;
  c.source = path;
  const std::vector<std::string> allowed = {"name",     "description", "scenario", "set",
                                            "controllers", "runs",     "seed",     "sampling",
                                            "metrics",  "horizon"};
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      fail(path, it->first, k, "unknown key; expected one of: " + join(allowed));
  }
  for (const char* req : {"scenario", "controllers", "sampling"})
    if (!root[req]) fail(path, root, req, "missing required field");
  if (root["name"]) c.name = root["name"].Scalar();
  else c.name = fs::path(path).stem().string();
  if (root["description"]) c.description = root["description"].Scalar();
  if (root["seed"]) c.seed = integer(path, root["seed"], "seed", 0);
  if (root["runs"]) c.runs = integer(path, root["runs"], "runs", 1);

  // common overrides: `set` (a scenario fragment) and `horizon`
  std::vector<Override> common;
  if (root["set"]) {
    if (!root["set"].IsMap()) fail(path, root["set"], "set", "expected a mapping (scenario fragment)");
    for (auto it = root["set"].begin(); it != root["set"].end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (!it->second.IsMap()) fail(path, it->second, "set." + k, "expected a mapping (section)");
      fragment_overrides(path, it->second, k, common);
    }
  }
  if (root["horizon"]) {
    const YAML::Node h = root["horizon"];
    number(path, h, "horizon", 0.0, true);
    common.push_back({"simulation.duration", h.Scalar(), path, h.Mark().line + 1, h.Mark().column + 1});
  }

  // metrics (checked against the plant's once the scenarios are known, below)
  if (root["metrics"] && !root["metrics"].IsSequence())
    fail(path, root["metrics"], "metrics", "expected a list of metric names");

  // sampling
  {
    const YAML::Node s = root["sampling"];
    if (!s.IsSequence()) fail(path, s, "sampling", "expected a list of samplers");
    std::set<std::string> keys_seen;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const YAML::Node n = s[i];
      const std::string at = "sampling[" + std::to_string(i) + "]";
      if (!n.IsMap()) fail(path, n, at, "expected a mapping with a type");
      if (!n["type"]) fail(path, n, at + ".type", std::string("missing required field; expected one of: ") + kSamplerTypes);
      const std::string type = n["type"].Scalar();
      SamplerSpec sp;
      std::vector<std::string> known = {"type"};
      auto need = [&](const char* k) {
        known.push_back(k);
        if (!n[k]) fail(path, n, at + "." + k, "missing required field for type " + type);
        return n[k];
      };
      auto opt = [&](const char* k) {
        known.push_back(k);
        return n[k];
      };
      if (type == "thesis-3.64") {
        sp.kind = SamplerSpec::Kind::thesis_3_64;
        if (auto r = opt("reading")) {
          if (r.Scalar() == "area") sp.area_reading = true;
          else if (r.Scalar() == "radius-angle") sp.area_reading = false;
          else fail(path, r, at + ".reading", "unknown value \"" + r.Scalar() + "\"; expected one of: area, radius-angle");
        }
        if (auto r = opt("position_radius")) sp.position_radius = number(path, r, at + ".position_radius", 0);
        if (auto r = opt("velocity_radius")) sp.velocity_radius = number(path, r, at + ".velocity_radius", 0);
        if (auto r = opt("theta_max")) sp.theta_max = number(path, r, at + ".theta_max", 0);
        if (auto r = opt("omega_max")) sp.omega_max = number(path, r, at + ".omega_max", 0);
      } else if (type == "thesis-3.64-6dof") {
        sp.kind = SamplerSpec::Kind::thesis_3_64_6dof;
        if (auto r = opt("reading")) {
          if (r.Scalar() == "area") sp.area_reading = true;
          else if (r.Scalar() == "radius-angle") sp.area_reading = false;
          else fail(path, r, at + ".reading", "unknown value \"" + r.Scalar() + "\"; expected one of: area, radius-angle");
        }
        if (auto r = opt("position_radius")) sp.position_radius = number(path, r, at + ".position_radius", 0);
        if (auto r = opt("velocity_radius")) sp.velocity_radius = number(path, r, at + ".velocity_radius", 0);
        if (auto r = opt("tilt_max")) {
          sp.tilt_max = number(path, r, at + ".tilt_max", 0);
          if (sp.tilt_max > 3.141592653589793)
            fail(path, r, at + ".tilt_max", "expected a number <= pi (the tilt of the thrust axis from Ez), got " + r.Scalar());
        }
        if (auto r = opt("yaw_max")) sp.yaw_max = number(path, r, at + ".yaw_max", 0);
        if (auto r = opt("omega_max")) sp.omega_max = number(path, r, at + ".omega_max", 0);
        if (auto r = opt("omega_z_max")) sp.omega_z_max = number(path, r, at + ".omega_z_max", 0);
      } else if (type == "uniform" || type == "normal" || type == "list") {
        const YAML::Node k = need("key");
        sp.key = k.Scalar();
        if (!is_numeric_scenario_key(sp.key))
          fail(path, k, at + ".key", "not a numeric scenario key (e.g. initial_state.theta, model.epsilon, controller.gains.c11)");
        if (type == "uniform") {
          sp.kind = SamplerSpec::Kind::uniform;
          sp.low = number(path, need("low"), at + ".low");
          sp.high = number(path, need("high"), at + ".high");
          if (!(sp.high >= sp.low)) fail(path, n["high"], at + ".high", "expected high >= low");
        } else if (type == "normal") {
          sp.kind = SamplerSpec::Kind::normal;
          sp.mean = number(path, need("mean"), at + ".mean");
          sp.std = number(path, need("std"), at + ".std", 0);
        } else {
          sp.kind = SamplerSpec::Kind::list;
          const YAML::Node v = need("values");
          if (!v.IsSequence() || v.size() == 0) fail(path, v, at + ".values", "expected a non-empty list of numbers");
          for (std::size_t j = 0; j < v.size(); ++j) sp.values.push_back(number(path, v[j], at + ".values"));
        }
      } else if (type == "states") {
        sp.kind = SamplerSpec::Kind::states;
        const YAML::Node v = need("values");
        if (!v.IsSequence() || v.size() == 0) fail(path, v, at + ".values", "expected a non-empty list of initial states");
        for (std::size_t j = 0; j < v.size(); ++j) {
          if (!v[j].IsMap()) fail(path, v[j], at + ".values", "expected a mapping of initial_state keys");
          std::vector<std::pair<std::string, double>> st;
          for (auto it = v[j].begin(); it != v[j].end(); ++it) {
            const std::string key = "initial_state." + it->first.as<std::string>();
            if (!is_numeric_scenario_key(key)) fail(path, it->first, at + ".values", "unknown initial_state key \"" + it->first.as<std::string>() + "\"");
            st.emplace_back(key, number(path, it->second, key));
          }
          sp.states.push_back(st);
        }
        if (!c.runs) c.runs = sp.states.size();
      } else {
        fail(path, n["type"], at + ".type", "unknown sampler \"" + type + "\"; expected one of: " + kSamplerTypes);
      }
      for (auto it = n.begin(); it != n.end(); ++it) {
        const std::string k = it->first.as<std::string>();
        if (std::find(known.begin(), known.end(), k) == known.end())
          fail(path, it->first, at + "." + k, "unknown key for sampler " + type + "; expected one of: " + join(known));
      }
      for (const auto& k : sp.keys())
        if (!keys_seen.insert(k).second) fail(path, n, at, "key " + k + " is sampled twice");
      c.sampling.push_back(sp);
    }
    // one coordinate set for the sampled initial state, one attitude form (6DOF)
    bool cg = false, cp = false, angles = false, quaternion = false;
    for (const auto& k : keys_seen) {
      cg = cg || k == "initial_state.x" || k == "initial_state.vx" || k == "initial_state.y" || k == "initial_state.vy" ||
           k == "initial_state.z" || k == "initial_state.vz";
      cp = cp || k.rfind("initial_state.lambda", 0) == 0 || k.rfind("initial_state.sigma", 0) == 0;
      angles = angles || k == "initial_state.roll" || k == "initial_state.pitch" || k == "initial_state.yaw";
      quaternion = quaternion || is_quaternion_key(k);
    }
    if (cg && cp) fail(path, s, "sampling", "samples both CG (x, vx, y, vy, z, vz) and control-point (lambda_*, sigma_*) initial-state keys; use one set");
    if (angles && quaternion) fail(path, s, "sampling", "samples both angles (roll, pitch, yaw) and quaternion (qw, qx, qy, qz) initial-state keys; use one");
  }
  if (!c.runs) fail(path, root, "runs", "missing required field (number of runs)");

  // controllers: each a controller block over the template's controller
  {
    const YAML::Node ctrls = root["controllers"];
    if (!ctrls.IsMap() || ctrls.size() == 0)
      fail(path, ctrls, "controllers", "expected a mapping label -> controller block");
    for (auto it = ctrls.begin(); it != ctrls.end(); ++it) {
      const std::string label = it->first.as<std::string>();
      if (label.empty() || label.find(',') != std::string::npos || label.find('"') != std::string::npos)
        fail(path, it->first, "controllers", "a controller label must be non-empty, without commas or quotes");
      std::vector<Override> ov = common;
      if (it->second.IsMap()) fragment_overrides(path, it->second, "controller", ov);
      else if (!it->second.IsNull()) fail(path, it->second, "controllers." + label, "expected a mapping (controller block)");
      ControllerVariant v;
      v.label = label;
      const YAML::Node sc = root["scenario"];
      if (sc.IsScalar()) {
        const fs::path p = fs::path(path).parent_path() / sc.Scalar();
        if (!fs::exists(p)) fail(path, sc, "scenario", "no such scenario file " + p.string());
        v.scenario = load_scenario_file(p.string(), ov);
      } else if (sc.IsMap()) {
        YAML::Node fresh = load_root()["scenario"];  // a fresh copy, with this file's marks
        v.scenario = load_scenario_node(fresh, path, ov);
      } else {
        fail(path, sc, "scenario", "expected a scenario file name or an inline scenario mapping");
      }
      c.controllers.push_back(std::move(v));
    }
  }

  // every sampler fits the template's model, and every sampled key applies to it (probed on the
  // first variant: `controllers` blocks change only the controller, so all share the model)
  {
    const Scenario& tpl = c.controllers.front().scenario;
    const bool rigid = is_rigid_body_model(tpl.model.type);
    const YAML::Node s = root["sampling"];
    for (std::size_t i = 0; i < c.sampling.size(); ++i) {
      const SamplerSpec& sp = c.sampling[i];
      const YAML::Node n = s[i];
      const std::string at = "sampling[" + std::to_string(i) + "]";
      if (sp.kind == SamplerSpec::Kind::thesis_3_64 && rigid)
        fail(path, n["type"], at + ".type",
             "thesis-3.64 samples the PVTOL's initial state (lambda, sigma, theta, omega), but the template's "
             "model is " + tpl.model.type + " (6DOF); use thesis-3.64-6dof");
      if (sp.kind == SamplerSpec::Kind::thesis_3_64_6dof && !rigid)
        fail(path, n["type"], at + ".type",
             "thesis-3.64-6dof samples a 6DOF initial state, but the template's model is " + tpl.model.type +
                 "; use thesis-3.64, or a model.type vtol6 or symmetric-vtol template");
      for (const auto& k : sp.keys()) {
        Scenario probe = tpl;
        const std::string e = set_scenario_number(probe, k, 0.5);  // in range or not: only the key
        if (e.rfind("not a numeric scenario key", 0) != 0) continue;
        if (sp.kind == SamplerSpec::Kind::states) {
          const YAML::Node v = n["values"];
          for (std::size_t j = 0; j < v.size(); ++j)
            for (auto it = v[j].begin(); it != v[j].end(); ++it)
              if ("initial_state." + it->first.as<std::string>() == k)
                fail(path, it->first, at + ".values", k + ": " + e);
        }
        if (n["key"]) fail(path, n["key"], at + ".key", e);
        fail(path, n, at, k + ": " + e);
      }
    }
  }

  // the plant: every controller runs on the template's model, and its metrics are the campaign's
  c.model_type = c.controllers.empty() ? std::string("pvtol") : c.controllers.front().scenario.model.type;
  {
    const PlantEntry& plant = plant_entry(c.model_type);
    if (root["metrics"]) {
      const YAML::Node m = root["metrics"];
      for (std::size_t i = 0; i < m.size(); ++i) {
        const std::string name = m[i].Scalar();
        if (!plant.find_metric(name))
          fail(path, m[i], "metrics",
               "unknown metric \"" + name + "\" for model " + c.model_type + "; expected one of: " +
                   join(plant.metric_names()));
        c.metrics.push_back(name);
      }
    } else {
      c.metrics = {"cost_mu", "cost_u1", "cost_u2", "cost_total", "peak_abs_u2", "settle_time"};
    }
  }

  // fingerprint: the resolved campaign (after --set) and every resolved scenario
  {
    YAML::Emitter em;
    em << root;
    std::string f = std::string("vtolkit campaign v1\n") + em.c_str() + "\n";
    for (const auto& v : c.controllers) f += "--- " + v.label + "\n" + v.scenario.resolved_yaml + "\n";
    c.fingerprint = f;
  }
  return c;
}

struct RunRow {
  std::string text;  ///< the CSV rows of one run (all controllers)
};

std::string csv_number(double v) { return std::isfinite(v) ? format_double(v) : std::string(); }

}  // namespace

/// Sample run i: the values of every sampled key, in sampled_keys() order.
std::vector<double> sample_run(const CampaignSpec& c, std::uint64_t i) {
  std::vector<double> out;
  for (std::size_t j = 0; j < c.sampling.size(); ++j) {
    const SamplerSpec& s = c.sampling[j];
    RandomStream rs(c.seed, i, static_cast<std::uint32_t>(j));
    switch (s.kind) {
      case SamplerSpec::Kind::thesis_3_64: {
        // (3.64): |lambda| <= R1, |sigma| <= R2, |theta| <= theta_max, |omega| <= omega_max
        auto disc = [&](double radius, double& a, double& b) {
          const double u = rs.uniform(), phi = rs.uniform(0.0, 2 * 3.141592653589793);
          const double r = radius * (s.area_reading ? std::sqrt(u) : u);
          a = r * std::cos(phi);
          b = r * std::sin(phi);
        };
        double lx, ly, sx, sy;
        disc(s.position_radius, lx, ly);
        disc(s.velocity_radius, sx, sy);
        const double th = rs.uniform(-s.theta_max, s.theta_max);
        const double om = rs.uniform(-s.omega_max, s.omega_max);
        out.insert(out.end(), {lx, sx, ly, sy, th, om});
        break;
      }
      case SamplerSpec::Kind::thesis_3_64_6dof: {
        // The 6DOF analogue of (3.64), 12 draws in this order:
        //  * lambda in the ball |lambda| <= position_radius, then sigma in |sigma| <= velocity_radius:
        //    radius r = R u (radius-angle, the default, as thesis-3.64) or R u^(1/3) (area: uniform
        //    in volume), then the direction uniform on the unit sphere (z uniform in [-1, 1],
        //    azimuth uniform in [0, 2 pi));
        //  * attitude: tilt alpha of the thrust axis r3 = R ez from Ez uniform in [0, tilt_max]
        //    (area: cos alpha uniform in [cos tilt_max, 1], r3 uniform on the spherical cap), tilt
        //    azimuth beta uniform in [0, 2 pi), yaw psi uniform in [-yaw_max, yaw_max];
        //    q = q_axis((-sin beta, cos beta, 0), alpha) (x) q_z(psi) (Hamilton, (w, x, y, z)), so
        //    that r3 = R(q) ez = (sin alpha cos beta, sin alpha sin beta, cos alpha); the sampler
        //    normalises q (a unit quaternion to rounding);
        //  * body rate: (omega_x, omega_y) in the disc of radius omega_max (r = R u, or R sqrt(u)
        //    with reading area; angle uniform), omega_z uniform in [-omega_z_max, omega_z_max]
        //    (default 0: yaw is decoupled, tau_z = -k wz).
        constexpr double pi = 3.141592653589793;
        auto ball = [&](double radius, double* a) {
          const double u = rs.uniform();
          const double z = rs.uniform(-1.0, 1.0), phi = rs.uniform(0.0, 2 * pi);
          const double r = radius * (s.area_reading ? std::cbrt(u) : u);
          const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
          a[0] = r * rho * std::cos(phi);
          a[1] = r * rho * std::sin(phi);
          a[2] = r * z;
        };
        double lam[3], sig[3];
        ball(s.position_radius, lam);
        ball(s.velocity_radius, sig);
        const double ua = rs.uniform();
        const double c0 = std::cos(s.tilt_max);
        const double alpha =
            s.area_reading ? std::acos(std::min(1.0, c0 + (1.0 - c0) * ua)) : s.tilt_max * ua;
        const double beta = rs.uniform(0.0, 2 * pi);
        const double psi = rs.uniform(-s.yaw_max, s.yaw_max);
        const Quaternion<double> tilt =
            quaternion_from_axis_angle(Vec3<double>(-std::sin(beta), std::cos(beta), 0.0), alpha);
        const Quaternion<double> yaw{std::cos(psi / 2), 0.0, 0.0, std::sin(psi / 2)};
        const Quaternion<double> q = normalised(tilt * yaw);
        const double uw = rs.uniform(), phw = rs.uniform(0.0, 2 * pi);
        const double rw = s.omega_max * (s.area_reading ? std::sqrt(uw) : uw);
        const double wz = rs.uniform(-s.omega_z_max, s.omega_z_max);
        out.insert(out.end(), {lam[0], lam[1], lam[2], sig[0], sig[1], sig[2], q.w, q.x, q.y, q.z,
                               rw * std::cos(phw), rw * std::sin(phw), wz});
        break;
      }
      case SamplerSpec::Kind::uniform: out.push_back(rs.uniform(s.low, s.high)); break;
      case SamplerSpec::Kind::normal: out.push_back(s.mean + s.std * rs.normal()); break;
      case SamplerSpec::Kind::list: out.push_back(s.values[i % s.values.size()]); break;
      case SamplerSpec::Kind::states: {
        const auto& st = s.states[i % s.states.size()];
        for (const auto& k : s.keys()) {
          double v = 0;
          for (const auto& [name, val] : st)
            if (name == k) v = val;
          out.push_back(v);
        }
        break;
      }
    }
  }
  return out;
}

namespace {

std::string header_line(const CampaignSpec& c) {
  std::string h = "run,controller";
  for (const auto& k : c.sampled_keys()) h += "," + k;
  h += ",status,t_end";
  for (const auto& m : campaign_metric_names(c)) h += "," + m;
  h += ",steps,rhs_evaluations,events";
  return h;
}

RunRow execute_run(const CampaignSpec& c, std::uint64_t i) {
  const std::vector<double> values = sample_run(c, i);
  const std::vector<std::string> keys = c.sampled_keys();
  std::string text;
  for (const auto& v : c.controllers) {
    Scenario s = v.scenario;
    std::string invalid;
    bool sampled_quaternion = false;
    for (std::size_t k = 0; k < keys.size() && invalid.empty(); ++k) {
      invalid = set_scenario_number(s, keys[k], values[k]);
      sampled_quaternion = sampled_quaternion || is_quaternion_key(keys[k]);
    }
    // a sampled attitude quaternion is used normalised (any q != 0; the scenario parse, by
    // contrast, accepts only |q| within 1e-3 of 1)
    if (invalid.empty() && sampled_quaternion && s.initial_state.rigid_body) {
      auto& q = s.initial_state.rigid_body->quaternion;
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(norm > 0) || !std::isfinite(norm)) invalid = "sampled quaternion is zero";
      else for (double& x : q) x /= norm;
    }
    const auto& names = campaign_metric_names(c);
    text += std::to_string(i) + "," + v.label;
    for (double x : values) text += "," + csv_number(x);
    if (!invalid.empty()) {
      text += ",invalid,0";
      for (std::size_t m = 0; m < names.size(); ++m) text += ",";
      text += ",0,0,0\n";
      continue;
    }
    RunResult r;
    try {
      r = run_scenario(s, false);
    } catch (const std::exception&) {
      text += ",failed,0";
      for (std::size_t m = 0; m < names.size(); ++m) text += ",";
      text += ",0,0,0\n";
      continue;
    }
    text += std::string(",") + to_string(r.report.status) + "," + csv_number(r.report.t_end);
    for (const auto& name : names) {  // the plant's metrics; an undefined one is an empty field
      const std::optional<double> x = r.metric(name);
      text += "," + (x ? csv_number(*x) : std::string());
    }
    text += "," + std::to_string(r.report.steps) + "," + std::to_string(r.report.rhs_evaluations) +
            "," + std::to_string(r.report.events) + "\n";
  }
  return {std::move(text)};
}

/// Complete runs already in a partial runs file; truncates a torn tail. Returns the next index.
std::uint64_t recover_partial(const std::string& path, const std::string& header,
                              std::size_t n_controllers) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw ConfigError(path, 1, 1, "", "the partial runs file does not match this campaign's columns");
  std::uint64_t next = 0;
  std::size_t in_run = 0;
  std::streamoff good_end = in.tellg();
  std::streamoff pos = good_end;
  while (true) {
    const std::streampos before = in.tellg();
    if (!std::getline(in, line)) break;
    if (in.eof()) break;  // no newline: a torn last line
    pos = in.tellg();
    (void)before;
    const std::string idx = line.substr(0, line.find(','));
    if (idx != std::to_string(next)) break;
    if (++in_run == n_controllers) {
      in_run = 0;
      ++next;
      good_end = pos;
    }
  }
  in.close();
  fs::resize_file(path, static_cast<std::uintmax_t>(good_end));
  return next;
}

}  // namespace

CampaignOutcome run_campaign(const CampaignSpec& c, const CampaignOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  CampaignOutcome out;
  const fs::path dir(o.output_dir);
  fs::create_directories(dir);
  const std::string spec_path = (dir / "campaign.yaml").string();
  const std::string partial = (dir / "runs.csv.partial").string();
  const std::string final_runs = (dir / "runs.csv").string();
  const std::string summary = (dir / "summary.json").string();
  const std::string header = header_line(c);

  std::uint64_t start = 0;
  if (o.resume) {
    std::ifstream in(spec_path);
    std::stringstream b;
    b << in.rdbuf();
    if (!in || b.str() != c.fingerprint)
      throw ConfigError(spec_path, 1, 1, "", "--resume: this directory holds a different campaign (or none); its campaign.yaml does not match");
    if (fs::exists(final_runs) && !fs::exists(partial)) {
      start = c.runs;  // complete: only the summary is (re)written
    } else if (fs::exists(partial)) {
      start = recover_partial(partial, header, c.controllers.size());
    }
    out.runs_resumed = start;
  } else {
    if (fs::exists(partial))
      throw ConfigError(partial, 1, 1, "", "an interrupted campaign is here; continue it with --resume or remove the directory");
    fs::remove(final_runs);
    fs::remove(summary);
    write_file_atomically(spec_path, [&](std::ostream& s) { s << c.fingerprint; });
  }

  if (start < c.runs) {
    if (!fs::exists(partial)) {
      std::ofstream f(partial, std::ios::binary);
      f << header << "\n";
    }
    std::ofstream f(partial, std::ios::binary | std::ios::app);
    if (!f) throw std::runtime_error(partial + ": cannot open for writing");
    const unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    std::uint64_t next = start, done = start;
    std::size_t pending = 0;
    const auto t_start = std::chrono::steady_clock::now();
    auto last_draw = t_start;
    bool stopped = false;
    auto progress = [&](bool final_draw) {
      if (!o.progress) return;
      const auto now = std::chrono::steady_clock::now();
      if (!final_draw && now - last_draw < std::chrono::milliseconds(200)) return;
      last_draw = now;
      const double el = std::chrono::duration<double>(now - t_start).count();
      const double rate = el > 0 ? double(done - start) / el : 0;
      const double eta = rate > 0 ? double(c.runs - done) / rate : 0;
      const int width = 30;
      const int filled = static_cast<int>(width * double(done) / double(c.runs));
      std::fprintf(stderr, "\r[%s%s] %llu/%llu runs  %.0f runs/s  ETA %.1f s ", std::string(filled, '=').c_str(),
                   std::string(width - filled, ' ').c_str(), (unsigned long long)done,
                   (unsigned long long)c.runs, rate, eta);
      if (final_draw) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
    tbb::parallel_pipeline(
        4 * threads,
        tbb::make_filter<void, std::uint64_t>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& fc) -> std::uint64_t {
              const bool interrupted = (o.stop && o.stop->load()) ||
                                       (o.stop_after && next - start >= o.stop_after);
              if (next >= c.runs || interrupted) {
                stopped = interrupted && next < c.runs;
                fc.stop();
                return 0;
              }
              return next++;
            }) &
            tbb::make_filter<std::uint64_t, RunRow>(
                tbb::filter_mode::parallel, [&](std::uint64_t i) { return execute_run(c, i); }) &
            tbb::make_filter<RunRow, void>(tbb::filter_mode::serial_in_order, [&](RunRow r) {
              f << r.text;
              ++done;
              if (++pending >= o.batch) {
                f.flush();
                pending = 0;
              }
              progress(false);
            }));
    f.flush();
    if (!f) throw std::runtime_error(partial + ": write failed");
    f.close();
    progress(true);
    out.runs_done = done;
    if (stopped || done < c.runs) {
      out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return out;
    }
    fs::rename(partial, final_runs);
  }
  out.runs_done = c.runs;

  SummaryRequest rq;
  rq.runs_csv = final_runs;
  for (const auto& v : c.controllers) rq.controllers.push_back(v.label);
  rq.metrics = c.metrics;
  const SummaryResult sr = summarize_runs(rq);
  nlohmann::json j;
  j["campaign"] = {{"name", c.name}, {"source", c.source}, {"description", c.description},
                   {"runs", c.runs}, {"seed", c.seed}, {"controllers", rq.controllers},
                   {"sampled_keys", c.sampled_keys()}, {"metrics", c.metrics}};
  j["statistics"] = nlohmann::json::parse(sr.json);
  // what each summarised metric measures, in its unit (the plant's definitions: every controller
  // of the campaign is measured the same way)
  const PlantEntry& plant = plant_entry(c.model_type);
  std::string defs = "metrics (model " + c.model_type + ", the same definition for every controller):\n";
  for (const auto& name : c.metrics) {
    const MetricSpec* m = plant.find_metric(name);
    j["metric_definitions"][name] = {{"unit", m->unit}, {"definition", m->definition}};
    defs += "  " + name + " [" + m->unit + "]: " + m->definition + "\n";
  }
  j["campaign"]["model"] = c.model_type;
  write_file_atomically(summary, [&](std::ostream& s) { s << j.dump(2) << "\n"; });
  out.summary_table = sr.table + defs;
  out.complete = true;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace vtolkit::app
