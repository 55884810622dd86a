#include "io/atomic_file.hpp"

#include "io/io_error.hpp"

#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace vtolkit::app {

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& fill) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string name = target.filename().string();
  name.insert(name.begin(), '.');
  name.append(".tmp.XXXXXX");
  const std::string templ = (dir / name).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const int fd = mkstemp(buf.data());
  if (fd < 0) throw_io_error(path, "cannot create a temporary file in " + dir.string());
  close(fd);
  const std::string tmp(buf.data());
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw_io_error(path, "cannot open for writing");
      errno = 0;
      fill(out);
      out.flush();
      if (!out) throw_io_error(path, "write failed");
      out.close();
      if (out.fail()) throw_io_error(path, "write failed");
    }
    std::error_code ec;
    fs::permissions(tmp, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                             fs::perms::others_read, ec);
    if (ec) throw IoError(path + ": cannot set permissions: " + ec.message());
    fs::rename(tmp, target, ec);
    if (ec) throw IoError(path + ": cannot rename the temporary file into place: " + ec.message());
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

std::string format_double(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

}  // namespace vtolkit::app
