// A failure to write (or read back) output: a full disk, a quota, a file-size limit, a vanished
// directory. Distinct from bad input (ConfigError): the CLI exits with status 4 for it.
#pragma once

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace vtolkit::app {

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// IoError "path: what: strerror(errno)" (errno as the failed call left it; omitted when 0).
[[noreturn]] inline void throw_io_error(const std::string& path, const std::string& what, int error = errno) {
  throw IoError(path + ": " + what + (error ? std::string(": ") + std::strerror(error) : std::string()));
}

}  // namespace vtolkit::app
