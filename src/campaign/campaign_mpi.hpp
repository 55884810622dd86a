// Campaigns across MPI ranks (docs/cluster.md): `mpirun -n N vtolkit mc ...` or `srun vtolkit mc
// ...`. Rank 0 owns the output directory (CampaignOutput, the same writer as run_campaign) and
// also computes; every rank takes chunks of run indices from rank 0 on request (dynamic, sized to
// about 0.1 s of its work), computes them with its TBB threads and sends back the rows; rank 0
// keeps them in a bounded reorder buffer and appends them in run order. A run's rows depend only on
// (campaign, run index) (campaign_run_rows), so the files are the bytes of a one-process run for
// every rank count, thread count and chunking. Compiled only with VTOLKIT_MPI (CMake).
//
// Open MPI is loaded only when a launcher started the process: the MPI code is the shared module
// vtolkit_mpi.so (src/campaign/campaign_mpi.cpp, the one file that includes <mpi.h>), which
// src/campaign/mpi_session.cpp dlopen()s in MpiSession's constructor. A plain `vtolkit` start
// maps none of Open MPI's six libraries (docs/performance.md#start-up). The module takes the
// campaign code it calls (CampaignOutput, campaign_run_rows, ...) from the executable, which
// exports vtolkit::app's symbols for it (src/campaign/mpi_module_exports.list).
#pragma once

#include <string>

#include "campaign/campaign.hpp"

namespace vtolkit::app {

class MpiSession;

struct MpiCampaignOutcome {
  CampaignOutcome outcome;  ///< rank 0: the campaign's (as run_campaign's); other ranks: empty
  bool interrupted = false; ///< stopped by a signal (any rank) before every run was written
  bool root_failed = false; ///< other ranks: rank 0 could not open the output (it reports why)
  std::string missing;      ///< rank 0, interrupted: which runs are not on disk, and where they were
  bool ranks_lost = false;  ///< rank 0: a rank holding runs never answered (MPI_Finalize would hang)
};

/// What vtolkit_mpi.so provides: its exported C function vtolkit_mpi_module() returns this table.
struct MpiModule {
  static constexpr unsigned kVersion = 1;  ///< the executable refuses a module of another version
  unsigned version = kVersion;
  /// MPI_Init_thread (MPI_THREAD_FUNNELED), then this process's rank and the job's size.
  void (*init)(int& argc, char**& argv, int& rank, int& size) = nullptr;
  void (*finalize)() = nullptr;                    ///< MPI_Finalize
  bool (*all)(bool ok) = nullptr;                  ///< MPI_Allreduce with MPI_LAND
  bool (*root_value)(bool value) = nullptr;        ///< MPI_Bcast from rank 0
  void (*abort)(int exit_code) = nullptr;          ///< MPI_Abort on MPI_COMM_WORLD
  /// Run (or resume) `spec` over the ranks of `session` (a collective: every rank calls it with the
  /// same campaign, options.output_dir is used by rank 0 only). Rank 0 throws as run_campaign does
  /// (other ranks then return root_failed); a campaign that differs between ranks is a ConfigError.
  /// Worker threads of a rank when options.threads is 0: the hardware threads shared by the ranks
  /// of this node (OMPI_COMM_WORLD_LOCAL_SIZE), or Slurm's SLURM_CPUS_PER_TASK.
  MpiCampaignOutcome (*run_campaign)(const CampaignSpec& spec, const CampaignOptions& options,
                                     const MpiSession& session) = nullptr;
};

/// True when an MPI launcher started this process (Open MPI's mpirun/mpiexec, or srun with PMI or
/// PMIx): the environment names a rank. A plain `vtolkit mc` never loads or initialises MPI.
bool started_by_mpi_launcher();

/// Loads vtolkit_mpi.so (next to the executable, or in VTOLKIT_MPI_MODULE_DIR relative to it: the
/// installed layout), MPI_Init_thread for the lifetime of the object, MPI_Finalize at its end.
/// Throws std::runtime_error naming the module and dlerror() when it cannot be loaded.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// True on every rank when `ok` is true on every rank (a collective).
  bool all(bool ok) const { return module_->all(ok); }
  /// Rank 0's `value` on every rank (a collective).
  bool root_value(bool value) const { return module_->root_value(value); }
  /// MPI_Abort: ends every rank of the job; the launcher exits with `exit_code`.
  [[noreturn]] void abort(int exit_code) const;
  /// MpiModule::run_campaign over this session's ranks.
  MpiCampaignOutcome run_campaign(const CampaignSpec& spec, const CampaignOptions& options) const {
    return module_->run_campaign(spec, options, *this);
  }
  /// Between the start of a campaign's runs and their end: the ranks wait for each other, so an
  /// error on one must abort() the job rather than return.
  bool campaign_running() const { return campaign_running_; }
  void set_campaign_running(bool running) const { campaign_running_ = running; }

 private:
  const MpiModule* module_ = nullptr;
  int rank_ = 0, size_ = 1;
  mutable bool campaign_running_ = false;
};

}  // namespace vtolkit::app

/// The entry point of vtolkit_mpi.so (found with dlsym).
extern "C" const vtolkit::app::MpiModule* vtolkit_mpi_module();
