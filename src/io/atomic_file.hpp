// Output files are written to a temporary file in the target's directory and renamed into place,
// so a failed or interrupted write never leaves a half-written or truncated file.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace vtolkit::app {

/// Write `path` atomically; `fill` writes the content. Throws IoError (io/io_error.hpp) on I/O failure
/// (the temporary file is removed and `path` is untouched).
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill);

/// Shortest decimal text that reads back to exactly `v` (std::to_chars).
std::string format_double(double v);

}  // namespace vtolkit::app
