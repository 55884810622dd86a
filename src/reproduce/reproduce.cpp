#include "reproduce/reproduce.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "aero/fig2_12.hpp"
#include "campaign/campaign.hpp"
#include "io/atomic_file.hpp"
#include "io/run_output.hpp"
#include "registry/registry.hpp"
#include "reproduce/data_dir.hpp"
#include "reproduce/chapter7.hpp"
#include "reproduce/recovery.hpp"
#include "reproduce/runs_table.hpp"

namespace vtolkit::app {
namespace fs = std::filesystem;

namespace {

struct Variant {
  std::string label;
  std::vector<std::pair<std::string, std::string>> set;  ///< key, value
};

struct FigureReproduction {
  ReproductionInfo info;
  std::string scenario;            ///< under scenarios/thesis
  std::vector<Variant> variants;
  std::string plot;                ///< plot kind for scripts/plot_reproduction.py
};

const std::vector<FigureReproduction>& figures() {
  static const std::vector<FigureReproduction> f = {
      {{"fig3.4", "Fig. 3.4: response from lambda(0) = (1, -1), upright, at rest", "fig3_4.yaml"},
       "fig3_4.yaml",
       {{"conventional", {{"controller.thrust_law", "conventional"}}},
        {"modified-nonnegative", {{"controller.thrust_law", "modified-nonnegative"}}}},
       "time"},
      {{"fig3.5", "Fig. 3.5: response from lambda(0) = (1, 1), upright, at rest", "fig3_5.yaml"},
       "fig3_5.yaml",
       {{"conventional", {{"controller.thrust_law", "conventional"}}},
        {"modified-nonnegative", {{"controller.thrust_law", "modified-nonnegative"}}}},
       "time"},
      {{"fig3.6", "Fig. 3.6: inverted vehicle at rest, lambda(0) = (0, -1)", "fig3_6.yaml"},
       "fig3_6.yaml",
       {{"conventional", {{"controller.thrust_law", "conventional"}}},
        {"modified-nonnegative", {{"controller.thrust_law", "modified-nonnegative"}}}},
       "time"},
      {{"fig3.8",
        "Fig. 3.8: unit horizontal displacement, weighted law with wx^2/wy^2 = 0, 1 and a third "
        "value lost from the legend (16 here)",
        "fig3_8.yaml"},
       "fig3_8.yaml",
       {{"ratio-0", {{"controller.weight_ratio", "0"}}},
        {"ratio-1", {{"controller.weight_ratio", "1"}}},
        {"ratio-16", {{"controller.weight_ratio", "16"}}}},
       "time"},
      {{"fig4.2",
        "Figs 4.2-4.6: lambda(0) = (-1.285, 1.285); controllers A (singular), B (saturated), "
        "C (added dynamics), conventional thrust",
        "fig4_2.yaml"},
       "fig4_2.yaml",
       {{"A-plain", {{"controller.virtual_control", "plain"}}},
        {"B-saturated", {{"controller.virtual_control", "saturated"}}},
        {"C-dynamic", {{"controller.virtual_control", "dynamic"}}}},
       "chapter4"},
  };
  return f;
}

struct CampaignReproduction {
  ReproductionInfo info;
};

const std::vector<ReproductionInfo>& campaign_infos() {
  static const std::vector<ReproductionInfo> c = {
      {"table-3.1",
       "Table 3.1: 10^3 initial states from (3.64), conventional vs modified non-negative; "
       "both readings of 'uniform over the set'",
       "table3_1.yaml"},
      {"chapter4",
       "Section 4.3.3: A, B, C x thrust laws on initial states aimed at the singularity and on "
       "the set (3.64)",
       "chapter4_aimed.yaml, chapter4_random.yaml"},
      {"chapter5",
       "Chapter 5 (docs/chapter5.md#results): does the modified non-negative thrust law beat the "
       "conventional one in 6DOF? 10^3 states from the 6DOF analogue of (3.64), "
       "{conventional, modified-nonnegative} x {sphere, angles}, both readings; hard starts",
       "scenarios/chapter5/table5_1.yaml, scenarios/chapter5/hard_starts.yaml"},
      {"chapter6",
       "Chapter 6 (docs/chapter6.md section 10): numerical vs approximate inverse vs the drag-free "
       "Chapter 5 cascade, and the numerical inverse with CN off by -+20%, on constant-velocity, helix, "
       "figure-eight and speed-step references x 3 winds x 2 initial states (paired); inversion "
       "iterations and non-convergence per run; the Chapter 5 hard starts with the drag on",
       "scenarios/chapter6/compare.yaml, scenarios/chapter6/hard_starts.yaml"},
  };
  return c;
}

std::string fmt(double v, int prec = 4) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

/// Run the plot script; throws with its output on failure.
void run_plot(const ReproduceOptions& o, const std::string& kind, const std::string& png,
              const std::vector<std::string>& inputs) {
  const std::string script = (fs::path(o.data_dir) / "scripts" / "plot_reproduction.py").string();
  std::string cmd = "'" + o.python + "' '" + script + "' " + kind + " '" + png + "'";
  for (const auto& in : inputs) cmd += " '" + in + "'";
  cmd += " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + o.python);
  std::string output;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) output += buf;
  const int status = pclose(p);
  if (status != 0) throw std::runtime_error("plot failed (" + cmd + "):\n" + output);
}

ReproduceResult reproduce_figure(const FigureReproduction& fr, const ReproduceOptions& o) {
  ReproduceResult res;
  res.output_dir = o.output_dir;
  fs::create_directories(o.output_dir);
  const std::string scenario = (fs::path(o.data_dir) / "scenarios" / "thesis" / fr.scenario).string();
  std::vector<std::pair<std::string, RunResult>> runs;
  std::vector<std::string> plot_inputs;
  for (const auto& v : fr.variants) {
    std::vector<Override> ov;
    for (const auto& [k, val] : v.set) ov.push_back({k, val});
    const Scenario s = load_scenario_file(scenario, ov);
    RunResult r = run_scenario(s, true);
    const std::string stem = (fs::path(o.output_dir) / (fr.info.name + "_" + v.label)).string();
    write_file_atomically(stem + ".csv", [&](std::ostream& out) { write_csv(out, r.series); });
    write_file_atomically(stem + ".json", [&](std::ostream& out) { out << summary_json(s, r); });
    res.files.push_back(stem + ".csv");
    res.files.push_back(stem + ".json");
    plot_inputs.push_back(stem + ".csv:" + v.label);
    runs.emplace_back(v.label, std::move(r));
  }
  std::ostringstream t;
  t << fr.info.thesis << "\n(" << fr.scenario << ", " << fr.variants.size() << " variants)\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-22s", "");
  t << line;
  for (const auto& [label, r] : runs) {
    std::snprintf(line, sizeof line, "%22s", label.c_str());
    t << line;
  }
  t << "\n";
  auto row = [&](const char* name, auto get) {
    std::snprintf(line, sizeof line, "%-22s", name);
    t << line;
    for (const auto& [label, r] : runs) {
      std::snprintf(line, sizeof line, "%22s", get(r).c_str());
      t << line;
    }
    t << "\n";
  };
  row("status", [](const RunResult& r) { return std::string(to_string(r.report.status)); });
  row("int |mu| dt", [](const RunResult& r) { return fmt(r.metric_or_nan("cost_mu")); });
  row("int (|u1| - g) dt", [](const RunResult& r) { return fmt(r.metric_or_nan("cost_u1")); });
  row("int |u2| dt", [](const RunResult& r) { return fmt(r.metric_or_nan("cost_u2")); });
  row("peak |mu|", [](const RunResult& r) { return fmt(r.metrics.peak_mu); });
  row("u1(0)", [](const RunResult& r) { return fmt(r.metrics.initial_u1); });
  row("peak u1", [](const RunResult& r) { return fmt(r.metrics.peak_u1); });
  row("peak |u2|", [](const RunResult& r) { return fmt(r.metrics.peak_abs_u2); });
  row("settling time [s]", [&](const RunResult& r) {
    return r.metrics.settle_time ? fmt(*r.metrics.settle_time)
                                 : "> " + fmt(r.report.t_end) + " (|mu| " + fmt(r.metrics.final_mu, 2) + ")";
  });
  row("roll turns", [](const RunResult& r) { return fmt(r.metrics.turns, 3); });
  row("steps / events", [](const RunResult& r) {
    return std::to_string(r.report.steps) + " / " + std::to_string(r.report.events);
  });
  if (fr.plot == "chapter4") {
    row("min |a_d - g|", [](const RunResult& r) {
      const auto& s = r.series;
      const std::size_t cx = s.column("ad_x"), cy = s.column("ad_y");
      double m = INFINITY;
      for (std::size_t i = 0; i < s.rows(); ++i) m = std::min(m, std::hypot(s.at(i, cx), s.at(i, cy) + 1.0));
      return fmt(m);
    });
  }
  res.report = t.str();
  if (o.plot) {
    const std::string png = (fs::path(o.output_dir) / (fr.info.name + ".png")).string();
    run_plot(o, fr.plot, png, plot_inputs);
    res.files.push_back(png);
    if (fr.plot == "chapter4") {
      for (const char* extra : {"path", "virtual-control"}) {
        const std::string p2 = (fs::path(o.output_dir) / (fr.info.name + "_" + extra + ".png")).string();
        run_plot(o, extra, p2, plot_inputs);
        res.files.push_back(p2);
      }
    }
  }
  return res;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  return nlohmann::json::parse(in);
}

double jnum(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

ReproduceResult reproduce_table_3_1(const ReproduceOptions& o) {
  ReproduceResult res;
  res.output_dir = o.output_dir;
  const std::string campaign = (fs::path(o.data_dir) / "scenarios" / "thesis" / "table3_1.yaml").string();
  struct Thesis {
    const char* metric;
    const char* title;
    double conv, mod, win;
  };
  const Thesis thesis[] = {{"cost_mu", "int |mu| dt", 27.67, 8.65, 70.8},
                           {"cost_u1", "int (|u1| - 1) dt", 37.21, 1.14, 81.4},
                           {"cost_u2", "int |u2| dt", 12.68, 11.05, 53.7},
                           {"cost_total", "int (|mu| + |u1| - 1 + |u2|) dt", 77.56, 20.84, 91.0}};
  std::vector<std::pair<std::string, nlohmann::json>> readings;
  for (const char* reading : {"radius-angle", "area"}) {
    const CampaignSpec s2 = load_campaign_file(campaign, {{"sampling.0.reading", reading}});
    CampaignOptions co;
    co.output_dir = (fs::path(o.output_dir) / reading).string();
    co.threads = o.threads;
    co.counters = o.counters;
    const CampaignOutcome out = run_campaign(s2, co);
    (void)out;
    res.files.push_back(co.output_dir + "/runs.csv");
    res.files.push_back(co.output_dir + "/summary.json");
    readings.emplace_back(reading, read_json(co.output_dir + "/summary.json"));
  }
  std::ostringstream t;
  t << "Thesis Table 3.1 vs vtolkit (" << readings.front().second["campaign"]["runs"].get<double>()
    << " paired runs each; mean (median); modified wins % [95% CI])\n\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-32s | %-23s | %-48s | %-48s\n", "cost", "thesis conv / mod / win",
                "ours, radius-angle reading (default)", "ours, area reading");
  t << line << std::string(160, '-') << "\n";
  for (const auto& th : thesis) {
    std::string cells[2];
    for (int k = 0; k < 2; ++k) {
      const auto& st = readings[k].second["statistics"];
      const auto& c = st["controllers"]["conventional"]["metrics"][th.metric];
      const auto& m = st["controllers"]["modified-nonnegative"]["metrics"][th.metric];
      const auto& p = st["pairs"][0]["metrics"][th.metric];
      cells[k] = fmt(jnum(c["mean"])) + " (" + fmt(jnum(c["median"])) + ") / " + fmt(jnum(m["mean"])) +
                 " (" + fmt(jnum(m["median"])) + ") / " + fmt(jnum(p["b_win_percent"]), 3) + "% [" +
                 fmt(jnum(p["b_win_percent_ci95"][0]), 3) + ", " + fmt(jnum(p["b_win_percent_ci95"][1]), 3) + "]";
    }
    std::snprintf(line, sizeof line, "%-32s | %6.2f / %5.2f / %4.1f%%  | %-48s | %-48s\n", th.title,
                  th.conv, th.mod, th.win, cells[0].c_str(), cells[1].c_str());
    t << line;
  }
  for (const auto& [reading, j] : readings) {
    const auto& st = j["statistics"]["controllers"];
    t << "\n" << reading << " reading, run status:";
    for (const char* c : {"conventional", "modified-nonnegative"}) {
      t << " " << c << " {";
      bool first = true;
      for (auto it = st[c]["status"].begin(); it != st[c]["status"].end(); ++it) {
        t << (first ? "" : ", ") << it.key() << " " << it.value().get<double>();
        first = false;
      }
      t << "}";
    }
  }
  t << "\nhorizon 40 s, dopri5 rtol = atol = 1e-9, k2 on the principal branch at t = 0; "
       "files under " << o.output_dir << "\n";
  res.report = t.str();
  if (o.plot) {
    for (const auto& [reading, j] : readings) {
      const std::string png = (fs::path(o.output_dir) / ("table3_1_" + reading + ".png")).string();
      run_plot(o, "monte-carlo", png, {(fs::path(o.output_dir) / reading / "runs.csv").string()});
      res.files.push_back(png);
    }
  }
  return res;
}

ReproduceResult reproduce_chapter4(const ReproduceOptions& o) {
  ReproduceResult res;
  res.output_dir = o.output_dir;
  std::ostringstream t;
  for (const char* name : {"chapter4_aimed", "chapter4_random"}) {
    const std::string campaign =
        (fs::path(o.data_dir) / "scenarios" / "thesis" / (std::string(name) + ".yaml")).string();
    const CampaignSpec spec = load_campaign_file(campaign);
    CampaignOptions co;
    co.output_dir = (fs::path(o.output_dir) / name).string();
    co.threads = o.threads;
    co.counters = o.counters;
    run_campaign(spec, co);
    res.files.push_back(co.output_dir + "/summary.json");
    const nlohmann::json j = read_json(co.output_dir + "/summary.json");
    t << spec.description << "\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-28s %14s %14s %14s %14s %14s %8s\n", "controller",
                  "int|mu| mean", "int|mu| med", "peak|u2| mean", "peak|u2| med", "int|u2| mean", "ok");
    t << line;
    for (const auto& v : spec.controllers) {
      const auto& c = j["statistics"]["controllers"][v.label];
      const auto& m = c["metrics"];
      double ok = c["status"].contains("ok") ? c["status"]["ok"].get<double>() : 0.0;
      std::snprintf(line, sizeof line, "%-28s %14s %14s %14s %14s %14s %8.0f\n", v.label.c_str(),
                    fmt(jnum(m["cost_mu"]["mean"])).c_str(), fmt(jnum(m["cost_mu"]["median"])).c_str(),
                    fmt(jnum(m["peak_abs_u2"]["mean"])).c_str(),
                    fmt(jnum(m["peak_abs_u2"]["median"])).c_str(),
                    fmt(jnum(m["cost_u2"]["mean"])).c_str(), ok);
      t << line;
    }
    t << "\n";
  }
  res.report = t.str();
  return res;
}

ReproduceResult reproduce_chapter5(const ReproduceOptions& o) {
  ReproduceResult res;
  res.output_dir = o.output_dir;
  const std::string campaign = (fs::path(o.data_dir) / "scenarios" / "chapter5" / "table5_1.yaml").string();
  struct Cost {
    const char* metric;
    const char* title;
    double conv, mod, win;  // Table 3.1 (3DOF), for comparison
  };
  const Cost costs[] = {{"cost_mu", "int |mu| dt", 27.67, 8.65, 70.8},
                        {"cost_u1", "int (|Tz|/m - g) dt", 37.21, 1.14, 81.4},
                        {"cost_u2", "int |u2| dt", 12.68, 11.05, 53.7},
                        {"cost_total", "sum", 77.56, 20.84, 91.0}};
  std::ostringstream t;
  char line[512];
  for (const char* reading : {"radius-angle", "area"}) {
    const CampaignSpec spec = load_campaign_file(campaign, {{"sampling.0.reading", reading}});
    CampaignOptions co;
    co.output_dir = (fs::path(o.output_dir) / reading).string();
    co.threads = o.threads;
    co.counters = o.counters;
    run_campaign(spec, co);
    res.files.push_back(co.output_dir + "/runs.csv");
    res.files.push_back(co.output_dir + "/summary.json");
    const nlohmann::json j = read_json(co.output_dir + "/summary.json");
    const auto& st = j["statistics"];
    t << "6DOF analogue of Table 3.1, " << reading << " reading (" << spec.runs
      << " paired runs; mean (median); modified wins % [95% CI] over the runs both completed)\n";
    std::snprintf(line, sizeof line, "%-22s | %-22s | %-50s | %-50s\n", "cost", "Table 3.1 (3DOF)",
                  "sphere error: conventional / modified", "angles error: conventional / modified");
    t << line << std::string(154, '-') << "\n";
    for (const auto& c : costs) {
      std::string cells[2];
      const char* errs[] = {"sphere", "angles"};
      for (int k = 0; k < 2; ++k) {
        const std::string a = std::string("conventional-") + errs[k], b = std::string("modified-nonnegative-") + errs[k];
        const auto& ca = st["controllers"][a]["metrics"][c.metric];
        const auto& cb = st["controllers"][b]["metrics"][c.metric];
        double win = NAN, lo = NAN, hi = NAN;
        for (const auto& p : st["pairs"]) {
          const bool ab = p["a"] == a && p["b"] == b, ba = p["a"] == b && p["b"] == a;
          if (!ab && !ba) continue;
          const auto& m = p["metrics"][c.metric];
          win = jnum(m["b_win_percent"]);
          lo = jnum(m["b_win_percent_ci95"][0]);
          hi = jnum(m["b_win_percent_ci95"][1]);
          if (ba) {
            win = 100 - win;
            const double l = 100 - hi;
            hi = 100 - lo;
            lo = l;
          }
        }
        cells[k] = fmt(jnum(ca["mean"])) + " (" + fmt(jnum(ca["median"])) + ") / " + fmt(jnum(cb["mean"])) + " (" +
                   fmt(jnum(cb["median"])) + ") / " + fmt(win, 3) + "% [" + fmt(lo, 3) + ", " + fmt(hi, 3) + "]";
      }
      std::snprintf(line, sizeof line, "%-22s | %5.2f / %5.2f / %4.1f%% | %-50s | %-50s\n", c.title, c.conv, c.mod, c.win,
                    cells[0].c_str(), cells[1].c_str());
      t << line;
    }
    t << "run status:";
    for (const auto& v : spec.controllers) {
      t << " " << v.label << " {";
      bool first = true;
      for (auto it = st["controllers"][v.label]["status"].begin(); it != st["controllers"][v.label]["status"].end(); ++it) {
        t << (first ? "" : ", ") << it.key() << " " << it.value().get<double>();
        first = false;
      }
      t << "}";
    }
    t << "\n\n";
  }
  t << "g = 1, m = 1, all poles at -1, 40 s, dopri5 rtol = atol = 1e-9 (docs/chapter5.md, Results)\n\n";
  {  // hard starts
    const std::string hs = (fs::path(o.data_dir) / "scenarios" / "chapter5" / "hard_starts.yaml").string();
    const CampaignSpec spec = load_campaign_file(hs);
    CampaignOptions co;
    co.output_dir = (fs::path(o.output_dir) / "hard_starts").string();
    co.threads = o.threads;
    co.counters = o.counters;
    run_campaign(spec, co);
    res.files.push_back(co.output_dir + "/runs.csv");
    res.files.push_back(co.output_dir + "/summary.json");
    const nlohmann::json j = read_json(co.output_dir + "/summary.json");
    t << "Hard starts (nearly inverted, exactly inverted, offset (12, -9, 4) m, rates (8, -6, 0) rad/s, "
         "yaw spin 5 rad/s; SI vehicle, 40 s):\n";
    std::snprintf(line, sizeof line, "%-40s %-26s %10s %10s %10s\n", "controller", "status", "settled",
                  "settle med", "settle max");
    t << line;
    for (const auto& v : spec.controllers) {
      const auto& c = j["statistics"]["controllers"][v.label];
      std::string status;
      for (auto it = c["status"].begin(); it != c["status"].end(); ++it)
        status += (status.empty() ? "" : ", ") + it.key() + " " + fmt(it.value().get<double>());
      const auto& st = c["metrics"]["settle_time"];
      std::snprintf(line, sizeof line, "%-40s %-26s %7s/%-2llu %10s %10s\n", v.label.c_str(), status.c_str(),
                    fmt(jnum(st["n"])).c_str(), static_cast<unsigned long long>(spec.runs),
                    fmt(jnum(st["median"])).c_str(), fmt(jnum(st["max"])).c_str());
      t << line;
    }
  }
  t << "files under " << o.output_dir << "\n";
  res.report = t.str();
  return res;
}


/// The comparison of one campaign's rows of a controller label: statistics over its runs.
struct Chapter6Row {
  std::size_t runs = 0, ok = 0, settled = 0;
  double cost_mu = 0, peak_mu = 0, final_mu_median = NAN, final_mu_max = NAN, settle_median = NAN,
         cost_thrust = 0, iterations_mean = 0, iterations_max = NAN, failures = 0;
};


/// Means over the runs that ended ok; the failure count summed over every run.
Chapter6Row chapter6_row(const RunsTable& t, const std::string& label) {
  Chapter6Row r;
  std::vector<double> finals, settles;
  const std::size_t c_label = t.col("controller"), c_status = t.col("status");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.rows[i][c_label] != label) continue;
    ++r.runs;
    const double failures = t.number(i, "inversion_failures");
    if (std::isfinite(failures)) r.failures += failures;
    if (t.rows[i][c_status] != "ok") continue;
    ++r.ok;
    r.cost_mu += t.number(i, "cost_mu");
    r.peak_mu += t.number(i, "peak_mu");
    r.cost_thrust += t.number(i, "cost_thrust");
    r.iterations_mean += t.number(i, "inversion_iterations_mean");
    const double im = t.number(i, "inversion_iterations_max");
    r.iterations_max = std::isnan(r.iterations_max) ? im : std::max(r.iterations_max, im);
    finals.push_back(t.number(i, "final_mu"));
    const double st = t.number(i, "settle_time");
    if (std::isfinite(st)) {
      ++r.settled;
      settles.push_back(st);
    }
  }
  if (r.ok) {
    for (double* x : {&r.cost_mu, &r.peak_mu, &r.cost_thrust, &r.iterations_mean}) *x /= double(r.ok);
    r.final_mu_median = median_of(finals);
    r.final_mu_max = *std::max_element(finals.begin(), finals.end());
    r.settle_median = median_of(settles);
  } else {
    r.cost_mu = r.peak_mu = r.cost_thrust = r.iterations_mean = NAN;
  }
  return r;
}

ReproduceResult reproduce_chapter6(const ReproduceOptions& o) {
  ReproduceResult res;
  res.output_dir = o.output_dir;
  std::ostringstream t;
  char line[512];
  std::vector<Override> fewer;
  if (o.runs) fewer.push_back({"runs", std::to_string(o.runs)});
  {
    const std::string file = (fs::path(o.data_dir) / "scenarios" / "chapter6" / "compare.yaml").string();
    const CampaignSpec spec = load_campaign_file(file, fewer);
    CampaignOptions co;
    co.output_dir = (fs::path(o.output_dir) / "compare").string();
    co.threads = o.threads;
    co.counters = o.counters;
    run_campaign(spec, co);
    res.files.push_back(co.output_dir + "/runs.csv");
    res.files.push_back(co.output_dir + "/summary.json");
    const RunsTable runs = read_runs(co.output_dir + "/runs.csv");
    t << "Chapter 6 comparison (" << spec.runs
      << " paired runs per row: run i has wind i mod 3 of {still, -6 m/s Ex, 5 m/s Ey} and initial state i mod 2 "
         "of {on the reference at rest, 3 m off moving}; means over the runs that ended ok; 40 s, dopri5 rtol = "
         "atol = 1e-8; cylinder vehicle m = 2 kg, first-order drag in the plant)\n";
    std::string reference;
    for (const auto& v : spec.controllers) {
      const std::string ref = v.label.substr(0, v.label.find('/'));
      const std::string method = v.label.substr(v.label.find('/') + 1);
      if (ref != reference) {
        reference = ref;
        t << "\nreference " << ref << (ref == "speed-step" ? " (the step starts at 10 s)" : "") << "\n";
        std::snprintf(line, sizeof line, "%-18s %5s %10s %10s %19s %9s %9s %11s %11s %10s\n", "controller", "ok",
                      "int|e|dt", "max|e|", "|e(40)| med / max", "settled", "settle", "int|T-mg|", "iter mean/max",
                      "not conv.");
        t << line;
      }
      const Chapter6Row r = chapter6_row(runs, v.label);
      std::snprintf(line, sizeof line, "%-18s %2zu/%-2zu %10s %10s %9s / %-7s %6zu/%-2zu %9s %11s %6s/%-4s %10s\n",
                    method.c_str(), r.ok, r.runs, fmt(r.cost_mu).c_str(), fmt(r.peak_mu).c_str(),
                    fmt(r.final_mu_median, 3).c_str(), fmt(r.final_mu_max, 3).c_str(), r.settled, r.ok,
                    fmt(r.settle_median).c_str(), fmt(r.cost_thrust).c_str(), fmt(r.iterations_mean, 3).c_str(),
                    fmt(r.iterations_max).c_str(), fmt(r.failures).c_str());
      t << line;
    }
    t << "\n|e| = |mu - mu_r| at the control point (position and velocity error); settled: |e| < 0.1 from then on, "
         "settle = median settle time; int|T-mg| [N s]; iter = inversion iterations per sample (numerical: Newton "
         "iterates, approximate: passes); not conv. = samples, summed over the runs, where Newton failed\n\n";
  }
  {  // Still global? The Chapter 5 hard starts with the drag on, run by run
    const std::string file = (fs::path(o.data_dir) / "scenarios" / "chapter6" / "hard_starts.yaml").string();
    const CampaignSpec spec = load_campaign_file(file, fewer);
    CampaignOptions co;
    co.output_dir = (fs::path(o.output_dir) / "hard_starts").string();
    co.threads = o.threads;
    co.counters = o.counters;
    run_campaign(spec, co);
    res.files.push_back(co.output_dir + "/runs.csv");
    res.files.push_back(co.output_dir + "/summary.json");
    const RunsTable runs = read_runs(co.output_dir + "/runs.csv");
    const char* starts[] = {"nearly inverted", "inverted at rest", "far, moving", "high rates", "yaw spin"};
    t << "Hard starts with the drag on (cylinder vehicle, 8 m/s wind along Ex, 40 s; |e(40)|, settle time "
         "(|e| < 0.05 from then on), not-converged samples):\n";
    std::snprintf(line, sizeof line, "%-18s", "start");
    t << line;
    for (const auto& v : spec.controllers) {
      std::snprintf(line, sizeof line, " | %-34s", v.label.c_str());
      t << line;
    }
    t << "\n";
    const std::size_t c_run = runs.col("run"), c_label = runs.col("controller"), c_status = runs.col("status");
    for (std::uint64_t i = 0; i < spec.runs; ++i) {
      std::snprintf(line, sizeof line, "%-18s", i < 5 ? starts[i] : std::to_string(i).c_str());
      t << line;
      for (const auto& v : spec.controllers)
        for (std::size_t k = 0; k < runs.rows.size(); ++k) {
          if (runs.rows[k][c_run] != std::to_string(i) || runs.rows[k][c_label] != v.label) continue;
          const std::string cell = runs.rows[k][c_status] + " " + fmt(runs.number(k, "final_mu"), 3) + ", " +
                                   fmt(runs.number(k, "settle_time"), 3) + " s, " +
                                   fmt(runs.number(k, "inversion_failures"), 3);
          std::snprintf(line, sizeof line, " | %-34s", cell.c_str());
          t << line;
        }
      t << "\n";
    }
  }
  t << "files under " << o.output_dir << "\n";
  res.report = t.str();
  return res;
}
}  // namespace

const std::vector<ReproductionInfo>& reproductions() {
  static const std::vector<ReproductionInfo> all = [] {
    std::vector<ReproductionInfo> v;
    for (const auto& f : figures()) v.push_back(f.info);
    for (const auto& c : campaign_infos()) v.push_back(c);
    v.push_back(fig_2_12_info());
    v.push_back(chapter7_info());
    v.push_back(recovery_info());
    return v;
  }();
  return all;
}

ReproduceResult reproduce(const std::string& name, const ReproduceOptions& options) {
  ReproduceOptions o = options;
  if (o.data_dir.empty()) o.data_dir = find_data_dir();
  if (o.python.empty()) o.python = default_python();
  if (o.output_dir.empty()) o.output_dir = "out/reproduce/" + name;
  for (const auto& f : figures())
    if (f.info.name == name) return reproduce_figure(f, o);
  if (name == "table-3.1") return reproduce_table_3_1(o);
  if (name == "chapter4") return reproduce_chapter4(o);
  if (name == "chapter5") return reproduce_chapter5(o);
  if (name == "chapter6") return reproduce_chapter6(o);
  if (name == "fig2.12") return reproduce_fig_2_12(o);
  if (name == "chapter7") return reproduce_chapter7(o);
  if (name == "recovery") return reproduce_recovery(o);
  std::string names;
  for (const auto& r : reproductions()) names += (names.empty() ? "" : ", ") + r.name;
  throw ConfigError("<command line>", 1, 1, "reproduce", "unknown reproduction \"" + name + "\"; expected one of: " + names);
}

}  // namespace vtolkit::app
