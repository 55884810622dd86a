// Measured normal-drag coefficients for an RBF fit: a CSV with header Re,alpha,CN (alpha in
// radians, thesis (2.56): 0 when the flow is normal to the body axis). Every problem with the file
// is a ConfigError naming file:line:column and the column.
#pragma once

#include <string>
#include <vector>

namespace vtolkit::app {

struct AeroSample {
  double re = 0;     ///< Reynolds number (2.57)
  double alpha = 0;  ///< angle of attack [rad], |alpha| <= pi/2
  double cn = 0;     ///< normal-drag coefficient
  int line = 0;      ///< 1-based line in the file
};

struct AeroSamples {
  std::string source;
  std::vector<AeroSample> points;
  int header_line = 0;  ///< 1-based line of the header
  int last_line = 0;    ///< 1-based line of the last data row
};

/// Read Re,alpha,CN samples. Columns may come in any order; other columns are ignored; blank lines
/// and lines starting with '#' are skipped; fields may be surrounded by spaces. Checks: the file
/// can be read, the header has the three columns once each, every row has the header's number of
/// fields, every value is a finite number, Re > 0 (Re >= 0 if `allow_zero_re`) and
/// |CN| <= 1e6, |alpha| <= pi/2 (with a hint if the values look like degrees), at least one row.
AeroSamples read_aero_samples(const std::string& path, bool allow_zero_re = false);

/// The same from text (`source` names it in messages).
AeroSamples parse_aero_samples(const std::string& text, const std::string& source,
                               bool allow_zero_re = false);

}  // namespace vtolkit::app
