// The model file `vtolkit aero fit -o` writes and scenarios reference: an RBF network for
// CN(Re, sin alpha) as YAML (the weights as one row of n_re numbers per sin alpha centre, doubles
// written to round trip exactly), with the fit's provenance and errors as comments and a `fit`
// section. Loading validates everything and reports file:line:col: key: message.
#pragma once

#include <ostream>
#include <string>

#include "aero/rbf_fit.hpp"

namespace vtolkit::app {

struct RbfModelProvenance {
  std::string command;  ///< how it was made (e.g. the command line)
  std::string source;   ///< the data file
  const RbfFitResult* fit = nullptr;  ///< errors and conditioning, if fitted
};

/// Write the network as YAML.
void write_rbf_model(std::ostream& out, const AppRbfNetwork& network, const RbfModelProvenance& p);

/// Load and validate a model file. Throws ConfigError.
AppRbfNetwork load_rbf_model_file(const std::string& path);

/// The same from text; `source` names it in messages.
AppRbfNetwork load_rbf_model_text(const std::string& text, const std::string& source);

const char* to_string(aero::RbfBasis b);
const char* to_string(aero::ReynoldsScale s);

}  // namespace vtolkit::app
