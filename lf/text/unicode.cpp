// lf/text/unicode.cpp — UTF-8 codec, character classes, lower() and NFC (see unicode.h).
#include "lf/text/unicode.h"

#include "lf/core/error.h"

#include <cstdlib>

#ifdef LF_HAVE_UTF8PROC
#include <utf8proc.h>
#endif

namespace lf::text {
namespace {

constexpr char32_t kCapitalSigma = 0x3A3;
constexpr char32_t kSmallSigma = 0x3C3;
constexpr char32_t kFinalSigma = 0x3C2;
constexpr char32_t kCapitalIDot = 0x130;
constexpr char32_t kCombiningDotAbove = 0x307;

bool is_cont(unsigned char b) { return (b & 0xC0) == 0x80; }

#ifdef LF_HAVE_UTF8PROC
utf8proc_category_t cat(char32_t c) {
  return utf8proc_category(static_cast<utf8proc_int32_t>(c));
}
char32_t simple_lower(char32_t c) {
  return static_cast<char32_t>(utf8proc_tolower(static_cast<utf8proc_int32_t>(c)));
}
char32_t simple_upper(char32_t c) {
  return static_cast<char32_t>(utf8proc_toupper(static_cast<utf8proc_int32_t>(c)));
}
#else
char32_t simple_lower(char32_t c) { return (c >= 'A' && c <= 'Z') ? c + 32 : c; }
char32_t simple_upper(char32_t c) { return (c >= 'a' && c <= 'z') ? c - 32 : c; }
#endif

// Unicode "Cased": has a case mapping or is Lu/Ll/Lt.
bool is_cased(char32_t c) {
#ifdef LF_HAVE_UTF8PROC
  const auto k = cat(c);
  if (k == UTF8PROC_CATEGORY_LU || k == UTF8PROC_CATEGORY_LL || k == UTF8PROC_CATEGORY_LT) return true;
#endif
  return simple_lower(c) != c || simple_upper(c) != c;
}

// Unicode "Case_Ignorable": Mn Me Cf Lm Sk, or Word_Break MidLetter/MidNumLet/Single_Quote.
bool is_case_ignorable(char32_t c) {
  switch (c) {
    case 0x27: case 0x2E: case 0x3A: case 0x5E: case 0x60: case 0xA8: case 0xAD: case 0xAF:
    case 0xB4: case 0xB7: case 0xB8: case 0x387: case 0x5F4: case 0x2018: case 0x2019:
    case 0x2024: case 0x2027: case 0xFE13: case 0xFE52: case 0xFE55: case 0xFF07: case 0xFF0E:
    case 0xFF1A:
      return true;
    default:
      break;
  }
#ifdef LF_HAVE_UTF8PROC
  const auto k = cat(c);
  return k == UTF8PROC_CATEGORY_MN || k == UTF8PROC_CATEGORY_ME || k == UTF8PROC_CATEGORY_CF ||
         k == UTF8PROC_CATEGORY_LM || k == UTF8PROC_CATEGORY_SK;
#else
  return false;
#endif
}

}  // namespace

U32 utf8_to_u32(const std::string& s, const std::string& what) {
  U32 out;
  out.reserve(s.size());
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char b = p[i];
    char32_t c = 0;
    size_t len = 0;
    char32_t min = 0;
    if (b < 0x80) {
      c = b; len = 1;
    } else if (b >= 0xC2 && b <= 0xDF) {
      c = b & 0x1F; len = 2; min = 0x80;
    } else if (b >= 0xE0 && b <= 0xEF) {
      c = b & 0x0F; len = 3; min = 0x800;
    } else if (b >= 0xF0 && b <= 0xF4) {
      c = b & 0x07; len = 4; min = 0x10000;
    }
    bool ok = len > 0 && i + len <= n;
    for (size_t k = 1; ok && k < len; ++k) {
      ok = is_cont(p[i + k]);
      c = (c << 6) | (p[i + k] & 0x3F);
    }
    ok = ok && c >= min && c <= kMaxCodePoint;
    LF_CHECK(ok, "{}: invalid UTF-8 at byte {} (0x{:02X}); expected UTF-8 text", what, i, b);
    out.push_back(c);
    i += len;
  }
  return out;
}

void append_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out.push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (c >> 6)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else if (c < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (c >> 12)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (c >> 18)));
    out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

std::string u32_to_utf8(const U32& s) {
  std::string out;
  out.reserve(s.size());
  for (char32_t c : s) append_utf8(out, c);
  return out;
}

bool have_unicode_tables() {
#ifdef LF_HAVE_UTF8PROC
  return true;
#else
  return false;
#endif
}

bool is_letter(char32_t c) {
#ifdef LF_HAVE_UTF8PROC
  const auto k = cat(c);
  return k == UTF8PROC_CATEGORY_LU || k == UTF8PROC_CATEGORY_LL || k == UTF8PROC_CATEGORY_LT ||
         k == UTF8PROC_CATEGORY_LM || k == UTF8PROC_CATEGORY_LO;
#else
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
#endif
}

bool is_number(char32_t c) {
#ifdef LF_HAVE_UTF8PROC
  const auto k = cat(c);
  return k == UTF8PROC_CATEGORY_ND || k == UTF8PROC_CATEGORY_NL || k == UTF8PROC_CATEGORY_NO;
#else
  return c >= '0' && c <= '9';
#endif
}

bool is_decimal(char32_t c) {
#ifdef LF_HAVE_UTF8PROC
  return cat(c) == UTF8PROC_CATEGORY_ND;
#else
  return c >= '0' && c <= '9';
#endif
}

bool is_white_space(char32_t c) {
  return (c >= 0x09 && c <= 0x0D) || c == 0x20 || c == 0x85 || c == 0xA0 || c == 0x1680 ||
         (c >= 0x2000 && c <= 0x200A) || c == 0x2028 || c == 0x2029 || c == 0x202F ||
         c == 0x205F || c == 0x3000;
}

bool is_py_space(char32_t c) { return is_white_space(c) || (c >= 0x1C && c <= 0x1F); }

bool is_py_word(char32_t c) { return c == '_' || is_letter(c) || is_number(c); }

U32 py_lower(const U32& s) {
  U32 out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    const char32_t c = s[i];
    if (c == kCapitalIDot) {
      out.push_back('i');
      out.push_back(kCombiningDotAbove);
    } else if (c == kCapitalSigma) {
      // Final_Sigma: cased (case-ignorable)* SIGMA !((case-ignorable)* cased), as CPython.
      size_t j = i;
      while (j > 0 && is_case_ignorable(s[j - 1])) --j;
      bool final_sigma = j > 0 && is_cased(s[j - 1]);
      if (final_sigma) {
        size_t k = i + 1;
        while (k < s.size() && is_case_ignorable(s[k])) ++k;
        final_sigma = k == s.size() || !is_cased(s[k]);
      }
      out.push_back(final_sigma ? kFinalSigma : kSmallSigma);
    } else {
      out.push_back(simple_lower(c));
    }
  }
  return out;
}

U32 nfc(const U32& s) {
#ifdef LF_HAVE_UTF8PROC
  bool ascii = true;
  for (char32_t c : s) ascii = ascii && c < 0x80;
  if (ascii) return s;
  const std::string utf8 = u32_to_utf8(s);
  utf8proc_uint8_t* res = nullptr;
  const utf8proc_ssize_t len =
      utf8proc_map(reinterpret_cast<const utf8proc_uint8_t*>(utf8.data()),
                   static_cast<utf8proc_ssize_t>(utf8.size()), &res,
                   static_cast<utf8proc_option_t>(UTF8PROC_STABLE | UTF8PROC_COMPOSE));
  LF_INTERNAL_ASSERT(len >= 0 && res != nullptr, "utf8proc NFC failed: {}", utf8proc_errmsg(len));
  const std::string norm(reinterpret_cast<const char*>(res), static_cast<size_t>(len));
  std::free(res);
  return utf8_to_u32(norm, "NFC output");
#else
  return s;
#endif
}

}  // namespace lf::text
