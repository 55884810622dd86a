// Campaign files: YAML -> a validated CampaignSpec (the sampled keys, the controller variants
// with their resolved scenarios, the fingerprint --resume compares). Kept apart from the runner
// (campaign.cpp) so that the loader builds without the simulation code (the fuzz harness of
// fuzz/ compiles only this, the scenario parser and the parameter table).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "campaign/campaign.hpp"
#include "registry/parameters.hpp"
#include "registry/registry.hpp"
#include "scenario/yaml_input.hpp"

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

/// Largest number of runs of one campaign.
constexpr std::uint64_t kMaxRuns = 10'000'000;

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
      if (!state_keys.empty() || states.empty()) return state_keys;
      std::vector<std::string> k;  // not indexed (a spec built by hand): the same order
      std::set<std::string> seen;
      for (const auto& st : states)
        for (const auto& [name, v] : st)
          if (seen.insert(name).second) k.push_back(name);
      return k;
    }
  }
  return {};
}

void SamplerSpec::index_states() {
  state_keys.clear();
  std::map<std::string, std::size_t> column;
  for (const auto& st : states)
    for (const auto& [name, v] : st)
      if (column.emplace(name, state_keys.size()).second) state_keys.push_back(name);
  state_table.assign(states.size() * state_keys.size(), 0.0);
  for (std::size_t r = 0; r < states.size(); ++r)
    for (const auto& [name, v] : states[r]) state_table[r * state_keys.size() + column.at(name)] = v;  // last wins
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

std::vector<const RunQuantitySpec*> campaign_quantities(const CampaignSpec& c) {
  std::vector<const RunQuantitySpec*> q;
  for (const auto& v : c.controllers)
    for (const auto& spec : controller_entry(v.scenario).run_quantities) {
      bool seen = false;
      for (const auto* p : q) seen = seen || p->name == spec.name;
      if (!seen) q.push_back(&spec);
    }
  return q;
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
  const std::string text = read_yaml_file(path, "campaign");
  auto load_root = [&] {
    YAML::Node r = load_yaml_text(text, path);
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
  if (root["runs"]) {
    c.runs = integer(path, root["runs"], "runs", 1);
    if (c.runs > kMaxRuns)
      fail(path, root["runs"], "runs", "expected at most " + std::to_string(kMaxRuns) + " runs (the limit of one campaign), got " + root["runs"].Scalar());
  }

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
        sp.index_states();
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
        bool quantity = false;  // or a per-run quantity of one of the controllers
        std::vector<std::string> names = plant.metric_names();
        for (const auto* q : campaign_quantities(c)) {
          quantity = quantity || q->name == name;
          names.push_back(q->name);
        }
        if (!plant.find_metric(name) && !quantity)
          fail(path, m[i], "metrics",
               "unknown metric \"" + name + "\" for model " + c.model_type + "; expected one of: " +
                   join(names));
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

}  // namespace

}  // namespace vtolkit::app
