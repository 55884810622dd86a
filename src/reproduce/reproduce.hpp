// Reproductions of the thesis's figures and tables: each is a scenario (or campaign) from
// scenarios/thesis/ run for the variants the thesis compares, written under one directory with a
// printed comparison. The same entry points serve `vtolkit reproduce` and `vtolkit.reproduce()`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vtolkit::app {

struct ProgressCounters;  // campaign/campaign.hpp

struct ReproductionInfo {
  std::string name;      ///< e.g. "fig3.6", "table-3.1"
  std::string thesis;    ///< the thesis figure/table and its caption, abridged
  std::string files;     ///< scenario or campaign files used
};

const std::vector<ReproductionInfo>& reproductions();

struct ReproduceOptions {
  std::string data_dir;     ///< holds scenarios/ and scripts/; default find_data_dir() (data_dir.hpp)
  std::string output_dir;   ///< default out/reproduce/NAME
  bool plot = false;        ///< also write PNGs (Debian python3 + matplotlib)
  unsigned threads = 0;     ///< campaigns
  std::string python;       ///< interpreter for plots; default default_python() (data_dir.hpp)
  std::uint64_t runs = 0;   ///< campaigns that support it (chapter6): only the first `runs` runs (0: all)
  ProgressCounters* counters = nullptr;  ///< each campaign's progress (optional; campaign.hpp)
};

struct ReproduceResult {
  std::string output_dir;
  std::vector<std::string> files;  ///< written files
  std::string report;              ///< printed comparison
};

/// Run a reproduction. Throws ConfigError for an unknown name or bad files, std::runtime_error
/// when a plot could not be made.
ReproduceResult reproduce(const std::string& name, const ReproduceOptions& options);

}  // namespace vtolkit::app
