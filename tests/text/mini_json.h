// tests/text/mini_json.h — a tiny test-only JSON reader (strings with \uXXXX escapes incl.
// surrogate pairs, numbers, bools, null, arrays, objects) for the golden prompt/meta files, and a
// reader for the (N, L) int32 tokens.npy. Not library code.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace lf::test::json {

struct Value {
  enum Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = kNull;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Value> arr;
  std::map<std::string, Value> obj;
  const Value& at(const std::string& k) const {
    auto it = obj.find(k);
    if (it == obj.end()) throw std::runtime_error("json: missing key " + k);
    return it->second;
  }
};

class Parser {
 public:
  explicit Parser(std::string s) : s_(std::move(s)) {}
  Value parse() {
    Value v = value();
    ws();
    if (i_ != s_.size()) fail("trailing data");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& m) { throw std::runtime_error("json: " + m + " at " + std::to_string(i_)); }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_;
  }
  bool lit(const char* w) {
    const std::string t(w);
    if (s_.compare(i_, t.size(), t) == 0) return i_ += t.size(), true;
    return false;
  }
  static void put_utf8(std::string& o, uint32_t c) {
    if (c < 0x80) o += static_cast<char>(c);
    else if (c < 0x800) o += static_cast<char>(0xC0 | (c >> 6)), o += static_cast<char>(0x80 | (c & 0x3F));
    else if (c < 0x10000)
      o += static_cast<char>(0xE0 | (c >> 12)), o += static_cast<char>(0x80 | ((c >> 6) & 0x3F)),
          o += static_cast<char>(0x80 | (c & 0x3F));
    else
      o += static_cast<char>(0xF0 | (c >> 18)), o += static_cast<char>(0x80 | ((c >> 12) & 0x3F)),
          o += static_cast<char>(0x80 | ((c >> 6) & 0x3F)), o += static_cast<char>(0x80 | (c & 0x3F));
  }
  uint32_t hex4() {
    if (i_ + 4 > s_.size()) fail("short \\u escape");
    const uint32_t v = static_cast<uint32_t>(std::strtoul(s_.substr(i_, 4).c_str(), nullptr, 16));
    i_ += 4;
    return v;
  }
  std::string string() {
    ++i_;  // opening quote
    std::string o;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return o;
      if (c != '\\') {
        o += c;
        continue;
      }
      const char e = s_[i_++];
      switch (e) {
        case 'n': o += '\n'; break;
        case 't': o += '\t'; break;
        case 'r': o += '\r'; break;
        case 'b': o += '\b'; break;
        case 'f': o += '\f'; break;
        case 'u': {
          uint32_t cp = hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF && s_.compare(i_, 2, "\\u") == 0) {
            const size_t save = i_;
            i_ += 2;
            const uint32_t lo = hex4();
            if (lo >= 0xDC00 && lo <= 0xDFFF) cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            else i_ = save;
          }
          put_utf8(o, cp);  // a lone surrogate becomes its 3-byte (surrogatepass) form
          break;
        }
        default: o += e;
      }
    }
  }
  Value value() {
    ws();
    Value v;
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '"') v.kind = Value::kString, v.str = string();
    else if (c == '[') {
      v.kind = Value::kArray;
      ++i_;
      ws();
      if (s_[i_] == ']') return ++i_, v;
      while (true) {
        v.arr.push_back(value());
        ws();
        if (s_[i_] == ',') ++i_;
        else if (s_[i_] == ']') return ++i_, v;
        else fail("expected , or ]");
      }
    } else if (c == '{') {
      v.kind = Value::kObject;
      ++i_;
      ws();
      if (s_[i_] == '}') return ++i_, v;
      while (true) {
        ws();
        const std::string k = string();
        ws();
        if (s_[i_++] != ':') fail("expected :");
        v.obj[k] = value();
        ws();
        if (s_[i_] == ',') ++i_;
        else if (s_[i_] == '}') return ++i_, v;
        else fail("expected , or }");
      }
    } else if (lit("true")) v.kind = Value::kBool, v.b = true;
    else if (lit("false")) v.kind = Value::kBool;
    else if (lit("null")) v.kind = Value::kNull;
    else {
      char* end = nullptr;
      v.kind = Value::kNumber;
      v.num = std::strtod(s_.c_str() + i_, &end);
      if (end == s_.c_str() + i_) fail("bad value");
      i_ = static_cast<size_t>(end - s_.c_str());
    }
    return v;
  }
  std::string s_;
  size_t i_ = 0;
};

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline Value parse_file(const std::string& path) { return Parser(read_file(path)).parse(); }

/// Reads a little-endian '<i4' C-order 2-D .npy; returns rows.
inline std::vector<std::vector<int32_t>> read_npy_i4_2d(const std::string& path) {
  const std::string d = read_file(path);
  if (d.compare(0, 6, "\x93NUMPY") != 0) throw std::runtime_error(path + ": not an npy file");
  const size_t hlen = (d[6] == 1) ? static_cast<uint8_t>(d[8]) | (static_cast<uint8_t>(d[9]) << 8) : 0;
  const size_t off = 10 + hlen;
  const std::string header = d.substr(10, hlen);
  if (header.find("<i4") == std::string::npos || header.find("'fortran_order': False") == std::string::npos)
    throw std::runtime_error(path + ": expected <i4 C-order, header " + header);
  const size_t p = header.find("'shape': (");
  const long rows = std::strtol(header.c_str() + p + 10, nullptr, 10);
  const long cols = std::strtol(header.c_str() + header.find(',', p + 10) + 1, nullptr, 10);
  std::vector<std::vector<int32_t>> out(static_cast<size_t>(rows), std::vector<int32_t>(static_cast<size_t>(cols)));
  for (long r = 0; r < rows; ++r)
    for (long c = 0; c < cols; ++c) {
      const size_t k = off + 4 * static_cast<size_t>(r * cols + c);
      out[r][c] = static_cast<int32_t>(static_cast<uint8_t>(d[k]) | (static_cast<uint8_t>(d[k + 1]) << 8) |
                                       (static_cast<uint8_t>(d[k + 2]) << 16) |
                                       (static_cast<uint32_t>(static_cast<uint8_t>(d[k + 3])) << 24));
    }
  return out;
}

}  // namespace lf::test::json
