#include "scenario/yaml_input.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

namespace vtolkit::app {
namespace {

/// Checks one document as yaml-cpp's event parser reports it (see yaml_input.hpp). Throws
/// ConfigError at the offending node.
class CheckingHandler : public YAML::EventHandler {
 public:
  CheckingHandler(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      fail(mark, "", "a second YAML document ('---'); a file holds one document");
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    node(mark, Kind::null, anchor, nullptr);
    finish(mark, anchor, Kind::null, "");
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchors_.find(anchor);
    const Anchor a = it == anchors_.end() ? Anchor{} : it->second;
    node(mark, a.kind == Kind::scalar ? Kind::scalar : Kind::alias, YAML::NullAnchor,
         a.kind == Kind::scalar ? &a.scalar : nullptr);
    count(mark, a.nodes);
    if (!frames_.empty()) frames_.back().after_node();
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    check_quote(mark);
    node(mark, Kind::scalar, anchor, &value);
    finish(mark, anchor, Kind::scalar, value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    start(mark, Kind::sequence, anchor);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    start(mark, Kind::map, anchor);
  }
  void OnMapEnd() override { end(); }

 private:
  enum class Kind { null, scalar, alias, sequence, map };
  struct Anchor {
    Kind kind = Kind::null;
    std::size_t nodes = 1;
    std::string scalar;
  };
  struct Frame {
    Kind kind;
    std::string path;          ///< dotted key path of this container ("" at the top)
    YAML::anchor_t anchor;
    std::size_t nodes_at_start;
    bool expecting_key = true;  ///< map: the next node is a key
    std::size_t index = 0;      ///< sequence: index of the next item
    std::string key;            ///< map: the key whose value comes next
    std::map<std::string, YAML::Mark> keys;
    void after_node() {
      if (kind == Kind::map) expecting_key = !expecting_key;
      else ++index;
    }
  };

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& key, const std::string& message) const {
    throw ConfigError(source_, m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column + 1 : 1, key, message);
  }

  void count(const YAML::Mark& mark, std::size_t n) {
    nodes_ += n;
    if (nodes_ > kMaxYamlNodes)
      fail(mark, "", "more than " + std::to_string(kMaxYamlNodes) +
                         " YAML nodes once aliases are expanded (an alias counts every node of its anchor)");
  }

  /// The dotted path of the node about to start, for messages.
  std::string child_path() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    if (f.kind == Kind::sequence) return f.path + "[" + std::to_string(f.index) + "]";
    return f.path.empty() ? f.key : f.path + "." + f.key;
  }

  /// A node begins at `mark`: as a mapping key it must be a scalar that was not given before.
  void node(const YAML::Mark& mark, Kind kind, YAML::anchor_t, const std::string* scalar) {
    if (frames_.empty() || frames_.back().kind != Kind::map || !frames_.back().expecting_key) return;
    Frame& f = frames_.back();
    const std::string where = f.path.empty() ? "" : f.path;
    if (kind != Kind::scalar || !scalar)
      fail(mark, where, kind == Kind::null ? "a mapping key is empty" : "a mapping key must be a plain name (a scalar), not a " +
                                                std::string(kind == Kind::map ? "mapping" : kind == Kind::sequence ? "list" : "alias"));
    const std::string full = f.path.empty() ? *scalar : f.path + "." + *scalar;
    const auto [it, inserted] = f.keys.emplace(*scalar, mark);
    if (!inserted)
      fail(mark, full, "duplicate key (first given at line " + std::to_string(it->second.line + 1) + ", column " +
                           std::to_string(it->second.column + 1) + ")");
    f.key = *scalar;
  }

  void finish(const YAML::Mark& mark, YAML::anchor_t anchor, Kind kind, const std::string& scalar) {
    count(mark, 1);
    if (anchor != YAML::NullAnchor) anchors_[anchor] = Anchor{kind, 1, scalar};
    if (!frames_.empty()) frames_.back().after_node();
  }

  void start(const YAML::Mark& mark, Kind kind, YAML::anchor_t anchor) {
    node(mark, kind, anchor, nullptr);
    count(mark, 1);
    frames_.push_back(Frame{kind, child_path(), anchor, nodes_ - 1, true, 0, {}, {}});
  }

  void end() {
    const Frame f = std::move(frames_.back());
    frames_.pop_back();
    if (f.anchor != YAML::NullAnchor) anchors_[f.anchor] = Anchor{f.kind, nodes_ - f.nodes_at_start, ""};
    if (!frames_.empty()) frames_.back().after_node();
  }

  /// yaml-cpp 0.7 reads a quoted scalar left open at the end of the text (followed by a newline)
  /// as a scalar running to the end; refuse it where the quote opens.
  void check_quote(const YAML::Mark& mark) const {
    if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text_.size()) return;
    const char q = text_[mark.pos];
    if (q != '"' && q != '\'') return;
    for (std::size_t i = mark.pos + 1; i < text_.size(); ++i) {
      if (q == '"' && text_[i] == '\\') {
        ++i;
        continue;
      }
      if (text_[i] != q) continue;
      if (q == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
        ++i;
        continue;
      }
      return;
    }
    fail(mark, child_path(), std::string("unterminated quoted string (no closing ") + q + ")");
  }

  const std::string& text_;
  const std::string& source_;
  int documents_ = 0;
  std::size_t nodes_ = 0;
  std::vector<Frame> frames_;
  std::map<YAML::anchor_t, Anchor> anchors_;
};

[[noreturn]] void syntax_error(const std::string& source, const YAML::Exception& e) {
  throw ConfigError(source, e.mark.line >= 0 ? e.mark.line + 1 : 1, e.mark.column >= 0 ? e.mark.column + 1 : 1,
                    "", "YAML syntax error: " + e.msg);
}

}  // namespace

YAML::Node load_yaml_text(const std::string& text, const std::string& source) {
  if (text.size() > kMaxYamlBytes)
    throw ConfigError(source, 1, 1, "", "larger than the input limit of " + std::to_string(kMaxYamlBytes) + " bytes");
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    CheckingHandler handler(text, source);
    while (parser.HandleNextDocument(handler)) {
    }
  } catch (const YAML::Exception& e) {
    syntax_error(source, e);
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    syntax_error(source, e);
  }
}

std::string read_yaml_file(const std::string& path, const std::string& what) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    throw ConfigError(path, 1, 1, "", "cannot open the " + what + " file: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ConfigError(path, 1, 1, "", "is a directory, not a " + what + " file");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode))
    throw ConfigError(path, 1, 1, "", "is not a regular file (a device or socket), not a " + what + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 1, 1, "", "cannot open the " + what + " file: " + std::strerror(errno));
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxYamlBytes)
      throw ConfigError(path, 1, 1, "", "larger than the input limit of " + std::to_string(kMaxYamlBytes) + " bytes");
  }
  if (in.bad()) throw ConfigError(path, 1, 1, "", "cannot read the " + what + " file: " + std::strerror(errno));
  return text;
}

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  return load_yaml_text(read_yaml_file(path, what), path);
}

}  // namespace vtolkit::app
