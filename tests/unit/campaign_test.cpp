// Monte Carlo campaigns through the C++ API (src/campaign): bit-identical files for any thread
// count and flush batch, interrupt (CampaignOptions::stop_after) and resume to the same bytes as an
// uninterrupted run, recovery of a torn runs.csv.partial, refusal to resume a different campaign,
// the counter-based random streams, and the summary statistics on hand-made runs files (by hand;
// and the bounded-memory medians against std::sort, with more ties than its exact buffer holds).
//
// Independent expectations: files are compared with those of another run of the same campaign
// (never with output of the code under test reformatted); the statistics of the hand-made CSV are
// worked out by hand in the comments; Wilson intervals and sign-test p-values are SciPy 1.10's
// (scipy.stats.binomtest(k, n).proportion_ci(method="wilson") and binomtest(k, n, 0.5).pvalue),
// pasted as literals.
//
// Kept small for the sanitizer build: 24 runs x 2 controllers x 3 s of simulated time per campaign.
#include "campaign/campaign.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/random_stream.hpp"
#include "campaign/statistics.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vtolkit::app;

// Two controllers on the (3.64) set, plus model.epsilon ~ N(0.02, 0.02^2): P(epsilon < 0) =
// Phi(-1) = 15.9%, so about 4 of the 24 runs are `invalid` rows (epsilon >= 0 is required), and
// the ordered output is checked with both kinds of row.
constexpr const char* kCampaign = R"(name: unit_campaign
description: campaign_test.cpp
scenario:
  model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
  controller: {type: cascade}
  initial_state: {theta: 0}
  simulation: {duration: 3, sample_period: 0.1, rtol: 1.0e-9, atol: 1.0e-9}
controllers:
  conventional: {thrust_law: conventional}
  modified-nonnegative: {thrust_law: modified-nonnegative}
runs: 24
seed: 77
sampling:
  - {type: thesis-3.64}
  - {type: normal, key: model.epsilon, mean: 0.02, std: 0.02}
metrics: [cost_mu, cost_u1, cost_u2, cost_total]
)";
constexpr std::uint64_t kRuns = 24;
constexpr std::size_t kControllers = 2;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

/// A scratch directory per test, removed afterwards.
class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::path(::testing::TempDir()) /
            ("vtolkit_campaign_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    spit(root_ / "campaign.yaml", kCampaign);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  CampaignSpec spec(const std::vector<Override>& overrides = {}) const {
    return load_campaign_file((root_ / "campaign.yaml").string(), overrides);
  }
  CampaignOutcome run(const std::string& dir, unsigned threads, std::uint64_t stop_after = 0,
                      bool resume = false, std::size_t batch = 64) const {
    CampaignOptions o;
    o.output_dir = (root_ / dir).string();
    o.threads = threads;
    o.stop_after = stop_after;
    o.resume = resume;
    o.batch = batch;
    return run_campaign(spec(), o);
  }
  std::string file(const std::string& dir, const std::string& name) const {
    return slurp(root_ / dir / name);
  }
  bool exists(const std::string& dir, const std::string& name) const {
    return fs::exists(root_ / dir / name);
  }
  /// The uninterrupted reference run, on 2 threads.
  void reference() const {
    const CampaignOutcome r = run("reference", 2);
    ASSERT_TRUE(r.complete);
    ASSERT_EQ(r.runs_done, kRuns);
  }
  void expect_same_as_reference(const std::string& dir) const {
    EXPECT_FALSE(exists(dir, "runs.csv.partial"));
    ASSERT_TRUE(exists(dir, "runs.csv"));
    ASSERT_TRUE(exists(dir, "summary.json"));
    EXPECT_TRUE(file(dir, "runs.csv") == file("reference", "runs.csv"))
        << dir << "/runs.csv differs";
    EXPECT_TRUE(file(dir, "summary.json") == file("reference", "summary.json"))
        << dir << "/summary.json differs";
    EXPECT_TRUE(file(dir, "campaign.yaml") == file("reference", "campaign.yaml"));
  }

  fs::path root_;
};

// --- 1. bit-identical results for any thread count --------------------------------------------

TEST_F(CampaignTest, AnyThreadCountAndFlushBatchGiveByteIdenticalFiles) {
  reference();
  ASSERT_TRUE(run("t1", 1).complete);
  ASSERT_TRUE(run("t2_batch1", 2, 0, false, 1).complete);
  ASSERT_TRUE(run("t2_batch7", 2, 0, false, 7).complete);
  ASSERT_TRUE(run("t3", 3).complete);  // more threads than cores: still the same bytes
  for (const char* d : {"t1", "t2_batch1", "t2_batch7", "t3"}) expect_same_as_reference(d);

  // The files are what the comparison claims: one header, one row per run x controller, run
  // indices in order, controllers in campaign order within a run.
  const std::vector<std::string> rows = lines_of(file("reference", "runs.csv"));
  ASSERT_EQ(rows.size(), 1 + kRuns * kControllers);
  std::size_t invalid = 0, ok = 0;
  for (std::uint64_t i = 0; i < kRuns; ++i)
    for (std::size_t c = 0; c < kControllers; ++c) {
      const std::string& row = rows[1 + i * kControllers + c];
      const std::string label = c == 0 ? "conventional" : "modified-nonnegative";
      EXPECT_EQ(row.rfind(std::to_string(i) + "," + label + ",", 0), 0u) << row;
      invalid += row.find(",invalid,") != std::string::npos;
      ok += row.find(",ok,") != std::string::npos;
    }
  // Both kinds of row are present (P(no invalid run in 24) = 0.841^24 = 1.6%; the seed is fixed).
  EXPECT_GT(invalid, 0u);
  EXPECT_GT(ok, 0u);
  std::printf("[ measured ] %zu ok rows, %zu invalid rows (epsilon < 0)\n", ok, invalid);

  // ...and the comparison is not vacuous: another seed gives other runs.
  CampaignOptions o;
  o.output_dir = (root_ / "seed78").string();
  o.threads = 2;
  ASSERT_TRUE(run_campaign(spec({{"seed", "78"}}), o).complete);
  EXPECT_NE(file("seed78", "runs.csv"), file("reference", "runs.csv"));
}

// --- 2. interrupt and resume -------------------------------------------------------------------

TEST_F(CampaignTest, StopAfterKLeavesExactlyKCompleteRunsAndNoSummaryThenResumeMatches) {
  reference();
  constexpr std::uint64_t k = 7;
  const CampaignOutcome stopped = run("interrupted", 2, k);
  EXPECT_FALSE(stopped.complete);
  EXPECT_EQ(stopped.runs_done, k);
  ASSERT_TRUE(exists("interrupted", "runs.csv.partial"));
  EXPECT_FALSE(exists("interrupted", "runs.csv"));
  EXPECT_FALSE(exists("interrupted", "summary.json"));

  // exactly the first k runs, every row complete: byte-equal to the reference's first lines
  const std::string partial = file("interrupted", "runs.csv.partial");
  ASSERT_FALSE(partial.empty());
  EXPECT_EQ(partial.back(), '\n');
  const std::vector<std::string> got = lines_of(partial),
                                 want = lines_of(file("reference", "runs.csv"));
  ASSERT_EQ(got.size(), 1 + k * kControllers);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], want[i]) << "line " << i + 1;

  const CampaignOutcome resumed = run("interrupted", 1, 0, true);
  EXPECT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.runs_resumed, k);
  EXPECT_EQ(resumed.runs_done, kRuns);
  expect_same_as_reference("interrupted");
}

TEST_F(CampaignTest, TwoInterruptionsThenResumeMatches) {
  reference();
  EXPECT_FALSE(run("twice", 2, 5).complete);
  const CampaignOutcome second = run("twice", 1, 6, true);  // stop_after counts this invocation
  EXPECT_FALSE(second.complete);
  EXPECT_EQ(second.runs_resumed, 5u);
  EXPECT_EQ(second.runs_done, 11u);
  EXPECT_EQ(lines_of(file("twice", "runs.csv.partial")).size(), 1 + 11 * kControllers);
  const CampaignOutcome last = run("twice", 2, 0, true);
  EXPECT_TRUE(last.complete);
  EXPECT_EQ(last.runs_resumed, 11u);
  expect_same_as_reference("twice");
}

TEST_F(CampaignTest, TornPartialFileResumesFromTheLastCompleteRun) {
  reference();
  constexpr std::uint64_t k = 9;
  ASSERT_FALSE(run("base", 2, k).complete);
  const std::string partial = file("base", "runs.csv.partial");
  std::vector<std::size_t> line_start;  // offsets of the lines' first bytes
  for (std::size_t i = 0; i < partial.size(); ++i)
    if (i == 0 || partial[i - 1] == '\n') line_start.push_back(i);
  ASSERT_EQ(line_start.size(), 1 + k * kControllers);
  const std::size_t last = line_start.back();                           // run k-1, 2nd controller
  const std::size_t first_of_last = line_start[line_start.size() - 2];  // run k-1, 1st controller

  struct Cut {
    const char* name;
    std::size_t size;      // bytes kept
    std::uint64_t resume;  // the run it must resume from
  };
  const std::vector<Cut> cuts = {
      {"mid_last_line", last + (partial.size() - last) / 2, k - 1},
      {"last_line_one_byte", last + 1, k - 1},
      {"last_newline_missing", partial.size() - 1, k - 1},
      {"run_half_written", last, k - 1},  // a line boundary, but the run lacks a controller
      {"mid_first_row_of_last_run", first_of_last + 10, k - 1},
      {"header_only", line_start[1], 0},
  };
  for (const Cut& c : cuts) {
    SCOPED_TRACE(c.name);
    fs::copy(root_ / "base", root_ / c.name);
    fs::resize_file(root_ / c.name / "runs.csv.partial", c.size);
    const CampaignOutcome r = run(c.name, 2, 0, true);
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.runs_resumed, c.resume);
    expect_same_as_reference(c.name);
  }
}

TEST_F(CampaignTest, ResumeRefusesADifferentCampaignAndAFreshStartRefusesAPartial) {
  ASSERT_FALSE(run("interrupted", 2, 4).complete);
  const std::string before = file("interrupted", "runs.csv.partial");

  CampaignOptions o;
  o.output_dir = (root_ / "interrupted").string();
  o.threads = 2;
  o.resume = true;
  EXPECT_THROW(run_campaign(spec({{"seed", "78"}}), o), ConfigError);  // changed seed
  EXPECT_THROW(run_campaign(spec({{"runs", "30"}}), o), ConfigError);  // changed size
  EXPECT_THROW(run_campaign(spec({{"set.simulation.rtol", "1.0e-8"}}), o), ConfigError);
  o.resume = false;
  EXPECT_THROW(run_campaign(spec(), o), ConfigError);  // would overwrite the partial
  EXPECT_EQ(file("interrupted", "runs.csv.partial"), before);
  EXPECT_FALSE(exists("interrupted", "runs.csv"));
  EXPECT_FALSE(exists("interrupted", "summary.json"));
}

TEST_F(CampaignTest, ResumeOfACompleteCampaignReproducesItsFiles) {
  reference();
  fs::copy(root_ / "reference", root_ / "again");
  fs::remove(root_ / "again" / "summary.json");
  const CampaignOutcome r = run("again", 1, 0, true);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.runs_resumed, kRuns);
  expect_same_as_reference("again");
}

// --- counter-based random streams --------------------------------------------------------------

TEST(RandomStream, DrawsDependOnlyOnSeedRunAndStream) {
  // the same (seed, run, stream) gives the same sequence whatever else was drawn before
  RandomStream a(2007, 12345, 1);
  std::vector<double> first;
  for (int i = 0; i < 9; ++i) first.push_back(a.uniform());
  RandomStream other(2007, 12344, 1);
  for (int i = 0; i < 5; ++i) (void)other.uniform();
  RandomStream b(2007, 12345, 1);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(b.uniform(), first[static_cast<std::size_t>(i)]);
  // and anything else differs
  EXPECT_NE(RandomStream(2007, 12346, 1).uniform(), first[0]);
  EXPECT_NE(RandomStream(2007, 12345, 2).uniform(), first[0]);
  EXPECT_NE(RandomStream(2008, 12345, 1).uniform(), first[0]);
  EXPECT_NE(RandomStream(2007 + (std::uint64_t{1} << 32), 12345, 1).uniform(), first[0]);
  EXPECT_NE(RandomStream(2007, 12345 + (std::uint64_t{1} << 32), 1).uniform(), first[0]);
}

TEST(RandomStream, UniformAndNormalMomentsWithinSamplingError) {
  // n = 200000 draws over many runs: mean of U(0,1] within 5 sigma = 5/sqrt(12 n) = 3.2e-3,
  // variance 1/12 within 5 sd(var) = 5 sqrt(1/180 / n) = 8.3e-4; N(0,1) mean within 5/sqrt(n) =
  // 0.011, variance within 5 sqrt(2/n) = 0.016.
  constexpr int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    RandomStream r(99, static_cast<std::uint64_t>(i), 0);
    const double u = r.uniform();
    const double z = r.normal();
    su += u;
    su2 += u * u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    sn += z;
    sn2 += z * z;
  }
  const double mu = su / n, vu = su2 / n - mu * mu, mz = sn / n, vz = sn2 / n - mz * mz;
  EXPECT_NEAR(mu, 0.5, 3.2e-3);
  EXPECT_NEAR(vu, 1.0 / 12, 8.3e-4);
  EXPECT_GT(umin, 0.0);
  EXPECT_LE(umax, 1.0);
  EXPECT_NEAR(mz, 0.0, 0.011);
  EXPECT_NEAR(vz, 1.0, 0.016);
}

// --- statistics --------------------------------------------------------------------------------

TEST(CampaignStatistics, WilsonIntervalAndSignTestMatchScipy) {
  struct W {
    double k, n, lo, hi;
  };
  for (const W& w :
       {W{1, 3, 0.06149194472039626, 0.7923403991979523}, W{0, 10, 0.0, 0.27753279986288926},
        W{7, 20, 0.1811918241010821, 0.5671457233147637},
        W{708, 1000, 0.6790657630768688, 0.73534230539314}}) {
    double lo = 0, hi = 0;
    wilson_interval(w.k, w.n, lo, hi);
    EXPECT_NEAR(lo, w.lo, 1e-12) << w.k << "/" << w.n;
    EXPECT_NEAR(hi, w.hi, 1e-12) << w.k << "/" << w.n;
  }
  // exact for n <= 1000: binomtest(k, n, 0.5).pvalue (2 (1 + 10 + 45) / 2^10 for k = 2, n = 10);
  // the implementation sums exp(lgamma ...) terms, hence 1e-12 rather than bit equality
  EXPECT_NEAR(sign_test_p(2, 10), 0.109375, 1e-12);
  EXPECT_NEAR(sign_test_p(8, 10), 0.109375, 1e-12);
  EXPECT_NEAR(sign_test_p(0, 10), 0.001953125, 1e-14);
  EXPECT_NEAR(sign_test_p(5, 10), 1.0, 1e-12);
  EXPECT_NEAR(sign_test_p(480, 1000) / 0.2174482932041409, 1.0, 1e-10);
  EXPECT_NEAR(sign_test_p(400, 1000) / 2.728464156065976e-10, 1.0, 1e-9);
  // above n = 1000 a normal approximation (documented): within 1% where p > 1e-4
  EXPECT_NEAR(sign_test_p(520, 1001) / 0.22970881468650617, 1.0, 0.01);
  EXPECT_NEAR(sign_test_p(4800, 10000) / 6.593515598672341e-05, 1.0, 0.01);
}

TEST(CampaignStatistics, HandMadeRunsFile) {
  // run | a (status, cost) | b (status, cost) | pair
  //  0  | ok 2             | ok 1             | b wins
  //  1  | ok 1             | ok 3             | a wins
  //  2  | ok 2             | ok 2             | tie
  //  3  | diverged 5       | ok 1             | excluded (a failed; its 5 is never averaged)
  //  4  | ok 4             | ok (empty)       | excluded (b's metric missing)
  // a: n 4, mean 9/4, sd sqrt(4.75/3), median (2+2)/2 = 2; b: n 4, mean 7/4, median (1+2)/2.
  // pair: n 3, b_wins 1, a_wins 1, ties 1, excluded 2, 33.3%, Wilson(1, 3), sign test on the 2
  // decided pairs p = 1, differences b - a = (-1, 2, 0): mean 1/3, sd sqrt(7/3).
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("vtolkit_stats_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path csv = dir / "runs.csv";
  spit(csv,
       "run,controller,status,cost\n"
       "0,a,ok,2\n0,b,ok,1\n1,a,ok,1\n1,b,ok,3\n2,a,ok,2\n2,b,ok,2\n3,a,diverged,5\n3,b,ok,1\n"
       "4,a,ok,4\n4,b,ok,\n");
  const SummaryResult r = summarize_runs({csv.string(), {"a", "b"}, {"cost"}});
  fs::remove_all(dir);
  const nlohmann::json j = nlohmann::json::parse(r.json);
  EXPECT_EQ(j["runs"].get<double>(), 5);
  const auto &a = j["controllers"]["a"], &b = j["controllers"]["b"];
  EXPECT_EQ(a["status"]["ok"].get<double>(), 4);
  EXPECT_EQ(a["status"]["diverged"].get<double>(), 1);
  EXPECT_EQ(b["status"]["ok"].get<double>(), 5);
  const auto &am = a["metrics"]["cost"], &bm = b["metrics"]["cost"];
  EXPECT_EQ(am["n"].get<double>(), 4);
  EXPECT_DOUBLE_EQ(am["mean"].get<double>(), 2.25);
  EXPECT_NEAR(am["sd"].get<double>(), std::sqrt(4.75 / 3), 1e-14);
  EXPECT_DOUBLE_EQ(am["median"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(am["max"].get<double>(), 4.0);  // not the failed run's 5
  const double half = 1.959963984540054 * std::sqrt(4.75 / 3) / 2;
  EXPECT_NEAR(am["mean_ci95"][0].get<double>(), 2.25 - half, 1e-12);
  EXPECT_NEAR(am["mean_ci95"][1].get<double>(), 2.25 + half, 1e-12);
  // median CI of 4 values: the ranks reach the extremes
  EXPECT_DOUBLE_EQ(am["median_ci95"][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(am["median_ci95"][1].get<double>(), 4.0);
  EXPECT_EQ(bm["n"].get<double>(), 4);
  EXPECT_DOUBLE_EQ(bm["mean"].get<double>(), 1.75);
  EXPECT_DOUBLE_EQ(bm["median"].get<double>(), 1.5);

  ASSERT_EQ(j["pairs"].size(), 1u);
  const auto& p = j["pairs"][0];
  EXPECT_EQ(p["a"], "a");
  EXPECT_EQ(p["b"], "b");
  const auto& pm = p["metrics"]["cost"];
  EXPECT_EQ(pm["n"].get<double>(), 3);
  EXPECT_EQ(pm["excluded"].get<double>(), 2);
  EXPECT_EQ(pm["b_wins"].get<double>(), 1);
  EXPECT_EQ(pm["a_wins"].get<double>(), 1);
  EXPECT_EQ(pm["ties"].get<double>(), 1);
  EXPECT_NEAR(pm["b_win_percent"].get<double>(), 100.0 / 3, 1e-12);
  EXPECT_NEAR(pm["b_win_percent_ci95"][0].get<double>(), 6.149194472039626, 1e-10);
  EXPECT_NEAR(pm["b_win_percent_ci95"][1].get<double>(), 79.23403991979523, 1e-10);
  EXPECT_DOUBLE_EQ(pm["sign_test_p"].get<double>(), 1.0);
  EXPECT_NEAR(pm["mean_difference"].get<double>(), 1.0 / 3, 1e-14);
  const double dhalf = 1.959963984540054 * std::sqrt(7.0 / 3) / std::sqrt(3.0);
  EXPECT_NEAR(pm["mean_difference_ci95"][0].get<double>(), 1.0 / 3 - dhalf, 1e-12);
  EXPECT_NEAR(pm["mean_difference_ci95"][1].get<double>(), 1.0 / 3 + dhalf, 1e-12);
}

TEST(CampaignStatistics, MedianAndItsIntervalAmongManyTiedValues) {
  // 10000 ok runs: 6000 exactly 0 (u1(0) of a clamped non-negative law, say), then 1, 2, ..., 4000.
  // Sorted, ranks 1..6000 are 0 and rank 6000 + j is j. The median (ranks 5000, 5001) is 0; the
  // 95% order-statistic interval (ranks 4902 and 5099 +- 1, n/2 -+ 1.96 sqrt(n)/2) is [0, 0].
  // A second group: 3000 values 1..3000 then 7000 values exactly 5, median 5 (ties above the
  // rank), interval [5, 5]. More tied values than the exact-selection buffer (4096) holds.
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("vtolkit_ties_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path csv = dir / "runs.csv";
  {
    std::ofstream out(csv, std::ios::binary);
    out << "run,controller,status,x\n";
    for (int i = 0; i < 10000; ++i) {
      out << i << ",zeros,ok," << (i < 6000 ? 0 : i - 5999) << "\n";
      out << i << ",fives,ok," << (i < 3000 ? i + 1 : 5) << "\n";
    }
  }
  const SummaryResult r = summarize_runs({csv.string(), {"zeros", "fives"}, {"x"}});
  fs::remove_all(dir);
  const nlohmann::json j = nlohmann::json::parse(r.json);
  const auto& z = j["controllers"]["zeros"]["metrics"]["x"];
  ASSERT_TRUE(z["median"].is_number()) << z.dump();
  EXPECT_EQ(z["median"].get<double>(), 0.0);
  ASSERT_TRUE(z["median_ci95"][0].is_number()) << z.dump();
  ASSERT_TRUE(z["median_ci95"][1].is_number()) << z.dump();
  EXPECT_EQ(z["median_ci95"][0].get<double>(), 0.0);
  EXPECT_EQ(z["median_ci95"][1].get<double>(), 0.0);
  const auto& f = j["controllers"]["fives"]["metrics"]["x"];
  ASSERT_TRUE(f["median"].is_number()) << f.dump();
  EXPECT_EQ(f["median"].get<double>(), 5.0);
  ASSERT_TRUE(f["median_ci95"][0].is_number()) << f.dump();
  ASSERT_TRUE(f["median_ci95"][1].is_number()) << f.dump();
  EXPECT_EQ(f["median_ci95"][0].get<double>(), 5.0);
  EXPECT_EQ(f["median_ci95"][1].get<double>(), 5.0);
}

TEST(CampaignStatistics, OrderStatisticsAgreeWithSortingOnAwkwardData) {
  // Bounded-memory medians (histogram refinement over repeated passes) against std::sort, for
  // groups larger than the exact-selection buffer: heavy ties on a coarse grid, a lognormal with
  // 12 decades of spread, values of both signs across 1e-30..1e30, and a constant. Expected:
  // the median (mean of the two middle order statistics) and the order statistics at the
  // documented ranks n/2 -+ 1.96 sqrt(n)/2 (0-based floor(n/2 - h) - 1 and ceil(n/2 + h)).
  constexpr int n = 9001;
  const std::vector<std::string> groups = {"grid", "lognormal", "wide", "constant"};
  std::vector<std::vector<double>> values(groups.size());
  for (int i = 0; i < n; ++i) {
    RandomStream r(5, static_cast<std::uint64_t>(i), 0);
    values[0].push_back(std::round(r.normal() * 3) / 4);  // about 40 distinct values
    values[1].push_back(std::exp(6 * r.normal()));
    const double e = r.uniform(-30, 30);
    values[2].push_back((r.uniform() < 0.5 ? -1 : 1) * std::pow(10.0, e));
    values[3].push_back(-2.5);
  }
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("vtolkit_order_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path csv = dir / "runs.csv";
  {
    std::ofstream out(csv, std::ios::binary);
    out.precision(17);
    out << "run,controller,status,x\n";
    for (int i = 0; i < n; ++i)
      for (std::size_t g = 0; g < groups.size(); ++g)
        out << i << "," << groups[g] << ",ok," << values[g][static_cast<std::size_t>(i)] << "\n";
  }
  const SummaryResult r = summarize_runs({csv.string(), groups, {"x"}});
  fs::remove_all(dir);
  const nlohmann::json j = nlohmann::json::parse(r.json);
  const double h = 1.959963984540054 * std::sqrt(double(n)) / 2;
  const auto lo_rank = static_cast<std::size_t>(std::floor(n / 2.0 - h) - 1);
  const auto hi_rank = static_cast<std::size_t>(std::ceil(n / 2.0 + h));
  for (std::size_t g = 0; g < groups.size(); ++g) {
    SCOPED_TRACE(groups[g]);
    std::vector<double> v = values[g];
    // what the CSV holds (17 significant digits round-trip)
    std::sort(v.begin(), v.end());
    const auto& m = j["controllers"][groups[g]]["metrics"]["x"];
    ASSERT_TRUE(m["median"].is_number()) << m.dump();
    ASSERT_TRUE(m["median_ci95"][0].is_number() && m["median_ci95"][1].is_number()) << m.dump();
    EXPECT_EQ(m["median"].get<double>(), v[n / 2]);  // n odd: the middle value
    EXPECT_EQ(m["median_ci95"][0].get<double>(), v[lo_rank]);
    EXPECT_EQ(m["median_ci95"][1].get<double>(), v[hi_rank]);
  }
}

}  // namespace
