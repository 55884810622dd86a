// libFuzzer harness: the scenario parser (load_scenario_text). Properties: only ConfigError
// escapes; a scenario that loads re-loads from its own resolved YAML (the summary's copy).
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
    try {
      (void)vtolkit::app::load_scenario_text(s.resolved_yaml, "<resolved>");
    } catch (const vtolkit::app::ConfigError& e) {
      std::fprintf(stderr, "scenario_fuzzer: the resolved YAML of a valid scenario is refused: %s\n", e.what());
      std::abort();
    }
  });
  return 0;
}
