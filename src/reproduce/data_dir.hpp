// Where the run-time data of `vtolkit reproduce` (scenarios/, scripts/, python/vtolkit) is found.
// No path of the source or build tree is compiled in; the lookup happens at run time.
#pragma once

#include <string>

namespace vtolkit::app {

/// The directory that holds scenarios/ (and the plot scripts, scripts/), the first of:
///  1. $VTOLKIT_DATA_DIR, if set (an error if it has no scenarios/);
///  2. an installed tree: A/share/vtolkit for the nearest ancestor A (up to four levels) of the
///     binary that holds this code (the vtolkit executable in PREFIX/bin, the Python module in
///     PREFIX/lib/python3/dist-packages/vtolkit) or of the running executable;
///  3. a build tree (development only): the source tree named by the file vtolkit-data-dir.txt
///     that CMake writes into its build directory, in the nearest ancestor of the same binaries.
/// Throws std::runtime_error listing the places tried when none has scenarios/.
std::string find_data_dir();

/// The Python interpreter for plots: $VTOLKIT_PYTHON, else the one chosen at configure time.
std::string default_python();

}  // namespace vtolkit::app
