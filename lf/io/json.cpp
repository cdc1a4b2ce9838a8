#include "lf/io/json.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <cstdlib>

#include "lf/core/error.h"
#include "lf/io/atomic_file.h"

namespace lf::io {
namespace {

const char* type_name(Json::Type t) {
  switch (t) {
    case Json::Type::kNull: return "null";
    case Json::Type::kBool: return "a boolean";
    case Json::Type::kNumber: return "a number";
    case Json::Type::kString: return "a string";
    case Json::Type::kArray: return "an array";
    case Json::Type::kObject: return "an object";
  }
  return "?";
}

void escape(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (c < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += static_cast<char>(c);
    }
  }
  out += '"';
}

void append_utf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

class JsonParser {
 public:
  JsonParser(const std::string& t, const std::string& src) : t_(t), src_(src) {}
  Json parse() {
    Json v = value();
    ws();
    if (i_ != t_.size()) fail("trailing characters after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    int line = 1;
    for (size_t k = 0; k < i_ && k < t_.size(); ++k) line += t_[k] == '\n';
    throw Error(fmt::format("{}:{}: invalid JSON: {}", src_, line, what));
  }
  void ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\n' || t_[i_] == '\r' || t_[i_] == '\t')) ++i_;
  }
  bool lit(const char* s) {
    size_t n = std::char_traits<char>::length(s);
    if (t_.compare(i_, n, s) == 0) {
      i_ += n;
      return true;
    }
    return false;
  }
  Json value() {
    ws();
    if (i_ >= t_.size()) fail("unexpected end of input");
    char c = t_[i_];
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return Json(string());
    if (lit("true")) return Json(true);
    if (lit("false")) return Json(false);
    if (lit("null")) return Json();
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    if (lit("NaN")) return Json(std::nan(""));
    fail(fmt::format("unexpected character '{}'", c));
  }
  Json number() {
    const char* b = t_.c_str() + i_;
    char* e = nullptr;
    double d = std::strtod(b, &e);
    if (e == b) fail("malformed number");
    i_ += static_cast<size_t>(e - b);
    return Json(d);
  }
  uint32_t hex4() {
    if (i_ + 4 > t_.size()) fail("truncated \\u escape");
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      char c = t_[i_++];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= c - '0';
      else if (c >= 'a' && c <= 'f') v |= c - 'a' + 10;
      else if (c >= 'A' && c <= 'F') v |= c - 'A' + 10;
      else fail("bad \\u escape");
    }
    return v;
  }
  std::string string() {
    ++i_;  // opening quote
    std::string out;
    while (true) {
      if (i_ >= t_.size()) fail("unterminated string");
      char c = t_[i_++];
      if (c == '"') return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= t_.size()) fail("unterminated escape");
      char e = t_[i_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          uint32_t cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00 && i_ + 1 < t_.size() && t_[i_] == '\\' && t_[i_ + 1] == 'u') {
            size_t save = i_;
            i_ += 2;
            uint32_t lo = hex4();
            if (lo >= 0xDC00 && lo < 0xE000) cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            else i_ = save;
          }
          append_utf8(out, cp);
          break;
        }
        default: fail(fmt::format("bad escape '\\{}'", e));
      }
    }
  }
  Json array() {
    ++i_;
    Json a = Json::array();
    ws();
    if (i_ < t_.size() && t_[i_] == ']') {
      ++i_;
      return a;
    }
    while (true) {
      a.push_back(value());
      ws();
      if (i_ < t_.size() && t_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < t_.size() && t_[i_] == ']') {
        ++i_;
        return a;
      }
      fail("expected ',' or ']' in array");
    }
  }
  Json object() {
    ++i_;
    Json o = Json::object();
    ws();
    if (i_ < t_.size() && t_[i_] == '}') {
      ++i_;
      return o;
    }
    while (true) {
      ws();
      if (i_ >= t_.size() || t_[i_] != '"') fail("expected a string key in object");
      std::string k = string();
      ws();
      if (i_ >= t_.size() || t_[i_] != ':') fail("expected ':' after object key");
      ++i_;
      o.set(k, value());
      ws();
      if (i_ < t_.size() && t_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < t_.size() && t_[i_] == '}') {
        ++i_;
        return o;
      }
      fail("expected ',' or '}' in object");
    }
  }
  const std::string& t_;
  const std::string& src_;
  size_t i_ = 0;
};

}  // namespace

Json Json::array(Array a) {
  Json j;
  j.type_ = Type::kArray;
  j.arr_ = std::make_shared<Array>(std::move(a));
  return j;
}

Json Json::object(Object o) {
  Json j;
  j.type_ = Type::kObject;
  j.obj_ = std::make_shared<Object>(std::move(o));
  return j;
}

bool Json::as_bool() const {
  LF_CHECK(type_ == Type::kBool, "JSON value: expected a boolean, got {}", type_name(type_));
  return bool_;
}
double Json::as_number() const {
  LF_CHECK(type_ == Type::kNumber, "JSON value: expected a number, got {}", type_name(type_));
  return num_;
}
double Json::as_number_or_nan() const {
  return type_ == Type::kNull ? std::numeric_limits<double>::quiet_NaN() : as_number();
}
int64_t Json::as_int() const {
  double d = as_number();
  LF_CHECK(d == std::floor(d), "JSON value: expected an integer, got {}", d);
  return static_cast<int64_t>(d);
}
const std::string& Json::as_string() const {
  LF_CHECK(type_ == Type::kString, "JSON value: expected a string, got {}", type_name(type_));
  return str_;
}
const Json::Array& Json::as_array() const {
  LF_CHECK(type_ == Type::kArray, "JSON value: expected an array, got {}", type_name(type_));
  return *arr_;
}
const Json::Object& Json::as_object() const {
  LF_CHECK(type_ == Type::kObject, "JSON value: expected an object, got {}", type_name(type_));
  return *obj_;
}
const Json& Json::at(const std::string& key) const {
  for (const auto& kv : as_object())
    if (kv.first == key) return kv.second;
  throw Error(fmt::format("JSON object: missing key '{}'", key));
}
bool Json::contains(const std::string& key) const {
  if (type_ != Type::kObject) return false;
  for (const auto& kv : *obj_)
    if (kv.first == key) return true;
  return false;
}
size_t Json::size() const {
  if (type_ == Type::kArray) return arr_->size();
  if (type_ == Type::kObject) return obj_->size();
  return 0;
}
Json& Json::set(const std::string& key, Json v) {
  if (type_ == Type::kNull) *this = object();
  LF_INTERNAL_ASSERT(type_ == Type::kObject, "Json::set on {}", type_name(type_));
  for (auto& kv : *obj_)
    if (kv.first == key) {
      kv.second = std::move(v);
      return *this;
    }
  obj_->emplace_back(key, std::move(v));
  return *this;
}
Json& Json::push_back(Json v) {
  if (type_ == Type::kNull) *this = array();
  LF_INTERNAL_ASSERT(type_ == Type::kArray, "Json::push_back on {}", type_name(type_));
  arr_->push_back(std::move(v));
  return *this;
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  auto nl = [&](int d) {
    if (indent < 0) return;
    out += '\n';
    out += std::string(static_cast<size_t>(indent * d), ' ');
  };
  switch (type_) {
    case Type::kNull: out += "null"; break;
    case Type::kBool: out += bool_ ? "true" : "false"; break;
    case Type::kNumber:
      if (!std::isfinite(num_)) out += "null";
      else if (num_ == std::floor(num_) && std::fabs(num_) < 1e15) out += fmt::format("{}", static_cast<int64_t>(num_));
      else out += fmt::format("{}", num_);
      break;
    case Type::kString: escape(out, str_); break;
    case Type::kArray: {
      out += '[';
      bool simple = true;
      for (const auto& v : *arr_) simple &= !(v.is_array() || v.is_object());
      for (size_t i = 0; i < arr_->size(); ++i) {
        if (i) out += simple && indent >= 0 ? ", " : ",";
        if (!simple) nl(depth + 1);
        (*arr_)[i].dump_to(out, indent, depth + 1);
      }
      if (!simple && !arr_->empty()) nl(depth);
      out += ']';
      break;
    }
    case Type::kObject: {
      out += '{';
      for (size_t i = 0; i < obj_->size(); ++i) {
        if (i) out += ',';
        nl(depth + 1);
        escape(out, (*obj_)[i].first);
        out += indent >= 0 ? ": " : ":";
        (*obj_)[i].second.dump_to(out, indent, depth + 1);
      }
      if (!obj_->empty()) nl(depth);
      out += '}';
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

Json parse_json(const std::string& text, const std::string& source) { return JsonParser(text, source).parse(); }

Json read_json(const std::string& path) { return parse_json(read_file(path), path); }

void write_json(const std::string& path, const Json& j) { write_file_atomic(path, j.dump(2) + "\n"); }

}  // namespace lf::io
