// lf/io/bvh.cpp — BVH text parser (see bvh.h). Hierarchy is read token by token with line numbers;
// the MOTION section line by line (one frame per line), so every error can name its line.
#include "lf/io/bvh.h"

#include "lf/io/gzip.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "lf/core/error.h"

namespace lf::io {
namespace {

constexpr const char* kChannelNames[] = {"Xposition", "Yposition", "Zposition",
                                         "Xrotation", "Yrotation", "Zrotation"};
constexpr int kNumChannelKinds = 6;
constexpr int kMaxChannelsPerJoint = 6;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// One line of the file split on whitespace, with its 1-based line number.
struct Line {
  int number = 0;
  std::vector<std::string> tokens;
};

std::vector<std::string> split_tokens(const std::string& s) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    size_t j = i;
    while (j < s.size() && !is_space(s[j])) ++j;
    if (j > i) out.emplace_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

/// Splits on LF, CRLF or a lone CR; keeps raw line text.
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '\n' || c == '\r') {
      lines.push_back(cur);
      cur.clear();
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

/// Parses a whole token as a finite double; false if it is not one.
bool parse_double(const std::string& tok, double& out) {
  if (tok.empty()) return false;
  const char* begin = tok.c_str();
  char* end = nullptr;
  errno = 0;
  out = std::strtod(begin, &end);
  return end == begin + tok.size() && errno != ERANGE && std::isfinite(out);
}

bool parse_int(const std::string& tok, int64_t& out) {
  if (tok.empty()) return false;
  const char* begin = tok.c_str();
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(begin, &end, 10);
  if (end != begin + tok.size() || errno == ERANGE) return false;
  out = static_cast<int64_t>(v);
  return true;
}

class BvhParser {
 public:
  BvhParser(const std::string& text, std::string name) : name_(std::move(name)) {
    raw_ = split_lines(text);
    for (size_t i = 0; i < raw_.size(); ++i) {
      Line l;
      l.number = static_cast<int>(i) + 1;
      l.tokens = split_tokens(raw_[i]);
      lines_.push_back(std::move(l));
    }
  }

  Bvh parse() {
    Bvh bvh;
    bvh.path = name_;
    expect_keyword("HIERARCHY", "the file to start with HIERARCHY");
    bool any_root = false;
    while (true) {
      if (at_end()) {
        LF_CHECK(any_root, "{}:{}: expected ROOT after HIERARCHY, got end of file", name_, last_line());
        LF_CHECK(false, "{}:{}: missing MOTION section after the hierarchy", name_, last_line());
      }
      const std::string& tok = peek();
      if (tok == "MOTION") break;
      LF_CHECK(tok == "ROOT", "{}:{}: expected {}, got '{}'", name_, line_no(),
               any_root ? "ROOT or MOTION" : "ROOT", tok);
      next();
      parse_joint(bvh, -1, "ROOT");
      any_root = true;
    }
    LF_CHECK(any_root, "{}:{}: expected ROOT before MOTION", name_, line_no());
    const int motion_line = line_no();
    LF_CHECK(rest_of_line().empty(), "{}:{}: unexpected text after MOTION", name_, motion_line);
    skip_line();
    int64_t col = 0;
    for (auto& j : bvh.joints) {
      j.channel_start = col;
      col += static_cast<int64_t>(j.channels.size());
    }
    parse_motion(bvh, motion_line, col);
    return bvh;
  }

 private:
  // ---- token cursor over the hierarchy ----
  bool at_end() {
    while (li_ < lines_.size() && ti_ >= lines_[li_].tokens.size()) {
      ++li_;
      ti_ = 0;
    }
    return li_ >= lines_.size();
  }
  const std::string& peek() {
    LF_INTERNAL_ASSERT(!at_end(), "peek at end");
    return lines_[li_].tokens[ti_];
  }
  int line_no() { return at_end() ? last_line() : lines_[li_].number; }
  int last_line() const { return static_cast<int>(lines_.size()); }
  std::string next() {
    std::string t = peek();
    ++ti_;
    return t;
  }
  /// Tokens after the current one on the same line.
  std::vector<std::string> rest_of_line() {
    const auto& toks = lines_[li_].tokens;
    return std::vector<std::string>(toks.begin() + static_cast<std::ptrdiff_t>(ti_) + 1, toks.end());
  }
  void skip_line() {
    ++li_;
    ti_ = 0;
  }
  void expect_keyword(const char* kw, const char* what) {
    LF_CHECK(!at_end(), "{}:{}: expected {}, got end of file", name_, last_line(), what);
    LF_CHECK(peek() == kw, "{}:{}: expected {}, got '{}'", name_, line_no(), what, peek());
    next();
  }

  void parse_offset(BvhJoint& j) {
    const int ln = line_no();
    auto vals = rest_of_line();
    LF_CHECK(vals.size() == 3, "{}:{}: OFFSET of '{}' needs 3 numbers, got {}", name_, ln, j.name, vals.size());
    for (int k = 0; k < 3; ++k)
      LF_CHECK(parse_double(vals[k], j.offset[k]), "{}:{}: OFFSET of '{}': '{}' is not a number", name_, ln,
               j.name, vals[k]);
    skip_line();
  }

  void parse_channels(BvhJoint& j) {
    const int ln = line_no();
    auto vals = rest_of_line();
    int64_t n = 0;
    LF_CHECK(!vals.empty() && parse_int(vals[0], n) && n >= 0 && n <= kMaxChannelsPerJoint,
             "{}:{}: CHANNELS of '{}' must start with a count in [0, {}], got '{}'", name_, ln, j.name,
             kMaxChannelsPerJoint, vals.empty() ? std::string() : vals[0]);
    LF_CHECK(static_cast<int64_t>(vals.size()) - 1 == n, "{}:{}: CHANNELS of '{}' declares {} channels but lists {}",
             name_, ln, j.name, n, vals.size() - 1);
    for (size_t k = 1; k < vals.size(); ++k) {
      int kind = -1;
      for (int c = 0; c < kNumChannelKinds; ++c)
        if (vals[k] == kChannelNames[c]) kind = c;
      LF_CHECK(kind >= 0,
               "{}:{}: bad channel name '{}' for '{}', expected one of Xposition Yposition Zposition "
               "Xrotation Yrotation Zrotation",
               name_, ln, vals[k], j.name);
      auto ch = static_cast<BvhChannel>(kind);
      for (auto prev : j.channels)
        LF_CHECK(prev != ch, "{}:{}: channel {} listed twice for '{}'", name_, ln, vals[k], j.name);
      j.channels.push_back(ch);
    }
    skip_line();
  }

  /// True when the cursor still has a token on the line it is on (no line advance).
  bool token_on_this_line() const { return li_ < lines_.size() && ti_ < lines_[li_].tokens.size(); }

  /// Called right after the ROOT / JOINT / End keyword was consumed: name (rest of that line,
  /// optional trailing '{'), '{', body, '}'.
  void parse_joint(Bvh& bvh, int parent, const char* kind) {
    const int open_line = lines_[li_].number;
    BvhJoint j;
    j.parent = parent;
    const bool end_site = std::string(kind) == "End";
    bool brace_on_line = false;
    if (end_site) {
      LF_CHECK(token_on_this_line() && peek() == "Site", "{}:{}: expected 'End Site'", name_, open_line);
      auto rest = rest_of_line();
      brace_on_line = !rest.empty() && rest.back() == "{";
      LF_CHECK(rest.size() == (brace_on_line ? 1u : 0u), "{}:{}: unexpected text after 'End Site'", name_,
               open_line);
      j.name = bvh.joints[parent].name + "_End";
      j.end_site = true;
      skip_line();
    } else {
      LF_CHECK(token_on_this_line() && peek() != "{", "{}:{}: {} needs a name", name_, open_line, kind);
      std::vector<std::string> toks{peek()};
      for (auto& t : rest_of_line()) toks.push_back(t);
      if (toks.back() == "{") {
        brace_on_line = true;
        toks.pop_back();
      }
      for (size_t k = 0; k < toks.size(); ++k) j.name += (k ? " " : "") + toks[k];
      skip_line();
    }
    if (!brace_on_line) {
      LF_CHECK(!at_end(), "{}:{}: missing '{{' after '{}', got end of file", name_, last_line(), j.name);
      LF_CHECK(peek() == "{", "{}:{}: missing '{{' after '{}', got '{}'", name_, line_no(), j.name, peek());
      next();
    }
    const int index = static_cast<int>(bvh.joints.size());
    bvh.joints.push_back(j);
    bool have_offset = false, have_channels = false;
    while (true) {
      LF_CHECK(!at_end(), "{}:{}: missing '}}' closing '{}' (opened at line {}), got end of file", name_,
               last_line(), j.name, open_line);
      const std::string tok = peek();
      const int ln = line_no();
      if (tok == "}") {
        next();
        break;
      }
      if (tok == "OFFSET") {
        LF_CHECK(!have_offset, "{}:{}: second OFFSET in '{}'", name_, ln, j.name);
        parse_offset(bvh.joints[index]);
        have_offset = true;
      } else if (tok == "CHANNELS" && !end_site) {
        LF_CHECK(!have_channels, "{}:{}: second CHANNELS in '{}'", name_, ln, j.name);
        parse_channels(bvh.joints[index]);
        have_channels = true;
      } else if ((tok == "JOINT" || tok == "End") && !end_site) {
        next();
        parse_joint(bvh, index, tok == "JOINT" ? "JOINT" : "End");
      } else if (tok == "MOTION" || tok == "ROOT") {
        LF_CHECK(false, "{}:{}: missing '}}' closing '{}' (opened at line {}) before {}", name_, ln, j.name,
                 open_line, tok);
      } else {
        LF_CHECK(false, "{}:{}: unexpected '{}' in {} '{}', expected {}", name_, ln, tok,
                 end_site ? "End Site of" : "joint", j.name,
                 end_site ? "OFFSET or '}'" : "OFFSET, CHANNELS, JOINT, End Site or '}'");
      }
    }
    LF_CHECK(have_offset, "{}:{}: '{}' has no OFFSET", name_, open_line, j.name);
  }

  void parse_motion(Bvh& bvh, int motion_line, int64_t num_channels) {
    // Line-based from here; li_ points at the line after MOTION.
    auto next_nonempty = [&]() -> const Line* {
      while (li_ < lines_.size() && lines_[li_].tokens.empty()) ++li_;
      return li_ < lines_.size() ? &lines_[li_++] : nullptr;
    };
    const Line* fl = next_nonempty();
    LF_CHECK(fl, "{}:{}: expected 'Frames: N' after MOTION, got end of file", name_, motion_line);
    int64_t frames = -1;
    LF_CHECK(fl->tokens.size() == 2 && fl->tokens[0] == "Frames:" && parse_int(fl->tokens[1], frames) && frames >= 0,
             "{}:{}: expected 'Frames: N' with N >= 0, got '{}'", name_, fl->number, raw_[fl->number - 1]);
    const Line* tl = next_nonempty();
    LF_CHECK(tl, "{}:{}: expected 'Frame Time: seconds' after Frames, got end of file", name_, fl->number);
    double ft = 0;
    LF_CHECK(tl->tokens.size() == 3 && tl->tokens[0] == "Frame" && tl->tokens[1] == "Time:" &&
                 parse_double(tl->tokens[2], ft) && ft > 0,
             "{}:{}: expected 'Frame Time: seconds' with seconds > 0, got '{}'", name_, tl->number,
             raw_[tl->number - 1]);
    bvh.frames = frames;
    bvh.frame_time = ft;

    std::vector<double> values;
    values.reserve(static_cast<size_t>(frames * num_channels));
    int64_t found = 0;
    for (const Line* l = next_nonempty(); l; l = next_nonempty()) {
      LF_CHECK(found < frames, "{}:{}: more frame lines than the declared Frames: {}", name_, l->number, frames);
      LF_CHECK(static_cast<int64_t>(l->tokens.size()) == num_channels,
               "{}:{}: frame {} has {} values, expected {} (one per channel)", name_, l->number, found,
               l->tokens.size(), num_channels);
      for (const auto& tok : l->tokens) {
        double v = 0;
        LF_CHECK(parse_double(tok, v), "{}:{}: frame {}: '{}' is not a number", name_, l->number, found, tok);
        values.push_back(v);
      }
      ++found;
    }
    LF_CHECK(found == frames, "{}:{}: declared Frames: {} but found {} frame lines", name_, fl->number, frames,
             found);
    bvh.motion = torch::from_blob(values.data(), {frames, num_channels}, torch::kFloat64).clone();
  }

  std::string name_;
  std::vector<std::string> raw_;
  std::vector<Line> lines_;
  size_t li_ = 0, ti_ = 0;
};

}  // namespace

const char* channel_name(BvhChannel c) { return kChannelNames[static_cast<int>(c)]; }
bool is_rotation(BvhChannel c) { return static_cast<int>(c) >= 3; }
int channel_axis(BvhChannel c) { return static_cast<int>(c) % 3; }

int64_t Bvh::num_channels() const {
  int64_t n = 0;
  for (const auto& j : joints) n += static_cast<int64_t>(j.channels.size());
  return n;
}

int Bvh::find_joint(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string Bvh::joint_names() const {
  std::string s;
  for (size_t i = 0; i < joints.size(); ++i) s += (i ? ", " : "") + joints[i].name;
  return s;
}

Bvh parse_bvh(const std::string& text, const std::string& name) { return BvhParser(text, name).parse(); }

Bvh read_bvh(const std::string& path) {
  return parse_bvh(read_file_maybe_gzip(path), path);  // plain or gzip (.bvh.gz) text
}

}  // namespace lf::io
