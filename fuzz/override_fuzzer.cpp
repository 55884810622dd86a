// libFuzzer harness: `--set` parsing. Each line of the input is one --set argument
// (parse_override), applied in order (apply_overrides inside load_scenario_text) to a valid base
// scenario. Only ConfigError may escape.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "scenario/scenario.hpp"

namespace {
const char* const kBase = R"(name: fuzz-base
model:
  type: pvtol
  gravity: 1.0
  epsilon: 0.1
controller:
  type: cascade
  thrust_law: modified-nonnegative
  virtual_control: saturated
  gains:
    c11: 1
    c12: 2
initial_state:
  lambda_x: 1
  lambda_y: -1
simulation:
  duration: 0.5
  sample_period: 0.1
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vtolkit::fuzz::expect_only_config_errors("override_fuzzer", [&] {
    std::vector<vtolkit::app::Override> overrides;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) overrides.push_back(vtolkit::app::parse_override(line));
    (void)vtolkit::app::load_scenario_text(kBase, "<base>", overrides);
  });
  return 0;
}
