#include "campaign/campaign_mpi.hpp"

#include <mpi.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/io_error.hpp"
#include "scenario/scenario.hpp"

namespace vtolkit::app {

namespace {

using Clock = std::chrono::steady_clock;

// Message tags. kWork (rank r -> 0): the rows of a chunk and a request for the next one; kGrant
// (0 -> r): the next chunk, or that there is none.
constexpr int kTagWork = 1;
constexpr int kTagGrant = 2;

// A chunk takes about this long on the rank that computes it: short enough that a stop finishes
// the rows in flight within Open MPI's 1 s between SIGTERM and SIGKILL, long enough that
// messages cost nothing (a Table 3.1 run is ~0.4 ms).
constexpr double kChunkSeconds = 0.1;
constexpr std::uint64_t kMaxChunk = 1u << 16;
// Runs rank 0 may hold out of order (waiting for an earlier chunk) before it grants no further
// chunks: bounds its memory when a rank is slow or dead.
constexpr std::uint64_t kReorderWindowPerRank = 1u << 15;
// After a stop, rank 0 waits for the chunks still out for this long after the last message, plus
// the longest a chunk has taken, before it reports them missing (a rank that died never answers;
// Open MPI's mpirun kills the job 1 s after a rank died, and rank 0 reports before that).
constexpr double kStopWaitSeconds = 0.5;
// A rank that has not returned its chunk after this many times the longest chunk so far (and at
// least kSilentSeconds) is reported on stderr, once.
constexpr double kSilentFactor = 20.0, kSilentSeconds = 10.0;
// Without a progress bar (stderr not a terminal: a batch job's log), rank 0 writes a progress line
// this often.
constexpr double kProgressLineSeconds = 30.0;

enum class GrantStatus : std::uint64_t { work = 0, done = 1, stopped = 2 };

struct Grant {
  std::uint64_t begin = 0, count = 0;
  GrantStatus status = GrantStatus::done;
};

/// kWork message: {begin, count, wanted, stopping, length[count]} as uint64, then the rows.
std::vector<char> pack_work(std::uint64_t begin, const std::vector<std::string>& rows,
                            std::uint64_t wanted, bool stopping) {
  std::vector<std::uint64_t> head{begin, rows.size(), wanted, stopping ? 1u : 0u};
  std::size_t bytes = 0;
  for (const auto& r : rows) {
    head.push_back(r.size());
    bytes += r.size();
  }
  std::vector<char> buf(head.size() * sizeof(std::uint64_t) + bytes);
  std::memcpy(buf.data(), head.data(), head.size() * sizeof(std::uint64_t));
  char* p = buf.data() + head.size() * sizeof(std::uint64_t);
  for (const auto& r : rows) {
    std::memcpy(p, r.data(), r.size());
    p += r.size();
  }
  return buf;
}

struct Work {
  std::uint64_t begin = 0, wanted = 0;
  bool stopping = false;
  std::vector<std::string> rows;
};

Work unpack_work(const std::vector<char>& buf) {
  auto word = [&](std::size_t k) {
    std::uint64_t v;
    std::memcpy(&v, buf.data() + k * sizeof v, sizeof v);
    return v;
  };
  Work w;
  w.begin = word(0);
  const std::uint64_t count = word(1);
  w.wanted = word(2);
  w.stopping = word(3) != 0;
  const char* p = buf.data() + (4 + count) * sizeof(std::uint64_t);
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::uint64_t n = word(4 + k);
    w.rows.emplace_back(p, n);
    p += n;
  }
  return w;
}

/// Wait for `request` without spinning a core (Open MPI's blocking calls poll): the ranks share
/// the node's cores with the TBB threads.
void wait_politely(MPI_Request& request) {
  int done = 0;
  while (true) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void send_bytes(const std::vector<char>& buf, int to, int tag) {
  MPI_Request rq;
  MPI_Isend(buf.data(), static_cast<int>(buf.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &rq);
  wait_politely(rq);
}

/// The rows of runs [begin, begin + count), computed with this rank's TBB threads.
std::vector<std::string> compute_chunk(const CampaignSpec& c, std::uint64_t begin, std::uint64_t count) {
  std::vector<std::string> rows(count);
  tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, count, 1),
                    [&](const tbb::blocked_range<std::uint64_t>& r) {
                      for (std::uint64_t k = r.begin(); k != r.end(); ++k) rows[k] = campaign_run_rows(c, begin + k);
                    });
  return rows;
}

/// Runs this rank wants next: about kChunkSeconds of work at the rate of its last chunk.
std::uint64_t wanted_next(std::uint64_t count, double seconds, unsigned threads) {
  const double rate = seconds > 0 ? double(count) / seconds : 0;
  const double want = rate > 0 ? rate * kChunkSeconds : double(2 * count);
  return std::clamp<std::uint64_t>(static_cast<std::uint64_t>(want), threads, kMaxChunk);
}

std::string range_text(std::uint64_t b, std::uint64_t e) {
  return e == b + 1 ? std::to_string(b) : std::to_string(b) + "-" + std::to_string(e - 1);
}

MpiCampaignOutcome run_worker(const CampaignSpec& c, unsigned threads, const CampaignOptions& o) {
  MpiCampaignOutcome out;
  std::uint64_t wanted = threads, begin = 0;
  std::vector<std::string> rows;
  while (true) {
    const bool stopping = o.stop && o.stop->load();
    send_bytes(pack_work(begin, rows, wanted, stopping), 0, kTagWork);
    if (stopping) {
      out.interrupted = true;
      return out;
    }
    std::uint64_t g[3];
    MPI_Request rq;
    MPI_Irecv(g, 3, MPI_UINT64_T, 0, kTagGrant, MPI_COMM_WORLD, &rq);
    wait_politely(rq);
    const Grant grant{g[0], g[1], static_cast<GrantStatus>(g[2])};
    if (grant.status != GrantStatus::work) {
      out.interrupted = grant.status == GrantStatus::stopped;
      return out;
    }
    const auto t = Clock::now();
    rows = compute_chunk(c, grant.begin, grant.count);  // the rows in flight finish even on a stop
    begin = grant.begin;
    wanted = wanted_next(grant.count, std::chrono::duration<double>(Clock::now() - t).count(), threads);
  }
}

/// Rank 0: hands out chunks, computes some itself, writes the rows in run order.
class Coordinator {
 public:
  Coordinator(const CampaignSpec& c, const CampaignOptions& o, CampaignOutput& output, int ranks,
              unsigned threads)
      : c_(c), o_(o), output_(output), ranks_(ranks), threads_(threads), next_(output.first_run()),
        window_(kReorderWindowPerRank * std::uint64_t(ranks)), in_flight_(std::size_t(ranks)),
        finished_(std::size_t(ranks), false), pending_(std::size_t(ranks), 0),
        written_(output.first_run()), granted_at_(std::size_t(ranks)),
        reported_silent_(std::size_t(ranks), false), progress_(o.progress, c.runs, output.first_run()) {}

  MpiCampaignOutcome run() {
    std::thread local([this] { compute_locally(); });
    try {
      serve();
    } catch (...) {
      {
        std::lock_guard<std::mutex> g(m_);
        stopping_ = true;
      }
      local.join();
      throw;
    }
    local.join();
    drain();
    MpiCampaignOutcome out;
    progress_.draw(output_.runs_written(), true);
    out.interrupted = output_.runs_written() < c_.runs;
    if (out.interrupted) out.missing = missing_report();
    out.outcome = output_.finish();
    return out;
  }

 private:
  bool stop_requested() const { return o_.stop && o_.stop->load(); }

  /// The next chunk for a rank that wants `wanted` runs (guided: at most a 1/(2 ranks) share of
  /// what is left, so the last chunks are small), if one may be granted now. Under m_.
  std::optional<Grant> allocate(std::uint64_t wanted) {
    if (stopping_) return Grant{0, 0, GrantStatus::stopped};
    if (next_ >= c_.runs) return Grant{0, 0, GrantStatus::done};
    if (next_ >= written_ + window_) return std::nullopt;  // the reorder buffer is full: wait
    const std::uint64_t left = c_.runs - next_;
    const std::uint64_t share = std::max<std::uint64_t>(1, left / (2 * std::uint64_t(ranks_)));
    const std::uint64_t n = std::min({std::max<std::uint64_t>(wanted, 1), share, written_ + window_ - next_});
    const Grant g{next_, n, GrantStatus::work};
    next_ += n;
    return g;
  }

  void compute_locally() {
    std::uint64_t wanted = threads_;
    while (true) {
      std::optional<Grant> g;
      {
        std::lock_guard<std::mutex> lk(m_);
        if (stop_requested()) stopping_ = true;
        g = allocate(wanted);
        if (g && g->status == GrantStatus::work) in_flight_[0] = {g->begin, g->begin + g->count};
      }
      if (!g) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (g->status != GrantStatus::work) break;
      const auto t = Clock::now();
      std::vector<std::string> rows = compute_chunk(c_, g->begin, g->count);
      wanted = wanted_next(g->count, std::chrono::duration<double>(Clock::now() - t).count(), threads_);
      std::lock_guard<std::mutex> lk(m_);
      for (std::uint64_t k = 0; k < g->count; ++k) buffer_.emplace(g->begin + k, std::move(rows[k]));
      in_flight_[0] = {0, 0};
    }
    std::lock_guard<std::mutex> lk(m_);
    finished_[0] = true;
  }

  /// Append the runs that are next in order; flushes so that a killed job keeps them.
  void drain() {
    std::vector<std::string> ready;
    {
      std::lock_guard<std::mutex> lk(m_);
      auto it = buffer_.begin();
      while (it != buffer_.end() && it->first == written_ + ready.size()) {
        ready.push_back(std::move(it->second));
        it = buffer_.erase(it);
      }
    }
    if (ready.empty()) return;
    for (const auto& r : ready) output_.append(r);
    output_.flush();
    std::lock_guard<std::mutex> lk(m_);
    written_ = output_.runs_written();
  }

  void answer(int rank, std::uint64_t wanted) {
    std::optional<Grant> g;
    {
      std::lock_guard<std::mutex> lk(m_);
      g = allocate(wanted);
      if (!g) {
        pending_[std::size_t(rank)] = std::max<std::uint64_t>(wanted, 1);  // answered once the window moves
        return;
      }
      pending_[std::size_t(rank)] = 0;
      if (g->status == GrantStatus::work) {
        in_flight_[std::size_t(rank)] = {g->begin, g->begin + g->count};
        granted_at_[std::size_t(rank)] = Clock::now();
      }
      else finished_[std::size_t(rank)] = true;
    }
    std::uint64_t msg[3] = {g->begin, g->count, static_cast<std::uint64_t>(g->status)};
    MPI_Request rq;
    MPI_Isend(msg, 3, MPI_UINT64_T, rank, kTagGrant, MPI_COMM_WORLD, &rq);
    wait_politely(rq);
  }

  bool all_finished() {
    std::lock_guard<std::mutex> lk(m_);
    return std::all_of(finished_.begin(), finished_.end(), [](bool f) { return f; });
  }

  void serve() {
    Clock::time_point last_message = Clock::now();
    while (!all_finished()) {
      bool busy = false;
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagWork, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        busy = true;
        last_message = Clock::now();
        int bytes = 0;
        MPI_Get_count(&st, MPI_BYTE, &bytes);
        std::vector<char> buf(static_cast<std::size_t>(bytes));
        MPI_Recv(buf.data(), bytes, MPI_BYTE, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        Work w = unpack_work(buf);
        const std::size_t r = std::size_t(st.MPI_SOURCE);
        {
          std::lock_guard<std::mutex> lk(m_);
          for (std::uint64_t k = 0; k < w.rows.size(); ++k) buffer_.emplace(w.begin + k, std::move(w.rows[k]));
          if (in_flight_[r].second > in_flight_[r].first)
            longest_chunk_ = std::max(longest_chunk_, seconds_since(granted_at_[r]));
          in_flight_[r] = {0, 0};
          reported_silent_[r] = false;
          if (w.stopping) {
            stopping_ = true;  // a rank that was signalled stops the campaign
            finished_[r] = true;
          }
        }
        if (!w.stopping) answer(st.MPI_SOURCE, w.wanted);
      }
      {
        std::lock_guard<std::mutex> lk(m_);
        if (stop_requested()) stopping_ = true;
      }
      drain();
      for (int r = 1; r < ranks_; ++r)
        if (pending_[std::size_t(r)]) answer(r, pending_[std::size_t(r)]);
      progress_.draw(output_.runs_written(), false);
      progress_line();
      bool stopping;
      {
        std::lock_guard<std::mutex> lk(m_);
        stopping = stopping_;
      }
      if (stopping && seconds_since(last_message) > kStopWaitSeconds + longest_chunk_) {
        std::lock_guard<std::mutex> lk(m_);
        for (int r = 1; r < ranks_; ++r)
          if (!finished_[std::size_t(r)] && in_flight_[std::size_t(r)].second > in_flight_[std::size_t(r)].first) {
            gave_up_ = true;  // a rank that does not answer is dead or stuck: report its runs missing
            return;
          }
      }
      report_silent_ranks();
      if (!busy) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }

  /// The progress line of a batch log (no bar): runs on disk, rate, the chunks out at the ranks.
  void progress_line() {
    if (o_.progress || seconds_since(last_line_) < kProgressLineSeconds) return;
    last_line_ = Clock::now();
    std::lock_guard<std::mutex> lk(m_);
    const double el = seconds_since(t_start_);
    const double rate = el > 0 ? double(written_ - output_.first_run()) / el : 0;
    std::fprintf(stderr, "vtolkit mc: %llu/%llu runs written, %.0f runs/s, ETA %.0f s, %zu runs buffered\n",
                 (unsigned long long)written_, (unsigned long long)c_.runs, rate,
                 rate > 0 ? double(c_.runs - written_) / rate : 0.0, buffer_.size());
    std::fflush(stderr);
  }

  static double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }

  /// A rank whose chunk is long overdue: say so once (it may be dead; the others go on until the
  /// reorder window is full).
  void report_silent_ranks() {
    std::lock_guard<std::mutex> lk(m_);
    const double limit = std::max(kSilentSeconds, kSilentFactor * longest_chunk_);
    for (int r = 1; r < ranks_; ++r) {
      const std::size_t k = std::size_t(r);
      const auto [b, e] = in_flight_[k];
      if (e > b && !reported_silent_[k] && seconds_since(granted_at_[k]) > limit) {
        reported_silent_[k] = true;
        std::fprintf(stderr, "\nvtolkit mc: rank %d has not returned runs %s for %.0f s; rows after run %llu wait for them\n",
                     r, range_text(b, e).c_str(), seconds_since(granted_at_[k]), (unsigned long long)written_);
      }
    }
  }

  /// Which runs are not on disk: those computed but waiting behind an earlier missing one, those
  /// out at a rank, and those not yet handed out.
  std::string missing_report() {
    std::lock_guard<std::mutex> lk(m_);
    std::string s = (written_ ? "runs.csv.partial holds runs " + range_text(0, written_) : std::string("no run is on disk")) +
                    "; missing: runs " + range_text(written_, c_.runs);
    std::string out_at;
    for (int r = 0; r < ranks_; ++r) {
      const auto [b, e] = in_flight_[std::size_t(r)];
      if (e > b) out_at += (out_at.empty() ? "" : ", ") + range_text(b, e) + " at rank " + std::to_string(r);
    }
    if (!out_at.empty()) s += "; not returned: " + out_at;
    if (!buffer_.empty()) s += "; " + std::to_string(buffer_.size()) + " later runs were computed but wait behind them (discarded)";
    if (next_ < c_.runs) s += "; never handed out: " + range_text(next_, c_.runs);
    return s;
  }

 public:
  bool gave_up() const { return gave_up_; }

 private:
  const CampaignSpec& c_;
  const CampaignOptions& o_;
  CampaignOutput& output_;
  const int ranks_;
  const unsigned threads_;
  std::mutex m_;  // guards what follows, shared by the serving and the computing thread of rank 0
  std::uint64_t next_;
  const std::uint64_t window_;
  std::map<std::uint64_t, std::string> buffer_;  // computed runs, not yet next in order
  std::vector<std::pair<std::uint64_t, std::uint64_t>> in_flight_;  // per rank: runs out there
  std::vector<bool> finished_;
  std::vector<std::uint64_t> pending_;  // per rank: a request not answered yet (wanted runs)
  std::uint64_t written_;
  std::vector<Clock::time_point> granted_at_;  // per rank: when its chunk was handed out
  std::vector<bool> reported_silent_;
  double longest_chunk_ = 0;  // seconds from grant to rows, any rank
  const Clock::time_point t_start_ = Clock::now();
  Clock::time_point last_line_ = Clock::now();
  bool stopping_ = false, gave_up_ = false;
  CampaignProgress progress_;
};

/// Worker threads of one rank when --threads is not given (MpiModule::run_campaign).
unsigned default_threads_per_rank() {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  if (const char* s = std::getenv("SLURM_CPUS_PER_TASK")) {
    const long n = std::strtol(s, nullptr, 10);
    if (n > 0) return static_cast<unsigned>(n);
  }
  if (const char* s = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE")) {
    const long n = std::strtol(s, nullptr, 10);
    if (n > 0) return std::max(1u, hw / static_cast<unsigned>(n));
  }
  return hw;
}

void init(int& argc, char**& argv, int& rank, int& size) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
}

void finalize() { MPI_Finalize(); }

bool all(bool ok) {
  int mine = ok ? 1 : 0, every = 0;
  MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return every != 0;
}

bool root_value(bool value) {
  int v = value ? 1 : 0;
  MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return v != 0;
}

void abort_job(int exit_code) { MPI_Abort(MPI_COMM_WORLD, exit_code); }

MpiCampaignOutcome run_campaign_mpi(const CampaignSpec& c, const CampaignOptions& o, const MpiSession& session) {
  // every rank must compute the same campaign: compare each with rank 0's resolved description
  std::uint64_t n = c.fingerprint.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  std::string root_fingerprint(n, '\0');
  if (session.rank() == 0) root_fingerprint = c.fingerprint;
  MPI_Bcast(root_fingerprint.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  const bool same = session.all(root_fingerprint == c.fingerprint);

  const unsigned threads = o.threads ? o.threads : default_threads_per_rank();
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  if (session.rank() != 0) {
    if (!same || !session.root_value(true)) return {CampaignOutcome{}, false, true, {}};
    session.set_campaign_running(true);
    MpiCampaignOutcome out = run_worker(c, threads, o);
    session.set_campaign_running(false);
    return out;
  }
  std::optional<CampaignOutput> output;
  std::exception_ptr failure;
  try {
    if (!same)
      throw ConfigError(c.source, 1, 1, "",
                        "the ranks of this MPI job read different campaigns (is the file the same on every node?)");
    output.emplace(c, o);
  } catch (...) {
    failure = std::current_exception();
  }
  if (same) session.root_value(!failure);
  if (failure) std::rethrow_exception(failure);
  Coordinator coordinator(c, o, *output, session.size(), threads);
  session.set_campaign_running(true);
  MpiCampaignOutcome out = coordinator.run();
  session.set_campaign_running(false);
  out.ranks_lost = coordinator.gave_up();
  if (out.ranks_lost) out.missing += " (a rank holding runs did not answer after the stop)";
  return out;
}

}  // namespace

}  // namespace vtolkit::app

extern "C" __attribute__((visibility("default"))) const vtolkit::app::MpiModule* vtolkit_mpi_module() {
  namespace app = vtolkit::app;
  static const app::MpiModule module = [] {
    app::MpiModule m;
    m.init = app::init;
    m.finalize = app::finalize;
    m.all = app::all;
    m.root_value = app::root_value;
    m.abort = app::abort_job;
    m.run_campaign = app::run_campaign_mpi;
    return m;
  }();
  return &module;
}
