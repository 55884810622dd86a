// Campaigns across MPI ranks (docs/cluster.md): `mpirun -n N vtolkit mc ...` or `srun vtolkit mc
// ...`. Rank 0 owns the output directory (CampaignOutput, the same writer as run_campaign) and
// also computes; every rank takes chunks of run indices from rank 0 on request (dynamic, sized to
// about 0.1 s of its work), computes them with its TBB threads and sends back the rows; rank 0
// keeps them in a bounded reorder buffer and appends them in run order. A run's rows depend only on
// (campaign, run index) (campaign_run_rows), so the files are the bytes of a one-process run for
// every rank count, thread count and chunking. Compiled only with VTOLKIT_MPI (CMake).
#pragma once

#include <string>

#include "campaign/campaign.hpp"

namespace vtolkit::app {

/// True when an MPI launcher started this process (Open MPI's mpirun/mpiexec, or srun with PMI or
/// PMIx): the environment names a rank. A plain `vtolkit mc` never initialises MPI.
bool started_by_mpi_launcher();

/// MPI_Init_thread (MPI_THREAD_FUNNELED: only the thread that made the session calls MPI) for the
/// lifetime of the object, MPI_Finalize at its end.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// True on every rank when `ok` is true on every rank (a collective).
  bool all(bool ok) const;
  /// Rank 0's `value` on every rank (a collective).
  bool root_value(bool value) const;
  /// MPI_Abort: ends every rank of the job; the launcher exits with `exit_code`.
  [[noreturn]] void abort(int exit_code) const;
  /// Between the start of a campaign's runs and their end: the ranks wait for each other, so an
  /// error on one must abort() the job rather than return.
  bool campaign_running() const { return campaign_running_; }
  void set_campaign_running(bool running) const { campaign_running_ = running; }

 private:
  int rank_ = 0, size_ = 1;
  mutable bool campaign_running_ = false;
};

struct MpiCampaignOutcome {
  CampaignOutcome outcome;  ///< rank 0: the campaign's (as run_campaign's); other ranks: empty
  bool interrupted = false; ///< stopped by a signal (any rank) before every run was written
  bool root_failed = false; ///< other ranks: rank 0 could not open the output (it reports why)
  std::string missing;      ///< rank 0, interrupted: which runs are not on disk, and where they were
  bool ranks_lost = false;  ///< rank 0: a rank holding runs never answered (MPI_Finalize would hang)
};

/// Run (or resume) `spec` over the ranks of `session` (a collective: every rank calls it with the
/// same campaign, options.output_dir is used by rank 0 only). Rank 0 throws as run_campaign does
/// (other ranks then return root_failed); a campaign that differs between ranks is a ConfigError.
MpiCampaignOutcome run_campaign_mpi(const CampaignSpec& spec, const CampaignOptions& options,
                                    const MpiSession& session);

/// Worker threads of one rank when --threads is not given: the hardware threads shared by the
/// ranks of this node (OMPI_COMM_WORLD_LOCAL_SIZE), or Slurm's SLURM_CPUS_PER_TASK.
unsigned default_threads_per_rank();

}  // namespace vtolkit::app
