// lf/text/text_clean.cpp — CLIP's basic_clean / whitespace_clean / lower and its regex (see
// text_clean.h), over code points.
#include "lf/text/text_clean.h"

#include "lf/text/ftfy_fix.h"
#include "lf/text/html_unescape.h"
#include "lf/text/unicode.h"

namespace lf::text {
namespace {

U32 strip(const U32& s) {  // str.strip(): Python whitespace at both ends
  size_t b = 0, e = s.size();
  while (b < e && is_py_space(s[b])) ++b;
  while (e > b && is_py_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

U32 collapse_whitespace(const U32& s) {  // regex.sub(r'\s+', ' ', s)
  U32 out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    if (is_white_space(s[i])) {
      out.push_back(' ');
      while (i < s.size() && is_white_space(s[i])) ++i;
    } else {
      out.push_back(s[i++]);
    }
  }
  return out;
}

// Case-insensitive equality with a lower-case ASCII pattern char (simple case folding, so the
// long s U+017F matches 's' and the Kelvin sign U+212A matches 'k').
bool eq_ignore_case(char32_t c, char32_t pat) {
  if (c == pat) return true;
  if (c >= 'A' && c <= 'Z' && c + 32 == pat) return true;
  if (pat == 's' && c == 0x17F) return true;
  if (pat == 'k' && c == 0x212A) return true;
  return false;
}

size_t match_literal(const U32& s, size_t i, const char* lit) {
  size_t k = 0;
  for (; lit[k] != '\0'; ++k)
    if (i + k >= s.size() || !eq_ignore_case(s[i + k], static_cast<unsigned char>(lit[k]))) return 0;
  return k;
}

}  // namespace

std::string clean_text(const std::string& raw) {
  U32 t = ftfy_fix_text(utf8_to_u32(raw, "prompt text"));
  t = strip(html_unescape(html_unescape(t)));
  t = strip(collapse_whitespace(t));
  return u32_to_utf8(py_lower(t));
}

std::vector<std::string> pretokenize(const std::string& cleaned) {
  static const char* const kLiterals[] = {"<|startoftext|>", "<|endoftext|>", "'s", "'t", "'re",
                                          "'ve", "'m", "'ll", "'d"};
  const U32 s = utf8_to_u32(cleaned, "cleaned text");
  std::vector<std::string> out;
  size_t i = 0;
  while (i < s.size()) {
    size_t len = 0;
    for (const char* lit : kLiterals) {
      len = match_literal(s, i, lit);
      if (len > 0) break;
    }
    if (len == 0 && is_letter(s[i])) {
      while (i + len < s.size() && is_letter(s[i + len])) ++len;
    } else if (len == 0 && is_number(s[i])) {
      len = 1;
    } else if (len == 0 && !is_white_space(s[i])) {
      while (i + len < s.size()) {
        const char32_t c = s[i + len];
        if (is_white_space(c) || is_letter(c) || is_number(c)) break;
        ++len;
      }
    }
    if (len == 0) {  // whitespace: no match starts here
      ++i;
      continue;
    }
    out.push_back(u32_to_utf8(s.substr(i, len)));
    i += len;
  }
  return out;
}

}  // namespace lf::text
