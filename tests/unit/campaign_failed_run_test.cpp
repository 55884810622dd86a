// A campaign run that throws (here: a controller variant whose thrust law the registry does not
// know, which only a program can construct: the loader validates every name) becomes a `failed`
// row whose `message` column carries the exception's text (issue 20, item 12), commas written as
// semicolons so the row still splits on commas, and the statistics count it without averaging it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"

namespace {
namespace fs = std::filesystem;
using namespace vtolkit::app;

constexpr const char* kCampaign = R"(name: failed_run
scenario:
  model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
  controller: {type: cascade}
  initial_state: {theta: 0}
  simulation: {duration: 0.5, sample_period: 0.5}
controllers:
  good: {thrust_law: conventional}
  broken: {thrust_law: modified-nonnegative}
runs: 6
seed: 3
sampling:
  - {type: thesis-3.64}
)";

std::vector<std::vector<std::string>> rows_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    rows.push_back(f);
  }
  return rows;
}

TEST(CampaignFailedRun, TheMessageColumnSaysWhyARunFailed) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("vtolkit_failed_run_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream(dir / "c.yaml") << kCampaign;
  }
  CampaignSpec spec = load_campaign_file((dir / "c.yaml").string());
  ASSERT_EQ(spec.controllers.size(), 2u);
  spec.controllers[1].scenario.controller.set_text("thrust_law", "no-such-law, really");  // throws in the registry
  CampaignOptions o;
  o.output_dir = (dir / "out").string();
  o.threads = 2;
  ASSERT_TRUE(run_campaign(spec, o).complete);

  const auto rows = rows_of(dir / "out" / "runs.csv");
  ASSERT_EQ(rows.size(), 1u + 6 * 2);
  const auto& header = rows[0];
  ASSERT_EQ(header.back(), "message");
  std::size_t status = 0;
  while (header[status] != "status") ++status;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), header.size()) << i;  // the message's comma did not split the row
    const bool broken = rows[i][1] == "broken";
    EXPECT_EQ(rows[i][status], broken ? "failed" : "ok") << i;
    EXPECT_EQ(rows[i].back(), broken ? "unknown thrust law no-such-law; really" : "") << i;
  }
  std::ifstream in(dir / "out" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NE(j.dump().find("\"failed\":6"), std::string::npos) << j.dump().substr(0, 2000);
  fs::remove_all(dir);
}

}  // namespace
