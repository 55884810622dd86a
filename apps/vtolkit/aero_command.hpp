// `vtolkit aero ...`: the aerodynamic-model tools (thesis section 2.4.4).
//   vtolkit aero fit DATA.csv [--centres NxM] [--ridge R] [--holdout F] [--basis B]
//                    [--re-scale S] [--re-range LO:HI] [--width F] [--solver svd|qr] [-o model.yaml]
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace vtolkit::app {

class AeroCommand {
 public:
  /// Register the `aero` subcommand (and its `fit` subcommand) on `app`.
  explicit AeroCommand(CLI::App& app);
  bool parsed() const;
  /// Run the parsed subcommand; returns the exit status. Throws ConfigError for bad input.
  int run(int argc, char** argv) const;

  struct Options;

 private:
  CLI::App* aero_ = nullptr;
  CLI::App* fit_ = nullptr;
  std::shared_ptr<Options> o_;
};

}  // namespace vtolkit::app
