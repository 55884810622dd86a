#include "aero/aero_samples.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scenario/config_error.hpp"

namespace vtolkit::app {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;
/// Largest |CN| accepted: a normal-force coefficient is of order 1 (a cylinder in cross flow: 1.2).
constexpr double kMaxAbsCn = 1.0e6;

struct Field {
  std::string text;
  int column;  ///< 1-based column of the field's first non-blank character
};

std::vector<Field> split(const std::string& line) {
  std::vector<Field> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    std::size_t a = start, b = end;
    while (a < b && (line[a] == ' ' || line[a] == '\t')) ++a;
    while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t' || line[b - 1] == '\r')) --b;
    out.push_back({line.substr(a, b - a), int(a) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool blank_or_comment(const std::string& line) {
  for (char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

}  // namespace

AeroSamples parse_aero_samples(const std::string& text, const std::string& source,
                               bool allow_zero_re) {
  AeroSamples out;
  out.source = source;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  int col_re = -1, col_alpha = -1, col_cn = -1;
  std::size_t fields = 0;
  const char* names[3] = {"Re", "alpha", "CN"};
  while (std::getline(in, line)) {
    ++number;
    if (blank_or_comment(line)) continue;
    const std::vector<Field> f = split(line);
    if (out.header_line == 0) {
      out.header_line = number;
      fields = f.size();
      int* cols[3] = {&col_re, &col_alpha, &col_cn};
      for (std::size_t i = 0; i < f.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (f[i].text == names[k]) {
            if (*cols[k] >= 0)
              throw ConfigError(source, number, f[i].column, "header",
                                std::string("column '") + names[k] + "' appears twice");
            *cols[k] = int(i);
          }
      for (int k = 0; k < 3; ++k)
        if (*cols[k] < 0)
          throw ConfigError(source, number, 1, "header",
                            std::string("missing column '") + names[k] +
                                "'; expected a header naming the columns Re,alpha,CN (alpha in "
                                "radians), got \"" + line + "\"");
      continue;
    }
    if (f.size() != fields)
      throw ConfigError(source, number, f.size() > fields ? f[fields].column : int(line.size()) + 1,
                        "row", "has " + std::to_string(f.size()) + " fields; the header on line " +
                                   std::to_string(out.header_line) + " has " + std::to_string(fields));
    AeroSample s;
    s.line = number;
    double* values[3] = {&s.re, &s.alpha, &s.cn};
    const int cols[3] = {col_re, col_alpha, col_cn};
    for (int k = 0; k < 3; ++k) {
      const Field& fd = f[cols[k]];
      const char* b = fd.text.data();
      const char* e = b + fd.text.size();
      if (b != e && *b == '+') ++b;
      double v = 0;
      const auto r = std::from_chars(b, e, v);
      const bool parsed = r.ec == std::errc() && r.ptr == e && b != e;
      // from_chars reads "nan" and "inf"; out-of-range values are not finite either
      if (!parsed && r.ec != std::errc::result_out_of_range)
        throw ConfigError(source, number, fd.column, names[k],
                          "expected a number, got \"" + fd.text + "\"");
      if (!parsed || !std::isfinite(v))
        throw ConfigError(source, number, fd.column, names[k],
                          "expected a finite number, got \"" + fd.text + "\"");
      *values[k] = v;
    }
    if (allow_zero_re ? !(s.re >= 0) : !(s.re > 0))
      throw ConfigError(source, number, f[col_re].column, "Re",
                        std::string("expected Re ") + (allow_zero_re ? ">= 0" : "> 0") +
                            " (the network's Re axis is logarithmic), got " + f[col_re].text);
    if (!(std::abs(s.cn) <= kMaxAbsCn))
      throw ConfigError(source, number, f[col_cn].column, "CN",
                        "expected |CN| <= 1e6 (a normal-force coefficient; larger values overflow the "
                        "least-squares fit), got " + f[col_cn].text);
    if (std::abs(s.alpha) > kHalfPi * (1 + 1e-12)) {
      std::string hint = std::abs(s.alpha) <= 90.0 ? " (degrees? the column is in radians)" : "";
      throw ConfigError(source, number, f[col_alpha].column, "alpha",
                        "expected |alpha| <= pi/2 rad (2.56), got " + f[col_alpha].text + hint);
    }
    out.points.push_back(s);
    out.last_line = number;
  }
  if (out.header_line == 0)
    throw ConfigError(source, 1, 1, "header",
                      "empty file; expected a header Re,alpha,CN and one row per measured point");
  if (out.points.empty())
    throw ConfigError(source, out.header_line, 1, "data", "no data rows after the header");
  return out;
}

AeroSamples read_aero_samples(const std::string& path, bool allow_zero_re) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path, 1, 1, "", "cannot read the data file (it is a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path, 1, 1, "", std::string("cannot read the data file (") +
                                          (err ? std::strerror(err) : "unknown error") + ")");
  }
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw ConfigError(path, 1, 1, "", "cannot read the data file (read error)");
  return parse_aero_samples(buf.str(), path, allow_zero_re);
}

}  // namespace vtolkit::app
