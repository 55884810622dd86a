// Output paths that must not name an input (or each other): `run s.yaml -o s.yaml` would replace
// the scenario with its own CSV.
#pragma once

#include <string>

namespace vtolkit::app {

/// Whether `a` and `b` name the same file: the same inode when both exist
/// (std::filesystem::equivalent, so links and ./x vs x are caught), otherwise the same
/// std::filesystem::weakly_canonical path.
bool same_file(const std::string& a, const std::string& b);

}  // namespace vtolkit::app
