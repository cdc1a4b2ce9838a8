// lf/data/prompts.cpp — label tables and caption templates (see prompts.h).
#include "lf/data/prompts.h"

#include <map>

#include "lf/core/error.h"

namespace lf::data {
namespace {

struct Phrase {
  std::string singular;  ///< "walks forward"
  std::string plural;    ///< "walk forward"
};

const std::map<std::string, Phrase>& contents() {
  static const std::map<std::string, Phrase> m = {
      {"walk", {"walks forward", "walk forward"}},
      {"run", {"runs forward", "run forward"}},
      {"dash", {"dashes forward", "dash forward"}},
      {"walk-back", {"walks backward", "walk backward"}},
      {"walk-left", {"walks to the left", "walk to the left"}},
      {"walk-right", {"walks to the right", "walk to the right"}},
      {"walk-turn-left", {"walks and turns left", "walk and turn left"}},
      {"walk-turn-right", {"walks and turns right", "walk and turn right"}},
      {"bow", {"bows", "bow"}},
      {"bye", {"waves goodbye", "wave goodbye"}},
      {"byebye", {"waves goodbye with both hands", "wave goodbye with both hands"}},
      {"guide", {"points the way with one hand", "point the way with one hand"}},
      {"respond", {"responds with a gesture", "respond with a gesture"}},
      {"call", {"calls someone over with a wave", "call someone over with a wave"}},
      {"punch", {"punches", "punch"}},
      {"kick", {"kicks", "kick"}},
      {"slash", {"slashes with a sword", "slash with a sword"}},
      {"dance-short", {"dances", "dance"}},
      {"dance-long", {"dances", "dance"}},
  };
  return m;
}

const std::map<std::string, std::string>& styles() {
  static const std::map<std::string, std::string> m = {
      {"normal", ""},
      {"happy", "happily"},
      {"sad", "sadly"},
      {"angry", "angrily"},
      {"proud", "proudly"},
      {"not-confident", "timidly"},
      {"masculinity", "in a masculine way"},
      {"masculine", "in a masculine way"},
      {"feminine", "in a feminine way"},
      {"childish", "like a child"},
      {"youthful", "like a young person"},
      {"old", "like an old person"},
      {"elderly", "like an old person"},
      {"tired", "wearily"},
      {"exhausted", "wearily"},
      {"active", "energetically"},
      {"musical", "theatrically"},
      {"giant", "with heavy steps"},
      {"chimpira", "like a thug"},
  };
  return m;
}

const Phrase& content_phrase(const std::string& c) {
  auto it = contents().find(c);
  LF_CHECK(it != contents().end(), "prompt tables: unknown Bandai-Namco content '{}'", c);
  return it->second;
}

/// " adverb" or "" for the normal style.
std::string adverb(const std::string& style) {
  auto it = styles().find(style);
  LF_CHECK(it != styles().end(), "prompt tables: unknown Bandai-Namco style '{}'", style);
  return it->second.empty() ? "" : " " + it->second;
}

}  // namespace

const char* formation_name(Formation f) {
  switch (f) {
    case Formation::kSideBySide: return "side_by_side";
    case Formation::kFollowing: return "following";
    case Formation::kFacing: return "facing";
  }
  return "?";
}

std::string strip_dataset_prefix(const std::string& label) {
  const auto us = label.find('_');
  return label.rfind("dataset-", 0) == 0 && us != std::string::npos ? label.substr(us + 1) : label;
}

bool is_locomotion(const std::string& c) { return c.rfind("walk", 0) == 0 || c == "run" || c == "dash"; }
bool is_attack(const std::string& c) { return c == "punch" || c == "kick" || c == "slash"; }
bool is_known_content(const std::string& c) { return contents().count(c) > 0; }

std::vector<std::string> pair_captions(const std::string& c1, const std::string& s1, const std::string& c2,
                                       const std::string& s2, Formation f) {
  const auto& p1 = content_phrase(c1);
  const auto& p2 = content_phrase(c2);
  const auto a1 = adverb(s1), a2 = adverb(s2);
  const bool same = c1 == c2;
  switch (f) {
    case Formation::kSideBySide:
      return {"two people " + (same ? p1.plural : p1.plural + " together") + " side by side.",
              "a person " + p1.singular + a1 + " while another person " + p2.singular + a2 + " beside them.",
              "two people " + p1.plural + " together, next to each other."};
    case Formation::kFollowing:
      return {"one person " + p1.singular + a1 + " ahead and the other follows behind.",
              "two people " + p1.plural + " together, one leading the other.",
              "a person " + p1.singular + " while another person " + p2.singular + a2 + " a few steps behind."};
    case Formation::kFacing: {
      const std::string at = is_attack(c1) ? " at the other person" : "";
      return {"two people face each other; one person " + p1.singular + a1 + " and the other " + p2.singular + a2 + ".",
              "a person " + p1.singular + a1 + at + ", who " + p2.singular + ".",
              "standing face to face, one person " + p1.singular + " and the other " + p2.singular + a2 + "."};
    }
  }
  return {};
}

std::vector<std::string> sbu_captions(int64_t action) {
  switch (action) {
    case 1: return {"one person walks towards the other, who stands still.",
                    "a person approaches another person.", "someone walks up to a person standing in front of them."};
    case 2: return {"one person walks away from the other, who stands still.",
                    "a person turns away and departs from another person.", "someone leaves the person in front of them."};
    case 3: return {"one person kicks the other.", "a person kicks another person, who flinches.",
                    "someone steps forward and kicks the person in front of them."};
    case 4: return {"one person pushes the other away.", "a person pushes another person with both hands.",
                    "someone shoves the person in front of them."};
    case 5: return {"two people shake hands.", "two people greet each other with a handshake.",
                    "a person shakes hands with another person."};
    case 6: return {"two people hug each other.", "two people embrace.", "a person hugs another person."};
    case 7: return {"one person hands an object to the other.", "two people exchange an object.",
                    "a person gives something to another person, who takes it."};
    case 8: return {"one person punches the other.", "a person throws a punch at another person.",
                    "someone punches the person in front of them."};
    default: break;
  }
  LF_CHECK(false, "sbu_captions: got class {}, expected 1..8", action);
  return {};
}

bool sbu_has_contact(int64_t action) { return action >= 3 && action <= 8; }

}  // namespace lf::data
