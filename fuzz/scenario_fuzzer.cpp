// libFuzzer harness: the scenario parser (load_scenario_text). Properties: only ConfigError
// escapes; a scenario that loads is within the output-row and max_steps limits and re-loads from
// its own resolved YAML (the summary's copy).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vtolkit::fuzz::expect_only_config_errors("scenario_fuzzer", [&] {
    const vtolkit::app::Scenario s = vtolkit::app::load_scenario_text(text, "<fuzz>");
    const auto& o = s.simulation.options;  // the documented limits (README, "Input limits")
    if (std::floor(o.duration / o.sample_period) + 1 > 1e6 || o.max_steps > 9'000'000'000'000'000ull) {
      std::fprintf(stderr, "scenario_fuzzer: a scenario beyond the output-row or max_steps limit was accepted\n");
      std::abort();
    }
    try {
      (void)vtolkit::app::load_scenario_text(s.resolved_yaml, "<resolved>");
    } catch (const vtolkit::app::ConfigError& e) {
      std::fprintf(stderr, "scenario_fuzzer: the resolved YAML of a valid scenario is refused: %s\n", e.what());
      std::abort();
    }
  });
  return 0;
}
