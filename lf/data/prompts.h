// lf/data/prompts.h — text prompts for the mocap training set (lf/data/mocap_set.h): the Bandai-Namco
// content / style labels as verb phrases and adverbs, the SBU interaction classes as captions, and
// the templates that describe a built pair (two single-person clips placed side by side, one behind
// the other, or face to face). Every caption says only what the pair's motion shows: who moves how,
// and where the partner is.
#pragma once

#include <string>
#include <vector>

namespace lf::data {

/// How a pair of single-person clips is arranged (frame 0, person 1 at the origin facing +Z).
enum class Formation {
  kSideBySide,  ///< person 2 beside person 1, same heading
  kFollowing,   ///< person 2 behind person 1, same heading (person 1 leads)
  kFacing,      ///< person 2 in front of person 1, facing it
};
const char* formation_name(Formation f);

/// A Bandai-Namco label ("dataset-1_walk-turn-left" or "walk-turn-left") without its dataset prefix.
std::string strip_dataset_prefix(const std::string& label);

/// True for the contents that move the body through the room (walk, run, dash, walk-back,
/// walk-left/right, walk-turn-left/right); these are paired side by side or following.
bool is_locomotion(const std::string& content);
/// True for the attack contents (punch, kick, slash).
bool is_attack(const std::string& content);
/// Every content the prompt tables know (lf::Error for another one, naming the clip).
bool is_known_content(const std::string& content);

/// Three captions for a pair built from single-person clips: contents/styles of person 1 and 2
/// (labels without the dataset prefix) and the formation.
std::vector<std::string> pair_captions(const std::string& content1, const std::string& style1,
                                       const std::string& content2, const std::string& style2, Formation f);

/// Three captions of SBU class `action` (1..8).
std::vector<std::string> sbu_captions(int64_t action);
/// True for the SBU classes whose motion makes contact (kicking, pushing, shaking hands, hugging,
/// exchanging, punching); approaching and departing keep apart.
bool sbu_has_contact(int64_t action);

}  // namespace lf::data
