#include "aero_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "aero/aero_model_file.hpp"
#include "aero/aero_samples.hpp"
#include "aero/rbf_fit.hpp"
#include "io/atomic_file.hpp"
#include "io/output_paths.hpp"
#include "scenario/config_error.hpp"

namespace vtolkit::app {

struct AeroCommand::Options {
  std::string data, output, centres = "8x12", basis = "cross-flow", re_scale = "log", re_range,
                        solver = "svd";
  double ridge = 0, holdout = 0.2, width = 1;
  int pad = 1;
  unsigned long long seed = 1;
};

namespace {

constexpr const char* kArgs = "<command line>";

std::string fmt(double v, int prec = 4) {
  if (std::isinf(v)) return "inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

[[noreturn]] void bad_option(const std::string& option, const std::string& message) {
  throw ConfigError(kArgs, 1, 1, option, message);
}

/// "NxM" -> (N, M).
std::pair<int, int> parse_centres(const std::string& s) {
  const std::size_t x = s.find_first_of("xX");
  auto to_int = [&](const std::string& t) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (t.empty() || used != t.size())
      bad_option("--centres", "expected NxM (centres along sin alpha x along Re, e.g. 8x12), got \"" + s + "\"");
    return v;
  };
  if (x == std::string::npos)
    bad_option("--centres", "expected NxM (centres along sin alpha x along Re, e.g. 8x12), got \"" + s + "\"");
  const int n = to_int(s.substr(0, x)), m = to_int(s.substr(x + 1));
  if (n < 2 || m < 2 || n > AppRbfNetwork::max_axis || m > AppRbfNetwork::max_axis ||
      n * m > AppRbfNetwork::max_centres)
    bad_option("--centres", "expected 2 to " + std::to_string(AppRbfNetwork::max_axis) +
                                " centres per axis and at most " +
                                std::to_string(AppRbfNetwork::max_centres) + " in all, got " + s);
  return {n, m};
}

std::pair<double, double> parse_range(const std::string& s) {
  const std::size_t c = s.find(':');
  double lo = 0, hi = 0;
  bool ok = c != std::string::npos;
  if (ok) {
    try {
      std::size_t u1 = 0, u2 = 0;
      const std::string a = s.substr(0, c), b = s.substr(c + 1);
      lo = std::stod(a, &u1);
      hi = std::stod(b, &u2);
      ok = u1 == a.size() && u2 == b.size() && std::isfinite(lo) && std::isfinite(hi);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok) bad_option("--re-range", "expected LO:HI (e.g. 1e3:1e7), got \"" + s + "\"");
  if (!(hi > lo)) bad_option("--re-range", "expected LO < HI, got " + s);
  return {lo, hi};
}

void check_output_target(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) bad_option("-o", path + ": no directory " + dir.string());
  if (fs::is_directory(target, ec)) bad_option("-o", path + ": is a directory");
  if (access(dir.c_str(), W_OK) != 0) bad_option("-o", path + ": directory " + dir.string() + " is not writable");
}

void print_errors(std::ostream& out, const char* label, const FitErrors& e) {
  char line[256];
  std::snprintf(line, sizeof line, "  %-34s rms %-10s max %-10s (%zu points)\n", label,
                fmt(e.rms, 3).c_str(), fmt(e.max, 3).c_str(), e.points);
  out << line;
}

int fit(const AeroCommand::Options&, int argc, char** argv);

}  // namespace

AeroCommand::AeroCommand(CLI::App& app) : o_(std::make_shared<Options>()) {
  aero_ = app.add_subcommand("aero", "aerodynamic models (thesis 2.4.4): fit an RBF network to CN data");
  aero_->require_subcommand(1);
  fit_ = aero_->add_subcommand(
      "fit",
      "fit the RBF network (2.58)-(2.69) to measured CN: CSV with header Re,alpha,CN (alpha in "
      "radians); reports RMS, max and held-out error and the conditioning; -o writes the model "
      "YAML (atomically) that scenarios reference");
  fit_->add_option("data", o_->data, "CSV file with columns Re,alpha,CN")->required();
  fit_->add_option("--centres", o_->centres, "centre grid NxM: N along sin alpha, M along Re (default 8x12)");
  fit_->add_option("--ridge", o_->ridge, "ridge regularisation lambda >= 0: min |Y - Gw|^2 + lambda |w|^2 (default 0)");
  fit_->add_option("--holdout", o_->holdout, "fraction of points held out for the error estimate, in [0, 1) (default 0.2)");
  fit_->add_option("--seed", o_->seed, "selects the held-out points (default 1)");
  fit_->add_option("--basis", o_->basis, "cross-flow: CN = (1 - sin^2 alpha) g^T w (0 in axial flow; default) | thesis: CN = g^T w (2.61)");
  fit_->add_option("--re-scale", o_->re_scale, "log (default) | linear: how Re is normalised to [0, 1]");
  fit_->add_option("--re-range", o_->re_range, "LO:HI, the Re span of the centres (default: the data's)");
  fit_->add_option("--pad", o_->pad, "of the centres per axis, how many lie beyond each end of the data range (default 1; 0 = the thesis's grid over the data; 2 or more improves the edges further but needs data denser than the centres there, or a --ridge: watch cond(G))");
  fit_->add_option("--width", o_->width, "Gaussian width kappa as a multiple of the centre spacing (default 1)");
  fit_->add_option("--solver", o_->solver, "svd (default) | qr: the least-squares factorisation");
  fit_->add_option("-o,--output", o_->output, "write the fitted model as YAML");
}

bool AeroCommand::parsed() const { return aero_->parsed(); }

int AeroCommand::run(int argc, char** argv) const {
  if (fit_->parsed()) return fit(*o_, argc, argv);
  return 2;
}

namespace {

int fit(const AeroCommand::Options& o, int argc, char** argv) {
  RbfFitOptions f;
  std::tie(f.n_sin, f.n_re) = parse_centres(o.centres);
  if (!(o.ridge >= 0) || !std::isfinite(o.ridge)) bad_option("--ridge", "expected a finite number >= 0, got " + fmt(o.ridge));
  if (!(o.holdout >= 0 && o.holdout < 1)) bad_option("--holdout", "expected a fraction in [0, 1), got " + fmt(o.holdout));
  if (!(o.width > 0) || !std::isfinite(o.width)) bad_option("--width", "expected a finite number > 0, got " + fmt(o.width));
  if (o.basis == "cross-flow") f.basis = aero::RbfBasis::cross_flow;
  else if (o.basis == "thesis") f.basis = aero::RbfBasis::thesis;
  else bad_option("--basis", "unknown value \"" + o.basis + "\"; expected one of: cross-flow, thesis");
  if (o.re_scale == "log") f.re_scale = aero::ReynoldsScale::log;
  else if (o.re_scale == "linear") f.re_scale = aero::ReynoldsScale::linear;
  else bad_option("--re-scale", "unknown value \"" + o.re_scale + "\"; expected one of: log, linear");
  if (o.solver == "svd") f.solver = RbfSolver::svd;
  else if (o.solver == "qr") f.solver = RbfSolver::qr;
  else bad_option("--solver", "unknown value \"" + o.solver + "\"; expected one of: svd, qr");
  if (!o.re_range.empty()) {
    f.re_range = parse_range(o.re_range);
    if (f.re_scale == aero::ReynoldsScale::log && !(f.re_range->first > 0))
      bad_option("--re-range", "expected LO > 0 on the log Re scale, got " + o.re_range);
  }
  if (o.pad < 0 || f.n_sin < 2 + 2 * o.pad || f.n_re < 2 + 2 * o.pad)
    bad_option("--pad", "expected 0 <= pad <= (centres - 2)/2 along both axes, got " + std::to_string(o.pad) +
                            " for --centres " + o.centres);
  f.pad = o.pad;
  f.ridge = o.ridge;
  f.holdout = o.holdout;
  f.width_factor = o.width;
  f.seed = o.seed;
  if (!o.output.empty()) check_output_target(o.output);
  if (!o.output.empty() && same_file(o.output, o.data))
    bad_option("-o", o.output + " is the data file; choose another output");

  const AeroSamples data = read_aero_samples(o.data, f.re_scale == aero::ReynoldsScale::linear);
  RbfFitResult r;
  try {
    r = fit_rbf(data.points, f);
  } catch (const RbfFitError& e) {
    throw ConfigError(data.source, data.last_line, 1, "data", e.what());
  }

  double re_lo = INFINITY, re_hi = -INFINITY, a_lo = INFINITY, a_hi = -INFINITY, c_lo = INFINITY, c_hi = -INFINITY;
  for (const AeroSample& s : data.points) {
    re_lo = std::min(re_lo, s.re);
    re_hi = std::max(re_hi, s.re);
    a_lo = std::min(a_lo, s.alpha);
    a_hi = std::max(a_hi, s.alpha);
    c_lo = std::min(c_lo, s.cn);
    c_hi = std::max(c_hi, s.cn);
  }
  std::ostream& out = std::cout;
  out << data.source << ": " << data.points.size() << " points (" << r.distinct_re << " distinct Re, "
      << r.distinct_sin << " distinct alpha), Re " << fmt(re_lo) << " .. " << fmt(re_hi)
      << ", alpha " << fmt(a_lo) << " .. " << fmt(a_hi) << " rad, CN " << fmt(c_lo) << " .. " << fmt(c_hi) << "\n";
  const AppRbfNetwork& n = r.network;
  out << "network: " << n.n_sin << " x " << n.n_re << " = " << n.centres()
      << " Gaussian centres (" << n.pad_sin << " beyond each end per axis; basis " << to_string(n.basis) << ", Re " << to_string(n.re_scale)
      << " over " << fmt(n.re_min) << " .. " << fmt(n.re_max) << "), kappa " << fmt(n.width_sin, 3)
      << " x " << fmt(n.width_re, 3) << " (normalised), memory " << n.centres() * sizeof(double)
      << " bytes of weights\n";
  out << "design matrix G: " << r.rows << " x " << r.cols << ", singular values " << fmt(r.sigma_max, 3)
      << " .. " << fmt(r.sigma_min, 3) << ", cond(G) " << fmt(r.condition_number, 3)
      << " (the normal equations (2.69) would face cond(G^T G) = " << fmt(r.condition_number * r.condition_number, 3)
      << "), rank " << r.rank << " of " << r.cols << "\n";
  out << "solver: " << (f.solver == RbfSolver::svd ? "SVD" : "column-pivoting Householder QR")
      << ", ridge " << fmt(f.ridge);
  if (f.ridge > 0) out << " (cond of [G; sqrt(lambda) I] " << fmt(r.regularised_condition, 3) << ")";
  out << ", |w| " << fmt(r.weight_norm, 3) << ", " << fmt(r.seconds * 1e3, 3) << " ms\n";
  out << "errors (CN - fit):\n";
  if (r.holdout.points) {
    print_errors(out, "fit on the training points", r.training);
    print_errors(out, "held out (not used in that fit)", r.holdout);
  }
  print_errors(out, "final model, all points", r.all);
  if (r.condition_number > 1e8 && f.ridge == 0)
    out << "warning: cond(G) > 1e8: the weights are ill-determined and the network can swing between "
           "the data points (a random hold-out of gridded data does not show it; with "
        << r.distinct_re << " distinct Re values for " << f.n_re
        << " centres along Re); check it on a finer grid, or use fewer centres, less --pad, or --ridge\n";
  if (r.rank < int(r.cols))
    out << "warning: G is rank deficient (some centres have no data near them); the SVD solution "
           "is the minimum-norm one -- consider fewer centres or --ridge\n";

  if (!o.output.empty()) {
    std::string command = "vtolkit";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    RbfModelProvenance p{command, o.data, &r};
    write_file_atomically(o.output, [&](std::ostream& os) { write_rbf_model(os, r.network, p); });
    out << "wrote " << o.output << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace vtolkit::app
