#include "aero/aero_model_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.hpp"
#include "scenario/config_error.hpp"
#include "scenario/yaml_input.hpp"

namespace vtolkit::app {
namespace {

[[noreturn]] void fail(const std::string& source, const YAML::Node& node, const std::string& key,
                       const std::string& message) {
  int line = 1, col = 1;
  if (node.IsDefined()) {
    const YAML::Mark m = node.Mark();
    if (m.line >= 0) {
      line = m.line + 1;
      col = m.column + 1;
    }
  }
  throw ConfigError(source, line, col, key, message);
}

double number(const std::string& source, const YAML::Node& node, const std::string& key) {
  double v = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v))
    fail(source, node, key, "expected a number" + (node.IsScalar() ? ", got \"" + node.Scalar() + "\"" : std::string()));
  if (!std::isfinite(v)) fail(source, node, key, "expected a finite number, got " + node.Scalar());
  return v;
}

YAML::Node pair(const std::string& source, const YAML::Node& root, const YAML::Node& parent,
                const std::string& key) {
  const YAML::Node n = root[key];
  if (!n.IsDefined()) fail(source, parent, key, "missing required field");
  if (!n.IsSequence() || n.size() != 2) fail(source, n, key, "expected a list of two numbers [a, b]");
  return n;
}

/// Shortest round-trip text of v that YAML 1.1 readers (PyYAML) also take as a float: a mantissa
/// with a dot before any exponent ("1.0e+07", not "1e+07"), .inf / .nan.
std::string yaml_double(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::string t = format_double(v);
  const std::size_t e = t.find('e');
  if (e != std::string::npos && t.find('.') == std::string::npos) t.insert(e, ".0");
  return t;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (c == '\n') {
      q += "\\n";
      continue;
    }
    q += c;
  }
  return q + "\"";
}

}  // namespace

const char* to_string(aero::RbfBasis b) { return b == aero::RbfBasis::thesis ? "thesis" : "cross-flow"; }
const char* to_string(aero::ReynoldsScale s) { return s == aero::ReynoldsScale::log ? "log" : "linear"; }

void write_rbf_model(std::ostream& out, const AppRbfNetwork& n, const RbfModelProvenance& p) {
  out << "# vtolkit aero model: radial basis function network for the normal-drag coefficient\n"
         "# CN(Re, sin alpha), thesis (2.58)-(2.65), Gaussian centres on a uniform grid over the\n"
         "# normalised inputs xi = (sin alpha + 1)/2 and eta(Re) in [0, 1] (see\n"
         "# include/vtolkit/aero/rbf_network.hpp).\n";
  if (!p.command.empty()) out << "# made by: " << p.command << "\n";
  if (p.fit) {
    const RbfFitResult& f = *p.fit;
    out << "# fit: " << f.all.points << " points, rms " << yaml_double(f.all.rms) << ", max "
        << yaml_double(f.all.max) << "; held out " << f.holdout.points << " points: rms "
        << yaml_double(f.holdout.rms) << ", max " << yaml_double(f.holdout.max) << "\n"
        << "# design matrix G " << f.rows << " x " << f.cols << ", cond(G) = "
        << yaml_double(f.condition_number) << ", rank " << f.rank << "\n";
  }
  out << "type: rbf\n";
  out << "basis: " << to_string(n.basis)
      << "          # cross-flow: CN = (1 - sin^2 alpha) g(x)^T w;  thesis: CN = g(x)^T w (2.61)\n";
  out << "re_scale: " << to_string(n.re_scale) << "            # eta linear in ln Re (log) or in Re\n";
  out << "re_range: [" << yaml_double(n.re_min) << ", " << yaml_double(n.re_max)
      << "]   # Re at eta = 0 and 1\n";
  out << "centres: [" << n.n_sin << ", " << n.n_re << "]       # along sin alpha, along Re\n";
  out << "pad: [" << n.pad_sin << ", " << n.pad_re << "]           # of those, beyond each end of [0, 1]\n";
  out << "width: [" << yaml_double(n.width_sin) << ", " << yaml_double(n.width_re)
      << "]   # kappa along xi and eta (2.62)\n";
  out << "weights:   # one row per sin alpha centre (sin alpha = -1 first), n_re values each (2.64)\n";
  for (int i = 0; i < n.n_sin; ++i) {
    out << "  - [";
    for (int j = 0; j < n.n_re; ++j)
      out << (j ? ", " : "") << yaml_double(n.weights[std::size_t(i * n.n_re + j)]);
    out << "]\n";
  }
  if (p.fit || !p.source.empty()) {
    out << "fit:\n";
    if (!p.source.empty()) out << "  source: " << quoted(p.source) << "\n";
    if (p.fit) {
      const RbfFitResult& f = *p.fit;
      out << "  points: " << f.all.points << "\n  rms: " << yaml_double(f.all.rms)
          << "\n  max: " << yaml_double(f.all.max) << "\n  holdout_points: " << f.holdout.points
          << "\n  holdout_rms: " << yaml_double(f.holdout.rms)
          << "\n  holdout_max: " << yaml_double(f.holdout.max)
          << "\n  condition_number: " << yaml_double(f.condition_number) << "\n  rank: " << f.rank
          << "\n";
    }
  }
}

AppRbfNetwork load_rbf_model_text(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = load_yaml_text(text, source);  // duplicate keys, aliases, size: scenario/yaml_input.hpp
  } catch (const ConfigError& e) {
    throw ConfigError(e.file(), e.line(), e.column(), e.key(), "invalid YAML: " + e.message());
  }
  if (!root.IsMap()) fail(source, root, "", "expected a mapping (an aero model file)");
  static const char* known[] = {"type", "basis", "re_scale", "re_range", "centres", "pad", "width", "weights", "fit"};
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.Scalar();
    bool ok = false;
    for (const char* kk : known) ok = ok || k == kk;
    if (!ok)
      fail(source, it->first, k,
           "unknown key; expected one of: type, basis, re_scale, re_range, centres, pad, width, weights, fit");
  }
  const YAML::Node type = root["type"];
  if (!type.IsDefined()) fail(source, root, "type", "missing required field (rbf)");
  if (type.Scalar() != "rbf") fail(source, type, "type", "unknown value \"" + type.Scalar() + "\"; expected rbf");

  AppRbfNetwork n;
  if (const YAML::Node b = root["basis"]) {
    if (b.Scalar() == "thesis") n.basis = aero::RbfBasis::thesis;
    else if (b.Scalar() == "cross-flow") n.basis = aero::RbfBasis::cross_flow;
    else fail(source, b, "basis", "unknown value \"" + b.Scalar() + "\"; expected one of: cross-flow, thesis");
  }
  if (const YAML::Node s = root["re_scale"]) {
    if (s.Scalar() == "log") n.re_scale = aero::ReynoldsScale::log;
    else if (s.Scalar() == "linear") n.re_scale = aero::ReynoldsScale::linear;
    else fail(source, s, "re_scale", "unknown value \"" + s.Scalar() + "\"; expected one of: log, linear");
  }
  const YAML::Node range = pair(source, root, root, "re_range");
  n.re_min = number(source, range[0], "re_range");
  n.re_max = number(source, range[1], "re_range");
  if (!(n.re_max > n.re_min)) fail(source, range, "re_range", "expected re_range[0] < re_range[1]");
  if (n.re_scale == aero::ReynoldsScale::log && !(n.re_min > 0))
    fail(source, range[0], "re_range", "expected Re > 0 on the log scale");

  const YAML::Node centres = pair(source, root, root, "centres");
  int counts[2];
  for (int k = 0; k < 2; ++k) {
    const double v = number(source, centres[k], "centres");
    if (v != std::floor(v) || v < 2 || v > AppRbfNetwork::max_axis)
      fail(source, centres[k], "centres",
           "expected an integer from 2 to " + std::to_string(AppRbfNetwork::max_axis) + ", got " +
               centres[k].Scalar());
    counts[k] = int(v);
  }
  n.n_sin = counts[0];
  n.n_re = counts[1];
  if (n.centres() > AppRbfNetwork::max_centres)
    fail(source, centres, "centres", "at most " + std::to_string(AppRbfNetwork::max_centres) + " centres in all");
  if (const YAML::Node pad = root["pad"]) {
    if (!pad.IsSequence() || pad.size() != 2) fail(source, pad, "pad", "expected a list of two integers [a, b]");
    int pads[2];
    for (int k = 0; k < 2; ++k) {
      const double v = number(source, pad[k], "pad");
      if (v != std::floor(v) || v < 0 || 2 + 2 * v > counts[k])
        fail(source, pad[k], "pad",
             "expected an integer from 0 to (centres - 2)/2 = " + std::to_string((counts[k] - 2) / 2) +
                 ", got " + pad[k].Scalar());
      pads[k] = int(v);
    }
    n.pad_sin = pads[0];
    n.pad_re = pads[1];
  }

  const YAML::Node width = pair(source, root, root, "width");
  n.width_sin = number(source, width[0], "width");
  n.width_re = number(source, width[1], "width");
  if (!(n.width_sin > 0)) fail(source, width[0], "width", "expected a width > 0");
  if (!(n.width_re > 0)) fail(source, width[1], "width", "expected a width > 0");

  const YAML::Node w = root["weights"];
  if (!w.IsDefined()) fail(source, root, "weights", "missing required field");
  if (!w.IsSequence() || w.size() != std::size_t(n.n_sin))
    fail(source, w, "weights",
         "expected " + std::to_string(n.n_sin) + " rows (one per sin alpha centre), got " +
             (w.IsSequence() ? std::to_string(w.size()) : std::string("no list")));
  for (int i = 0; i < n.n_sin; ++i) {
    const YAML::Node row = w[std::size_t(i)];
    const std::string key = "weights[" + std::to_string(i) + "]";
    if (!row.IsSequence() || row.size() != std::size_t(n.n_re))
      fail(source, row, key,
           "expected " + std::to_string(n.n_re) + " numbers (one per Re centre), got " +
               (row.IsSequence() ? std::to_string(row.size()) : std::string("no list")));
    for (int j = 0; j < n.n_re; ++j)
      n.weights[std::size_t(i * n.n_re + j)] = number(source, row[std::size_t(j)], key);
  }
  if (!n.valid()) fail(source, root, "", "inconsistent network");
  return n;
}

AppRbfNetwork load_rbf_model_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path, 1, 1, "", "is a directory, not an aero model file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 1, 1, "", "cannot open the aero model file");
  std::stringstream buf;
  buf << in.rdbuf();
  return load_rbf_model_text(buf.str(), path);
}

}  // namespace vtolkit::app
