// Monte Carlo campaigns: the scenario path run N times on sampled initial states and parameters,
// for several controllers on the *same* samples (paired comparison), in parallel, streamed to
// disk, interruptible and resumable, with bit-identical results for any thread count.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "scenario/scenario.hpp"

namespace vtolkit::app {

/// How one sampler assigns scenario keys for run i.
struct SamplerSpec {
  enum class Kind { thesis_3_64, thesis_3_64_6dof, uniform, normal, list, states } kind = Kind::uniform;
  std::string key;                   ///< uniform / normal / list: the numeric scenario key
  double low = 0, high = 1;          ///< uniform
  double mean = 0, std = 1;          ///< normal
  std::vector<double> values;        ///< list
  /// states: explicit initial states, each a map key -> value (unset entries 0)
  std::vector<std::vector<std::pair<std::string, double>>> states;
  /// states, indexed once by index_states(): the keys in first-seen order and the values as a
  /// states.size() x state_keys.size() table (row-major, unset 0), so that sampling run i costs
  /// O(keys), not O(all states) (the sampler was quadratic in the number of runs).
  std::vector<std::string> state_keys;
  std::vector<double> state_table;
  void index_states();
  // thesis-3.64: |lambda| <= position_radius, |sigma| <= velocity_radius, |theta| <= theta_max,
  // |omega| <= omega_max; reading "radius-angle" (uniform in radius and in angle: r = R u; the
  // default, as it reproduces Table 3.1) or "area" (uniform over the discs: r = R sqrt(u)).
  bool area_reading = false;
  double position_radius = 1, velocity_radius = 1, theta_max = 3.141592653589793, omega_max = 1;
  // thesis-3.64-6dof (the 6DOF analogue; position_radius, velocity_radius, omega_max and the
  // reading as above): lambda, sigma in balls, tilt of the thrust axis from Ez <= tilt_max, yaw
  // |psi| <= yaw_max, (omega_x, omega_y) in a disc, |omega_z| <= omega_z_max (see campaign.cpp).
  double tilt_max = 3.141592653589793, yaw_max = 3.141592653589793, omega_z_max = 0;
  /// The scenario keys this sampler sets (in column order of runs.csv).
  std::vector<std::string> keys() const;
};

struct ControllerVariant {
  std::string label;
  Scenario scenario;  ///< the template with this controller block and the common `set` applied
};

struct CampaignSpec {
  std::string source;            ///< campaign file
  std::string name, description;
  std::vector<ControllerVariant> controllers;
  std::vector<SamplerSpec> sampling;
  std::uint64_t runs = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> metrics;  ///< summarised metrics (runs.csv always holds all)
  std::string model_type;            ///< the plant every controller runs on (its metrics)
  std::string fingerprint;           ///< resolved description; --resume requires it unchanged
  std::vector<std::string> sampled_keys() const;
};

/// Load and validate a campaign file; errors are ConfigError (file:line:col: key: message).
CampaignSpec load_campaign_file(const std::string& path, const std::vector<Override>& overrides = {});

/// The sampled values of run `run`: every sampled key, in sampled_keys() order. They depend only
/// on (seed, run, sampler index), never on the thread that draws them.
std::vector<double> sample_run(const CampaignSpec& spec, std::uint64_t run);

/// Every metric name a run of this campaign reports (its plant's), in runs.csv order.
const std::vector<std::string>& campaign_metric_names(const CampaignSpec& c);

/// The per-run quantities the campaign's controllers declare (ControllerEntry::run_quantities; the
/// union by name, in order of first appearance): runs.csv holds them after the plant's metrics, an
/// empty field for a controller that does not declare one.
std::vector<const RunQuantitySpec*> campaign_quantities(const CampaignSpec& c);

/// Progress for a caller that polls from another thread (the Python module's progress bar): the
/// campaign's runs on disk and its total, updated as rows reach the file; `stage` counts the
/// campaigns started (a reproduction runs several).
struct ProgressCounters {
  std::atomic<std::uint64_t> done{0};
  std::atomic<std::uint64_t> total{0};
  std::atomic<std::uint64_t> stage{0};
};

struct CampaignOptions {
  std::string output_dir;
  unsigned threads = 0;      ///< 0: all hardware threads
  bool resume = false;
  bool progress = false;     ///< progress bar on stderr
  std::size_t batch = 64;    ///< rows buffered between flushes
  const std::atomic<bool>* stop = nullptr;  ///< set asynchronously to interrupt
  std::uint64_t stop_after = 0;             ///< testing: interrupt after this many runs (0: never)
  ProgressCounters* counters = nullptr;     ///< updated as runs are written (optional)
};

struct CampaignOutcome {
  bool complete = false;           ///< all runs done and summary written
  std::uint64_t runs_done = 0;     ///< sampled runs (each with every controller) in runs.csv
  std::uint64_t runs_resumed = 0;  ///< of which were already there when resuming
  double seconds = 0;
  std::string summary_table;       ///< the printed table (complete campaigns)
};

/// The CSV rows of run `run` (one per controller, each ending in a newline): a function of the
/// campaign and the run index only, so any process or thread may compute any run.
std::string campaign_run_rows(const CampaignSpec& spec, std::uint64_t run);

/// The progress bar on stderr (when enabled: a terminal), redrawn at most every 200 ms.
class CampaignProgress {
 public:
  CampaignProgress(bool enabled, std::uint64_t runs, std::uint64_t start);
  /// `done` runs of the campaign's are on disk; `note` is printed after the bar.
  void draw(std::uint64_t done, bool final_draw, const std::string& note = "");

 private:
  bool enabled_;
  std::uint64_t runs_, start_;
  std::chrono::steady_clock::time_point t_start_, last_draw_;
};

/// The output side of a campaign: owns OUTPUT_DIR (an flock held for the object's lifetime),
/// writes campaign.yaml, recovers runs.csv.partial on --resume, takes the rows of runs first_run(),
/// first_run() + 1, ... in order, and at the end renames the runs file and writes summary.json.
/// run_campaign and the MPI runner (campaign_mpi.hpp) both write through it, so their files are
/// the same bytes. Throws as run_campaign does.
class CampaignOutput {
 public:
  CampaignOutput(const CampaignSpec& spec, const CampaignOptions& options);
  ~CampaignOutput();
  CampaignOutput(const CampaignOutput&) = delete;
  CampaignOutput& operator=(const CampaignOutput&) = delete;

  /// Runs [0, first_run()) are on disk (resumed); the next append() is run first_run().
  std::uint64_t first_run() const { return first_; }
  /// Runs on disk so far.
  std::uint64_t runs_written() const { return written_; }
  /// Append the rows of run runs_written() (flushed every options.batch runs).
  void append(const std::string& rows);
  /// Write what append() buffered to the file now.
  void flush();
  /// Flush; when every run is written, rename runs.csv.partial to runs.csv and write
  /// summary.json. `seconds` and the summary are filled in the returned outcome.
  CampaignOutcome finish();

 private:
  struct Files;
  const CampaignSpec& spec_;
  const CampaignOptions& options_;
  std::unique_ptr<Files> files_;
  std::uint64_t first_ = 0, written_ = 0;
  std::size_t pending_ = 0;
};

/// Run (or resume) a campaign into options.output_dir: campaign.yaml (the resolved spec),
/// runs.csv (runs.csv.partial while incomplete) and summary.json. Throws ConfigError for bad
/// input (e.g. --resume on a different campaign) and std::runtime_error for I/O failure.
CampaignOutcome run_campaign(const CampaignSpec& spec, const CampaignOptions& options);

}  // namespace vtolkit::app
