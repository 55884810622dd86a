// libFuzzer harness: the aero CSV reader of `vtolkit aero fit` (parse_aero_samples). Only
// ConfigError may escape; every accepted point is finite and within the documented ranges.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "aero/aero_samples.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool allow_zero_re = (data[0] & 1) != 0;  // the first byte picks the Re scale's rule
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  vtolkit::fuzz::expect_only_config_errors("aero_csv_fuzzer", [&] {
    const vtolkit::app::AeroSamples s = vtolkit::app::parse_aero_samples(text, "<fuzz>", allow_zero_re);
    for (const auto& p : s.points)
      if (!std::isfinite(p.re) || !std::isfinite(p.alpha) || !std::isfinite(p.cn) || !(p.re >= 0) ||
          std::abs(p.alpha) > 1.5708 || std::abs(p.cn) > 1e6) {
        std::fprintf(stderr, "aero_csv_fuzzer: an out-of-range point was accepted (line %d)\n", p.line);
        std::abort();
      }
  });
  return 0;
}
