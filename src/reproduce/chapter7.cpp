#include "reproduce/chapter7.hpp"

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

constexpr const char* kBase = "full-backstepping";  // the design the hypothesis is about
constexpr const char* kEps = "model.aero.cn_error.epsilon";
constexpr const char* kWave = "model.aero.cn_error.k";

std::string num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

/// "w/n = p% [lo, hi]" for w wins of n pairs (Wilson 95%).
std::string wins(std::size_t w, std::size_t n) {
  if (n == 0) return "-";
  double lo = 0, hi = 1;
  wilson_interval(double(w), double(n), lo, hi);
  lo = lo < 1e-12 ? 0.0 : lo;
  hi = 1 - hi < 1e-12 ? 1.0 : hi;
  return std::to_string(w) + "/" + std::to_string(n) + " [" + num(100 * lo) + ", " + num(100 * hi) + "]%";
}

/// The conditions of one block of the experiment: overrides of the campaign file (its samplers
/// sampling[5..7] draw the plant's parameter factors, 1 in the file; docs/chapter7.md#robustness).
struct Block {
  const char* dir;    ///< output subdirectory
  const char* title;  ///< the table's heading
  std::vector<std::pair<const char*, const char*>> overrides;
};
const std::vector<Block>& blocks() {
  static const std::vector<Block> b = {
      {"robustness", "CN error only (the plant's mass, inertia and lever are the model's)", {}},
      {"robustness_parameters",
       "CN error + parameter error: the plant's mass, inertia and lever each x U(0.9, 1.1), unknown to every "
       "controller",
       {{"sampling.5.low", "0.9"}, {"sampling.5.high", "1.1"}, {"sampling.6.low", "0.9"}, {"sampling.6.high", "1.1"},
        {"sampling.7.low", "0.9"}, {"sampling.7.high", "1.1"}}},
      {"robustness_realistic",
       "CN error + parameter error + sensor noise + actuator lag + sampled control: as above, and 200 Hz "
       "control with a 2 ms delay, a 30 ms first-order lag on every input, noise std 0.02 m, 0.05 m/s, "
       "0.005 rad, 0.01 rad/s",
       {{"sampling.5.low", "0.9"}, {"sampling.5.high", "1.1"}, {"sampling.6.low", "0.9"}, {"sampling.6.high", "1.1"},
        {"sampling.7.low", "0.9"}, {"sampling.7.high", "1.1"},
        {"set.actuators.time_constant", "0.03"}, {"set.simulation.control_rate", "200"},
        {"set.simulation.control_delay", "0.002"}, {"set.sensors.position_std", "0.02"},
        {"set.sensors.velocity_std", "0.05"}, {"set.sensors.attitude_std", "0.005"},
        {"set.sensors.rate_std", "0.01"}}},
  };
  return b;
}

}  // namespace

ReproductionInfo chapter7_info() {
  return {"chapter7",
          "Chapter 7 (docs/chapter7.md#robustness): is filter-based backstepping more robust to high-frequency "
          "modelling error than full backstepping with dynamic extension? Paired runs on the 10 m/s helix with "
          "the plant's CN x (1 + eps sin(k Re/Re_ref) sin(4 alpha)), eps in {0, 0.1, 0.3}, k in {5, 50}; the "
          "Chapter 6 cascade as a further row; three blocks: the CN error alone, with the plant's mass, inertia and "
          "lever +-10%, and with sensor noise, actuator lag and 200 Hz sampled control as well",
          "scenarios/chapter7/robustness.yaml"};
}

namespace {

/// The per-cell means and the paired win rates of one block's runs.csv.
void report_block(const CampaignSpec& spec, const RunsTable& t, std::ostringstream& s) {
  // cell (eps, k) -> run -> controller -> row index
  std::map<std::pair<double, double>, std::map<std::string, std::map<std::string, std::size_t>>> cells;
  const std::size_t c_run = t.col("run"), c_label = t.col("controller");
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    cells[{t.number(i, kEps), t.number(i, kWave)}][t.rows[i][c_run]][t.rows[i][c_label]] = i;
  const auto ok = [&](std::size_t i) { return t.rows[i][t.col("status")] == "ok"; };

  char line[512];
  s << "means over the runs that ended ok: |e(20)| final error, int|e| tracking, int|T-mg| thrust effort, "
       "int|u2| lateral effort\n";
  const char* metrics[] = {"final_mu", "cost_mu", "cost_thrust", "cost_u2"};
  for (const auto& [cell, runs] : cells) {
    s << "\neps = " << num(cell.first) << ", k = " << num(cell.second) << " (" << runs.size() << " runs)\n";
    std::snprintf(line, sizeof line, "%-20s %6s %10s %10s %12s %12s\n", "controller", "ok", "|e(20)|", "int|e|",
                  "int|T-mg|", "int|u2|");
    s << line;
    for (const auto& v : spec.controllers) {
      std::size_t n = 0, n_ok = 0;
      double sum[4] = {0, 0, 0, 0};
      for (const auto& [run, by] : runs) {
        const auto it = by.find(v.label);
        if (it == by.end()) continue;
        ++n;
        if (!ok(it->second)) continue;
        ++n_ok;
        for (int m = 0; m < 4; ++m) sum[m] += t.number(it->second, metrics[m]);
      }
      const double d = n_ok ? double(n_ok) : NAN;
      std::snprintf(line, sizeof line, "%-20s %2zu/%-3zu %10s %10s %12s %12s\n", v.label.c_str(), n_ok, n,
                    num(sum[0] / d).c_str(), num(sum[1] / d).c_str(), num(sum[2] / d).c_str(),
                    num(sum[3] / d).c_str());
      s << line;
    }
  }
  // the hypothesis: paired win rates against full backstepping over the runs with a modelling error
  s << "\nagainst " << kBase
    << " over the runs with eps > 0 (paired, both ok; a win = lower value; 95% Wilson interval):\n";
  std::snprintf(line, sizeof line, "%-20s %-7s %28s %28s %28s\n", "controller", "k", "tracking int|e|",
                "thrust effort int|T-mg|", "lateral effort int|u2|");
  s << line;
  for (const auto& v : spec.controllers) {
    if (v.label == kBase) continue;
    for (const double k : {5.0, 50.0, double(NAN)}) {
      std::size_t w[3] = {0, 0, 0}, n = 0;
      for (const auto& [cell, runs] : cells) {
        if (!(cell.first > 0) || (std::isfinite(k) && cell.second != k)) continue;
        for (const auto& [run, by] : runs) {
          const auto a = by.find(v.label), b = by.find(kBase);
          if (a == by.end() || b == by.end() || !ok(a->second) || !ok(b->second)) continue;
          ++n;
          const char* pm[] = {"cost_mu", "cost_thrust", "cost_u2"};
          for (int m = 0; m < 3; ++m) w[m] += t.number(a->second, pm[m]) < t.number(b->second, pm[m]);
        }
      }
      std::snprintf(line, sizeof line, "%-20s %-7s %28s %28s %28s\n", v.label.c_str(),
                    std::isfinite(k) ? num(k).c_str() : "all", wins(w[0], n).c_str(), wins(w[1], n).c_str(),
                    wins(w[2], n).c_str());
      s << line;
    }
  }
}

}  // namespace

ReproduceResult reproduce_chapter7(const ReproduceOptions& o) {
  ReproduceResult res;
  res.output_dir = o.output_dir;
  const std::string file = (fs::path(o.data_dir) / "scenarios" / "chapter7" / "robustness.yaml").string();
  std::ostringstream s;
  for (const Block& b : blocks()) {
    std::vector<Override> ov;
    if (o.runs) ov.push_back({"runs", std::to_string(o.runs)});
    for (const auto& [k, v] : b.overrides) ov.push_back({k, v});
    const CampaignSpec spec = load_campaign_file(file, ov);
    CampaignOptions co;
    co.output_dir = (fs::path(o.output_dir) / b.dir).string();
    co.threads = o.threads;
    co.counters = o.counters;
    run_campaign(spec, co);
    res.files.push_back(co.output_dir + "/runs.csv");
    res.files.push_back(co.output_dir + "/summary.json");
    const RunsTable t = read_runs(co.output_dir + "/runs.csv");
    s << (s.tellp() > 0 ? "\n" : "") << "== Chapter 7 robustness, " << b.title << " ==\n"
      << spec.runs
      << " paired runs: the 10 m/s climbing helix in a 3 m/s crosswind, a start within 1 m; the plant's CN x (1 + "
         "eps sin(k Re/1e5) sin(4 alpha)), unknown to every controller; 20 s (" << b.dir << "/runs.csv)\n";
    report_block(spec, t, s);
  }
  s << "files under " << o.output_dir << "\n";
  res.report = s.str();
  return res;
}

}  // namespace vtolkit::app
