// lf/text/html_unescape.cpp — html.unescape and ftfy's unescape_html over the generated
// entity tables (text_tables.cpp).
#include "lf/text/html_unescape.h"

#include "lf/core/error.h"
#include "lf/text/text_tables.h"
#include "lf/text/unicode.h"

#include <cstdlib>
#include <mutex>
#include <unordered_map>
#include <unordered_set>

namespace lf::text {
namespace {

constexpr size_t kMaxNamedRef = 32;   // html.unescape: [^\t\n\f <&#;]{1,32}
constexpr size_t kMaxFtfyRef = 24;    // ftfy: &#?[0-9A-Za-z]{1,24};

using Table = std::unordered_map<std::string, U32>;

// Parses "key=HEX[+HEX] key=..." into a map.
Table parse_table(const char* data) {
  Table t;
  const std::string s(data);
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && s[i] == ' ') ++i;
    if (i >= s.size()) break;
    size_t end = s.find(' ', i);
    if (end == std::string::npos) end = s.size();
    const std::string item = s.substr(i, end - i);
    const size_t eq = item.rfind('=');
    LF_INTERNAL_ASSERT(eq != std::string::npos && eq > 0, "bad table entry '{}'", item);
    U32 value;
    size_t p = eq + 1;
    while (p < item.size()) {
      size_t q = item.find('+', p);
      if (q == std::string::npos) q = item.size();
      value.push_back(static_cast<char32_t>(std::strtoul(item.substr(p, q - p).c_str(), nullptr, 16)));
      p = q + 1;
    }
    t[item.substr(0, eq)] = value;
    i = end;
  }
  return t;
}

struct Tables {
  Table html5;            // name (with ';' where the standard has it) -> value
  Table ftfy;             // "&name;" -> value (html5 names ending ';' + upper-cased variants)
  std::unordered_map<uint32_t, U32> invalid_charrefs;
  std::unordered_set<uint32_t> invalid_codepoints;
};

const Tables& entity_tables() {
  static const Tables t = [] {
    Tables r;
    r.html5 = parse_table(tables::kHtml5Entities);
    for (const auto& [name, v] : r.html5)
      if (!name.empty() && name.back() == ';') r.ftfy["&" + name] = v;
    for (const auto& [name, v] : parse_table(tables::kUpperEntities)) r.ftfy["&" + name] = v;
    for (const auto& [num, v] : parse_table(tables::kInvalidCharrefs))
      r.invalid_charrefs[static_cast<uint32_t>(std::strtoul(num.c_str(), nullptr, 16))] = v;
    for (int i = 0; i < tables::kNumInvalidCodepoints; ++i)
      r.invalid_codepoints.insert(static_cast<uint32_t>(tables::kInvalidCodepoints[i]));
    return r;
  }();
  return t;
}

bool is_digit(char32_t c) { return c >= '0' && c <= '9'; }
bool is_hex(char32_t c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
bool is_alnum_ascii(char32_t c) { return is_digit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

std::string ascii(const U32& s, size_t b, size_t e) {
  std::string out;
  for (size_t i = b; i < e; ++i) out.push_back(s[i] < 0x80 ? static_cast<char>(s[i]) : '?');
  return out;
}

// Value of a numeric reference with html.unescape's rules; digits s[b, e) in `base`.
U32 numeric_ref(const U32& s, size_t b, size_t e, int base) {
  uint64_t num = 0;
  bool huge = false;
  for (size_t i = b; i < e; ++i) {
    const char32_t c = s[i];
    const uint64_t d = is_digit(c) ? c - '0' : ((c | 0x20) - 'a' + 10);
    num = num * static_cast<uint64_t>(base) + d;
    if (num > kMaxCodePoint) huge = true, num = kMaxCodePoint + 1;
  }
  const Tables& t = entity_tables();
  if (!huge) {
    const auto it = t.invalid_charrefs.find(static_cast<uint32_t>(num));
    if (it != t.invalid_charrefs.end()) return it->second;
  }
  if (huge || (num >= 0xD800 && num <= 0xDFFF)) return U32(1, kReplacement);
  if (t.invalid_codepoints.count(static_cast<uint32_t>(num))) return U32();
  return U32(1, static_cast<char32_t>(num));
}

bool named_char(char32_t c) {
  return c != '\t' && c != '\n' && c != '\f' && c != ' ' && c != '<' && c != '&' && c != '#' && c != ';';
}

}  // namespace

U32 html_unescape(const U32& s) {
  if (s.find(U'&') == U32::npos) return s;
  const Tables& t = entity_tables();
  U32 out;
  size_t i = 0;
  const size_t n = s.size();
  while (i < n) {
    if (s[i] != '&') {
      out.push_back(s[i++]);
      continue;
    }
    size_t j = i + 1;
    if (j < n && s[j] == '#') {
      size_t k = j + 1;
      int base = 10;
      if (k < n && (s[k] == 'x' || s[k] == 'X')) base = 16, ++k;
      size_t e = k;
      while (e < n && (base == 10 ? is_digit(s[e]) : is_hex(s[e]))) ++e;
      if (e == k) {  // '&#' without digits: no reference here
        out.push_back(s[i++]);
        continue;
      }
      out += numeric_ref(s, k, e, base);
      i = (e < n && s[e] == ';') ? e + 1 : e;
      continue;
    }
    size_t e = j;
    while (e < n && e - j < kMaxNamedRef && named_char(s[e])) ++e;
    if (e == j) {
      out.push_back(s[i++]);
      continue;
    }
    if (e < n && s[e] == ';') ++e;
    // Name (with its ';' if any): exact match, else the longest prefix of length >= 2.
    const size_t len = e - j;
    bool done = false;
    for (size_t x = len; x >= 2 && !done; --x) {
      const auto it = t.html5.find(ascii(s, j, j + x));  // non-ASCII -> '?': never a name
      if (it != t.html5.end()) {
        out += it->second;
        out.append(s, j + x, len - x);
        done = true;
      }
    }
    if (!done && len == 1) {
      const auto it = t.html5.find(ascii(s, j, e));
      if (it != t.html5.end()) out += it->second, done = true;
    }
    if (!done) out.append(s, i, e - i);
    i = e;
  }
  return out;
}

U32 ftfy_unescape_html(const U32& s) {
  if (s.find(U'&') == U32::npos) return s;
  const Tables& t = entity_tables();
  U32 out;
  size_t i = 0;
  const size_t n = s.size();
  while (i < n) {
    if (s[i] != '&') {
      out.push_back(s[i++]);
      continue;
    }
    const bool numeric = i + 1 < n && s[i + 1] == '#';
    const size_t b = i + 1 + (numeric ? 1 : 0);
    size_t e = b;
    while (e < n && is_alnum_ascii(s[e])) ++e;
    const size_t len = e - b;
    if (len < 1 || len > kMaxFtfyRef || e >= n || s[e] != ';') {
      out.push_back(s[i++]);
      continue;
    }
    const U32 ref = s.substr(i, e + 1 - i);
    const auto it = t.ftfy.find(ascii(ref, 0, ref.size()));
    if (it != t.ftfy.end()) {
      out += it->second;
    } else if (numeric) {
      const U32 un = html_unescape(ref);
      out += un.find(U';') != U32::npos ? ref : un;
    } else {
      out += ref;
    }
    i = e + 1;
  }
  return out;
}

}  // namespace lf::text
