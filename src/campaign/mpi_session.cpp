// The executable's side of MPI campaigns (campaign/campaign_mpi.hpp): it finds and dlopen()s the
// module vtolkit_mpi.so only when a launcher started the process, so that a plain start maps no
// Open MPI library. Compiled into the CLI only with VTOLKIT_MPI (CMake).
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "campaign/campaign_mpi.hpp"

#ifndef VTOLKIT_MPI_MODULE_DIR
#define VTOLKIT_MPI_MODULE_DIR "../lib/vtolkit"  // relative to the executable's directory
#endif

namespace vtolkit::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kModuleName = "vtolkit_mpi.so";

/// vtolkit_mpi.so next to the executable (a build tree), else in VTOLKIT_MPI_MODULE_DIR relative
/// to it (an installed one): the directories tried, and the first file that exists.
const MpiModule& load_module() {
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  // never fall back to the working directory: a module found there would be loaded RTLD_GLOBAL
  if (ec) throw std::runtime_error("cannot find the vtolkit executable (/proc/self/exe: " + ec.message() +
                                   ") to look for the MPI module beside it");
  const fs::path exe_dir = exe.parent_path();
  std::string tried;
  for (const fs::path& dir : {exe_dir, exe_dir / VTOLKIT_MPI_MODULE_DIR}) {
    const fs::path file = dir / kModuleName;
    tried += (tried.empty() ? "" : ", ") + file.lexically_normal().string();
    if (!fs::is_regular_file(file, ec)) continue;
    // RTLD_GLOBAL: Open MPI's own components, which it dlopen()s, resolve libmpi's symbols
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!handle) throw std::runtime_error("cannot load the MPI module " + file.string() + ": " + dlerror());
    using Entry = const MpiModule* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "vtolkit_mpi_module"));
    if (!entry) throw std::runtime_error(file.string() + " has no vtolkit_mpi_module(): " + dlerror());
    const MpiModule* m = entry();
    if (!m || m->version != MpiModule::kVersion)
      throw std::runtime_error(file.string() + " is a vtolkit_mpi.so of another vtolkit version");
    return *m;  // never dlclose()d: Open MPI keeps threads and handlers until the process ends
  }
  throw std::runtime_error("started by an MPI launcher, but the MPI module is missing (looked for " + tried +
                           "); this vtolkit was built with VTOLKIT_MPI=ON, is its installation complete?");
}

}  // namespace

bool started_by_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

MpiSession::MpiSession(int& argc, char**& argv) : module_(&load_module()) {
  module_->init(argc, argv, rank_, size_);
}

MpiSession::~MpiSession() { module_->finalize(); }

void MpiSession::abort(int exit_code) const {
  module_->abort(exit_code);
  std::_Exit(exit_code);
}

}  // namespace vtolkit::app
