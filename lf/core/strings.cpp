// lf/core/strings.cpp — trim, split and join.
#include "lf/core/strings.h"

#include <cctype>

#include "lf/core/error.h"

namespace lf {

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split(const std::string& s, const std::string& sep, bool trim_items) {
  LF_INTERNAL_ASSERT(!sep.empty(), "split: empty separator");
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t p = s.find(sep, start);
    std::string item = s.substr(start, p == std::string::npos ? std::string::npos : p - start);
    out.push_back(trim_items ? trim(item) : item);
    if (p == std::string::npos) return out;
    start = p + sep.size();
  }
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

}  // namespace lf
