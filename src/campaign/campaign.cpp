#include "campaign/campaign.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <tbb/global_control.h>
#include <tbb/parallel_pipeline.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "campaign/random_stream.hpp"
#include "campaign/statistics.hpp"
#include "io/atomic_file.hpp"
#include "io/io_error.hpp"
#include "registry/registry.hpp"
#include "vtolkit/math/rotation.hpp"

namespace vtolkit::app {
namespace fs = std::filesystem;

namespace {

bool is_quaternion_key(const std::string& k) {
  return k == "initial_state.qw" || k == "initial_state.qx" || k == "initial_state.qy" ||
         k == "initial_state.qz";
}
std::string csv_number(double v) { return std::isfinite(v) ? format_double(v) : std::string(); }

/// The `message` column: why a run is invalid or failed, as one field that needs no CSV quoting
/// (commas become semicolons, double quotes single ones, line breaks spaces), so that every row of
/// runs.csv splits on commas.
std::string csv_message(std::string m) {
  for (char& ch : m) {
    if (ch == ',') ch = ';';
    else if (ch == '"') ch = '\'';
    else if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return m;
}

}  // namespace

/// Sample run i: the values of every sampled key, in sampled_keys() order.
std::vector<double> sample_run(const CampaignSpec& c, std::uint64_t i) {
  std::vector<double> out;
  for (std::size_t j = 0; j < c.sampling.size(); ++j) {
    const SamplerSpec& s = c.sampling[j];
    RandomStream rs(c.seed, i, static_cast<std::uint32_t>(j));
    switch (s.kind) {
      case SamplerSpec::Kind::thesis_3_64: {
        // (3.64): |lambda| <= R1, |sigma| <= R2, |theta| <= theta_max, |omega| <= omega_max
        auto disc = [&](double radius, double& a, double& b) {
          const double u = rs.uniform(), phi = rs.uniform(0.0, 2 * 3.141592653589793);
          const double r = radius * (s.area_reading ? std::sqrt(u) : u);
          a = r * std::cos(phi);
          b = r * std::sin(phi);
        };
        double lx, ly, sx, sy;
        disc(s.position_radius, lx, ly);
        disc(s.velocity_radius, sx, sy);
        const double th = rs.uniform(-s.theta_max, s.theta_max);
        const double om = rs.uniform(-s.omega_max, s.omega_max);
        out.insert(out.end(), {lx, sx, ly, sy, th, om});
        break;
      }
      case SamplerSpec::Kind::thesis_3_64_6dof: {
        // The 6DOF analogue of (3.64), 12 draws in this order:
        //  * lambda in the ball |lambda| <= position_radius, then sigma in |sigma| <= velocity_radius:
        //    radius r = R u (radius-angle, the default, as thesis-3.64) or R u^(1/3) (area: uniform
        //    in volume), then the direction uniform on the unit sphere (z uniform in [-1, 1],
        //    azimuth uniform in [0, 2 pi));
        //  * attitude: tilt alpha of the thrust axis r3 = R ez from Ez uniform in [0, tilt_max]
        //    (area: cos alpha uniform in [cos tilt_max, 1], r3 uniform on the spherical cap), tilt
        //    azimuth beta uniform in [0, 2 pi), yaw psi uniform in [-yaw_max, yaw_max];
        //    q = q_axis((-sin beta, cos beta, 0), alpha) (x) q_z(psi) (Hamilton, (w, x, y, z)), so
        //    that r3 = R(q) ez = (sin alpha cos beta, sin alpha sin beta, cos alpha); the sampler
        //    normalises q (a unit quaternion to rounding);
        //  * body rate: (omega_x, omega_y) in the disc of radius omega_max (r = R u, or R sqrt(u)
        //    with reading area; angle uniform), omega_z uniform in [-omega_z_max, omega_z_max]
        //    (default 0: yaw is decoupled, tau_z = -k wz).
        constexpr double pi = 3.141592653589793;
        auto ball = [&](double radius, double* a) {
          const double u = rs.uniform();
          const double z = rs.uniform(-1.0, 1.0), phi = rs.uniform(0.0, 2 * pi);
          const double r = radius * (s.area_reading ? std::cbrt(u) : u);
          const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
          a[0] = r * rho * std::cos(phi);
          a[1] = r * rho * std::sin(phi);
          a[2] = r * z;
        };
        double lam[3], sig[3];
        ball(s.position_radius, lam);
        ball(s.velocity_radius, sig);
        const double ua = rs.uniform();
        const double c0 = std::cos(s.tilt_max);
        const double alpha =
            s.area_reading ? std::acos(std::min(1.0, c0 + (1.0 - c0) * ua)) : s.tilt_max * ua;
        const double beta = rs.uniform(0.0, 2 * pi);
        const double psi = rs.uniform(-s.yaw_max, s.yaw_max);
        const Quaternion<double> tilt =
            quaternion_from_axis_angle(Vec3<double>(-std::sin(beta), std::cos(beta), 0.0), alpha);
        const Quaternion<double> yaw{std::cos(psi / 2), 0.0, 0.0, std::sin(psi / 2)};
        const Quaternion<double> q = normalised(tilt * yaw);
        const double uw = rs.uniform(), phw = rs.uniform(0.0, 2 * pi);
        const double rw = s.omega_max * (s.area_reading ? std::sqrt(uw) : uw);
        const double wz = rs.uniform(-s.omega_z_max, s.omega_z_max);
        out.insert(out.end(), {lam[0], lam[1], lam[2], sig[0], sig[1], sig[2], q.w, q.x, q.y, q.z,
                               rw * std::cos(phw), rw * std::sin(phw), wz});
        break;
      }
      case SamplerSpec::Kind::uniform: out.push_back(rs.uniform(s.low, s.high)); break;
      case SamplerSpec::Kind::normal: out.push_back(s.mean + s.std * rs.normal()); break;
      case SamplerSpec::Kind::list: out.push_back(s.values[i % s.values.size()]); break;
      case SamplerSpec::Kind::states: {
        const std::size_t n = s.state_keys.size();
        if (n && s.state_table.size() == s.states.size() * n) {  // indexed: O(keys) per run
          const double* row = s.state_table.data() + (i % s.states.size()) * n;
          out.insert(out.end(), row, row + n);
          break;
        }
        const auto& st = s.states[i % s.states.size()];
        for (const auto& k : s.keys()) {
          double v = 0;
          for (const auto& [name, val] : st)
            if (name == k) v = val;
          out.push_back(v);
        }
        break;
      }
    }
  }
  return out;
}

namespace {

std::string header_line(const CampaignSpec& c) {
  std::string h = "run,controller";
  for (const auto& k : c.sampled_keys()) h += "," + k;
  h += ",status,t_end";
  for (const auto& m : campaign_metric_names(c)) h += "," + m;
  for (const auto* q : campaign_quantities(c)) h += "," + q->name;
  h += ",steps,rhs_evaluations,events,message";
  return h;
}

}  // namespace

std::string campaign_run_rows(const CampaignSpec& c, std::uint64_t i) {
  const std::vector<double> values = sample_run(c, i);
  const std::vector<std::string> keys = c.sampled_keys();
  const std::vector<const RunQuantitySpec*> quantities = campaign_quantities(c);
  const std::string no_quantities(quantities.size(), ',');
  std::string text;
  for (const auto& v : c.controllers) {
    Scenario s = v.scenario;
    s.sensors.seed = c.seed;  // the sensor noise of run i: keyed by (campaign seed, run index, sample)
    s.sensors.run = i;
    std::string invalid;
    bool sampled_quaternion = false;
    for (std::size_t k = 0; k < keys.size() && invalid.empty(); ++k) {
      invalid = set_scenario_number(s, keys[k], values[k]);
      sampled_quaternion = sampled_quaternion || is_quaternion_key(keys[k]);
    }
    // a sampled attitude quaternion is used normalised (any q != 0; the scenario parse, by
    // contrast, accepts only |q| within 1e-3 of 1)
    if (invalid.empty() && sampled_quaternion && s.initial_state.rigid_body) {
      auto& q = s.initial_state.rigid_body->quaternion;
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(norm > 0) || !std::isfinite(norm)) invalid = "sampled quaternion is zero";
      else for (double& x : q) x /= norm;
    }
    const auto& names = campaign_metric_names(c);
    text += std::to_string(i) + "," + v.label;
    for (double x : values) text += "," + csv_number(x);
    if (!invalid.empty()) {
      text += ",invalid,0";
      for (std::size_t m = 0; m < names.size(); ++m) text += ",";
      text += no_quantities + ",0,0,0," + csv_message(invalid) + "\n";
      continue;
    }
    RunResult r;
    try {
      r = run_scenario(s, false);
    } catch (const std::exception& e) {
      text += ",failed,0";
      for (std::size_t m = 0; m < names.size(); ++m) text += ",";
      text += no_quantities + ",0,0,0," + csv_message(e.what()) + "\n";
      continue;
    }
    text += std::string(",") + to_string(r.report.status) + "," + csv_number(r.report.t_end);
    for (const auto& name : names) {  // the plant's metrics; an undefined one is an empty field
      const std::optional<double> x = r.metric(name);
      text += "," + (x ? csv_number(*x) : std::string());
    }
    for (const auto* q : quantities) {  // the controller's per-run quantities (empty: not its own)
      const std::optional<double> x = r.quantity(q->name);
      text += "," + (x ? csv_number(*x) : std::string());
    }
    text += "," + std::to_string(r.report.steps) + "," + std::to_string(r.report.rhs_evaluations) +
            "," + std::to_string(r.report.events) + "," + csv_message(r.report.message) + "\n";
  }
  return text;
}

namespace {

/// An exclusive flock(2) on OUTPUT_DIR/.vtolkit-mc.lock for the lifetime of the object; a second
/// process on the same directory is refused (ConfigError) instead of interleaving its rows.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    const std::string path = (dir / ".vtolkit-mc.lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw_io_error(path, "cannot open the campaign lock file");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      char pid[32] = {0};
      const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      if (error != EWOULDBLOCK) throw_io_error(path, "cannot lock the campaign directory", error);
      std::string who = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string();
      while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
      throw ConfigError(dir.string(), 1, 1, "",
                        "another vtolkit mc" + (who.empty() ? std::string() : " (pid " + who + ")") +
                            " is running on this campaign directory; wait for it to finish (or stop it) "
                            "before --resume, or choose another --output-dir");
    }
    const std::string me = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, me.data(), me.size(), 0);
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// Complete runs already in a partial runs file; truncates a torn tail. Returns the next index.
std::uint64_t recover_partial(const std::string& path, const std::string& header,
                              std::size_t n_controllers) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw ConfigError(path, 1, 1, "", "the partial runs file does not match this campaign's columns");
  std::uint64_t next = 0;
  std::size_t in_run = 0;
  std::streamoff good_end = in.tellg();
  std::streamoff pos = good_end;
  while (true) {
    const std::streampos before = in.tellg();
    if (!std::getline(in, line)) break;
    if (in.eof()) break;  // no newline: a torn last line
    pos = in.tellg();
    (void)before;
    const std::string idx = line.substr(0, line.find(','));
    if (idx != std::to_string(next)) break;
    if (++in_run == n_controllers) {
      in_run = 0;
      ++next;
      good_end = pos;
    }
  }
  in.close();
  fs::resize_file(path, static_cast<std::uintmax_t>(good_end));
  return next;
}

/// `d`, created (with its parents) if missing.
const fs::path& created_directory(const fs::path& d) {
  fs::create_directories(d);
  return d;
}

}  // namespace

CampaignProgress::CampaignProgress(bool enabled, std::uint64_t runs, std::uint64_t start)
    : enabled_(enabled), runs_(runs), start_(start), t_start_(std::chrono::steady_clock::now()),
      last_draw_(t_start_) {}

void CampaignProgress::draw(std::uint64_t done, bool final_draw, const std::string& note) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!final_draw && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  const double el = std::chrono::duration<double>(now - t_start_).count();
  const double rate = el > 0 ? double(done - start_) / el : 0;
  const double eta = rate > 0 ? double(runs_ - done) / rate : 0;
  const int width = 30;
  const int filled = static_cast<int>(width * double(done) / double(runs_));
  std::fprintf(stderr, "\r[%s%s] %llu/%llu runs  %.0f runs/s  ETA %.1f s %s", std::string(filled, '=').c_str(),
               std::string(width - filled, ' ').c_str(), (unsigned long long)done,
               (unsigned long long)runs_, rate, eta, note.c_str());
  if (final_draw) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

struct CampaignOutput::Files {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  fs::path dir;
  std::string partial, final_runs, summary;
  DirectoryLock lock;  // held for the lifetime of the output: one process per campaign directory
  std::ofstream runs;  // runs.csv.partial, appended
  explicit Files(const fs::path& d)
      : dir(d), partial((d / "runs.csv.partial").string()), final_runs((d / "runs.csv").string()),
        summary((d / "summary.json").string()), lock(created_directory(d)) {}
};

CampaignOutput::CampaignOutput(const CampaignSpec& c, const CampaignOptions& o)
    : spec_(c), options_(o), files_(std::make_unique<Files>(fs::path(o.output_dir))) {
  const fs::path& dir = files_->dir;
  const std::string spec_path = (dir / "campaign.yaml").string();
  const std::string& partial = files_->partial;
  const std::string& final_runs = files_->final_runs;
  const std::string header = header_line(c);

  // a directory that an early interrupt left without any campaign file: --resume starts afresh
  const bool resume =
      o.resume && (fs::exists(spec_path) || fs::exists(partial) || fs::exists(final_runs));
  std::uint64_t start = 0;
  if (resume) {
    std::ifstream in(spec_path);
    std::stringstream b;
    b << in.rdbuf();
    if (!in || b.str() != c.fingerprint)
      throw ConfigError(spec_path, 1, 1, "", "--resume: this directory holds a different campaign (or none); its campaign.yaml does not match");
    if (fs::exists(final_runs) && !fs::exists(partial)) {
      start = c.runs;  // complete: only the summary is (re)written
    } else if (fs::exists(partial)) {
      start = recover_partial(partial, header, c.controllers.size());
    }
  } else {
    if (fs::exists(partial))
      throw ConfigError(partial, 1, 1, "", "an interrupted campaign is here; continue it with --resume or remove the directory");
    fs::remove(final_runs);
    fs::remove(files_->summary);
    write_file_atomically(spec_path, [&](std::ostream& s) { s << c.fingerprint; });
  }
  first_ = written_ = start;
  if (start < c.runs) {
    // the header is written atomically: a kill cannot leave a torn header that --resume refuses
    if (!fs::exists(partial)) write_file_atomically(partial, [&](std::ostream& s) { s << header << "\n"; });
    files_->runs.open(partial, std::ios::binary | std::ios::app);
    if (!files_->runs) throw_io_error(partial, "cannot open for writing");
  }
}

CampaignOutput::~CampaignOutput() = default;

void CampaignOutput::append(const std::string& rows) {
  std::ofstream& f = files_->runs;
  f << rows;
  ++written_;
  if (++pending_ >= options_.batch) {
    f.flush();
    if (!f) throw_io_error(files_->partial, "write failed");
    pending_ = 0;
  }
}

void CampaignOutput::flush() {
  std::ofstream& f = files_->runs;
  f.flush();
  if (!f) throw_io_error(files_->partial, "write failed");
  pending_ = 0;
}

CampaignOutcome CampaignOutput::finish() {
  const CampaignSpec& c = spec_;
  CampaignOutcome out;
  out.runs_resumed = first_;
  out.runs_done = written_;
  const std::string& partial = files_->partial;
  const std::string& final_runs = files_->final_runs;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - files_->t0).count();
  };
  if (files_->runs.is_open()) {
    std::ofstream& f = files_->runs;
    f.flush();
    if (!f) throw_io_error(partial, "write failed");
    f.close();
    if (f.fail()) throw_io_error(partial, "write failed");
  }
  if (written_ < c.runs) {
    out.seconds = elapsed();
    return out;
  }
  // (also when every run was in the partial file: interrupted between its last flush and the rename)
  if (fs::exists(partial)) fs::rename(partial, final_runs);

  SummaryRequest rq;
  rq.runs_csv = final_runs;
  for (const auto& v : c.controllers) rq.controllers.push_back(v.label);
  rq.metrics = c.metrics;
  const SummaryResult sr = summarize_runs(rq);
  nlohmann::json j;
  j["campaign"] = {{"name", c.name}, {"source", c.source}, {"description", c.description},
                   {"runs", c.runs}, {"seed", c.seed}, {"controllers", rq.controllers},
                   {"sampled_keys", c.sampled_keys()}, {"metrics", c.metrics}};
  j["statistics"] = nlohmann::json::parse(sr.json);
  // what each summarised metric measures, in its unit (the plant's definitions: every controller
  // of the campaign is measured the same way)
  const PlantEntry& plant = plant_entry(c.model_type);
  std::string defs = "metrics (model " + c.model_type + ", the same definition for every controller):\n";
  for (const auto& name : c.metrics) {
    std::string unit, definition;
    if (const MetricSpec* m = plant.find_metric(name)) {
      unit = m->unit;
      definition = m->definition;
    } else {
      for (const auto* q : campaign_quantities(c))
        if (q->name == name) {
          unit = q->unit;
          definition = q->definition + " (a quantity of the controller, not of the plant)";
        }
    }
    j["metric_definitions"][name] = {{"unit", unit}, {"definition", definition}};
    defs += "  " + name + " [" + unit + "]: " + definition + "\n";
  }
  j["campaign"]["model"] = c.model_type;
  write_file_atomically(files_->summary, [&](std::ostream& s) { s << j.dump(2) << "\n"; });
  out.summary_table = sr.table + defs;
  out.complete = true;
  out.seconds = elapsed();
  return out;
}

CampaignOutcome run_campaign(const CampaignSpec& c, const CampaignOptions& o) {
  CampaignOutput output(c, o);
  const std::uint64_t start = output.first_run();
  if (o.counters) {
    o.counters->total.store(c.runs);
    o.counters->done.store(start);
    o.counters->stage.fetch_add(1);
  }
  if (start < c.runs) {
    const unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    std::uint64_t next = start;
    CampaignProgress progress(o.progress, c.runs, start);
    tbb::parallel_pipeline(
        4 * threads,
        tbb::make_filter<void, std::uint64_t>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& fc) -> std::uint64_t {
              const bool interrupted = (o.stop && o.stop->load()) ||
                                       (o.stop_after && next - start >= o.stop_after);
              if (next >= c.runs || interrupted) {
                fc.stop();
                return 0;
              }
              return next++;
            }) &
            tbb::make_filter<std::uint64_t, std::string>(
                tbb::filter_mode::parallel, [&](std::uint64_t i) { return campaign_run_rows(c, i); }) &
            tbb::make_filter<std::string, void>(tbb::filter_mode::serial_in_order, [&](const std::string& r) {
              output.append(r);
              if (o.counters) o.counters->done.store(output.runs_written());
              progress.draw(output.runs_written(), false);
            }));
    progress.draw(output.runs_written(), true);
  }
  return output.finish();
}

}  // namespace vtolkit::app
