// Shared by the libFuzzer harnesses: an error that escapes as anything but ConfigError is a
// defect (bad input must be reported at file:line:col), so it aborts and libFuzzer keeps the input.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "scenario/config_error.hpp"

namespace vtolkit::fuzz {

template <class Fn>
void expect_only_config_errors(const char* harness, Fn&& fn) {
  try {
    fn();
  } catch (const vtolkit::app::ConfigError&) {
    // the expected outcome for most inputs
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: an error escaped without a position: %s\n", harness, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s: a non-standard exception escaped\n", harness);
    std::abort();
  }
}

}  // namespace vtolkit::fuzz
