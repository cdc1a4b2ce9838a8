#include "lf/io/yaml_config.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <sstream>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>

#include "lf/core/error.h"
#include "lf/core/strings.h"
#include "lf/io/atomic_file.h"

namespace lf::io {
namespace {

constexpr const char* kQuotedTag = "!";  // yaml-cpp's tag for a quoted scalar (plain ones get "?")
constexpr size_t kMaxSuggestDistance = 2;
constexpr int kCommentColumn = 40;  // trailing help comments line up here in to_yaml

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1] ? 1 : 0)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// The value as written, for "got ..." in errors.
std::string describe_node(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    default: return "null";
  }
}

bool is_plain_scalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() != kQuotedTag; }

/// Collects the names (and kinds) of one level's fields, without recursing.
class NameVisitor : public FieldVisitor {
 public:
  std::vector<std::string> names;
  void field(const char* k, bool&, const FieldMeta&) override { names.emplace_back(k); }
  void field(const char* k, int64_t&, const FieldMeta&) override { names.emplace_back(k); }
  void field(const char* k, double&, const FieldMeta&) override { names.emplace_back(k); }
  void field(const char* k, std::string&, const FieldMeta&) override { names.emplace_back(k); }
  void field(const char* k, std::vector<int64_t>&, const FieldMeta&) override { names.emplace_back(k); }
  void field(const char* k, std::vector<double>&, const FieldMeta&) override { names.emplace_back(k); }
  void field(const char* k, std::vector<std::string>&, const FieldMeta&) override { names.emplace_back(k); }
  void group(const char* k, Config&, const std::string&) override { names.emplace_back(k); }
};

/// Where errors point: "<file>:<line>" for files, or the fixed "--set a.b=v" source.
struct Source {
  std::string name;
  bool fixed = false;  ///< true: `name` is the whole location (an override), no line numbers
  std::string at(const YAML::Mark& m) const {
    if (fixed || m.is_null() || m.line < 0) return name;
    return fmt::format("{}:{}", name, m.line + 1);
  }
};

/// Reads one YAML map level into a Config. With commit=false only checks (nothing is assigned),
/// so a file is applied all-or-nothing by running a check pass and then a commit pass.
class ReadVisitor : public FieldVisitor {
 public:
  ReadVisitor(const Source& src, std::string prefix, bool commit)
      : src_(src), prefix_(std::move(prefix)), commit_(commit) {}

  /// Checks the level's keys (unknown / duplicate / non-scalar), then visits the fields.
  void read(const YAML::Node& map, Config& cfg) {
    NameVisitor nv;
    cfg.visit_fields(nv);
    entries_.clear();
    for (const auto& kv : map) {  // kv is a by-value proxy: copy the nodes out of it
      const YAML::Node k = kv.first, value = kv.second;
      LF_CHECK(k.IsScalar(), "{}: {}: got {} as a key, expected one of: {}", src_.at(k.Mark()),
               prefix_.empty() ? "(top level)" : prefix_.substr(0, prefix_.size() - 1), describe_node(k),
               join(nv.names));
      const std::string& name = k.Scalar();
      if (std::find(nv.names.begin(), nv.names.end(), name) == nv.names.end())
        throw Error(unknown_key_message(src_.at(k.Mark()), name, nv.names));
      auto prev = entries_.find(name);
      LF_CHECK(prev == entries_.end(), "{}: {}{}: duplicate key (first given at line {})", src_.at(k.Mark()),
               prefix_, name, prev->second.first.Mark().line + 1);
      entries_.emplace(name, std::make_pair(k, value));
    }
    cfg.visit_fields(*this);
  }

  bool writes_fields() const override { return commit_; }

  void field(const char* k, bool& v, const FieldMeta& m) override {
    const auto* e = find(k);
    if (!e) return;
    const YAML::Node& n = e->second;
    bool ok = is_plain_scalar(n) && (n.Scalar() == "true" || n.Scalar() == "false");
    LF_CHECK(ok, "{}: {}{}: got {}, expected true or false", loc(*e), prefix_, k, describe_node(n));
    if (commit_) v = n.Scalar() == "true";
  }
  void field(const char* k, int64_t& v, const FieldMeta& m) override {
    const auto* e = find(k);
    if (!e) return;
    int64_t x = to_int(e->second, loc(*e), prefix_ + k, m, "an integer");
    if (commit_) v = x;
  }
  void field(const char* k, double& v, const FieldMeta& m) override {
    const auto* e = find(k);
    if (!e) return;
    double x = to_double(e->second, loc(*e), prefix_ + k, m, "a number");
    if (commit_) v = x;
  }
  void field(const char* k, std::string& v, const FieldMeta& m) override {
    const auto* e = find(k);
    if (!e) return;
    std::string x = to_string(e->second, loc(*e), prefix_ + k, m, "a string");
    if (commit_) v = x;
  }
  void field(const char* k, std::vector<int64_t>& v, const FieldMeta& m) override {
    read_list(k, v, m, "a list of integers", [&](const YAML::Node& n, const std::string& key) {
      return to_int(n, src_.at(n.Mark()), key, m, "an integer");
    });
  }
  void field(const char* k, std::vector<double>& v, const FieldMeta& m) override {
    read_list(k, v, m, "a list of numbers", [&](const YAML::Node& n, const std::string& key) {
      return to_double(n, src_.at(n.Mark()), key, m, "a number");
    });
  }
  void field(const char* k, std::vector<std::string>& v, const FieldMeta& m) override {
    read_list(k, v, m, "a list of strings", [&](const YAML::Node& n, const std::string& key) {
      return to_string(n, src_.at(n.Mark()), key, m, "a string");
    });
  }
  void group(const char* k, Config& sub, const std::string&) override {
    const auto* e = find(k);
    if (!e) return;
    const YAML::Node& n = e->second;
    if (n.IsNull()) return;  // "group:" with everything below commented out
    if (!n.IsMap()) {
      NameVisitor nv;
      sub.visit_fields(nv);
      throw Error(fmt::format("{}: {}{}: got {}, expected a map with keys: {}", loc(*e), prefix_, k,
                              describe_node(n), join(nv.names)));
    }
    ReadVisitor inner(src_, prefix_ + k + ".", commit_);
    inner.read(n, sub);
  }

 private:
  using Entry = std::pair<YAML::Node, YAML::Node>;  // (key node, value node)

  const Entry* find(const char* k) const {
    auto it = entries_.find(k);
    return it == entries_.end() ? nullptr : &it->second;
  }
  /// Scalars point at their own line, everything else at the key's line.
  std::string loc(const Entry& e) const {
    return src_.at(e.second.IsScalar() ? e.second.Mark() : e.first.Mark());
  }

  std::string unknown_key_message(const std::string& at, const std::string& name,
                                  const std::vector<std::string>& allowed) const {
    std::vector<std::string> close;  // the allowed keys nearest to `name`, if near enough
    size_t best = kMaxSuggestDistance + 1;
    for (const auto& a : allowed) {
      size_t d = edit_distance(a, name);
      if (d > kMaxSuggestDistance) continue;
      if (d < best) close.clear(), best = d;
      if (d == best) close.push_back(prefix_ + a);
    }
    std::string level = prefix_.empty() ? "at the top level" : "in " + prefix_.substr(0, prefix_.size() - 1);
    return fmt::format("{}: {}{}: unknown key{}; allowed keys {}: {}", at, prefix_, name,
                       close.empty() ? "" : " (did you mean " + join(close, " or ") + "?)", level,
                       join(allowed));
  }

  static int64_t to_int(const YAML::Node& n, const std::string& at, const std::string& key,
                        const FieldMeta& m, const char* type) {
    bool ok = is_plain_scalar(n) && !n.Scalar().empty();
    long long x = 0;
    if (ok) {
      const std::string& s = n.Scalar();
      ok = s.find_first_not_of("+-0123456789") == std::string::npos;
      char* end = nullptr;
      errno = 0;
      x = std::strtoll(s.c_str(), &end, 10);
      ok = ok && end && *end == '\0' && errno != ERANGE;
    }
    LF_CHECK(ok, "{}: {}: got {}, expected {}", at, key, describe_node(n), describe_expected(m, type));
    check_value(at, key, static_cast<double>(x), m, true);
    return x;
  }
  static double to_double(const YAML::Node& n, const std::string& at, const std::string& key,
                          const FieldMeta& m, const char* type) {
    bool ok = is_plain_scalar(n) && !n.Scalar().empty();
    double x = 0;
    if (ok) {
      const std::string& s = n.Scalar();
      ok = s.find_first_not_of("+-.0123456789eE") == std::string::npos;
      char* end = nullptr;
      x = std::strtod(s.c_str(), &end);
      ok = ok && end && *end == '\0' && std::isfinite(x);
    }
    LF_CHECK(ok, "{}: {}: got {}, expected {}", at, key, describe_node(n), describe_expected(m, type));
    check_value(at, key, x, m, false);
    return x;
  }
  static std::string to_string(const YAML::Node& n, const std::string& at, const std::string& key,
                               const FieldMeta& m, const char* type) {
    LF_CHECK(n.IsScalar(), "{}: {}: got {}, expected {}", at, key, describe_node(n), describe_expected(m, type));
    check_value(at, key, n.Scalar(), m);
    return n.Scalar();
  }

  template <typename T, typename Convert>
  void read_list(const char* k, std::vector<T>& v, const FieldMeta& m, const char* type, Convert convert) {
    const auto* e = find(k);
    if (!e) return;
    const YAML::Node& n = e->second;
    if (!n.IsSequence()) {
      std::string expected = m.choices.empty() ? describe_expected(m, type)
                                               : std::string(type) + ", each one of " + join(m.choices);
      throw Error(fmt::format("{}: {}{}: got {}, expected {}", loc(*e), prefix_, k, describe_node(n), expected));
    }
    std::vector<T> out;
    for (size_t i = 0; i < n.size(); ++i) out.push_back(convert(n[i], fmt::format("{}{}[{}]", prefix_, k, i)));
    if (commit_) v = std::move(out);
  }

  const Source& src_;
  std::string prefix_;
  bool commit_;
  std::map<std::string, Entry> entries_;
};

/// Checks everything, then assigns, then runs the config's own cross-field checks.
void read_root(const YAML::Node& root, const Source& src, Config& cfg) {
  if (root.IsNull()) return;  // empty document: everything keeps its default
  LF_CHECK(root.IsMap(), "{}: expected a map of config keys at the top level, got {}", src.at(root.Mark()),
           describe_node(root));
  for (bool commit : {false, true}) {
    ReadVisitor r(src, "", commit);
    r.read(root, cfg);
  }
}

// ---- writing ----------------------------------------------------------------------------------

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out += std::string("\\") + static_cast<char>(c);
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  return out + "\"";
}

std::string number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::string s = fmt::format("{}", v);  // shortest representation that reads back exactly
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // a real looks like one: 2.0, not 2
  return s;
}

template <typename T, typename Fmt>
std::string flow_list(const std::vector<T>& v, Fmt f) {
  std::vector<std::string> s;
  for (const auto& x : v) s.push_back(f(x));
  return "[" + join(s) + "]";
}

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

class WriteVisitor : public FieldVisitor {
 public:
  explicit WriteVisitor(int indent) : indent_(indent) {}
  std::string out;

  void field(const char* k, bool& v, const FieldMeta& m) override {
    line(k, v ? "true" : "false", m, "true or false");
  }
  void field(const char* k, int64_t& v, const FieldMeta& m) override {
    line(k, std::to_string(v), m, describe_expected(m, "an integer"));
  }
  void field(const char* k, double& v, const FieldMeta& m) override {
    line(k, number(v), m, describe_expected(m, "a number"));
  }
  void field(const char* k, std::string& v, const FieldMeta& m) override {
    line(k, quote(v), m, m.choices.empty() ? "" : describe_expected(m, "a string"));
  }
  void field(const char* k, std::vector<int64_t>& v, const FieldMeta& m) override {
    line(k, flow_list(v, [](int64_t x) { return std::to_string(x); }), m, describe_expected(m, "integers"));
  }
  void field(const char* k, std::vector<double>& v, const FieldMeta& m) override {
    line(k, flow_list(v, number), m, describe_expected(m, "numbers"));
  }
  void field(const char* k, std::vector<std::string>& v, const FieldMeta& m) override {
    line(k, flow_list(v, quote), m, m.choices.empty() ? "" : "each " + describe_expected(m, "a string"));
  }
  void group(const char* k, Config& sub, const std::string& help) override {
    WriteVisitor inner(indent_ + 2);
    sub.visit_fields(inner);
    std::string head = std::string(indent_, ' ') + k + ":" + (inner.out.empty() ? " {}" : "");
    out += with_comment(head, one_line(help)) + inner.out;
  }

 private:
  void line(const char* k, const std::string& value, const FieldMeta& m, const std::string& allowed) {
    std::string comment = one_line(m.help);
    if (!allowed.empty()) comment += (comment.empty() ? "" : " ") + std::string("(") + allowed + ")";
    out += with_comment(std::string(indent_, ' ') + k + ": " + value, comment);
  }
  static std::string with_comment(std::string text, const std::string& comment) {
    if (!comment.empty()) {
      text.resize(std::max(text.size() + 2, static_cast<size_t>(kCommentColumn)), ' ');
      text += "# " + comment;
    }
    return text + "\n";
  }
  int indent_;
};

/// {parts[i]: {parts[i+1]: ... value}}. (Fresh nodes each level: Node::operator= would alias.)
YAML::Node nest(const std::vector<std::string>& parts, size_t i, const YAML::Node& value) {
  if (i == parts.size()) return value;
  YAML::Node m(YAML::NodeType::Map);
  m[parts[i]] = nest(parts, i + 1, value);
  return m;
}

}  // namespace

void load_config_string(const std::string& yaml_text, const std::string& name, Config& cfg) {
  // Not YAML::LoadAll: yaml-cpp 0.7's never returns on some malformed text (a leading ',': found by
  // scripts/fuzz.sh). Documents are told apart by their separators here, the one is parsed by Load.
  bool content = false;
  int64_t line_no = 0;
  std::istringstream lines(yaml_text);
  for (std::string line; std::getline(lines, line);) {
    ++line_no;
    const std::string t = trim(line);
    // Document markers sit at column 0 and end there or at a space (an indented '---' is content).
    auto marker = [&](const char* m) {
      return line.rfind(m, 0) == 0 && (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    };
    const bool separator = marker("---") || marker("...");
    LF_CHECK(!(separator && content), "{}:{}: expected one YAML document, found another after this line's '{}' "
             "(remove it)", name, line_no, t.substr(0, 3));
    content = content || (!separator && !t.empty() && t[0] != '#');
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: YAML parse error: {}", name, e.mark.is_null() ? 1 : e.mark.line + 1, e.msg));
  }
  // yaml-cpp reads some garbage (", 20 0 nu1,") as an empty document: that is not "all defaults".
  LF_CHECK(!(root.IsNull() && content), "{}:1: expected a YAML mapping of config keys, got text that is not one",
           name);
  Source src{name, false};
  if (root.IsDefined() && !root.IsNull()) read_root(root, src, cfg);
  try {
    validate_all(cfg);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", name, e.what()));
  }
}

void load_config(const std::string& yaml_path, Config& cfg) {
  load_config_string(read_file(yaml_path), yaml_path, cfg);
}

void apply_overrides(Config& cfg, const std::vector<std::string>& sets, const std::string& flag) {
  for (const auto& set : sets) {
    std::string source = flag + " " + set;
    auto eq = set.find('=');
    LF_CHECK(eq != std::string::npos, "{}: expected key=value (a.b.c=value)", source);
    std::string key = set.substr(0, eq), text = set.substr(eq + 1);
    std::vector<std::string> parts;
    for (size_t b = 0;;) {
      size_t d = key.find('.', b);
      parts.push_back(key.substr(b, d == std::string::npos ? std::string::npos : d - b));
      LF_CHECK(!parts.back().empty(), "{}: malformed key '{}' (expected a.b.c=value)", source, key);
      if (d == std::string::npos) break;
      b = d + 1;
    }
    YAML::Node value;
    try {
      value = YAML::Load(text.empty() ? "''" : text);  // "a=" sets an empty string
    } catch (const YAML::Exception& e) {
      throw Error(fmt::format("{}: {}: cannot parse value '{}' as YAML: {}", source, key, text, e.msg));
    }
    // Read {a: {b: value}} like a file whose every location is the --set itself.
    read_root(nest(parts, 0, value), Source{source, true}, cfg);
  }
  if (sets.empty()) return;
  try {
    validate_all(cfg);
  } catch (const Error& e) {
    throw Error(fmt::format("after {} overrides: {}", flag, e.what()));
  }
}

std::string to_yaml(Config& cfg) {
  WriteVisitor w(0);
  cfg.visit_fields(w);
  return w.out;
}

void save_config(const std::string& path, Config& cfg) { write_file_atomic(path, to_yaml(cfg)); }

}  // namespace lf::io
