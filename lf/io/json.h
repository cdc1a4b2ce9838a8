// lf/io/json.h — a small JSON value type with a strict parser and a writer, for report.json,
// metrics, golden metadata (prompts.json, metrics.json, losses.json) and web-viewer exports.
// Numbers are doubles; objects keep insertion order. Parse errors name the source and line.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace lf::io {

class Json {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;                        // null
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::kBool), bool_(b) {}
  Json(double d) : type_(Type::kNumber), num_(d) {}
  Json(int v) : type_(Type::kNumber), num_(v) {}
  Json(int64_t v) : type_(Type::kNumber), num_(static_cast<double>(v)) {}
  Json(const char* s) : type_(Type::kString), str_(s) {}
  Json(std::string s) : type_(Type::kString), str_(std::move(s)) {}
  static Json array(Array a = {});
  static Json object(Object o = {});
  template <typename T>
  static Json array_of(const std::vector<T>& v) {
    Json j = array();
    for (const auto& x : v) j.push_back(Json(x));
    return j;
  }

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }
  bool is_number() const { return type_ == Type::kNumber; }
  bool is_string() const { return type_ == Type::kString; }
  bool is_array() const { return type_ == Type::kArray; }
  bool is_object() const { return type_ == Type::kObject; }

  // Typed access; throws lf::Error "<what>: expected <type>" on mismatch.
  bool as_bool() const;
  double as_number() const;
  /// A number, or NaN for null: dump() writes a non-finite number as null (JSON has no NaN), so a
  /// diverged sample's metric reads back as what it was.
  double as_number_or_nan() const;
  int64_t as_int() const;
  const std::string& as_string() const;
  const Array& as_array() const;
  const Object& as_object() const;

  /// Object member lookup; throws lf::Error naming the key if absent.
  const Json& at(const std::string& key) const;
  bool contains(const std::string& key) const;
  const Json& operator[](size_t i) const { return as_array().at(i); }
  size_t size() const;

  /// Object: sets (replaces or appends) a member. Array: appends.
  Json& set(const std::string& key, Json v);
  Json& push_back(Json v);

  /// Compact (indent < 0) or pretty-printed text. Non-finite numbers are written as null.
  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;
  Type type_ = Type::kNull;
  bool bool_ = false;
  double num_ = 0;
  std::string str_;
  std::shared_ptr<Array> arr_;
  std::shared_ptr<Object> obj_;
};

/// Parses JSON text (strict RFC 8259; \uXXXX with surrogate pairs decoded to UTF-8).
Json parse_json(const std::string& text, const std::string& source);
Json read_json(const std::string& path);
/// Writes pretty JSON atomically.
void write_json(const std::string& path, const Json& j);

}  // namespace lf::io
