// Configuration errors: where (file:line:col), which key, and what was expected.
#pragma once

#include <stdexcept>
#include <string>

namespace vtolkit::app {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, int column, std::string key, std::string message)
      : std::runtime_error(format(file, line, column, key, message)),
        file_(std::move(file)), line_(line), column_(column), key_(std::move(key)),
        message_(std::move(message)) {}

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }      ///< 1-based
  int column() const noexcept { return column_; }  ///< 1-based
  const std::string& key() const noexcept { return key_; }
  const std::string& message() const noexcept { return message_; }

 private:
  static std::string format(const std::string& f, int l, int c, const std::string& k,
                            const std::string& m) {
    std::string s = f + ":" + std::to_string(l) + ":" + std::to_string(c) + ": ";
    if (!k.empty()) s += k + ": ";
    return s + m;
  }
  std::string file_;
  int line_, column_;
  std::string key_, message_;
};

}  // namespace vtolkit::app
