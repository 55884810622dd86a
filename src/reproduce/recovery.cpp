#include "reproduce/recovery.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "campaign/campaign.hpp"
#include "campaign/statistics.hpp"
#include "reproduce/runs_table.hpp"

namespace vtolkit::app {
namespace fs = std::filesystem;

namespace {

/// Recovered means: inside the hover set from recovery_time to the end, and recovery_time no
/// later than this (the runs last 30 s, so a recovered vehicle has held hover for >= 10 s).
constexpr double kDeadline = 20.0;

struct Bench {
  const char* file;   ///< under scenarios/recovery
  const char* title;  ///< the table's heading
  /// the realistic conditions (docs/recovery.md#realistic), as overrides of the campaign's `set`
  std::vector<std::pair<const char*, const char*>> realistic;
};
const std::vector<Bench>& benches() {
  static const std::vector<Bench> b = {
      {"symmetric_vtol_recovery.yaml",
       "symmetric ducted fan (6DOF, SI): attitude uniform over the sphere x yaw, |(wx, wy)| <= 10 rad/s, "
       "|wz| <= 5 rad/s, |lambda| <= 5 m, |sigma| <= 2 m/s",
       {{"set.actuators.thrust_min", "0"},
        {"set.actuators.thrust_max", "20"},
        {"set.actuators.lateral_max", "2"},
        {"set.actuators.torque_max", "0.05"},
        {"set.actuators.time_constant", "0.03"},
        {"set.simulation.control_rate", "200"},
        {"set.simulation.control_delay", "0.002"},
        {"set.sensors.position_std", "0.02"},
        {"set.sensors.velocity_std", "0.05"},
        {"set.sensors.attitude_std", "0.005"},
        {"set.sensors.rate_std", "0.01"}}},
      {"pvtol_recovery.yaml",
       "normalised PVTOL (g = 1, eps = 0.1): roll uniform over the circle, |omega| <= 3, |lambda| <= 5, "
       "|sigma| <= 2",
       {{"set.actuators.thrust_min", "0"},
        {"set.actuators.thrust_max", "2"},
        {"set.actuators.torque_max", "5"},
        {"set.actuators.time_constant", "0.03"},
        {"set.simulation.control_rate", "100"},
        {"set.simulation.control_delay", "0.002"},
        {"set.sensors.position_std", "0.01"},
        {"set.sensors.velocity_std", "0.02"},
        {"set.sensors.attitude_std", "0.005"},
        {"set.sensors.rate_std", "0.01"}}},
  };
  return b;
}

std::string num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

struct Row {
  std::size_t runs = 0, recovered = 0;
  std::map<std::string, std::size_t> statuses;  ///< other than ok
  std::vector<double> t_rec, altitude_loss, peak_u1, peak_u2, saturated;
};

Row row_of(const RunsTable& t, const std::string& label) {
  Row r;
  const std::size_t c_label = t.col("controller"), c_status = t.col("status");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.rows[i][c_label] != label) continue;
    ++r.runs;
    const std::string& st = t.rows[i][c_status];
    if (st != "ok") {
      ++r.statuses[st];
      continue;
    }
    r.altitude_loss.push_back(t.number(i, "altitude_loss"));
    r.peak_u1.push_back(t.number(i, "peak_u1"));
    r.peak_u2.push_back(t.number(i, "peak_abs_u2"));
    r.saturated.push_back(t.number(i, "time_saturated"));
    const double tr = t.number(i, "recovery_time");
    if (std::isfinite(tr) && tr <= kDeadline) {
      ++r.recovered;
      r.t_rec.push_back(tr);
    }
  }
  return r;
}

}  // namespace

ReproductionInfo recovery_info() {
  return {"recovery",
          "the global-recovery benchmark (docs/recovery.md; not in the thesis): the thesis's cascades "
          "against the baselines from starts over the whole attitude sphere (circle) with high body rates; "
          "recovered rate with 95% CI, recovery time, altitude lost, peak thrust and torque",
          "scenarios/recovery/symmetric_vtol_recovery.yaml, scenarios/recovery/pvtol_recovery.yaml"};
}

ReproduceResult reproduce_recovery(const ReproduceOptions& o) {
  ReproduceResult res;
  res.output_dir = o.output_dir;
  std::ostringstream t;
  std::vector<Override> fewer;
  if (o.runs) fewer.push_back({"runs", std::to_string(o.runs)});
  t << "Global recovery (docs/recovery.md): recovered = back in the hover set (|CG error| < 0.5, speed < 0.1, "
       "tilt < 0.1 rad, |body rate| < 0.1 rad/s) by t = "
    << kDeadline << " s and inside it to the end of the 30 s run; paired starts, the same for every controller\n";
  char line[512];
  for (const Bench& b : benches())
    for (const bool realistic : {false, true}) {
      std::vector<Override> ov = fewer;
      std::string conditions;
      if (realistic)
        for (const auto& [k, v] : b.realistic) {
          ov.push_back({k, v});
          conditions += std::string(conditions.empty() ? "" : ", ") + (k + 4) + " = " + v;
        }
      const std::string file = (fs::path(o.data_dir) / "scenarios" / "recovery" / b.file).string();
      const CampaignSpec spec = load_campaign_file(file, ov);
      CampaignOptions co;
      co.output_dir =
          (fs::path(o.output_dir) / (fs::path(b.file).stem().string() + (realistic ? "_realistic" : ""))).string();
      co.threads = o.threads;
      co.counters = o.counters;
      run_campaign(spec, co);
      res.files.push_back(co.output_dir + "/runs.csv");
      res.files.push_back(co.output_dir + "/summary.json");
      const RunsTable runs = read_runs(co.output_dir + "/runs.csv");
      t << "\n" << b.title << "; " << spec.runs << " starts; "
        << (realistic ? "REALISTIC: " + conditions : std::string("ideal actuators, continuous control")) << "\n";
      std::snprintf(line, sizeof line, "%-40s %9s %15s %15s %17s %12s %14s %10s  %s\n", "controller", "recovered",
                    "95% CI", "t_rec med/p90", "alt. lost med/max", "peak u1 med", "peak |u2| med", "sat. med",
                    "not ok");
      t << line;
      for (const auto& v : spec.controllers) {
        const Row r = row_of(runs, v.label);
        double lo = NAN, hi = NAN;
        if (r.runs) wilson_interval(double(r.recovered), double(r.runs), lo, hi);
        lo = std::clamp(lo, 0.0, 1.0) < 1e-12 ? 0.0 : lo;  // the interval's rounding at k = 0
        hi = 1.0 - hi < 1e-12 ? 1.0 : hi;
        std::string not_ok;
        for (const auto& [st, n] : r.statuses) not_ok += (not_ok.empty() ? "" : ", ") + std::to_string(n) + " " + st;
        const std::string rate = num(r.runs ? 100.0 * double(r.recovered) / double(r.runs) : NAN) + "%";
        const std::string ci = "[" + num(100 * lo) + ", " + num(100 * hi) + "]%";
        const std::string tr = num(quantile(r.t_rec, 0.5)) + " / " + num(quantile(r.t_rec, 0.9));
        const std::string al =
            num(quantile(r.altitude_loss, 0.5)) + " / " +
            num(r.altitude_loss.empty() ? NAN : *std::max_element(r.altitude_loss.begin(), r.altitude_loss.end()));
        std::snprintf(line, sizeof line, "%-40s %9s %15s %15s %17s %12s %14s %10s  %s\n", v.label.c_str(),
                      rate.c_str(), ci.c_str(), tr.c_str(), al.c_str(), num(quantile(r.peak_u1, 0.5)).c_str(),
                      num(quantile(r.peak_u2, 0.5)).c_str(), num(quantile(r.saturated, 0.5)).c_str(),
                      not_ok.empty() ? "-" : not_ok.c_str());
        t << line;
      }
    }
  t << "\nt_rec [s]: recovery_time over the recovered runs; alt. lost [m]: altitude_loss over the runs that ended ok; "
       "peak u1: max thrust per unit mass [m/s^2; PVTOL: g = 1]; peak |u2|: max |(tau_x, tau_y)|/Ixx [rad/s^2] "
       "(PVTOL: |u2|); sat.: time_saturated [s], the time the command lay outside the actuator limits; not ok: run statuses other than ok (docs/metrics.md)\n";
  t << "files under " << o.output_dir << "\n";
  res.report = t.str();
  return res;
}

}  // namespace vtolkit::app
