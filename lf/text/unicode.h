// lf/text/unicode.h — code-point helpers for the CLIP text pipeline: UTF-8 <-> UTF-32, the
// character classes the tokenizer regex and Python's str methods use (\p{L}, \p{N}, \s,
// str.isspace, \w), Python's str.lower() and NFC. Backed by utf8proc when LF_HAVE_UTF8PROC is
// defined; otherwise an ASCII-only fallback (non-ASCII is neither letter, number nor space, NFC
// and lower() leave it unchanged) so the library still builds.
#pragma once

#include <string>

namespace lf::text {

using U32 = std::u32string;

constexpr char32_t kReplacement = 0xFFFD;    ///< U+FFFD REPLACEMENT CHARACTER
constexpr char32_t kMaxCodePoint = 0x10FFFF;  ///< the last Unicode code point

/// Decodes UTF-8. Encoded surrogates (ED A0..BF xx) are kept as surrogate code points (like
/// Python's surrogatepass) so fix_surrogates can repair them. Any other invalid byte sequence
/// throws lf::Error naming `what` and the byte offset.
U32 utf8_to_u32(const std::string& s, const std::string& what = "text");
/// Encodes UTF-8 (surrogate code points as 3-byte sequences).
std::string u32_to_utf8(const U32& s);
void append_utf8(std::string& out, char32_t c);

/// True when utf8proc backs the classes below (false: ASCII fallback).
bool have_unicode_tables();

bool is_letter(char32_t c);       ///< \p{L}: Lu Ll Lt Lm Lo
bool is_number(char32_t c);       ///< \p{N}: Nd Nl No
bool is_decimal(char32_t c);      ///< Nd (Python re's \d for str)
bool is_white_space(char32_t c);  ///< Unicode White_Space (the `regex` module's \s)
bool is_py_space(char32_t c);     ///< Python str.isspace() (White_Space plus U+001C..U+001F)
bool is_py_word(char32_t c);      ///< Python re's \w for str: letter, number or '_'

/// Python str.lower(): full lower-case mapping (U+0130 -> "i\u0307", final sigma in context).
U32 py_lower(const U32& s);
/// Unicode NFC (unicodedata.normalize("NFC", s)). Surrogates must have been removed.
U32 nfc(const U32& s);

}  // namespace lf::text
