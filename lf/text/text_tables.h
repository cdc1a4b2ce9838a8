// lf/text/text_tables.h — generated character data used by the text cleaner (see text_tables.cpp
// and tools/gen_text_tables.py): HTML5 entities, html.unescape's numeric fix-ups, code pages,
// the full-width map. Plain data; the rules that use it live in html_unescape.cpp / ftfy_fix.cpp.
#pragma once

namespace lf::text::tables {

/// One single-byte code page: what bytes 0x80..0xFF decode to (0 = undefined byte).
struct CodePage {
  const char* name;
  char32_t high[128];
};

extern const char* const kHtml5Entities;    ///< "name=HEX[+HEX] ..." (names keep a trailing ';')
extern const char* const kUpperEntities;    ///< "NAME;=HEX[+HEX] ..." upper-cased variants
extern const char* const kInvalidCharrefs;  ///< "NUM=HEX ..." numeric refs remapped (cp1252 etc.)
extern const char32_t kInvalidCodepoints[];  ///< numeric refs that decode to nothing
extern const int kNumInvalidCodepoints;
extern const CodePage kCodePages[];  ///< windows-1252, -1251, -1250, -1253, -1254, -1257, iso-8859-2, mac-roman, cp437
extern const int kNumCodePages;
extern const char* const kWidthMap;  ///< "HEX=HEX[+HEX] ..." NFKC of U+FF01..U+FFEF

}  // namespace lf::text::tables
