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
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "campaign/random_stream.hpp"
#include "campaign/statistics.hpp"
#include "vtolkit/math/rotation.hpp"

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
  const double half = 3.182446305284263 * std::sqrt(4.75 / 3) / 2;  // t(0.975, 3 dof), scipy.stats.t.ppf
  EXPECT_NEAR(am["mean_ci95"][0].get<double>(), 2.25 - half, 1e-10);  // scipy's ppf: +-2e-11 relative
  EXPECT_NEAR(am["mean_ci95"][1].get<double>(), 2.25 + half, 1e-10);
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
  const double dhalf = 4.302652729911275 * std::sqrt(7.0 / 3) / std::sqrt(3.0);  // t(0.975, 2 dof)
  EXPECT_NEAR(pm["mean_difference_ci95"][0].get<double>(), 1.0 / 3 - dhalf, 1e-9);
  EXPECT_NEAR(pm["mean_difference_ci95"][1].get<double>(), 1.0 / 3 + dhalf, 1e-9);
  // 2 degrees of freedom in closed form: t = (2p - 1)/sqrt(2p(1 - p)) at p = 0.975
  const double half2 = (pm["mean_difference_ci95"][1].get<double>() - pm["mean_difference_ci95"][0].get<double>()) / 2;
  EXPECT_NEAR(half2 / (std::sqrt(7.0 / 3) / std::sqrt(3.0)), 0.95 / std::sqrt(2 * 0.975 * 0.025), 1e-13);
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


// --- the 6DOF analogue of (3.64): sampler thesis-3.64-6dof ------------------------------------
//
// Expectations worked out by hand from the definition (campaign.hpp / README), not from the code:
// r = R u has E[r] = R/2, sd R/sqrt(12); r = R u^(1/3) (uniform in the ball's volume) has
// E[r] = 3R/4, E[r^2] = 3R^2/5, sd R sqrt(3/80); a direction uniform on the sphere has
// E[cos^2 of its angle to Ez] = 1/3 (z ~ U(-1, 1): Var z^2 = 1/5 - 1/9 = 4/45); the tilt alpha
// ~ U(0, a) has E = a/2, sd a/sqrt(12); cos alpha ~ U(cos a, 1) has E = (1 + cos a)/2, sd
// (1 - cos a)/sqrt(12). Means are checked within 3 sigma / sqrt(n), n = 20000.

constexpr double kPi = 3.141592653589793;
constexpr int kDraws6 = 20000;

const std::vector<std::string> kKeys6 = {
    "initial_state.lambda_x", "initial_state.lambda_y", "initial_state.lambda_z",
    "initial_state.sigma_x",  "initial_state.sigma_y",  "initial_state.sigma_z",
    "initial_state.qw",       "initial_state.qx",       "initial_state.qy",
    "initial_state.qz",       "initial_state.omega_x",  "initial_state.omega_y",
    "initial_state.omega_z"};

CampaignSpec sampler_6dof(const SamplerSpec& sp, std::uint64_t seed = 2007) {
  CampaignSpec c;
  c.seed = seed;
  c.sampling = {sp};
  return c;
}

SamplerSpec thesis_6dof(bool area, double position_radius = 1, double velocity_radius = 1,
                        double tilt_max = kPi, double omega_max = 1) {
  SamplerSpec sp;
  sp.kind = SamplerSpec::Kind::thesis_3_64_6dof;
  sp.area_reading = area;
  sp.position_radius = position_radius;
  sp.velocity_radius = velocity_radius;
  sp.tilt_max = tilt_max;
  sp.omega_max = omega_max;
  return sp;
}

/// Mean of a sample.
double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

vtolkit::Vec3<double> thrust_axis_of(const std::vector<double>& d) {
  const vtolkit::Quaternion<double> q{d[6], d[7], d[8], d[9]};
  return vtolkit::rotation_matrix(q) * vtolkit::Vec3<double>(0, 0, 1);
}

TEST(Thesis6dofSampler, KeysBoundsAndUnitQuaternionInBothReadings) {
  for (const bool area : {false, true}) {
    SCOPED_TRACE(area ? "area" : "radius-angle");
    SamplerSpec sp = thesis_6dof(area, 2.0, 0.5, 0.7, 1.5);
    sp.yaw_max = 0.3;
    const CampaignSpec c = sampler_6dof(sp);
    EXPECT_EQ(sp.keys(), kKeys6);
    EXPECT_EQ(c.sampled_keys(), kKeys6);
    for (int i = 0; i < 4000; ++i) {
      const std::vector<double> d = sample_run(c, static_cast<std::uint64_t>(i));
      ASSERT_EQ(d.size(), 13u);
      EXPECT_LE(std::hypot(d[0], d[1], d[2]), 2.0 + 1e-12);
      EXPECT_LE(std::hypot(d[3], d[4], d[5]), 0.5 + 1e-12);
      const double qn = std::sqrt(d[6] * d[6] + d[7] * d[7] + d[8] * d[8] + d[9] * d[9]);
      EXPECT_NEAR(qn, 1.0, 1e-14);
      const auto r3 = thrust_axis_of(d);
      EXPECT_LE(std::acos(std::min(1.0, r3.z())), 0.7 + 1e-12);  // tilt from Ez within tilt_max
      EXPECT_LE(std::hypot(d[10], d[11]), 1.5 + 1e-12);
      EXPECT_EQ(d[12], 0.0);  // omega_z_max = 0 by default
    }
  }
}

TEST(Thesis6dofSampler, ThrustAxisIsSinACosBSinASinBCosAAndYawIsTheZFactor) {
  // Redraw alpha, beta, psi from the same stream (draws 7-9 after the two balls' 3 + 3) and check
  // r3 = R(q) ez = (sin a cos b, sin a sin b, cos a) with rotation.hpp's rotation_matrix, and that
  // conj(q_axis(u, alpha)) (x) q = q_z(psi).
  SamplerSpec sp = thesis_6dof(false, 1, 1, 2.5);
  sp.yaw_max = 1.2;
  const CampaignSpec c = sampler_6dof(sp, 31);
  for (int i = 0; i < 500; ++i) {
    const std::vector<double> d = sample_run(c, static_cast<std::uint64_t>(i));
    RandomStream rs(31, static_cast<std::uint64_t>(i), 0);
    for (int k = 0; k < 6; ++k) (void)rs.uniform();
    const double a = 2.5 * rs.uniform(), b = rs.uniform(0.0, 2 * kPi), psi = rs.uniform(-1.2, 1.2);
    const auto r3 = thrust_axis_of(d);
    EXPECT_NEAR(r3.x(), std::sin(a) * std::cos(b), 1e-12);
    EXPECT_NEAR(r3.y(), std::sin(a) * std::sin(b), 1e-12);
    EXPECT_NEAR(r3.z(), std::cos(a), 1e-12);
    const double h = a / 2;
    const vtolkit::Quaternion<double> tilt_conj{std::cos(h), std::sin(b) * std::sin(h),
                                                -std::cos(b) * std::sin(h), 0.0};
    const auto qz = tilt_conj * vtolkit::Quaternion<double>{d[6], d[7], d[8], d[9]};
    EXPECT_NEAR(qz.w, std::cos(psi / 2), 1e-12);
    EXPECT_NEAR(qz.x, 0.0, 1e-12);
    EXPECT_NEAR(qz.y, 0.0, 1e-12);
    EXPECT_NEAR(qz.z, std::sin(psi / 2), 1e-12);
  }
}

TEST(Thesis6dofSampler, RadiusAngleAndAreaReadingMomentsWithinThreeSigma) {
  const double n = kDraws6;
  const double R = 2.0, tilt = 2.0;
  for (const bool area : {false, true}) {
    SCOPED_TRACE(area ? "area" : "radius-angle");
    SamplerSpec sp = thesis_6dof(area, R, 1.0, tilt, 1.0);
    sp.omega_z_max = 0.5;
    const CampaignSpec c = sampler_6dof(sp, 11);
    std::vector<double> rl, rs, cz2, tilt_stat, rw, wz, yaw_free;
    for (int i = 0; i < kDraws6; ++i) {
      const std::vector<double> d = sample_run(c, static_cast<std::uint64_t>(i));
      const double r = std::hypot(d[0], d[1], d[2]);
      rl.push_back(r);
      rs.push_back(std::hypot(d[3], d[4], d[5]));
      cz2.push_back(d[2] * d[2] / (r * r));
      const double cos_a = thrust_axis_of(d).z();
      tilt_stat.push_back(area ? cos_a : std::acos(std::clamp(cos_a, -1.0, 1.0)));
      rw.push_back(std::hypot(d[10], d[11]));
      wz.push_back(d[12]);
      EXPECT_LE(std::abs(d[12]), 0.5);
    }
    // |lambda|: E = R/2, sd R/sqrt(12) (radius-angle); E = 3R/4, sd R sqrt(3/80) (area)
    const double m_r = area ? 0.75 : 0.5, sd_r = area ? std::sqrt(3.0 / 80) : 1 / std::sqrt(12.0);
    EXPECT_NEAR(mean_of(rl), m_r * R, 3 * sd_r * R / std::sqrt(n));
    EXPECT_NEAR(mean_of(rs), m_r, 3 * sd_r / std::sqrt(n));
    // and the two readings are told apart: 3R/4 - R/2 = R/4 is > 30 sigma here
    EXPECT_GT(std::abs(mean_of(rl) - (area ? 0.5 : 0.75) * R), 30 * sd_r * R / std::sqrt(n));
    // the direction: uniform on the sphere in both readings
    EXPECT_NEAR(mean_of(cz2), 1.0 / 3, 3 * std::sqrt(4.0 / 45) / std::sqrt(n));
    // tilt: alpha ~ U(0, tilt) (radius-angle), cos alpha ~ U(cos tilt, 1) (area)
    if (area) {
      EXPECT_NEAR(mean_of(tilt_stat), (1 + std::cos(tilt)) / 2,
                  3 * (1 - std::cos(tilt)) / std::sqrt(12 * n));
    } else {
      EXPECT_NEAR(mean_of(tilt_stat), tilt / 2, 3 * tilt / std::sqrt(12 * n));
    }
    // body-rate disc: E r = 1/2 (sd 1/sqrt(12)) or 2/3 (r = sqrt(u): sd sqrt(1/2 - 4/9) = 1/sqrt(18))
    EXPECT_NEAR(mean_of(rw), area ? 2.0 / 3 : 0.5, 3 * (area ? 1 / std::sqrt(18.0) : 1 / std::sqrt(12.0)) / std::sqrt(n));
    // omega_z ~ U(-1/2, 1/2): mean 0, sd 1/sqrt(12)
    EXPECT_NEAR(mean_of(wz), 0.0, 3 / std::sqrt(12 * n));
  }
}

TEST(Thesis6dofSampler, DrawsDependOnlyOnSeedAndRun) {
  const CampaignSpec c = sampler_6dof(thesis_6dof(false), 5);
  const std::vector<double> a = sample_run(c, 17);
  (void)sample_run(c, 16);
  EXPECT_EQ(sample_run(c, 17), a);
  EXPECT_NE(sample_run(c, 18), a);
  EXPECT_NE(sample_run(sampler_6dof(thesis_6dof(false), 6), 17), a);
}

TEST(StatesSampler, IndexedTableGivesEachStatesValuesInFirstSeenKeyOrder) {
  // states with different key sets (unset entries 0), read through the index built at load
  // (O(keys) per run) and, for a spec without it, through the per-run key lookup
  SamplerSpec sp;
  sp.kind = SamplerSpec::Kind::states;
  sp.states = {{{"initial_state.theta", 0.5}, {"initial_state.x", 1.0}},
               {{"initial_state.x", -2.0}},
               {{"initial_state.omega", 0.25}, {"initial_state.theta", -1.0}}};
  CampaignSpec unindexed;
  unindexed.sampling = {sp};
  unindexed.runs = 7;
  sp.index_states();
  CampaignSpec indexed = unindexed;
  indexed.sampling = {sp};
  const std::vector<std::string> keys = {"initial_state.theta", "initial_state.x", "initial_state.omega"};
  EXPECT_EQ(indexed.sampled_keys(), keys);
  EXPECT_EQ(unindexed.sampled_keys(), keys);
  const std::vector<std::vector<double>> expected = {{0.5, 1.0, 0.0}, {0.0, -2.0, 0.0}, {-1.0, 0.0, 0.25}};
  for (std::uint64_t i = 0; i < 7; ++i) {
    EXPECT_EQ(sample_run(indexed, i), expected[i % 3]) << "run " << i;
    EXPECT_EQ(sample_run(unindexed, i), expected[i % 3]) << "run " << i;
  }
}

// --- numeric scenario keys of the 6DOF models -------------------------------------------------

constexpr const char* kSymmetric = R"(model: {type: symmetric-vtol, mass: 2.0, gravity: 9.81, inertia: {xx: 0.05, zz: 0.03}, eccentricity: 0.2}
controller: {type: feedback-linearisation, yaw: damp, yaw_damping: 0, gains: {kp: 1, kd: 2}}
initial_state: {x: 0.5, y: -0.3, z: 0.2, roll: 0.1, pitch: -0.05, yaw: 0}
simulation: {duration: 1, sample_period: 0.1}
)";
constexpr const char* kVtol6General = R"(model: {type: vtol6, inertia: {xx: 0.02, yy: 0.03, zz: 0.01}}
controller: {type: feedback-linearisation}
initial_state: {lambda_x: 0.1, qw: 1}
simulation: {duration: 1, sample_period: 0.1}
)";
constexpr const char* kPvtol = R"(model: {type: pvtol, epsilon: 0.1}
controller: {type: cascade}
initial_state: {theta: 0.5}
simulation: {duration: 1, sample_period: 0.1}
)";

TEST(ScenarioNumbers6dof, ModelKeysSetTheRigidBodyParameters) {
  Scenario s = load_scenario_text(kSymmetric, "sym.yaml");
  ASSERT_TRUE(s.model.rigid_body);
  EXPECT_EQ(s.model.rigid_body->mass, 2.0);  // the parse, through the same table
  EXPECT_EQ(set_scenario_number(s, "model.mass", 3.5), "");
  EXPECT_EQ(s.model.rigid_body->mass, 3.5);
  EXPECT_EQ(set_scenario_number(s, "model.inertia.xx", 0.07), "");
  EXPECT_EQ(s.model.rigid_body->Ixx, 0.07);
  EXPECT_EQ(s.model.rigid_body->Iyy, 0.07);  // symmetric: Iyy = Ixx
  EXPECT_EQ(set_scenario_number(s, "model.inertia.zz", 0.04), "");
  EXPECT_EQ(s.model.rigid_body->Izz, 0.04);
  EXPECT_EQ(set_scenario_number(s, "model.eccentricity", 0.25), "");
  EXPECT_EQ(s.model.rigid_body->eccentricity, 0.25);
  EXPECT_EQ(set_scenario_number(s, "model.gravity", 9.0), "");
  EXPECT_EQ(s.model.gravity, 9.0);
  // out of range (the table's: mass, inertia and, for symmetric-vtol, l > 0), not finite, and
  // keys the model does not have
  for (const auto& [key, v] : std::vector<std::pair<std::string, double>>{
           {"model.mass", 0.0}, {"model.mass", -1.0}, {"model.inertia.xx", -0.01},
           {"model.inertia.zz", 0.0}, {"model.eccentricity", 0.0}, {"model.eccentricity", -0.1},
           {"model.gravity", 0.0}, {"model.mass", std::nan("")}, {"model.inertia.yy", 0.05},
           {"model.epsilon", 0.1}}) {
    SCOPED_TRACE(key);
    EXPECT_NE(set_scenario_number(s, key, v), "");
  }
  EXPECT_EQ(s.model.rigid_body->mass, 3.5);  // refused values leave the scenario alone
  EXPECT_EQ(s.model.rigid_body->Ixx, 0.07);
  EXPECT_EQ(s.model.rigid_body->eccentricity, 0.25);
  EXPECT_NE(set_scenario_number(s, "model.inertia.yy", 0.05).find("not a numeric scenario key for model symmetric-vtol"),
            std::string::npos);
  // vtol6: inertia.yy is its own; eccentricity may be negative but not 0 (singular decoupling)
  Scenario g = load_scenario_text(kVtol6General, "vtol6.yaml");
  EXPECT_EQ(set_scenario_number(g, "model.inertia.yy", 0.04), "");
  EXPECT_EQ(g.model.rigid_body->Iyy, 0.04);
  EXPECT_EQ(g.model.rigid_body->Ixx, 0.02);
  EXPECT_EQ(set_scenario_number(g, "model.eccentricity", -0.1), "");
  EXPECT_EQ(g.model.rigid_body->eccentricity, -0.1);
  EXPECT_NE(set_scenario_number(g, "model.eccentricity", 0.0), "");
}

TEST(ScenarioNumbers6dof, InitialStateKeysSetTheRigidBodyState) {
  Scenario s = load_scenario_text(kSymmetric, "sym.yaml");
  ASSERT_TRUE(s.initial_state.rigid_body);
  auto& rb = *s.initial_state.rigid_body;
  EXPECT_EQ(rb.coordinates, Coordinates::centre_of_gravity);
  EXPECT_FALSE(rb.quaternion_given);
  // CG keys: position / velocity, stay CG
  EXPECT_EQ(set_scenario_number(s, "initial_state.x", 0.7), "");
  EXPECT_EQ(set_scenario_number(s, "initial_state.vz", -0.4), "");
  EXPECT_EQ(rb.position[0], 0.7);
  EXPECT_EQ(rb.velocity[2], -0.4);
  EXPECT_EQ(rb.coordinates, Coordinates::centre_of_gravity);
  EXPECT_EQ(s.initial_state.values[0], 0.0);  // the PVTOL's array is not touched
  // control-point keys switch to control-point coordinates
  const std::vector<std::pair<const char*, double*>> cp = {
      {"initial_state.lambda_x", &rb.position[0]}, {"initial_state.lambda_y", &rb.position[1]},
      {"initial_state.lambda_z", &rb.position[2]}, {"initial_state.sigma_x", &rb.velocity[0]},
      {"initial_state.sigma_y", &rb.velocity[1]},  {"initial_state.sigma_z", &rb.velocity[2]},
      {"initial_state.omega_x", &rb.body_rate[0]}, {"initial_state.omega_y", &rb.body_rate[1]},
      {"initial_state.omega_z", &rb.body_rate[2]}};
  double v = 0.125;
  for (const auto& [key, field] : cp) {
    SCOPED_TRACE(key);
    EXPECT_EQ(set_scenario_number(s, key, v), "");
    EXPECT_EQ(*field, v);
    v += 0.125;
  }
  EXPECT_EQ(rb.coordinates, Coordinates::control_point);
  EXPECT_EQ(set_scenario_number(s, "initial_state.y", 0.3), "");
  EXPECT_EQ(rb.coordinates, Coordinates::centre_of_gravity);
  EXPECT_EQ(rb.position[1], 0.3);
  // a quaternion component switches from the angles, starting from their quaternion
  const auto q0 = vtolkit::quaternion_from_euler(vtolkit::EulerAngles<double>{0.1, -0.05, 0.0});
  EXPECT_EQ(set_scenario_number(s, "initial_state.qz", 0.2), "");
  EXPECT_TRUE(rb.quaternion_given);
  EXPECT_NEAR(rb.quaternion[0], q0.w, 1e-15);
  EXPECT_NEAR(rb.quaternion[1], q0.x, 1e-15);
  EXPECT_NEAR(rb.quaternion[2], q0.y, 1e-15);
  EXPECT_EQ(rb.quaternion[3], 0.2);
  // all four as a campaign sets them: stored as given (normalised by the campaign run)
  for (const auto& [key, x] : std::vector<std::pair<const char*, double>>{
           {"initial_state.qw", 0.5}, {"initial_state.qx", 0.5}, {"initial_state.qy", -0.5},
           {"initial_state.qz", 0.5}})
    EXPECT_EQ(set_scenario_number(s, key, x), "");
  EXPECT_EQ(rb.quaternion, (std::array<double, 4>{0.5, 0.5, -0.5, 0.5}));
  EXPECT_TRUE(rb.quaternion_given);
  // an angle switches back, starting from the quaternion's angles
  const auto e = vtolkit::euler_from_quaternion(vtolkit::Quaternion<double>{0.5, 0.5, -0.5, 0.5});
  EXPECT_EQ(set_scenario_number(s, "initial_state.yaw", 0.3), "");
  EXPECT_FALSE(rb.quaternion_given);
  EXPECT_NEAR(rb.euler[0], e.roll, 1e-15);
  EXPECT_NEAR(rb.euler[1], e.pitch, 1e-15);
  EXPECT_EQ(rb.euler[2], 0.3);
  EXPECT_EQ(set_scenario_number(s, "initial_state.roll", -0.2), "");
  EXPECT_EQ(rb.euler[0], -0.2);
  // the PVTOL-only keys do not apply; non-finite values are refused
  EXPECT_NE(set_scenario_number(s, "initial_state.theta", 0.1).find("not a numeric scenario key for model"),
            std::string::npos);
  EXPECT_NE(set_scenario_number(s, "initial_state.omega", 0.1), "");
  EXPECT_NE(set_scenario_number(s, "initial_state.qw", std::numeric_limits<double>::infinity()), "");
  EXPECT_NE(set_scenario_number(s, "initial_state.lambdax", 0.1), "");
  EXPECT_TRUE(is_numeric_scenario_key("initial_state.qw"));
  EXPECT_TRUE(is_numeric_scenario_key("model.inertia.xx"));
}

TEST(ScenarioNumbers6dof, PvtolKeysStillSetThePvtolState) {
  Scenario s = load_scenario_text(kPvtol, "pvtol.yaml");
  EXPECT_FALSE(s.initial_state.rigid_body);
  EXPECT_EQ(s.initial_state.values[4], 0.5);  // the parse, through the same table
  EXPECT_EQ(s.initial_state.coordinates, Coordinates::control_point);
  EXPECT_EQ(set_scenario_number(s, "initial_state.x", 0.3), "");
  EXPECT_EQ(s.initial_state.values[0], 0.3);
  EXPECT_EQ(s.initial_state.coordinates, Coordinates::centre_of_gravity);
  EXPECT_EQ(set_scenario_number(s, "initial_state.sigma_y", -0.25), "");
  EXPECT_EQ(s.initial_state.values[3], -0.25);
  EXPECT_EQ(s.initial_state.coordinates, Coordinates::control_point);
  EXPECT_EQ(set_scenario_number(s, "initial_state.theta", 3.0), "");
  EXPECT_EQ(set_scenario_number(s, "initial_state.omega", -1.0), "");
  EXPECT_EQ(s.initial_state.values[4], 3.0);
  EXPECT_EQ(s.initial_state.values[5], -1.0);
  EXPECT_EQ(set_scenario_number(s, "model.epsilon", 0.2), "");
  EXPECT_EQ(s.model.epsilon, 0.2);
  EXPECT_NE(set_scenario_number(s, "model.epsilon", -0.1).find("outside the range"), std::string::npos);
  EXPECT_EQ(set_scenario_number(s, "controller.gains.c11", 1.5), "");
  EXPECT_EQ(s.controller.number("gains.c11"), 1.5);
  // the 6DOF keys do not apply to the PVTOL, and create nothing
  for (const char* key : {"initial_state.z", "initial_state.lambda_z", "initial_state.qw",
                          "initial_state.roll", "initial_state.omega_x",
                          "model.inertia.xx", "model.eccentricity"}) {
    SCOPED_TRACE(key);
    EXPECT_NE(set_scenario_number(s, key, 0.5).find("not a numeric scenario key for model pvtol"),
              std::string::npos);
  }
  // model.mass is the PVTOL's only with model.aero (the drag's A/m, docs/chapter6.md section 11):
  // without it a sampled mass would change nothing, so it is refused, as the file and --set refuse it
  EXPECT_NE(set_scenario_number(s, "model.mass", 0.5).find("no effect without model.aero"), std::string::npos);
  EXPECT_FALSE(s.model.rigid_body);
  Scenario a = load_scenario_text(R"(model: {type: pvtol, gravity: 9.81, mass: 2.0, aero: {type: first-order, table: fit-a}}
controller: {type: cascade}
initial_state: {theta: 0.5}
simulation: {duration: 1, sample_period: 0.1}
)", "pvtol_aero.yaml");
  EXPECT_EQ(set_scenario_number(a, "model.mass", 0.5), "");
  EXPECT_EQ(a.model.mass, 0.5);
  EXPECT_FALSE(a.initial_state.rigid_body);
  EXPECT_FALSE(a.model.rigid_body);
  EXPECT_EQ(set_scenario_number(s, "model.nothing", 0.5), "not a numeric scenario key");
}

TEST(ScenarioNumbers6dof, CampaignRefusesTheOtherModelsSamplerAtItsType) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("vtolkit_campaign6_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto body = [](const char* scenario, const char* sampler) {
    std::string t = "scenario:\n";
    std::stringstream ss(scenario);
    for (std::string l; std::getline(ss, l);) t += "  " + l + "\n";
    return t + "controllers:\n  a: {}\nruns: 2\nsampling:\n  - {type: " + sampler + "}\n";
  };
  const std::vector<std::tuple<const char*, const char*, const char*>> cases = {
      {kPvtol, "thesis-3.64-6dof", "template's model is pvtol"},
      {kSymmetric, "thesis-3.64", "use thesis-3.64-6dof"}};
  for (const auto& [scenario, sampler, fragment] : cases) {
    SCOPED_TRACE(sampler);
    const std::string text = body(scenario, sampler);
    spit(dir / "c.yaml", text);
    const int line = 10;  // "  - {type: ...}" is the last line; the type's value at column 12
    ASSERT_EQ(lines_of(text).size(), static_cast<std::size_t>(line));
    try {
      (void)load_campaign_file((dir / "c.yaml").string());
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind((dir / "c.yaml").string() + ":10:12: sampling[0].type: ", 0), 0u) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  }
  // and the right pairing loads
  spit(dir / "c.yaml", body(kSymmetric, "thesis-3.64-6dof, tilt_max: 1"));
  EXPECT_EQ(load_campaign_file((dir / "c.yaml").string()).sampled_keys(), kKeys6);
  spit(dir / "c.yaml", body(kSymmetric, "thesis-3.64-6dof, tilt_max: 4"));
  EXPECT_THROW((void)load_campaign_file((dir / "c.yaml").string()), ConfigError);
  fs::remove_all(dir);
}

}  // namespace
