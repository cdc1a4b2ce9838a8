// lf/core/config.h — typed configuration structs whose fields are listed exactly once.
//
// A config struct derives from lf::Config and lists its fields in visit_fields(); that one list
// drives YAML reading and writing (lf/io/yaml_config.h), `--set a.b=value` overrides, `--help`
// text with defaults (format_help() below) and equality. Example:
//
//   struct SamplerConfig : lf::Config {
//     int64_t steps = 50;
//     double eta = 0.0;
//     std::string strategy = "ddim";
//     void visit_fields(lf::FieldVisitor& v) override {
//       v.field("steps", steps, {"number of respaced DDIM steps", lf::Range{1, 1000}});
//       v.field("eta", eta, {"DDIM eta (0 = deterministic)", lf::Range{0, 1}});
//       v.field("strategy", strategy, {"sampler", {}, {"ddim", "ddpm"}});
//     }
//   };
//
// Integers are int64_t, reals double; lists are std::vector of those or of std::string; a nested
// config is visited with v.group("name", sub, "help"). yaml-cpp never appears here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lf {

/// Inclusive numeric range for a field (either end optional).
struct Range {
  std::optional<double> min;
  std::optional<double> max;
};

/// What a field means and which values it accepts.
struct FieldMeta {
  std::string help;
  Range range{};                      ///< for numbers and numeric lists (every element)
  std::vector<std::string> choices{}; ///< for strings (and string lists): allowed values; empty = any
};

class Config;

/// Visitor over a config's fields. Implemented by the YAML reader/writer, the help printer, ...
class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void field(const char* key, bool& value, const FieldMeta& meta) = 0;
  virtual void field(const char* key, int64_t& value, const FieldMeta& meta) = 0;
  virtual void field(const char* key, double& value, const FieldMeta& meta) = 0;
  virtual void field(const char* key, std::string& value, const FieldMeta& meta) = 0;
  virtual void field(const char* key, std::vector<int64_t>& value, const FieldMeta& meta) = 0;
  virtual void field(const char* key, std::vector<double>& value, const FieldMeta& meta) = 0;
  virtual void field(const char* key, std::vector<std::string>& value, const FieldMeta& meta) = 0;
  /// A nested config; the visitor decides whether and how to recurse.
  virtual void group(const char* key, Config& sub, const std::string& help) = 0;
  /// True for a visitor that writes values into the fields (a reader committing what it read): a
  /// field whose value sets others (guidance.preset) acts on them only then.
  virtual bool writes_fields() const { return false; }
};

/// Base of every config struct. Copyable value types; visit_fields() is the single field list.
class Config {
 public:
  virtual ~Config() = default;
  virtual void visit_fields(FieldVisitor& v) = 0;
  /// Cross-field checks after reading (throw lf::Error naming the keys). Default: none.
  virtual void validate() const {}
};

/// Checks `value` against meta (range / choices); throws lf::Error "<where>: <key>: got ..., expected ...".
void check_value(const std::string& where, const std::string& key, double value, const FieldMeta& meta,
                 bool integer);
void check_value(const std::string& where, const std::string& key, const std::string& value,
                 const FieldMeta& meta);
/// "an integer in [1, 1000]", "one of ddim, ddpm", ... for error messages and help.
std::string describe_expected(const FieldMeta& meta, const char* type_name);

/// One line per leaf field: "  a.b (type, default X): help [allowed]". Used by every --help.
std::string format_help(Config& cfg, const std::string& prefix = "");

/// Names of every leaf key, dotted ("sampler.steps", ...), in declaration order.
std::vector<std::string> list_keys(Config& cfg);

/// Runs validate() on cfg and every nested group.
void validate_all(Config& cfg);

}  // namespace lf
