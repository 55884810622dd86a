// The one way YAML input enters vtolkit (scenario files, campaign files, --set values).
//
// yaml-cpp accepts things a configuration must not: a repeated key (the node API keeps one of them,
// which one depends on how it is looked up), a second document (ignored), non-scalar keys (which
// fail later as "bad conversion" with no position), and aliases that expand exponentially when the
// tree is walked or emitted (a 1 KiB "billion laughs" file). Before building the node tree, the
// text is run through yaml-cpp's event parser (YAML::Parser + EventHandler), which sees every key
// with its Mark and every alias with its anchor, and refuses all of these at file:line:col. Only
// then is the text loaded with YAML::Load. Files are read with a size limit and must be regular
// files (or pipes): a directory, /dev/zero or an unreadable file is refused by name.
#pragma once

#include <cstddef>
#include <string>

#include <yaml-cpp/yaml.h>

#include "scenario/config_error.hpp"

namespace vtolkit::app {

/// Largest YAML input accepted (bytes). Scenario and campaign files are a few KiB.
inline constexpr std::size_t kMaxYamlBytes = std::size_t(4) << 20;  // 4 MiB
/// Largest number of YAML nodes after alias expansion (an alias counts as the nodes of its anchor).
inline constexpr std::size_t kMaxYamlNodes = 1'000'000;

/// Parse one YAML document from `text`; `source` names it in errors. Throws ConfigError for a
/// syntax error, an unterminated quoted string, a second document, a duplicate or non-scalar
/// mapping key, more than kMaxYamlBytes of text or more than kMaxYamlNodes expanded nodes.
YAML::Node load_yaml_text(const std::string& text, const std::string& source);

/// The text of the file `path` (`what`, e.g. "scenario", names it in errors). Throws ConfigError
/// if it does not exist, is a directory or a device, cannot be read (with the reason), or is
/// larger than kMaxYamlBytes.
std::string read_yaml_file(const std::string& path, const std::string& what);

/// read_yaml_file + load_yaml_text.
YAML::Node load_yaml_file(const std::string& path, const std::string& what);

}  // namespace vtolkit::app
