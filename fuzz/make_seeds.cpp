// Writes the fuzzers' dictionary and the seeds that are not files of the repository, from the
// parameter table (registry/parameters.cpp, the one list of scenario keys), so that both follow
// the table: fuzz/ holds no copy of it.
//   make_seeds DICT_FILE OVERRIDE_SEED_DIR
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "registry/parameters.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_seeds DICT_FILE OVERRIDE_SEED_DIR\n");
    return 2;
  }
  std::set<std::string> words = {"true", "false", "null", "~", ".inf", "-.inf", ".nan", "1e308", "-1e308",
                                 "1e-320", "99999999999999999999", "---", "&a", "*a", "? ", "[", "]", "{", "}",
                                 "\"", "'", ": ", "- ", "#", "\n  ", "Re", "alpha", "CN", "Re,alpha,CN",
                                 "scenario", "controllers", "sampling", "runs", "seed", "set", "horizon",
                                 "metrics", "values", "low", "high", "mean", "std", "key", "reading",
                                 "thesis-3.64", "thesis-3.64-6dof", "uniform", "normal", "list", "states"};
  std::ofstream over_all(std::string(argv[2]) + "/all_defaults");
  int n = 0;
  for (const auto& c : vtolkit::app::component_specs()) {
    words.insert(c.section);
    if (!c.name.empty()) words.insert(c.name);
    for (const auto& p : c.params) {
      words.insert(p.key);
      const auto dot = p.key.rfind('.');
      if (dot != std::string::npos) words.insert(p.key.substr(dot + 1));
      for (const auto& ch : p.choices) words.insert(ch);
      if (c.section == "scenario") continue;
      const std::string arg = c.section + "." + p.key + "=" + (p.default_text.empty() ? "1" : p.default_text);
      std::ofstream(std::string(argv[2]) + "/seed_" + std::to_string(n++)) << arg << "\n";
      over_all << arg << "\n";
    }
  }
  std::ofstream dict(argv[1]);
  for (const auto& w : words) {
    dict << '"';
    for (char ch : w) {
      if (ch == '"' || ch == '\\') dict << '\\' << ch;
      else if (ch == '\n') dict << "\\x0A";
      else dict << ch;
    }
    dict << "\"\n";
  }
  return 0;
}
