#include "campaign/statistics.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace vtolkit::app {
namespace {

/// The two-sided 95% quantile of Student's t with n - 1 degrees of freedom (the mean's interval
/// for n samples of unknown variance; 1.96 only as n -> infinity). Boost.Math, header-only.
double t95(double n) {
  const boost::math::students_t dist(n - 1);
  // Accurate to the last digits (1 dof: tan(0.475 pi); 2 dof: 0.95/sqrt(0.04875), checked with
  // mpmath); scipy 1.10's t.ppf, which the tests compare with, is within 2e-11 of it.
  return boost::math::quantile(boost::math::complement(dist, 0.025));
}

}  // namespace

namespace {

/// Calls fn(fields) for every data row of a CSV (header returned separately).
template <class Fn>
std::vector<std::string> for_each_row(const std::string& path, Fn&& fn) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::string line;
  std::vector<std::string> header;
  if (!std::getline(in, line)) return header;
  {
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) header.push_back(f);
  }
  std::vector<std::string_view> fields;
  while (std::getline(in, line)) {
    fields.clear();
    std::size_t start = 0;
    for (std::size_t i = 0; i <= line.size(); ++i)
      if (i == line.size() || line[i] == ',') {
        fields.emplace_back(line.data() + start, i - start);
        start = i + 1;
      }
    if (fields.size() != header.size()) continue;  // torn line: not a row
    fn(fields);
  }
  return header;
}

bool parse_number(std::string_view s, double& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && std::isfinite(v);
}

struct Moments {
  double n = 0, mean = 0, m2 = 0, min = INFINITY, max = -INFINITY;
  void add(double x) {
    n += 1;
    const double d = x - mean;
    mean += d / n;
    m2 += d * (x - mean);
    min = std::min(min, x);
    max = std::max(max, x);
  }
  double sd() const { return n > 1 ? std::sqrt(m2 / (n - 1)) : 0.0; }
};

/// Exact order statistics of many value groups with bounded memory: each pass histograms the
/// values inside the current bracket of every target rank, and once a bracket holds few values
/// they are collected and selected exactly.
class OrderStatistics {
 public:
  struct Target {
    std::size_t group;
    double rank;  ///< 0-based rank in the sorted group
    double lo = -INFINITY, hi = INFINITY;  ///< bracket (lo, hi]
    double below = 0;                      ///< values <= lo
    double lo0 = -INFINITY, hi0 = INFINITY;  ///< the group's whole range
    bool done = false;
    double value = NAN;
    std::vector<double> collected;
  };
  std::vector<Target> targets;
  static constexpr int kBuckets = 1024;
  static constexpr std::size_t kCollect = 4096;

  template <class Pass>
  void solve(Pass&& pass, const std::vector<double>& gmin, const std::vector<double>& gmax,
             const std::vector<double>& gcount) {
    for (auto& t : targets) {
      t.lo = t.lo0 = std::nextafter(gmin[t.group], -INFINITY);
      t.hi = t.hi0 = gmax[t.group];
      t.below = 0;
      if (gcount[t.group] < 1) t.done = true;
    }
    for (int iteration = 0; iteration < 64; ++iteration) {
      bool any = false;
      for (const auto& t : targets) any = any || !t.done;
      if (!any) return;
      // decide per target: collect (few values in bracket) or histogram
      std::vector<std::vector<double>> hist(targets.size());
      std::vector<double> in_bracket(targets.size(), 0.0), below(targets.size(), 0.0);
      std::vector<double> bmin(targets.size(), INFINITY), bmax(targets.size(), -INFINITY);
      pass([&](std::size_t g, double x) {
        for (std::size_t k = 0; k < targets.size(); ++k) {
          Target& t = targets[k];
          if (t.done || t.group != g) continue;
          if (x <= t.lo) below[k] += 1;  // exact count, independent of bucket rounding
          else if (x <= t.hi) {
            in_bracket[k] += 1;
            bmin[k] = std::min(bmin[k], x);
            bmax[k] = std::max(bmax[k], x);
          }
        }
      });
      for (std::size_t k = 0; k < targets.size(); ++k) {
        Target& t = targets[k];
        if (t.done) continue;
        t.below = below[k];
        if (t.rank < t.below || t.rank >= t.below + in_bracket[k]) {  // rounding lost the rank:
          t.lo = t.lo0;                                                // start again from the
          t.hi = t.hi0;                                                // whole range
          t.below = 0;
          in_bracket[k] = -1;  // histogram nothing this pass
        } else if (bmin[k] == bmax[k]) {  // the bracket holds one value, however many ties
          t.value = bmin[k];
          t.done = true;
        } else {  // tighten the bracket to the values in it (exact: none lies in between)
          t.lo = std::nextafter(bmin[k], -INFINITY);
          t.hi = bmax[k];
        }
      }
      pass([&](std::size_t g, double x) {
        for (std::size_t k = 0; k < targets.size(); ++k) {
          Target& t = targets[k];
          if (t.done || t.group != g || in_bracket[k] < 0 || !(x > t.lo && x <= t.hi)) continue;
          if (in_bracket[k] <= kCollect) {
            t.collected.push_back(x);
          } else {
            if (hist[k].empty()) hist[k].assign(kBuckets, 0.0);
            hist[k][bucket(t, x)] += 1;
          }
        }
      });
      for (std::size_t k = 0; k < targets.size(); ++k) {
        Target& t = targets[k];
        if (t.done || in_bracket[k] < 0) continue;
        if (in_bracket[k] <= kCollect) {
          std::sort(t.collected.begin(), t.collected.end());
          const double r = t.rank - t.below;
          const std::size_t i = static_cast<std::size_t>(std::clamp(r, 0.0, double(t.collected.size() - 1)));
          t.value = t.collected.empty() ? NAN : t.collected[i];
          t.collected.clear();
          t.collected.shrink_to_fit();
          t.done = true;
          continue;
        }
        double acc = t.below;
        const double width = (t.hi - t.lo) / kBuckets;
        for (int b = 0; b < kBuckets; ++b) {
          if (acc + hist[k][b] > t.rank) {
            const double nlo = edge(t, b), nhi = edge(t, b + 1);
            t.below = acc;
            t.lo = nlo;
            t.hi = nhi;
            break;
          }
          acc += hist[k][b];
        }
        if (!(t.hi > t.lo) || width == 0) {  // degenerate bracket: all equal
          t.value = t.hi;
          t.done = true;
        }
      }
    }
  }

 private:
  /// Bucket b is (edge(b), edge(b + 1)]: the same edges bound the next bracket, so that its
  /// count is the bucket's exactly.
  static double edge(const Target& t, int b) {
    return b >= kBuckets ? t.hi : t.lo + (t.hi - t.lo) * (double(b) / kBuckets);
  }
  static int bucket(const Target& t, double x) {
    const double f = (x - t.lo) / (t.hi - t.lo);
    int b = std::clamp(static_cast<int>(std::ceil(f * kBuckets)) - 1, 0, kBuckets - 1);
    while (b > 0 && x <= edge(t, b)) --b;
    while (b + 1 < kBuckets && x > edge(t, b + 1)) ++b;
    return b;
  }
};

double log_choose(double n, double k) {
  return std::lgamma(n + 1) - std::lgamma(k + 1) - std::lgamma(n - k + 1);
}

std::string fmt(double v, int prec = 4) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

void wilson_interval(double k, double n, double& lo, double& hi) {
  if (n <= 0) {
    lo = hi = NAN;
    return;
  }
  const double z = 1.959963984540054, p = k / n;
  const double den = 1 + z * z / n;
  const double c = (p + z * z / (2 * n)) / den;
  const double h = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den;
  lo = std::max(0.0, c - h);
  hi = std::min(1.0, c + h);
}

double sign_test_p(double k, double n) {
  if (n <= 0) return NAN;
  const double m = std::min(k, n - k);
  if (n <= 1000) {
    double tail = 0;
    for (double i = 0; i <= m; i += 1) tail += std::exp(log_choose(n, i) - n * std::log(2.0));
    return std::min(1.0, 2 * tail);
  }
  const double z = (std::abs(k - n / 2) - 0.5) / std::sqrt(n / 4);
  return std::min(1.0, std::erfc(z / std::sqrt(2.0)));
}

SummaryResult summarize_runs(const SummaryRequest& rq) {
  const std::size_t nc = rq.controllers.size(), nm = rq.metrics.size();
  std::map<std::string, std::size_t> ctrl_index;
  for (std::size_t i = 0; i < nc; ++i) ctrl_index[rq.controllers[i]] = i;

  // header
  std::vector<std::string> header;
  {
    std::ifstream in(rq.runs_csv);
    std::string line;
    if (!in || !std::getline(in, line)) throw std::runtime_error(rq.runs_csv + ": cannot read");
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) header.push_back(f);
  }
  auto col = [&](const std::string& name) -> std::size_t {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::runtime_error(rq.runs_csv + ": no column " + name);
  };
  const std::size_t c_run = col("run"), c_ctrl = col("controller"), c_status = col("status");
  std::vector<std::size_t> c_metric;
  for (const auto& m : rq.metrics) c_metric.push_back(col(m));

  // pass 1: status counts, moments, pairs (rows of one run are adjacent)
  std::vector<std::map<std::string, double>> status(nc);
  std::vector<Moments> mom(nc * nm);
  struct PairStats {
    double n = 0, b_wins = 0, a_wins = 0, ties = 0, excluded = 0;
    Moments diff;
  };
  std::vector<PairStats> pairs(nc * nc * nm);
  std::string current_run;
  std::vector<double> vals(nc * nm, NAN);
  std::vector<bool> ok(nc, false), seen(nc, false);
  double runs_seen = 0;
  auto flush_run = [&] {
    if (current_run.empty()) return;
    runs_seen += 1;
    for (std::size_t a = 0; a < nc; ++a)
      for (std::size_t b = a + 1; b < nc; ++b)
        for (std::size_t m = 0; m < nm; ++m) {
          PairStats& p = pairs[(a * nc + b) * nm + m];
          const double va = vals[a * nm + m], vb = vals[b * nm + m];
          if (!ok[a] || !ok[b] || !std::isfinite(va) || !std::isfinite(vb)) {
            p.excluded += 1;
            continue;
          }
          p.n += 1;
          if (vb < va) p.b_wins += 1;
          else if (va < vb) p.a_wins += 1;
          else p.ties += 1;
          p.diff.add(vb - va);
        }
    std::fill(vals.begin(), vals.end(), NAN);
    std::fill(ok.begin(), ok.end(), false);
    std::fill(seen.begin(), seen.end(), false);
  };
  for_each_row(rq.runs_csv, [&](const std::vector<std::string_view>& f) {
    const std::string run(f[c_run]);
    if (run != current_run) {
      flush_run();
      current_run = run;
    }
    const auto it = ctrl_index.find(std::string(f[c_ctrl]));
    if (it == ctrl_index.end()) return;
    const std::size_t c = it->second;
    seen[c] = true;
    const std::string st(f[c_status]);
    status[c][st] += 1;
    ok[c] = st == "ok";
    for (std::size_t m = 0; m < nm; ++m) {
      double v;
      if (parse_number(f[c_metric[m]], v)) {
        vals[c * nm + m] = v;
        if (ok[c]) mom[c * nm + m].add(v);
      }
    }
  });
  flush_run();

  // order statistics: median and its 95% interval (ranks n/2 -+ 1.96 sqrt(n)/2)
  OrderStatistics os;
  std::vector<double> gmin(nc * nm), gmax(nc * nm), gcount(nc * nm);
  for (std::size_t g = 0; g < nc * nm; ++g) {
    gmin[g] = mom[g].min;
    gmax[g] = mom[g].max;
    gcount[g] = mom[g].n;
    const double n = mom[g].n;
    if (n < 1) continue;
    const double h = 1.959963984540054 * std::sqrt(n) / 2;
    for (double r : {std::floor((n - 1) / 2), std::ceil((n - 1) / 2),
                     std::max(0.0, std::floor(n / 2 - h) - 1), std::min(n - 1, std::ceil(n / 2 + h))})
      {
        OrderStatistics::Target t;
        t.group = g;
        t.rank = r;
        os.targets.push_back(std::move(t));
      }
  }
  os.solve(
      [&](auto&& sink) {
        for_each_row(rq.runs_csv, [&](const std::vector<std::string_view>& f) {
          const auto it = ctrl_index.find(std::string(f[c_ctrl]));
          if (it == ctrl_index.end() || f[c_status] != "ok") return;
          for (std::size_t m = 0; m < nm; ++m) {
            double v;
            if (parse_number(f[c_metric[m]], v)) sink(it->second * nm + m, v);
          }
        });
      },
      gmin, gmax, gcount);
  std::vector<double> median(nc * nm, NAN), med_lo(nc * nm, NAN), med_hi(nc * nm, NAN);
  {
    std::vector<std::vector<double>> got(nc * nm);
    for (const auto& t : os.targets) got[t.group].push_back(t.value);
    for (std::size_t g = 0; g < nc * nm; ++g)
      if (got[g].size() == 4) {
        median[g] = 0.5 * (got[g][0] + got[g][1]);
        med_lo[g] = got[g][2];
        med_hi[g] = got[g][3];
      }
  }

  // JSON and table
  nlohmann::json j;
  j["runs"] = runs_seen;
  std::ostringstream tab;
  tab << "runs: " << runs_seen << "\n";
  for (std::size_t c = 0; c < nc; ++c) {
    nlohmann::json cj;
    nlohmann::json sj = nlohmann::json::object();
    std::string st_line;
    for (const auto& [k, v] : status[c]) {
      sj[k] = v;
      st_line += " " + k + " " + fmt(v, 10);
    }
    cj["status"] = sj;
    tab << rq.controllers[c] << ":" << st_line << "\n";
    for (std::size_t m = 0; m < nm; ++m) {
      const std::size_t g = c * nm + m;
      const Moments& mo = mom[g];
      const double half = mo.n > 1 ? t95(mo.n) * mo.sd() / std::sqrt(mo.n) : NAN;
      cj["metrics"][rq.metrics[m]] = {{"n", mo.n},
                                      {"mean", num(mo.n > 0 ? mo.mean : NAN)},
                                      {"mean_ci95", {num(mo.mean - half), num(mo.mean + half)}},
                                      {"sd", num(mo.sd())},
                                      {"median", num(median[g])},
                                      {"median_ci95", {num(med_lo[g]), num(med_hi[g])}},
                                      {"min", num(mo.min)},
                                      {"max", num(mo.max)}};
    }
    j["controllers"][rq.controllers[c]] = cj;
  }
  // per-metric table
  tab << "\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-14s %-24s %10s %-22s %10s %-22s %6s\n", "metric", "controller",
                "mean", "  95% CI", "median", "  95% CI", "n");
  tab << line;
  for (std::size_t m = 0; m < nm; ++m)
    for (std::size_t c = 0; c < nc; ++c) {
      const std::size_t g = c * nm + m;
      const Moments& mo = mom[g];
      const double half = mo.n > 1 ? t95(mo.n) * mo.sd() / std::sqrt(mo.n) : NAN;
      std::snprintf(line, sizeof line, "%-14s %-24s %10s [%9s, %9s] %10s [%9s, %9s] %6.0f\n",
                    c == 0 ? rq.metrics[m].c_str() : "", rq.controllers[c].c_str(),
                    fmt(mo.mean).c_str(), fmt(mo.mean - half).c_str(), fmt(mo.mean + half).c_str(),
                    fmt(median[g]).c_str(), fmt(med_lo[g]).c_str(), fmt(med_hi[g]).c_str(), mo.n);
      tab << line;
    }
  nlohmann::json pj = nlohmann::json::array();
  std::ostringstream pair_table, table_pairs;  // the printed table shows pairs with the first
  for (std::size_t a = 0; a < nc; ++a)
    for (std::size_t b = a + 1; b < nc; ++b) {
      nlohmann::json one;
      one["a"] = rq.controllers[a];
      one["b"] = rq.controllers[b];
      std::ostringstream& out_pair = pair_table;
      out_pair << "\n" << rq.controllers[b] << " vs " << rq.controllers[a]
               << " (paired; b wins = lower cost):\n";
      std::snprintf(line, sizeof line, "%-14s %8s %-18s %10s %12s %-24s %6s %8s\n", "metric", "b wins",
                    "  95% CI", "sign p", "mean diff", "  95% CI", "n", "excluded");
      out_pair << line;
      for (std::size_t m = 0; m < nm; ++m) {
        const PairStats& p = pairs[(a * nc + b) * nm + m];
        double lo, hi;
        wilson_interval(p.b_wins, p.n, lo, hi);
        const double decided = p.b_wins + p.a_wins;
        const double pv = sign_test_p(p.b_wins, decided);
        const double half =
            p.diff.n > 1 ? t95(p.diff.n) * p.diff.sd() / std::sqrt(p.diff.n) : NAN;
        one["metrics"][rq.metrics[m]] = {
            {"n", p.n},
            {"excluded", p.excluded},
            {"b_wins", p.b_wins},
            {"a_wins", p.a_wins},
            {"ties", p.ties},
            {"b_win_percent", num(p.n > 0 ? 100 * p.b_wins / p.n : NAN)},
            {"b_win_percent_ci95", {num(100 * lo), num(100 * hi)}},
            {"sign_test_p", num(pv)},
            {"mean_difference", num(p.diff.n > 0 ? p.diff.mean : NAN)},
            {"mean_difference_ci95", {num(p.diff.mean - half), num(p.diff.mean + half)}}};
        std::snprintf(line, sizeof line, "%-14s %7s%% [%6s, %6s]%% %10s %12s [%10s, %10s] %6.0f %8.0f\n",
                      rq.metrics[m].c_str(), fmt(p.n > 0 ? 100 * p.b_wins / p.n : NAN, 3).c_str(),
                      fmt(100 * lo, 3).c_str(), fmt(100 * hi, 3).c_str(), fmt(pv, 2).c_str(),
                      fmt(p.diff.mean).c_str(), fmt(p.diff.mean - half).c_str(),
                      fmt(p.diff.mean + half).c_str(), p.n, p.excluded);
        out_pair << line;
      }
      pj.push_back(one);
      if (a == 0) table_pairs << pair_table.str();
      pair_table.str("");
    }
  j["pairs"] = pj;
  tab << table_pairs.str();
  if (nc > 2) tab << "\n(pairs not involving " << rq.controllers[0] << " are in summary.json)\n";
  return {j.dump(2), tab.str()};
}

}  // namespace vtolkit::app
