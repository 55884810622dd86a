#include "aero/fig2_12.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "aero/aero_model_file.hpp"
#include "aero/rbf_fit.hpp"
#include "io/atomic_file.hpp"
#include "vtolkit/aero/first_order_model.hpp"

namespace vtolkit::app {
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kReMin = 1e3, kReMax = 1e7;  // the thesis's Re axis is normalised; its range is lost
constexpr int kSampleRe = 41, kSampleAlpha = 41, kSurface = 61;

std::string fmt(double v, int prec = 3) {
  if (std::isinf(v)) return "inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

double re_at(double eta) { return std::exp(std::log(kReMin) + eta * (std::log(kReMax) - std::log(kReMin))); }

struct Variant {
  const char* label;
  const char* what;
  RbfFitOptions options;
  RbfFitResult fit;
  double rms = 0, max = 0;  ///< against the first-order surface on the 61 x 61 grid
};

}  // namespace

ReproductionInfo fig_2_12_info() {
  return {"fig2.12",
          "Figs 2.11-2.12: cylinder cross-flow CN(Re) spline; first-order surface CN(Re, alpha) (2.55) "
          "and RBF networks (2.61) fitted to samples of it, with the fit error",
          "data/aero/cylinder_cross_flow_cd.csv"};
}

ReproduceResult reproduce_fig_2_12(const ReproduceOptions& o) {
  ReproduceResult res;
  res.output_dir = o.output_dir;
  fs::create_directories(o.output_dir);
  auto path = [&](const std::string& name) { return (fs::path(o.output_dir) / name).string(); };
  const auto fit_a = aero::cylinder_first_order_model<double>(aero::CylinderCrossFlowFit::fit_a);
  const auto fit_b = aero::cylinder_first_order_model<double>(aero::CylinderCrossFlowFit::fit_b);

  // Fig. 2.11: CN(Re, 0) -- the C2 monotone spline through both fits
  const std::string curve = path("fig2.11_cross_flow_cd.csv"), table = path("fig2.11_table.csv");
  write_file_atomically(curve, [&](std::ostream& out) {
    out << "Re,cd_fit_a,cd_fit_b\n";
    for (int k = 0; k <= 600; ++k) {
      const double re = std::exp(std::log(0.5) + (std::log(2e7) - std::log(0.5)) * k / 600.0);
      out << format_double(re) << "," << format_double(fit_a.cross_flow(re)) << ","
          << format_double(fit_b.cross_flow(re)) << "\n";
    }
  });
  write_file_atomically(table, [&](std::ostream& out) {
    out << "Re,cd_fit_a,cd_fit_b\n";
    for (int i = 0; i < aero::CylinderCrossFlowTable::size; ++i)
      out << format_double(aero::CylinderCrossFlowTable::reynolds[i]) << ","
          << format_double(aero::CylinderCrossFlowTable::cd_fit_a[i]) << ","
          << format_double(aero::CylinderCrossFlowTable::cd_fit_b[i]) << "\n";
  });

  // samples of the first-order surface (fit A): log-uniform in Re, uniform in alpha
  std::vector<AeroSample> samples;
  for (int i = 0; i < kSampleRe; ++i)
    for (int j = 0; j < kSampleAlpha; ++j) {
      AeroSample s;
      s.re = re_at(double(i) / (kSampleRe - 1));
      s.alpha = -kPi / 2 + kPi * j / (kSampleAlpha - 1);
      s.cn = fit_a.normal(s.re, std::sin(s.alpha));  // (2.55)
      s.line = int(samples.size()) + 2;
      samples.push_back(s);
    }
  const std::string samples_csv = path("fig2.12_samples.csv");
  write_file_atomically(samples_csv, [&](std::ostream& out) {
    out << "# samples of the first-order model (2.55) on the cylinder's cross-flow CD(Re) fit A\n"
           "Re,alpha,CN\n";
    for (const AeroSample& s : samples)
      out << format_double(s.re) << "," << format_double(s.alpha) << "," << format_double(s.cn) << "\n";
  });

  Variant variants[2];
  variants[0].label = "thesis";
  variants[0].what = "10 x 24: CN = g^T w (2.61), centres on [0, 1]^2 (no padding)";
  variants[0].options.basis = aero::RbfBasis::thesis;
  variants[0].options.pad = 0;
  variants[0].options.n_sin = 10;
  variants[0].options.n_re = 24;
  variants[1].label = "cross_flow";
  variants[1].what = "6 x 40: CN = (1 - sin^2 alpha) g^T w, 1 padding centre per end (vtolkit defaults)";
  variants[1].options.basis = aero::RbfBasis::cross_flow;
  variants[1].options.pad = 1;
  variants[1].options.n_sin = 6;
  variants[1].options.n_re = 40;
  for (Variant& v : variants) {
    v.options.re_range = std::make_pair(kReMin, kReMax);
    v.fit = fit_rbf(samples, v.options);
    const std::string yaml = path(std::string("fig2.12_rbf_") + v.label + ".yaml");
    RbfModelProvenance p{"vtolkit reproduce fig2.12", samples_csv, &v.fit};
    write_file_atomically(yaml, [&](std::ostream& out) { write_rbf_model(out, v.fit.network, p); });
    res.files.push_back(yaml);
  }

  // the surfaces on a finer grid than the samples
  const std::string surfaces = path("fig2.12_surfaces.csv");
  double sq[2] = {0, 0};
  write_file_atomically(surfaces, [&](std::ostream& out) {
    out << "sin_alpha,re,re_normalised,cn_first_order,cn_rbf_thesis,cn_rbf_cross_flow\n";
    for (int i = 0; i < kSurface; ++i)
      for (int j = 0; j < kSurface; ++j) {
        const double s = -1 + 2.0 * i / (kSurface - 1), eta = double(j) / (kSurface - 1), re = re_at(eta);
        const double cn = fit_a.normal(re, s);
        out << format_double(s) << "," << format_double(re) << "," << format_double(eta) << ","
            << format_double(cn);
        for (int k = 0; k < 2; ++k) {
          const double r = variants[k].fit.network.normal(re, s);
          out << "," << format_double(r);
          sq[k] += (r - cn) * (r - cn);
          variants[k].max = std::max(variants[k].max, std::abs(r - cn));
        }
        out << "\n";
      }
  });
  for (int k = 0; k < 2; ++k) variants[k].rms = std::sqrt(sq[k] / (kSurface * kSurface));
  res.files.insert(res.files.begin(), {curve, table, samples_csv, surfaces});

  std::ostringstream t;
  t << fig_2_12_info().thesis << "\n"
    << "first-order model: CN(Re, alpha) = CN(Re, 0) cos^2 alpha (2.55), CN(Re, 0) = C2 monotone quintic "
       "spline in ln Re through the cylinder's cross-flow CD fit A ("
    << fit_a.cross_flow_cd.size() << " points, " << fit_a.cross_flow_cd.curvature_reductions()
    << " knot curvatures reduced to keep it monotone)\n"
    << "Re axis: " << fmt(kReMin) << " .. " << fmt(kReMax)
    << ", log-normalised to [0, 1] (the thesis normalises Re; its range is not in the text)\n"
    << "samples: " << samples.size() << " = " << kSampleRe << " (log-uniform Re) x " << kSampleAlpha
    << " (uniform alpha); two networks of 240 centres each, kappa = spacing, SVD, 20% held out:\n"
    << "the thesis basis spends its centres on both axes, the cross-flow basis (whose cos^2 alpha is\n"
    << "built in) on Re, where the drag crisis needs them\n\n";
  char line[320];
  std::snprintf(line, sizeof line, "%-12s %-10s %-10s %-10s %-10s %-10s %-10s %-9s\n", "network",
                "rms(fit)", "max(fit)", "rms(held)", "max(held)", "rms(grid)", "max(grid)", "cond(G)");
  t << line;
  for (const Variant& v : variants) {
    std::snprintf(line, sizeof line, "%-12s %-10s %-10s %-10s %-10s %-10s %-10s %-9s  %s\n", v.label,
                  fmt(v.fit.all.rms).c_str(), fmt(v.fit.all.max).c_str(), fmt(v.fit.holdout.rms).c_str(),
                  fmt(v.fit.holdout.max).c_str(), fmt(v.rms).c_str(), fmt(v.max).c_str(),
                  fmt(v.fit.condition_number).c_str(), v.what);
    t << line;
  }
  t << "(grid: against the first-order surface on " << kSurface << " x " << kSurface
    << " points between the samples; the largest errors sit at the drag crisis, Re ~ 3e5)\n";
  res.report = t.str();

  if (o.plot) {
    const std::string png = path("fig2.12.png");
    const std::string script = (fs::path(o.data_dir) / "scripts" / "plot_aero.py").string();
    const std::string cmd = "'" + o.python + "' '" + script + "' '" + png + "' '" + surfaces + "' '" +
                            curve + "' '" + table + "' 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) throw std::runtime_error("cannot run " + o.python);
    std::string output;
    char buf[512];
    while (fgets(buf, sizeof buf, p)) output += buf;
    if (pclose(p) != 0) throw std::runtime_error("plot failed (" + cmd + "):\n" + output);
    res.files.push_back(png);
  }
  return res;
}

}  // namespace vtolkit::app
