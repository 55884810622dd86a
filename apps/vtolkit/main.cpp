// vtolkit command-line tool.
//   vtolkit run SCENARIO.yaml [--set key.path=value]... [-o out.csv] [--summary out.json]
//   vtolkit mc CAMPAIGN.yaml [--set key=value]... [--output-dir DIR] [--threads N] [--resume]
//   mpirun -n N vtolkit mc ...   (or srun: the runs shared among the ranks, docs/cluster.md)
//   vtolkit reproduce NAME [--output-dir DIR] [--plot] [--threads N] [--runs N]
//   vtolkit list
//   vtolkit report RUN_OR_CAMPAIGN -o report.html [--replay 0,3,17|all] (scripts/report.py, docs/report.md)
//   vtolkit aero fit DATA.csv [--centres NxM] [--ridge R] [-o model.yaml] (apps/vtolkit/aero_command.cpp)
// Exit status: 0 success; 2 bad input (file:line:col: key: message on stderr, nothing written);
// 3 the simulation ended early (diverged, singular or max_steps: outputs hold the run up to then);
// 4 an output could not be written (a full disk, a file-size limit: the message says which file);
// 130 a campaign was interrupted (SIGINT/SIGTERM): finished rows are kept, --resume continues.
#include <CLI/CLI.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aero_command.hpp"
#include "campaign/campaign.hpp"
#include "io/atomic_file.hpp"
#include "io/io_error.hpp"
#include "io/output_paths.hpp"
#include "io/run_output.hpp"
#include "registry/parameters.hpp"
#include "registry/registry.hpp"
#include "reproduce/data_dir.hpp"
#include "reproduce/reproduce.hpp"
#if VTOLKIT_HAVE_MPI
#include "campaign/campaign_mpi.hpp"
#endif

namespace {

/// Set by SIGINT/SIGTERM. The handler is installed during static initialisation (and again first
/// thing in main), so that a signal that arrives while a campaign is still loading stops it
/// cleanly instead of killing the process half-way through creating its directory.
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// Installs them during static initialisation, before main and the libraries' initialisers that
/// follow it; main installs them again (idempotent) in case the order put this one late.
const struct StopHandlersAtStartup {
  StopHandlersAtStartup() { install_stop_handlers(); }
} g_stop_handlers_at_startup;

void restore_default_signals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

using namespace vtolkit;
using namespace vtolkit::app;

constexpr const char* kCommandLine = "<command line>";
constexpr int kExitBadInput = 2;
constexpr int kExitRunFailed = 3;
constexpr int kExitIoError = 4;
constexpr int kExitInterrupted = 130;

std::string fmt(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

/// The run summary: the status, then every metric of the plant with its unit (the plant defines
/// them, so two controllers on one plant print the same quantities).
void print_summary(const Scenario& s, const RunResult& r, std::ostream& out) {
  out << (s.name.empty() ? s.source : s.name) << ": status " << to_string(r.report.status)
      << " at t = " << fmt(r.report.t_end) << " s (" << r.report.steps << " steps, "
      << r.report.rhs_evaluations << " rhs evaluations, " << r.report.events << " events)\n";
  if (!r.plant) return;
  std::string costs, others;
  for (const MetricSpec& m : r.plant->metrics) {
    const std::optional<double> v = m.value(r.metrics);
    std::string item = m.name + " " + (v ? fmt(*v) : std::string("-")) + " [" + m.unit + "]";
    if (m.name == "settle_time" && !v) item = "settle_time not settled (|mu| < " + fmt(r.metrics.settle_tolerance) + ")";
    std::string& line = m.name.rfind("cost_", 0) == 0 ? costs : others;
    line += (line.empty() ? "  " : "   ") + item;
  }
  out << costs << "\n" << others << "\n";
}

/// An output target that cannot be written is bad input. Checked for every target before anything
/// runs or is written, so that a bad --summary path cannot leave a fresh CSV behind (or the reverse).
void check_output_target(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(path + ": no directory " + dir.string());
  if (fs::is_directory(target, ec)) throw std::runtime_error(path + ": is a directory");
  if (access(dir.c_str(), W_OK) != 0)
    throw std::runtime_error(path + ": directory " + dir.string() + " is not writable");
}

int cmd_run(const std::string& file, const std::vector<std::string>& sets, const std::string& csv,
            const std::string& summary, bool quiet) {
  std::vector<Override> overrides;
  for (const auto& a : sets) overrides.push_back(parse_override(a));
  const Scenario s = load_scenario_file(file, overrides);
  for (const std::string* out : {&csv, &summary})
    if (!out->empty()) check_output_target(*out);
  // an output that names the scenario (or the other output) would replace it
  if (!csv.empty() && same_file(csv, file))
    throw ConfigError(kCommandLine, 1, 1, "-o", csv + " is the scenario file; choose another output");
  if (!summary.empty() && same_file(summary, file))
    throw ConfigError(kCommandLine, 1, 1, "--summary", summary + " is the scenario file; choose another output");
  if (!csv.empty() && !summary.empty() && same_file(csv, summary))
    throw ConfigError(kCommandLine, 1, 1, "--summary", summary + " is also the -o file; choose two outputs");
  // The CSV is streamed: each row is written as the run computes it (into the temporary file that
  // replaces the target when the run ends), so memory does not grow with the number of samples.
  RunResult r;
  if (csv.empty()) {
    r = run_scenario(s, false);
  } else {
    write_file_atomically(csv, [&](std::ostream& o) {
      TimeSeries header;
      header.columns = run_columns(s);
      write_csv(o, header);
      std::string line;
      r = run_scenario(s, [&](const double* row, std::size_t n) {
        line.clear();
        for (std::size_t c = 0; c < n; ++c) {
          if (c) line += ',';
          line += format_double(row[c]);
        }
        line += '\n';
        o << line;
      });
    });
  }
  if (!summary.empty())
    write_file_atomically(summary, [&](std::ostream& o) { o << summary_json(s, r); });
  if (!quiet) print_summary(s, r, std::cout);
  if (r.report.status != RunStatus::ok) {
    std::cerr << file << ": simulation " << to_string(r.report.status) << " at t = "
              << fmt(r.report.t_end, 8) << " s"
              << (r.report.message.empty() ? "" : " (" + r.report.message + ")") << "\n";
    return kExitRunFailed;
  }
  return 0;
}

int cmd_mc(const std::string& file, const std::vector<std::string>& sets, std::string out_dir,
           unsigned threads, bool resume) {
  std::vector<Override> overrides;
  for (const auto& a : sets) overrides.push_back(parse_override(a));
  const CampaignSpec spec = load_campaign_file(file, overrides);
  if (out_dir.empty()) out_dir = "out/mc/" + spec.name;
  CampaignOptions o;
  o.output_dir = out_dir;
  o.threads = threads;
  o.resume = resume;
  o.progress = isatty(STDERR_FILENO) != 0;
  o.stop = &g_stop;
  if (g_stop.load()) {  // interrupted while loading: nothing was written
    std::cerr << file << ": interrupted before the campaign started; nothing written\n";
    return kExitInterrupted;
  }
  const CampaignOutcome r = run_campaign(spec, o);
  restore_default_signals();
  if (!r.complete) {
    std::cerr << file << ": interrupted after " << r.runs_done << " of " << spec.runs
              << " runs; rows so far are in " << out_dir
              << "/runs.csv.partial; continue with --resume\n";
    return kExitInterrupted;
  }
  std::cout << spec.name << ": " << spec.runs << " runs x " << spec.controllers.size()
            << " controllers";
  if (r.runs_resumed) std::cout << " (" << r.runs_resumed << " resumed)";
  std::cout << ", results in " << out_dir << "/{runs.csv,summary.json}\n" << r.summary_table;
  std::cout << std::flush;
  std::cerr << fmt(r.seconds, 3) << " s";
  if (r.seconds > 0 && spec.runs > r.runs_resumed)
    std::cerr << " (" << fmt(double(spec.runs - r.runs_resumed) / r.seconds, 4) << " runs/s)";
  std::cerr << "\n";
  return 0;
}

#if VTOLKIT_HAVE_MPI
/// `vtolkit mc` on every rank of an MPI job (campaign/campaign_mpi.hpp). Rank 0 prints what a
/// one-process run prints; the other ranks print nothing and exit 0 (130 when they were stopped).
int cmd_mc_mpi(const std::string& file, const std::vector<std::string>& sets, std::string out_dir,
               unsigned threads, bool resume, const MpiSession& mpi) {
  const bool root = mpi.rank() == 0;
  // every rank loads the campaign; a bad one is reported once (by rank 0, or by the rank that
  // alone failed) and ends every rank
  std::optional<CampaignSpec> spec;
  std::string error;
  int code = 0;
  try {
    std::vector<Override> overrides;
    for (const auto& a : sets) overrides.push_back(parse_override(a));
    spec.emplace(load_campaign_file(file, overrides));
  } catch (const std::exception& e) {
    error = e.what();
    code = kExitBadInput;
  }
  if (!mpi.all(code == 0)) {
    const bool root_failed = !mpi.root_value(code == 0);
    if (code && (root || !root_failed))
      std::cerr << (root ? "" : "rank " + std::to_string(mpi.rank()) + ": ") << error << "\n";
    return code;
  }
  if (out_dir.empty()) out_dir = "out/mc/" + spec->name;
  CampaignOptions o;
  o.output_dir = out_dir;
  o.threads = threads;
  o.resume = resume;
  o.progress = root && isatty(STDERR_FILENO) != 0;
  o.stop = &g_stop;
  const MpiCampaignOutcome m = mpi.run_campaign(*spec, o);  // rank 0: setup errors throw
  restore_default_signals();
  if (!root) return m.interrupted ? kExitInterrupted : 0;
  const CampaignOutcome& r = m.outcome;
  if (!r.complete) {
    std::cerr << file << ": interrupted after " << r.runs_done << " of " << spec->runs
              << " runs; rows so far are in " << out_dir
              << "/runs.csv.partial; continue with --resume (any number of ranks)\n"
              << "  " << m.missing << "\n" << std::flush;
    if (m.ranks_lost) mpi.abort(kExitInterrupted);  // MPI_Finalize would wait for the lost rank
    return kExitInterrupted;
  }
  std::cout << spec->name << ": " << spec->runs << " runs x " << spec->controllers.size()
            << " controllers on " << mpi.size() << " ranks";
  if (r.runs_resumed) std::cout << " (" << r.runs_resumed << " resumed)";
  std::cout << ", results in " << out_dir << "/{runs.csv,summary.json}\n" << r.summary_table;
  std::cout << std::flush;
  std::cerr << fmt(r.seconds, 3) << " s";
  if (r.seconds > 0 && spec->runs > r.runs_resumed)
    std::cerr << " (" << fmt(double(spec->runs - r.runs_resumed) / r.seconds, 4) << " runs/s)";
  std::cerr << "\n";
  return 0;
}
#endif

int cmd_reproduce(const std::string& name, const std::string& out_dir, bool plot,
                  unsigned threads, std::uint64_t runs) {
  ReproduceOptions o;
  o.runs = runs;
  o.output_dir = out_dir;
  o.plot = plot;
  o.threads = threads;
  const ReproduceResult r = reproduce(name, o);
  std::cout << r.report;
  std::cout << "wrote " << r.files.size() << " files under " << r.output_dir << "\n";
  return 0;
}

/// A word for /bin/sh: single-quoted, its own single quotes closed, escaped and reopened.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// `vtolkit report`: the page is written by scripts/report.py of the data directory (Debian's
/// python3, the standard library only), which re-runs the replayed runs with this binary. Its
/// messages go straight to stderr; its exit status is passed on (2 bad input, nothing written).
int cmd_report(const std::string& input, const std::string& output, const std::string& replay,
               unsigned max_frames) {
  namespace fs = std::filesystem;
  check_output_target(output);
  const fs::path data = find_data_dir();
  const fs::path script = data / "scripts" / "report.py";
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) throw std::runtime_error(script.string() + ": missing (the report generator)");
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot locate the vtolkit binary (/proc/self/exe)");
  std::string cmd = shell_quote(default_python()) + " " + shell_quote(script.string()) + " " + shell_quote(input) +
                    " -o " + shell_quote(output) + " --vtolkit " + shell_quote(self.string()) + " --web-dir " +
                    shell_quote((data / "web").string());
  if (!replay.empty()) cmd += " --replay " + shell_quote(replay);
  if (max_frames) cmd += " --max-frames " + std::to_string(max_frames);
  std::cout << std::flush;
  const int status = std::system(cmd.c_str());
  if (status == -1 || !WIFEXITED(status)) throw std::runtime_error("cannot run " + default_python() + " " + script.string());
  const int code = WEXITSTATUS(status);
  if (code == 127) throw std::runtime_error(default_python() + ": not found (set VTOLKIT_PYTHON)");
  return code == 0 ? 0 : code == kExitBadInput ? kExitBadInput : 1;
}

/// A default scenario of a controller on a plant (for the column lists of `vtolkit list`).
std::optional<Scenario> default_scenario(const std::string& plant, const std::string& controller,
                                         const std::string& extra) {
  for (const char* model_extra : {"", ", epsilon: 0.1"}) {
    try {
      return load_scenario_text("model: {type: " + plant + model_extra + "}\ncontroller: {type: " + controller + extra +
                                    "}\ninitial_state: {}\nsimulation: {duration: 1}\n",
                                "<list>");
    } catch (const std::exception&) {
    }
  }
  return std::nullopt;
}

void print_columns(const std::vector<std::string>& cols) {
  std::cout << "  ";
  for (std::size_t i = 0; i < cols.size(); ++i) std::cout << (i ? "," : "") << cols[i];
  std::cout << "\n";
}

int cmd_list() {
  for (const auto& c : component_specs()) {
    if (c.section == "scenario") {
      std::cout << "Scenario files are YAML with the sections below (vtolkit run FILE).\n";
      continue;
    }
    // header "section: type NAME (model.type M1 | M2)"; sections without a type key show only
    // the models they apply to
    const bool typed = c.section == "model" || c.section == "controller";
    std::cout << "\n" << c.section << (c.name.empty() || !typed ? "" : ": type " + c.name);
    if (!c.models.empty()) {
      std::cout << (typed ? " (model.type " : ": model.type ");
      for (std::size_t i = 0; i < c.models.size(); ++i) std::cout << (i ? " | " : "") << c.models[i];
      std::cout << (typed ? ")" : "");
    }
    std::cout << "\n  " << c.summary << "\n";
    if (!c.thesis.empty()) std::cout << "  thesis: " << c.thesis << "\n";
    for (const auto& p : c.params) {
      std::string def = p.required ? "(required)" : "default " + p.default_text;
      std::cout << "    " << p.key;
      for (std::size_t i = p.key.size(); i < 22; ++i) std::cout << ' ';
      if (p.key.size() >= 22) std::cout << ' ';  // a long key (aero.turbulence.*) keeps its separator
      std::cout << def;
      for (std::size_t i = def.size(); i < 30; ++i) std::cout << ' ';
      std::cout << (p.units.empty() ? "" : "[" + p.units + "] ") << p.meaning;
      if (p.kind == ParamKind::choice) {
        std::cout << " {";
        for (std::size_t i = 0; i < p.choices.size(); ++i) std::cout << (i ? " | " : "") << p.choices[i];
        std::cout << "}";
      }
      if (!p.plants.empty()) {
        std::cout << " (model.type ";
        for (std::size_t i = 0; i < p.plants.size(); ++i) std::cout << (i ? " | " : "") << p.plants[i];
        std::cout << " only)";
      }
      std::cout << "\n";
    }
    if (c.section == "model") {  // the plant's metrics and columns (the same for every controller)
      const PlantEntry& plant = plant_entry(c.name);
      std::cout << "  metrics (every controller on this model is measured by these):\n";
      for (const auto& m : plant.metrics) std::cout << "  - " << m.name << " [" << m.unit << "]: " << m.definition << "\n";
      std::cout << "  CSV columns of every run on it (then the controller's diagnostics";
      if (is_rigid_body_model(c.name)) std::cout << ", then the drag columns with model.aero";
      std::cout << "):\n";
      print_columns(plant.state_columns);
    }
    if (c.section == "controller") {  // the controller's own columns, per plant
      for (const auto& plant : c.models) {
        const std::string extra = c.name == "cascade" ? ", virtual_control: dynamic" : "";
        if (const auto s = default_scenario(plant, c.name, extra)) {
          std::cout << "  diagnostic columns on " << plant << (extra.empty() ? "" : " (with virtual_control: dynamic)")
                    << ":\n";
          print_columns(controller_entry(*s).diagnostic_columns(*s));
        }
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  install_stop_handlers();
  CLI::App app{"vtolkit: Lyapunov-based cascade control of VTOL aircraft (Wood, 2007)"};
  app.require_subcommand(1);

  std::string file, csv, summary;
  std::vector<std::string> sets;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "simulate one scenario");
  run->add_option("scenario", file, "scenario YAML file")->required();
  run->add_option("--set", sets, "override a scenario value, key.path=value (repeatable)");
  run->add_option("-o,--output", csv, "write the sampled time histories as CSV");
  run->add_option("--summary", summary, "write the run summary as JSON");
  run->add_flag("-q,--quiet", quiet, "do not print the summary");
  auto* list = app.add_subcommand("list", "models, controllers, parts and every parameter");

  std::string campaign_file, out_dir;
  std::vector<std::string> mc_sets;
  unsigned threads = 0;
  bool resume = false;
  std::string repro_name, repro_dir;
  bool repro_plot = false;
  unsigned repro_threads = 0;
  std::uint64_t repro_runs = 0;
  std::string repro_help = "reproduce a thesis figure or table:";
  for (const auto& r : reproductions()) repro_help += "\n  " + r.name + ": " + r.thesis;
  auto* rep = app.add_subcommand("reproduce", repro_help);
  rep->add_option("name", repro_name, "which reproduction")->required();
  rep->add_option("--output-dir", repro_dir, "where the files go (default out/reproduce/NAME)");
  rep->add_flag("--plot", repro_plot, "also write the PNG figures (Debian python3 + matplotlib)");
  rep->add_option("--threads", repro_threads, "worker threads for campaigns (default: all)");
  rep->add_option("--runs", repro_runs, "chapter6: only the first N runs of each campaign (a quick check; default all)");

  auto* mc = app.add_subcommand("mc", "run a Monte Carlo campaign (paired, parallel, resumable)");
  mc->add_option("campaign", campaign_file, "campaign YAML file")->required();
  mc->add_option("--set", mc_sets, "override a campaign value, key.path=value (repeatable)");
  mc->add_option("--output-dir", out_dir, "where runs.csv and summary.json go (default out/mc/NAME)");
  mc->add_option("--threads", threads, "worker threads (default: all cores)");
  mc->add_flag("--resume", resume, "complete an interrupted campaign without re-running finished runs");

  std::string report_input, report_output, report_replay;
  unsigned report_frames = 0;
  auto* report = app.add_subcommand("report", "write a self-contained HTML report of a campaign or a run (docs/report.md)");
  report->add_option("input", report_input, "a campaign output directory (vtolkit mc), a run CSV (vtolkit run -o) or a scenario YAML")
      ->required();
  report->add_option("-o,--output", report_output, "the HTML file to write")->required();
  report->add_option("--replay", report_replay,
                     "campaign runs to replay, e.g. 0,3,17, or all (default: the first runs and each controller's "
                     "largest first metric)");
  report->add_option("--max-frames", report_frames, "samples kept per replayed trajectory (default 400)");

  AeroCommand aero(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  if (!mc->parsed()) {  // only campaigns stop gracefully; everything else ends at the signal
    restore_default_signals();
    if (g_stop.load()) return kExitInterrupted;
  }
#if VTOLKIT_HAVE_MPI
  // under mpirun/srun: one rank of a campaign; a plain `vtolkit mc` never initialises MPI
  std::optional<MpiSession> mpi;
  if (mc->parsed() && started_by_mpi_launcher()) {
    try {
      mpi.emplace(argc, argv);  // loads vtolkit_mpi.so and Open MPI (campaign/campaign_mpi.hpp)
    } catch (const std::exception& e) {
      std::cerr << "vtolkit: " << e.what() << "\n";
      return kExitBadInput;
    }
    install_stop_handlers();  // after MPI_Init, whatever handlers it installed
  }
  // after a rank began the campaign, an error on one rank ends the job (the others would wait)
  auto failed = [&](int exit_code) {
    if (mpi && mpi->size() > 1 && mpi->campaign_running()) mpi->abort(exit_code);
    return exit_code;
  };
#else
  auto failed = [](int exit_code) { return exit_code; };
#endif
  try {
    if (run->parsed()) return cmd_run(file, sets, csv, summary, quiet);
#if VTOLKIT_HAVE_MPI
    if (mc->parsed() && mpi && mpi->size() > 1)
      return cmd_mc_mpi(campaign_file, mc_sets, out_dir, threads, resume, *mpi);
#endif
    if (list->parsed()) return cmd_list();
    if (mc->parsed()) return cmd_mc(campaign_file, mc_sets, out_dir, threads, resume);
    if (rep->parsed()) return cmd_reproduce(repro_name, repro_dir, repro_plot, repro_threads, repro_runs);
    if (report->parsed()) return cmd_report(report_input, report_output, report_replay, report_frames);
    if (aero.parsed()) return aero.run(argc, argv);
  } catch (const ConfigError& e) {
    std::cerr << e.what() << "\n";
    return failed(kExitBadInput);
  } catch (const IoError& e) {
    std::cerr << "vtolkit: " << e.what() << "\n";
    return failed(kExitIoError);
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "vtolkit: " << e.what() << "\n";
    return failed(kExitIoError);
  } catch (const std::exception& e) {
    std::cerr << "vtolkit: " << e.what() << "\n";
    return failed(kExitBadInput);
  }
  return 0;
}
