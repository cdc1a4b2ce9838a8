// lf/text/ftfy_badness.cpp — ftfy 6.3.1's mojibake heuristic (badness.is_bad). ftfy groups the
// ~400 characters that occur in UTF-8 mojibake into categories and flags unlikely neighbours
// (e.g. an accented capital followed by a currency sign). Here each rule is a fixed-length
// sequence of character sets tried at every position; the category members are ftfy's data.
#include "lf/text/ftfy_fix.h"

#include <unordered_map>
#include <vector>

namespace lf::text {
namespace {

enum Cat : uint32_t {
  COMMON = 1u << 0, C1 = 1u << 1, BAD = 1u << 2, LAW = 1u << 3, CUR = 1u << 4, START = 1u << 5,
  END = 1u << 6, NUM = 1u << 7, KAO = 1u << 8, UPA = 1u << 9, LOA = 1u << 10, UPC = 1u << 11,
  LOC = 1u << 12, BOX = 1u << 13,
};
// Extra element kinds (bits above the categories).
enum Kind : uint32_t {
  ASCII_LETTER = 1u << 20, ASCII_LOWER = 1u << 21, SPACE = 1u << 22, WORD = 1u << 23,
  ANY = 1u << 24, NOT_ASCII_LETTER = 1u << 25,
};

struct Range {
  char32_t lo, hi;
};
struct CatDef {
  uint32_t cat;
  std::vector<Range> ranges;
};

// ftfy 6.3.1 MOJIBAKE_CATEGORIES as code-point ranges.
const std::vector<CatDef>& categories() {
  static const std::vector<CatDef> defs = {
      {COMMON, {{0xA0, 0xA0}, {0xAD, 0xAD}, {0xB7, 0xB7}, {0xB4, 0xB4}, {0x2013, 0x2015},
                {0x2026, 0x2026}, {0x2019, 0x2019}}},
      {C1, {{0x80, 0x9F}}},
      {BAD, {{0xA6, 0xA6}, {0xA4, 0xA4}, {0xA8, 0xA8}, {0xAC, 0xAC}, {0xAF, 0xAF}, {0xB8, 0xB8},
             {0x192, 0x192}, {0x2C6, 0x2C7}, {0x2D8, 0x2D8}, {0x2DB, 0x2DC}, {0x2020, 0x2021},
             {0x2030, 0x2030}, {0x2310, 0x2310}, {0x25CA, 0x25CA}, {0xFFFD, 0xFFFD},
             {0xAA, 0xAA}, {0xBA, 0xBA}}},
      {LAW, {{0xB6, 0xB6}, {0xA7, 0xA7}}},
      {CUR, {{0xA2, 0xA3}, {0xA5, 0xA5}, {0x20A7, 0x20A7}, {0x20AC, 0x20AC}}},
      {START, {{0xA1, 0xA1}, {0xAB, 0xAB}, {0xBF, 0xBF}, {0xA9, 0xA9}, {0x384, 0x385},
               {0x2018, 0x2018}, {0x201A, 0x201A}, {0x201C, 0x201C}, {0x201E, 0x201E},
               {0x2022, 0x2022}, {0x2039, 0x2039}, {0xF8FF, 0xF8FF}}},
      {END, {{0xAE, 0xAE}, {0xBB, 0xBB}, {0x2DD, 0x2DD}, {0x201D, 0x201D}, {0x203A, 0x203A},
             {0x2122, 0x2122}}},
      {NUM, {{0xB2, 0xB3}, {0xB9, 0xB9}, {0xB1, 0xB1}, {0xBC, 0xBE}, {0xD7, 0xD7}, {0xB5, 0xB5},
             {0xF7, 0xF7}, {0x2044, 0x2044}, {0x2202, 0x2202}, {0x2206, 0x2206}, {0x220F, 0x220F},
             {0x2211, 0x2211}, {0x221A, 0x221A}, {0x221E, 0x221E}, {0x2229, 0x2229},
             {0x222B, 0x222B}, {0x2248, 0x2248}, {0x2260, 0x2261}, {0x2264, 0x2265},
             {0x2116, 0x2116}}},
      {KAO, {{0xD2, 0xD6}, {0xD9, 0xDC}, {0xF2, 0xF6}, {0xF8, 0xFC}, {0x150, 0x150},
             {0x14C, 0x14C}, {0x16A, 0x16A}, {0x172, 0x172}, {0xB0, 0xB0}}},
      {UPA, {{0xC0, 0xD1}, {0xD8, 0xD8}, {0xDC, 0xDD}, {0x100, 0x100}, {0x102, 0x102},
             {0x104, 0x104}, {0x106, 0x106}, {0x10C, 0x10C}, {0x10E, 0x10E}, {0x110, 0x110},
             {0x112, 0x112}, {0x116, 0x116}, {0x118, 0x118}, {0x11A, 0x11A}, {0x11E, 0x11E},
             {0x122, 0x122}, {0x12A, 0x12A}, {0x130, 0x130}, {0x136, 0x136}, {0x139, 0x139},
             {0x13B, 0x13B}, {0x13D, 0x13D}, {0x141, 0x141}, {0x143, 0x143}, {0x145, 0x145},
             {0x147, 0x147}, {0x152, 0x152}, {0x158, 0x158}, {0x15A, 0x15A}, {0x15E, 0x15E},
             {0x160, 0x160}, {0x162, 0x162}, {0x164, 0x164}, {0x16E, 0x16E}, {0x170, 0x170},
             {0x178, 0x179}, {0x17B, 0x17B}, {0x17D, 0x17D}, {0x490, 0x490}}},
      {LOA, {{0xDF, 0xF1}, {0xFC, 0xFC}, {0x101, 0x101}, {0x103, 0x103}, {0x105, 0x105},
             {0x107, 0x107}, {0x10D, 0x10D}, {0x10F, 0x10F}, {0x111, 0x111}, {0x113, 0x113},
             {0x117, 0x117}, {0x119, 0x119}, {0x11B, 0x11B}, {0x11F, 0x11F}, {0x123, 0x123},
             {0x12B, 0x12B}, {0x12F, 0x12F}, {0x137, 0x137}, {0x13A, 0x13A}, {0x13C, 0x13C},
             {0x13E, 0x13E}, {0x142, 0x142}, {0x153, 0x153}, {0x155, 0x155}, {0x15B, 0x15B},
             {0x15F, 0x15F}, {0x161, 0x161}, {0x165, 0x165}, {0x17A, 0x17A}, {0x17C, 0x17C},
             {0x17E, 0x17E}, {0x491, 0x491}, {0xFB01, 0xFB02}}},
      {UPC, {{0xDE, 0xDE}, {0x391, 0x3A9}, {0x386, 0x386}, {0x388, 0x38A}, {0x38C, 0x38C},
             {0x38E, 0x38F}, {0x3AA, 0x3AB}, {0x401, 0x42F}}},
      {LOC, {{0x3B1, 0x3C9}, {0x3AC, 0x3B0}, {0x430, 0x45F}}},
      {BOX, {{0x2502, 0x2502}, {0x250C, 0x250C}, {0x2510, 0x2510}, {0x2518, 0x2518},
             {0x251C, 0x251C}, {0x2524, 0x2524}, {0x252C, 0x252C}, {0x253C, 0x253C},
             {0x2550, 0x256C}, {0x2580, 0x2580}, {0x2584, 0x2584}, {0x2588, 0x2588},
             {0x258C, 0x258C}, {0x2590, 0x2593}}},
  };
  return defs;
}

uint32_t cats_of(char32_t c) {
  static const std::unordered_map<char32_t, uint32_t> table = [] {
    std::unordered_map<char32_t, uint32_t> t;
    for (const auto& d : categories())
      for (const auto& r : d.ranges)
        for (char32_t x = r.lo; x <= r.hi; ++x) t[x] |= d.cat;
    return t;
  }();
  const auto it = table.find(c);
  return it == table.end() ? 0 : it->second;
}

struct Elem {
  uint32_t mask;      // categories and kinds
  std::u32string extra;  // literal members
  bool matches(char32_t c) const {
    if ((mask & 0xFFFFF) && (cats_of(c) & mask)) return true;
    if (extra.find(c) != std::u32string::npos) return true;
    const bool ascii_letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
    if ((mask & ASCII_LETTER) && ascii_letter) return true;
    if ((mask & ASCII_LOWER) && c >= 'a' && c <= 'z') return true;
    if ((mask & SPACE) && is_py_space(c)) return true;
    if ((mask & WORD) && is_py_word(c)) return true;
    if ((mask & ANY) && c != '\n') return true;
    if ((mask & NOT_ASCII_LETTER) && !ascii_letter) return true;
    return false;
  }
};
struct Rule {
  std::vector<Elem> seq;
  bool anchored = false;  // only at the start of the text (^)
};

Elem E(uint32_t mask, std::u32string extra = U"") { return Elem{mask, std::move(extra)}; }
Elem L(std::u32string chars) { return Elem{0, std::move(chars)}; }

// BADNESS_RE of ftfy 6.3.1, alternative by alternative.
const std::vector<Rule>& rules() {
  static const std::vector<Rule> r = [] {
    const uint32_t ALLP = LOA | UPA | BOX | START | END | CUR | NUM | LAW;
    const std::u32string arabic_next = U"\u0178\u0160\u00ae\u00b0\u00b5\u00bb";
    std::vector<Rule> v = {
        {{E(C1)}},
        {{E(BAD | ALLP), E(BAD)}},
        {{E(ASCII_LETTER), E(LOC | UPC), E(BAD)}},
        {{E(BAD), E(ALLP)}},
        {{E(LOA | LOC | BOX | END | CUR | NUM), E(UPA)}},
        {{E(BOX | END | CUR | NUM), E(LOA)}},
        {{E(LOA | BOX | END), E(CUR)}},
        {{E(SPACE), E(UPA), E(CUR)}},
        {{E(UPA | BOX), E(NUM | LAW)}},
        {{E(LOA | UPA | BOX | CUR | END), E(START), E(NUM)}},
        {{E(LOA | UPA | CUR | NUM | BOX | LAW), E(END), E(START)}},
        {{E(CUR | NUM | BOX), E(START)}},
        {{E(ASCII_LOWER), E(UPA), E(START | CUR)}},
        {{E(BOX), E(KAO)}},
        {{E(LOA | UPA | CUR | NUM | START | END | LAW), E(BOX)}},
        {{E(BOX), E(END)}},
        {{E(LOA | UPA), E(START | END), E(WORD)}},
        {{L(U"\u0152\u0153"), E(NOT_ASCII_LETTER)}},
        {{E(UPA), L(U"\u00b0")}},
        {{L(U"\u00c2\u00c3\u00ce\u00d0"),
          E(START | END, U"\u20ac\u0153\u0160\u0161\u00a2\u00a3\u0178\u017e\u00a0\u00ad\u00ae"
                         U"\u00a9\u00b0\u00b7\u00bb\u2013\u2014\u00b4")}},
        {{L(U"\u00d7"), L(U"\u00b2\u00b3")}},
        {{L(U"\u00d8\u00d9"), E(COMMON | CUR | BAD | NUM | START, arabic_next), L(U"\u00d8\u00d9"),
          E(COMMON | CUR | BAD | NUM | START, arabic_next)}},
        {{L(U"\u00e0"), L(U"\u00b2\u00b5\u00b9\u00bc\u00bd\u00be")}},
        {{L(U"\u221a"), L(U"\u00b1\u2202\u2020\u2260\u00ae\u2122\u00b4\u2264\u2265\u00a5\u00b5\u00f8")}},
        {{L(U"\u2248"), L(U"\u00b0\u00a2")}},
        {{L(U"\u201a"), L(U"\u00c4"),
          L(U"\u00ec\u00ee\u00ef\u00f2\u00f4\u00fa\u00f9\u00fb\u2020\u00b0\u00a2\u03c0")}},
        {{L(U"\u201a"), L(U"\u00e2\u00f3"), L(U"\u00e0\u00e4\u00b0\u00ea")}},
        {{L(U"\u0432"), L(U"\u0402")}},
        {{L(U"\u0412\u0413\u0420\u0421"), E(C1 | BAD | START | END | CUR, U"\u00b0\u00b5"),
          L(U"\u0412\u0413\u0420\u0421")}},
        {{L(U"\u0413"), L(U"\u045e"), L(U"\u0412"), L(U"\u0402"), L(U"\u0412"), E(ANY),
          E(ASCII_LETTER, U" ")}},
        {{L(U"\u00c3"), L(U"\u00a0\u00a1")}},
        {{E(ASCII_LOWER), L(U"\u00c3\u00c2"), L(U" ")}},
        {{E(ASCII_LOWER), E(SPACE), L(U"\u00c3\u00c2"), L(U" ")}},
        {{L(U"\u00c3\u00c2"), L(U" ")}, true},
        {{E(ASCII_LOWER | END, U".,?!"), L(U"\u00c2"), E(START | END, U" ")}},
        {{L(U"\u03b2"), L(U"\u20ac"), L(U"\u2122\u00a0\u0386\u00ad\u00ae\u00b0")}},
        {{L(U"\u0392\u0393\u039e\u039f"), E(C1 | BAD | START | END | CUR, U"\u00b0"),
          L(U"\u0392\u0393\u039e\u039f")}},
        {{L(U"\u0101"), L(U"\u20ac")}},
    };
    return v;
  }();
  return r;
}

}  // namespace

bool ftfy_is_bad(const U32& text) {
  const size_t n = text.size();
  for (size_t i = 0; i < n; ++i) {
    for (const Rule& rule : rules()) {
      if (rule.anchored && i != 0) continue;
      if (i + rule.seq.size() > n) continue;
      bool ok = true;
      for (size_t k = 0; ok && k < rule.seq.size(); ++k) ok = rule.seq[k].matches(text[i + k]);
      if (ok) return true;
    }
  }
  return false;
}

}  // namespace lf::text
