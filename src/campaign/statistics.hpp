// Summary statistics of a campaign, computed from runs.csv in streaming passes with bounded
// memory: moments (Welford), exact medians and their order-statistic confidence intervals (by
// histogram refinement over repeated passes), and paired comparisons (win rate with Wilson
// interval, two-sided sign test, mean paired difference with a normal-theory interval).
#pragma once

#include <string>
#include <vector>

namespace vtolkit::app {

struct SummaryRequest {
  std::string runs_csv;
  std::vector<std::string> controllers;  ///< labels, in campaign order
  std::vector<std::string> metrics;      ///< metrics to summarise (lower is better)
};

struct SummaryResult {
  std::string json;   ///< summary.json body (the "statistics" part)
  std::string table;  ///< printed table
};

SummaryResult summarize_runs(const SummaryRequest& request);

/// Wilson score interval for k successes in n trials at 95%.
void wilson_interval(double k, double n, double& lo, double& hi);
/// Two-sided sign test p-value for k wins out of n decided pairs (exact binomial for n <= 1000,
/// normal approximation with continuity correction above).
double sign_test_p(double k, double n);

}  // namespace vtolkit::app
