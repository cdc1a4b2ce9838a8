#include "lf/core/config.h"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <utility>

#include "lf/core/error.h"
#include "lf/core/strings.h"

namespace lf {
namespace {

std::string num(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) return fmt::format("{}", (int64_t)v);
  return fmt::format("{}", v);
}

std::string range_str(const Range& r) {
  if (r.min && r.max) return fmt::format(" in [{}, {}]", num(*r.min), num(*r.max));
  if (r.min) return fmt::format(" >= {}", num(*r.min));
  if (r.max) return fmt::format(" <= {}", num(*r.max));
  return "";
}

template <typename T>
std::string list_str(const std::vector<T>& v) {
  std::vector<std::string> s;
  for (const auto& x : v) s.push_back(fmt::format("{}", x));
  return "[" + join(s) + "]";
}

/// Prints help lines for leaf fields, recursing into groups.
class HelpVisitor : public FieldVisitor {
 public:
  explicit HelpVisitor(std::string prefix) : prefix_(std::move(prefix)) {}
  std::string out;

  void field(const char* k, bool& v, const FieldMeta& m) override { line(k, "bool", v ? "true" : "false", m); }
  void field(const char* k, int64_t& v, const FieldMeta& m) override { line(k, "int", std::to_string(v), m); }
  void field(const char* k, double& v, const FieldMeta& m) override { line(k, "real", num(v), m); }
  void field(const char* k, std::string& v, const FieldMeta& m) override {
    line(k, "string", v.empty() ? "\"\"" : v, m);
  }
  void field(const char* k, std::vector<int64_t>& v, const FieldMeta& m) override { line(k, "int list", list_str(v), m); }
  void field(const char* k, std::vector<double>& v, const FieldMeta& m) override { line(k, "real list", list_str(v), m); }
  void field(const char* k, std::vector<std::string>& v, const FieldMeta& m) override {
    line(k, "string list", list_str(v), m);
  }
  void group(const char* k, Config& sub, const std::string&) override {
    HelpVisitor h(prefix_ + k + ".");
    sub.visit_fields(h);
    out += h.out;
  }

 private:
  void line(const char* k, const char* type, const std::string& def, const FieldMeta& m) {
    std::string allowed = range_str(m.range);
    if (!m.choices.empty()) allowed = " one of {" + join(m.choices) + "}";
    out += fmt::format("  {}{} ({}, default {}): {}{}\n", prefix_, k, type, def, m.help,
                       allowed.empty() ? "" : " [" + allowed.substr(1) + "]");
  }
  std::string prefix_;
};

class KeyVisitor : public FieldVisitor {
 public:
  explicit KeyVisitor(std::string prefix) : prefix_(std::move(prefix)) {}
  std::vector<std::string> keys;
  void field(const char* k, bool&, const FieldMeta&) override { add(k); }
  void field(const char* k, int64_t&, const FieldMeta&) override { add(k); }
  void field(const char* k, double&, const FieldMeta&) override { add(k); }
  void field(const char* k, std::string&, const FieldMeta&) override { add(k); }
  void field(const char* k, std::vector<int64_t>&, const FieldMeta&) override { add(k); }
  void field(const char* k, std::vector<double>&, const FieldMeta&) override { add(k); }
  void field(const char* k, std::vector<std::string>&, const FieldMeta&) override { add(k); }
  void group(const char* k, Config& sub, const std::string&) override {
    KeyVisitor kv(prefix_ + k + ".");
    sub.visit_fields(kv);
    keys.insert(keys.end(), kv.keys.begin(), kv.keys.end());
  }

 private:
  void add(const char* k) { keys.push_back(prefix_ + k); }
  std::string prefix_;
};

/// Every field's value against its own range and choices (the one place a config from C++, YAML or
/// --set is checked field by field), then each group's cross-field validate().
class ValidateVisitor : public FieldVisitor {
 public:
  explicit ValidateVisitor(std::string prefix) : prefix_(std::move(prefix)) {}
  void field(const char*, bool&, const FieldMeta&) override {}
  void field(const char* k, int64_t& v, const FieldMeta& m) override {
    check_value(kWhere, prefix_ + k, static_cast<double>(v), m, true);
  }
  void field(const char* k, double& v, const FieldMeta& m) override { check_value(kWhere, prefix_ + k, v, m, false); }
  void field(const char* k, std::string& v, const FieldMeta& m) override { check_value(kWhere, prefix_ + k, v, m); }
  void field(const char* k, std::vector<int64_t>& v, const FieldMeta& m) override {
    for (size_t i = 0; i < v.size(); ++i)
      check_value(kWhere, fmt::format("{}{}[{}]", prefix_, k, i), static_cast<double>(v[i]), m, true);
  }
  void field(const char* k, std::vector<double>& v, const FieldMeta& m) override {
    for (size_t i = 0; i < v.size(); ++i) check_value(kWhere, fmt::format("{}{}[{}]", prefix_, k, i), v[i], m, false);
  }
  void field(const char* k, std::vector<std::string>& v, const FieldMeta& m) override {
    for (size_t i = 0; i < v.size(); ++i) check_value(kWhere, fmt::format("{}{}[{}]", prefix_, k, i), v[i], m);
  }
  void group(const char* k, Config& sub, const std::string&) override {
    ValidateVisitor inner(prefix_ + k + ".");
    sub.visit_fields(inner);
    sub.validate();
  }

 private:
  static constexpr const char* kWhere = "config";
  std::string prefix_;
};

}  // namespace

std::string describe_expected(const FieldMeta& meta, const char* type_name) {
  if (!meta.choices.empty()) return "one of " + join(meta.choices);
  return std::string(type_name) + range_str(meta.range);
}

void check_value(const std::string& where, const std::string& key, double value, const FieldMeta& meta,
                 bool integer) {
  bool ok = std::isfinite(value) && (!meta.range.min || value >= *meta.range.min) &&
            (!meta.range.max || value <= *meta.range.max);
  LF_CHECK(ok, "{}: {}: got {}, expected {}", where, key, num(value),
           describe_expected(meta, integer ? "an integer" : "a number"));
}

void check_value(const std::string& where, const std::string& key, const std::string& value,
                 const FieldMeta& meta) {
  if (meta.choices.empty()) return;
  for (const auto& c : meta.choices)
    if (c == value) return;
  throw Error(fmt::format("{}: {}: got '{}', expected one of {}", where, key, value, join(meta.choices)));
}

std::string format_help(Config& cfg, const std::string& prefix) {
  HelpVisitor h(prefix);
  cfg.visit_fields(h);
  return h.out;
}

std::vector<std::string> list_keys(Config& cfg) {
  KeyVisitor k("");
  cfg.visit_fields(k);
  return k.keys;
}

void validate_all(Config& cfg) {
  ValidateVisitor v("");
  cfg.visit_fields(v);
  cfg.validate();
}

}  // namespace lf
