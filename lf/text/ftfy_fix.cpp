// lf/text/ftfy_fix.cpp — ftfy 6.3.1 fix_text() pipeline and fix_encoding (see ftfy_fix.h).
#include "lf/text/ftfy_fix.h"

#include "lf/core/error.h"
#include "lf/text/html_unescape.h"
#include "lf/text/text_tables.h"
#include "lf/text/unicode.h"

#include <array>
#include <bitset>
#include <cstdlib>
#include <optional>
#include <unordered_map>
#include <vector>

namespace lf::text {
namespace {

using Bytes = std::string;
constexpr unsigned char kSubstitute = 0x1A;  // sloppy codecs encode U+FFFD as byte 0x1A
constexpr size_t kMaxDecodeLength = 1000000;  // ftfy's max_decode_length

// ---- single-byte codecs ------------------------------------------------------------------
struct Codec {
  std::string name;
  bool sloppy = false;
  std::array<char32_t, 256> dec{};
  std::unordered_map<char32_t, unsigned char> enc;
};

Codec make_codec(const std::string& name, const tables::CodePage* page, bool sloppy) {
  Codec c;
  c.name = name;
  c.sloppy = sloppy;
  for (int b = 0; b < 256; ++b) {
    char32_t v = static_cast<char32_t>(b);
    if (b >= 0x80 && page != nullptr && page->high[b - 0x80] != 0) v = page->high[b - 0x80];
    c.dec[b] = v;
  }
  if (sloppy) c.dec[kSubstitute] = kReplacement;
  for (int b = 255; b >= 0; --b) c.enc[c.dec[b]] = static_cast<unsigned char>(b);
  return c;
}

// ftfy's CHARMAP_ENCODINGS, in the order they are tried.
const std::vector<Codec>& codecs() {
  static const std::vector<Codec> v = [] {
    const auto* p = tables::kCodePages;  // 1252, 1251, 1250, 1253, 1254, 1257, 8859-2, macroman, cp437
    return std::vector<Codec>{
        make_codec("latin-1", nullptr, false),         make_codec("sloppy-windows-1252", &p[0], true),
        make_codec("sloppy-windows-1251", &p[1], true), make_codec("sloppy-windows-1250", &p[2], true),
        make_codec("sloppy-windows-1253", &p[3], true), make_codec("sloppy-windows-1254", &p[4], true),
        make_codec("sloppy-windows-1257", &p[5], true), make_codec("iso-8859-2", &p[6], false),
        make_codec("macroman", &p[7], false),          make_codec("cp437", &p[8], false)};
  }();
  return v;
}

std::optional<Bytes> encode(const Codec& c, const U32& text) {
  Bytes out;
  out.reserve(text.size());
  for (char32_t ch : text) {
    const auto it = c.enc.find(ch);
    if (it == c.enc.end()) return std::nullopt;
    out.push_back(static_cast<char>(it->second));
  }
  return out;
}

// ---- byte patterns (fixed-length sequences of byte classes) -------------------------------
using ByteClass = std::bitset<256>;
ByteClass bc(std::initializer_list<std::pair<int, int>> ranges) {
  ByteClass b;
  for (const auto& [lo, hi] : ranges)
    for (int x = lo; x <= hi; ++x) b.set(static_cast<size_t>(x));
  return b;
}
using BytePattern = std::vector<ByteClass>;

// Length of the first pattern matching at `i`, or 0.
size_t match_at(const std::vector<BytePattern>& pats, const Bytes& s, size_t i) {
  for (const auto& p : pats) {
    if (i + p.size() > s.size()) continue;
    bool ok = true;
    for (size_t k = 0; ok && k < p.size(); ++k) ok = p[k].test(static_cast<unsigned char>(s[i + k]));
    if (ok) return p.size();
  }
  return 0;
}

// UTF-8 that would be valid if a 0xA0 had not been turned into a space (ALTERED_UTF8_RE).
const std::vector<BytePattern>& altered_utf8() {
  static const std::vector<BytePattern> v = [] {
    const ByteClass sp = bc({{0x20, 0x20}});
    const ByteClass cont_no_a0 = bc({{0x80, 0x84}, {0x86, 0x9F}, {0xA1, 0xBF}});
    const ByteClass cont = bc({{0x80, 0xBF}});
    const ByteClass f0 = bc({{0xF0, 0xF0}});
    return std::vector<BytePattern>{
        {bc({{0xC2, 0xC3}, {0xC5, 0xC5}, {0xCE, 0xCE}, {0xD0, 0xD0}, {0xD9, 0xD9}}), sp},
        {bc({{0xE2, 0xE3}}), sp, cont_no_a0},
        {bc({{0xE0, 0xE3}}), cont_no_a0, sp},
        {f0, sp, cont, cont},
        {f0, cont, sp, cont},
        {f0, cont, cont, sp}};
  }();
  return v;
}

// UTF-8 sequences whose lost bytes a sloppy codec wrote as 0x1A (LOSSY_UTF8_RE).
const std::vector<BytePattern>& lossy_utf8() {
  static const std::vector<BytePattern> v = [] {
    const ByteClass sub = bc({{0x1A, 0x1A}});
    const ByteClass subq = bc({{0x1A, 0x1A}, {'?', '?'}});
    const ByteClass subc = bc({{0x1A, 0x1A}, {0x80, 0xBF}});
    const ByteClass subqc = bc({{0x1A, 0x1A}, {'?', '?'}, {0x80, 0xBF}});
    const ByteClass ed = bc({{0xED, 0xED}});
    const ByteClass hi = bc({{0xA0, 0xAF}});
    const ByteClass lo = bc({{0xB0, 0xBF}});
    const ByteClass e = bc({{0xE0, 0xEF}});
    const ByteClass f = bc({{0xF0, 0xF4}});
    return std::vector<BytePattern>{
        {bc({{0xC2, 0xDF}}), sub},  {bc({{0xC2, 0xC3}}), bc({{'?', '?'}})},
        {ed, hi, subq, ed, lo, subqc}, {ed, hi, subqc, ed, lo, subq},
        {e, subq, subc},            {e, subc, subq},
        {f, subq, subc, subc},      {f, subc, subq, subc},
        {f, subc, subc, subq},      {sub}};
  }();
  return v;
}

// ftfy.fixes.restore_byte_a0.
Bytes restore_byte_a0(const Bytes& in) {
  Bytes s;
  for (size_t i = 0; i < in.size(); ++i) {  // A_GRAVE_WORD_RE: "\xc3 " not before " ", "quele", ...
    if (static_cast<unsigned char>(in[i]) == 0xC3 && i + 1 < in.size() && in[i + 1] == ' ') {
      const std::string rest = in.substr(i + 2, 5);
      const bool keep = rest.rfind(" ", 0) == 0 || rest.rfind("quele", 0) == 0 ||
                        rest.rfind("quela", 0) == 0 || rest.rfind("quilo", 0) == 0 ||
                        rest.rfind("s ", 0) == 0;
      if (!keep) {
        s += "\xC3\xA0 ";
        ++i;
        continue;
      }
    }
    s.push_back(in[i]);
  }
  Bytes out;
  for (size_t i = 0; i < s.size();) {
    const size_t len = match_at(altered_utf8(), s, i);
    if (len == 0) {
      out.push_back(s[i++]);
      continue;
    }
    for (size_t k = 0; k < len; ++k) out.push_back(s[i + k] == ' ' ? '\xA0' : s[i + k]);
    i += len;
  }
  return out;
}

// ftfy.fixes.replace_lossy_sequences.
Bytes replace_lossy_sequences(const Bytes& s) {
  Bytes out;
  for (size_t i = 0; i < s.size();) {
    const size_t len = match_at(lossy_utf8(), s, i);
    if (len == 0) {
      out.push_back(s[i++]);
    } else {
      out += "\xEF\xBF\xBD";
      i += len;
    }
  }
  return out;
}

// Python's strict UTF-8 decoder; with `variants`, ftfy's utf-8-variants (C0 80 = NUL, CESU-8).
std::optional<U32> decode_utf8(const Bytes& bytes, bool variants) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t n = bytes.size();
  U32 out;
  size_t i = 0;
  auto cont = [&](size_t k) { return k < n && (p[k] & 0xC0) == 0x80; };
  while (i < n) {
    const unsigned char b = p[i];
    if (variants && b == 0xC0 && i + 1 < n && p[i + 1] == 0x80) {
      out.push_back(0);
      i += 2;
      continue;
    }
    if (variants && b == 0xED && i + 5 < n && p[i + 1] >= 0xA0 && p[i + 1] <= 0xAF && cont(i + 2) &&
        p[i + 3] == 0xED && p[i + 4] >= 0xB0 && p[i + 4] <= 0xBF && cont(i + 5)) {
      out.push_back(0x10000 + (static_cast<char32_t>(p[i + 1] & 0x0F) << 16) +
                    (static_cast<char32_t>(p[i + 2] & 0x3F) << 10) +
                    (static_cast<char32_t>(p[i + 4] & 0x0F) << 6) + (p[i + 5] & 0x3F));
      i += 6;
      continue;
    }
    char32_t c = 0;
    size_t len = 0;
    char32_t min = 0;
    if (b < 0x80) c = b, len = 1;
    else if (b >= 0xC2 && b <= 0xDF) c = b & 0x1F, len = 2, min = 0x80;
    else if (b >= 0xE0 && b <= 0xEF) c = b & 0x0F, len = 3, min = 0x800;
    else if (b >= 0xF0 && b <= 0xF4) c = b & 0x07, len = 4, min = 0x10000;
    else return std::nullopt;
    for (size_t k = 1; k < len; ++k) {
      if (!cont(i + k)) return std::nullopt;
      c = (c << 6) | (p[i + k] & 0x3F);
    }
    if (c < min || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return std::nullopt;
    out.push_back(c);
    i += len;
  }
  return out;
}

bool is_c1(char32_t c) { return c >= 0x80 && c <= 0x9F; }

U32 fix_c1_controls(const U32& s) {
  const Codec& cp1252 = codecs()[1];
  U32 out = s;
  for (char32_t& c : out)
    if (is_c1(c)) c = cp1252.dec[c];
  return out;
}

// One round of ftfy's _fix_encoding_one_step_and_explain.
U32 fix_encoding_one_step(const U32& text) {
  if (text.empty()) return text;
  bool ascii = true;
  for (char32_t c : text) ascii = ascii && c < 0x80;
  if (ascii || !ftfy_is_bad(text)) return text;
  bool latin1_possible = false;
  for (const Codec& codec : codecs()) {
    std::optional<Bytes> bytes = encode(codec, text);
    if (!bytes) continue;
    if (codec.name == "latin-1") latin1_possible = true;
    if (codec.name != "macroman") {
      bool altered = false;
      for (size_t i = 0; i < bytes->size() && !altered; ++i) altered = match_at(altered_utf8(), *bytes, i) > 0;
      if (altered) *bytes = restore_byte_a0(*bytes);
    }
    if (codec.sloppy) *bytes = replace_lossy_sequences(*bytes);
    const bool variants = bytes->find('\xED') != Bytes::npos || bytes->find('\xC0') != Bytes::npos;
    if (auto fixed = decode_utf8(*bytes, variants)) return *fixed;
  }
  // (decode_inconsistent_utf8 is not implemented.)
  if (latin1_possible) {  // latin-1 text meant as strict windows-1252 (C1 controls -> symbols)
    const auto* page = &tables::kCodePages[0];
    U32 fixed = text;
    bool ok = true;
    for (char32_t& c : fixed) {
      if (c >= 0x80 && c <= 0xFF) {
        ok = ok && page->high[c - 0x80] != 0;
        c = page->high[c - 0x80];
      }
    }
    if (ok && fixed != text) return fixed;
  }
  for (char32_t c : text)
    if (is_c1(c)) return fix_c1_controls(text);
  return text;
}

// ---- the character-level fixers ------------------------------------------------------------
U32 fix_latin_ligatures(const U32& s) {
  static const std::unordered_map<char32_t, U32> lig = {
      {0x132, U"IJ"}, {0x133, U"ij"}, {0x149, U"\u02bcn"}, {0x1F1, U"DZ"}, {0x1F2, U"Dz"},
      {0x1F3, U"dz"}, {0x1C4, U"D\u017d"}, {0x1C5, U"D\u017e"}, {0x1C6, U"d\u017e"},
      {0x1C7, U"LJ"}, {0x1C8, U"Lj"}, {0x1C9, U"lj"}, {0x1CA, U"NJ"}, {0x1CB, U"Nj"},
      {0x1CC, U"nj"}, {0xFB00, U"ff"}, {0xFB01, U"fi"}, {0xFB02, U"fl"}, {0xFB03, U"ffi"},
      {0xFB04, U"ffl"}, {0xFB05, U"\u017ft"}, {0xFB06, U"st"}};
  U32 out;
  for (char32_t c : s) {
    const auto it = lig.find(c);
    if (it == lig.end()) out.push_back(c);
    else out += it->second;
  }
  return out;
}

U32 fix_character_width(const U32& s) {
  static const std::unordered_map<char32_t, U32> width = [] {
    std::unordered_map<char32_t, U32> m;
    const std::string data(tables::kWidthMap);
    size_t i = 0;
    while (i < data.size()) {
      size_t end = data.find(' ', i);
      if (end == std::string::npos) end = data.size();
      const std::string item = data.substr(i, end - i);
      const size_t eq = item.find('=');
      if (eq != std::string::npos) {
        U32 v;
        for (size_t p = eq + 1; p < item.size();) {
          size_t q = item.find('+', p);
          if (q == std::string::npos) q = item.size();
          v.push_back(static_cast<char32_t>(std::strtoul(item.substr(p, q - p).c_str(), nullptr, 16)));
          p = q + 1;
        }
        m[static_cast<char32_t>(std::strtoul(item.substr(0, eq).c_str(), nullptr, 16))] = v;
      }
      i = end + 1;
    }
    m[0x3000] = U32(1, U' ');  // ideographic space
    return m;
  }();
  U32 out;
  for (char32_t c : s) {
    const auto it = (c >= 0x3000) ? width.find(c) : width.end();
    if (it == width.end()) out.push_back(c);
    else out += it->second;
  }
  return out;
}

U32 uncurl_quotes(const U32& s) {
  U32 out = s;
  for (char32_t& c : out) {
    if (c == 0x2BC || (c >= 0x2018 && c <= 0x201B)) c = '\'';
    else if (c >= 0x201C && c <= 0x201F) c = '"';
  }
  return out;
}

U32 fix_line_breaks(const U32& s) {
  U32 out;
  for (size_t i = 0; i < s.size(); ++i) {
    const char32_t c = s[i];
    if (c == '\r' && i + 1 < s.size() && s[i + 1] == '\n') continue;  // CRLF -> LF
    out.push_back((c == '\r' || c == 0x2028 || c == 0x2029 || c == 0x85) ? U'\n' : c);
  }
  return out;
}

bool is_surrogate(char32_t c) { return c >= 0xD800 && c <= 0xDFFF; }

U32 fix_surrogates(const U32& s) {
  U32 out;
  for (size_t i = 0; i < s.size(); ++i) {
    const char32_t c = s[i];
    if (c >= 0xD800 && c <= 0xDBFF && i + 1 < s.size() && s[i + 1] >= 0xDC00 && s[i + 1] <= 0xDFFF) {
      out.push_back(0x10000 + (c - 0xD800) * 0x400 + (s[i + 1] - 0xDC00));
      ++i;
    } else {
      out.push_back(is_surrogate(c) ? kReplacement : c);
    }
  }
  return out;
}

U32 remove_terminal_escapes(const U32& s) {  // ESC '[' (digit | ';')* letter
  U32 out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == 0x1B && i + 1 < s.size() && s[i + 1] == '[') {
      size_t j = i + 2;
      while (j < s.size() && (is_decimal(s[j]) || s[j] == ';')) ++j;
      if (j < s.size() && ((s[j] >= 'a' && s[j] <= 'z') || (s[j] >= 'A' && s[j] <= 'Z'))) {
        i = j;
        continue;
      }
    }
    out.push_back(s[i]);
  }
  return out;
}

bool is_removed_control(char32_t c) {
  return c <= 0x08 || c == 0x0B || (c >= 0x0E && c <= 0x1F) || c == 0x7F ||
         (c >= 0x206A && c <= 0x206F) || c == 0xFEFF || (c >= 0xFFF9 && c <= 0xFFFC);
}

U32 remove_control_chars(const U32& s) {
  U32 out;
  for (char32_t c : s)
    if (!is_removed_control(c)) out.push_back(c);
  return out;
}

// ftfy.fix_and_explain on one segment (a line).
U32 fix_segment(U32 text, bool unescape_html) {
  if (unescape_html && text.find(U'<') != U32::npos) unescape_html = false;
  while (true) {
    const U32 orig = text;
    if (unescape_html) text = ftfy_unescape_html(text);
    text = ftfy_fix_encoding(text);
    text = fix_c1_controls(text);
    text = fix_latin_ligatures(text);
    text = fix_character_width(text);
    text = uncurl_quotes(text);
    text = fix_line_breaks(text);
    text = fix_surrogates(text);
    text = remove_terminal_escapes(text);
    text = remove_control_chars(text);
    text = nfc(text);
    if (text == orig) return text;
  }
}

}  // namespace

U32 ftfy_fix_encoding(const U32& text) {
  U32 cur = text;
  while (true) {
    U32 next = fix_encoding_one_step(cur);
    if (next == cur) return cur;
    cur = std::move(next);
  }
}

U32 ftfy_fix_text(const U32& text) {
  U32 out;
  bool unescape_html = true;  // "auto": switched off for good once a segment contains '<'
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t nl = text.find(U'\n', pos);
    size_t brk = nl == U32::npos ? text.size() : nl + 1;
    if (brk - pos > kMaxDecodeLength) brk = pos + kMaxDecodeLength;
    const U32 segment = text.substr(pos, brk - pos);
    if (unescape_html && segment.find(U'<') != U32::npos) unescape_html = false;
    out += fix_segment(segment, unescape_html);
    pos = brk;
  }
  return out;
}

}  // namespace lf::text
