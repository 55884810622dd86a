#include "reproduce/data_dir.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#ifndef VTOLKIT_PYTHON_DEFAULT
#define VTOLKIT_PYTHON_DEFAULT "/usr/bin/python3"
#endif

namespace vtolkit::app {
namespace fs = std::filesystem;

namespace {

const int kAnchor = 0;  // an object of this binary, for dladdr

bool has_scenarios(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "scenarios", ec);
}

/// Directories of the binaries to search from: the shared object or executable that contains this
/// function (dladdr), then the running executable (/proc/self/exe). Canonical, without duplicates.
std::vector<fs::path> binary_directories() {
  std::vector<fs::path> dirs;
  auto add = [&](const fs::path& file) {
    std::error_code ec;
    const fs::path f = fs::canonical(file, ec);
    if (ec || !fs::is_regular_file(f, ec)) return;
    const fs::path d = f.parent_path();
    for (const auto& x : dirs)
      if (x == d) return;
    dirs.push_back(d);
  };
  Dl_info info{};
  if (dladdr(&kAnchor, &info) != 0 && info.dli_fname &&
      info.dli_fname[0] == '/')  // the main program is reported by argv[0]; /proc/self/exe covers it
    add(info.dli_fname);
  add("/proc/self/exe");
  return dirs;
}

constexpr int kAncestorLevels = 4;  // PREFIX/lib/python3/dist-packages/vtolkit -> PREFIX

}  // namespace

std::string find_data_dir() {
  if (const char* e = std::getenv("VTOLKIT_DATA_DIR"); e && *e) {
    if (!has_scenarios(e))
      throw std::runtime_error(std::string("VTOLKIT_DATA_DIR=") + e +
                               " has no scenarios/ directory (it should name PREFIX/share/vtolkit "
                               "of an installed vtolkit, or a source tree)");
    return e;
  }
  const std::vector<fs::path> dirs = binary_directories();
  std::string tried;
  for (const auto& d : dirs) {  // 2. installed tree
    fs::path a = d;
    for (int level = 0; level <= kAncestorLevels; ++level, a = a.parent_path()) {
      const fs::path candidate = a / "share" / "vtolkit";
      if (has_scenarios(candidate)) return candidate.string();
      tried += "\n  " + candidate.string();
      if (a == a.root_path()) break;
    }
  }
  for (const auto& d : dirs) {  // 3. build tree, marked by CMake
    fs::path a = d;
    for (int level = 0; level <= kAncestorLevels; ++level, a = a.parent_path()) {
      std::ifstream marker(a / "vtolkit-data-dir.txt");
      std::string source;
      if (marker && std::getline(marker, source) && has_scenarios(source)) return source;
      if (a == a.root_path()) break;
    }
  }
  throw std::runtime_error(
      "cannot find the vtolkit data directory (scenarios/, scripts/): set VTOLKIT_DATA_DIR to "
      "PREFIX/share/vtolkit or install with `cmake --install BUILD --prefix PREFIX`; looked in:" +
      tried);
}

std::string default_python() {
  if (const char* e = std::getenv("VTOLKIT_PYTHON"); e && *e) return e;
  return VTOLKIT_PYTHON_DEFAULT;
}

}  // namespace vtolkit::app
