// lf/data/interhuman.cpp — InterHumanDataset.__init__ (walk, split, ignore list, captions, cache)
// and __getitem__ (caption, crop, swaps, processing, canonicalisation, padding), see interhuman.h.
#include "lf/data/interhuman.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/io/npy.h"
#include "lf/motion/features.h"
#include "lf/motion/preprocess.h"

namespace lf::data {
namespace fs = std::filesystem;

namespace {

constexpr double kSwapProbability = 0.5;  ///< upstream: np.random.rand() > 0.5
constexpr int64_t kMinProcessFrames = 2;  ///< process_person needs two frames (one velocity)
constexpr double kMinSpeed = 0.25;        ///< time-stretch bounds (speed field)
constexpr double kMaxSpeed = 4.0;

/// Python str.replace(from, to): every non-overlapping occurrence, left to right.
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  if (from.empty()) return s;
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

/// Python str.strip().
std::string strip(const std::string& s) {
  const char* ws = " \t\n\r\v\f";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

/// readlines() with the line ends removed ("\n", and a "\r" before it).
std::vector<std::string> read_lines(const std::string& path, const char* what) {
  std::ifstream in(path);
  LF_CHECK(in.good(), "{}: cannot open {}", path, what);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

/// Ids listed one a line (surrounding whitespace ignored, empty lines skipped).
std::set<std::string> read_id_set(const std::string& path, const char* what) {
  std::set<std::string> ids;
  for (const auto& l : read_lines(path, what)) {
    const auto id = strip(l);
    if (!id.empty()) ids.insert(id);
  }
  return ids;
}

/// Frames of a (T, 492) npy from its header; lf::Error naming the file otherwise.
int64_t raw_frames(const std::string& path) {
  LF_CHECK(fs::is_regular_file(path), "{}: missing InterHuman motion file", path);
  const auto h = io::read_npy_header(path);
  LF_CHECK(h.shape.size() == 2 && h.shape[1] == kInterHumanRawCols,
           "{}: InterHuman motion must have shape (T, {}), got {} dims with {} columns", path, kInterHumanRawCols,
           h.shape.size(), h.shape.empty() ? 0 : h.shape.back());
  return h.shape[0];
}

}  // namespace

void InterHumanConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("data_root", data_root, {"InterHuman root: person1/, person2/, annots/, <split>.txt"});
  v.field("split", split, {"which split list to read", {}, {"train", "val", "test"}});
  v.field("min_length", min_length, {"skip motions shorter than this many raw frames", lf::Range{2, {}}});
  v.field("max_length", max_length, {"crop to / pad to this many frames", lf::Range{2, {}}});
  v.field("mirror", mirror, {"train split: add mirrored '<id>_swap' copies"});
  v.field("cache", cache, {"keep raw motions in RAM"});
  v.field("seed", seed, {"seed of the item generator", lf::Range{0, {}}});
  v.field("swap_before", swap_before, {"random person swap before canonicalisation (p=0.5)"});
  v.field("swap_after", swap_after, {"random person swap after canonicalisation (p=0.5)"});
  v.field("speed", speed,
          {"time-stretch range [lo, hi]: items play s times as fast, s log-uniform in it ([1, 1] = off)"});
}

void InterHumanConfig::validate() const {
  LF_CHECK(!data_root.empty(), "data_root: got an empty path, expected the InterHuman data folder");
  LF_CHECK(split == "train" || split == "val" || split == "test", "split: got '{}', expected train, val or test",
           split);
  LF_CHECK(min_length >= kMinProcessFrames, "min_length: got {}, expected >= {}", min_length, kMinProcessFrames);
  LF_CHECK(max_length >= min_length, "max_length: got {}, expected >= min_length ({})", max_length, min_length);
  std::string shown;
  for (size_t i = 0; i < speed.size(); ++i) shown += fmt::format("{}{}", i ? ", " : "", speed[i]);
  LF_CHECK(speed.size() == 2 && speed[0] >= kMinSpeed && speed[0] <= speed[1] && speed[1] <= kMaxSpeed,
           "speed: got [{}], expected [lo, hi] with {} <= lo <= hi <= {}", shown, kMinSpeed, kMaxSpeed);
}

torch::Tensor time_stretch(const torch::Tensor& raw, double speed) {
  LF_CHECK(raw.dim() == 2 && raw.size(0) >= 1, "time_stretch: expected a (T, C) motion, got {} dims", raw.dim());
  LF_CHECK(speed > 0, "time_stretch: speed must be > 0, got {}", speed);
  if (speed == 1.0) return raw;
  // resample_frames: times k / dst within a clip recorded at src fps -> source frame k * speed.
  return resample_frames(raw.to(torch::kFloat64), speed, 1.0).to(torch::kFloat32).contiguous();  // (T', C)
}

torch::Tensor load_interhuman_motion(const std::string& path) {
  raw_frames(path);  // existence + shape check with a clear message
  const auto m = io::read_npy(path, {-1, kInterHumanRawCols}).to(torch::kFloat32);  // (T, 492)
  return torch::cat({m.slice(1, 0, kBodyPosCols), m.slice(1, kBodyRotBegin, kBodyRotEnd)}, 1).contiguous();  // (T, 192)
}

InterHumanDataset::InterHumanDataset(InterHumanConfig cfg) : cfg_(std::move(cfg)) {
  cfg_.validate();
  const fs::path root(cfg_.data_root);
  LF_CHECK(fs::is_directory(root), "data_root: '{}' is not a directory", cfg_.data_root);
  const std::string split_path = (root / (cfg_.split + ".txt")).string();
  LF_CHECK(fs::is_regular_file(split_path), "{}: missing split file for split '{}'", split_path, cfg_.split);
  const auto split_ids = read_id_set(split_path, "split file");
  std::set<std::string> ignore;
  const std::string ignore_path = (root / "ignore_list.txt").string();
  if (fs::exists(ignore_path)) ignore = read_id_set(ignore_path, "ignore list");
  stats_.split_ids = static_cast<int64_t>(split_ids.size());

  // os.walk: every .npy whose directory path contains "person1" (sorted here for determinism).
  std::vector<std::string> person1_files;
  const auto opts = fs::directory_options::follow_directory_symlink | fs::directory_options::skip_permission_denied;
  for (auto it = fs::recursive_directory_iterator(root, opts); it != fs::recursive_directory_iterator(); ++it) {
    if (!it->is_regular_file()) continue;
    const auto p = it->path();
    const std::string file = p.filename().string();
    if (file.size() >= 4 && file.compare(file.size() - 4, 4, ".npy") == 0 &&
        p.parent_path().string().find("person1") != std::string::npos)
      person1_files.push_back(p.string());
  }
  std::sort(person1_files.begin(), person1_files.end());

  const bool add_mirror = cfg_.mirror && cfg_.split == "train";
  for (const auto& path1 : person1_files) {
    const fs::path p1(path1);
    const std::string file = p1.filename().string();
    const std::string id = file.substr(0, file.find('.'));  // file.split(".")[0]
    if (ignore.count(id)) {
      ++stats_.ignored;
      continue;
    }
    if (!split_ids.count(id)) {
      ++stats_.not_in_split;
      continue;
    }
    const std::string path2 = (fs::path(replace_all(p1.parent_path().string(), "person1", "person2")) / file).string();
    LF_CHECK(fs::is_regular_file(path2), "{}: person2 file missing for person1 file {}", path2, path1);
    // Upstream's derivation (replace on the whole path), then "a//b" -> "a/b" for the message.
    const std::string text_path =
        fs::path(replace_all(replace_all(replace_all(path1, "motions_processed", "annots"), "person1", ""), "npy", "txt"))
            .lexically_normal()
            .string();
    LF_CHECK(fs::is_regular_file(text_path), "{}: missing annots file for motion {}", text_path, path1);
    const auto texts = read_lines(text_path, "annots file");
    LF_CHECK(!texts.empty(), "{}: annots file has no caption lines", text_path);

    const int64_t t1 = raw_frames(path1), t2 = raw_frames(path2);
    LF_CHECK(t1 == t2, "{}: person2 has {} frames but person1 ({}) has {}", path2, t2, path1, t1);
    if (t1 < cfg_.min_length) {
      ++stats_.too_short;
      continue;
    }
    ++stats_.found;

    InterHumanEntry e{id, id, false, texts, path1, path2, t1};
    std::array<torch::Tensor, 2> raw;
    if (cfg_.cache) raw = {load_interhuman_motion(path1), load_interhuman_motion(path2)};
    entries_.push_back(e);
    if (cfg_.cache) cached_.push_back(raw);
    if (add_mirror) {
      InterHumanEntry m = e;
      m.name = id + "_swap";
      m.mirrored = true;
      for (auto& t : m.texts) t = motion::swap_left_right_text(t);
      entries_.push_back(m);
      if (cfg_.cache) cached_.push_back({motion::swap_left_right(raw[0]), motion::swap_left_right(raw[1])});
    }
  }
}

const InterHumanEntry& InterHumanDataset::entry(int64_t index) const {
  LF_CHECK(size() > 0, "{}: the InterHuman '{}' split has no usable entries", cfg_.data_root, cfg_.split);
  LF_CHECK(index >= 0, "InterHuman index must be >= 0, got {}", index);
  return entries_[static_cast<size_t>(index % size())];
}

torch::Tensor InterHumanDataset::raw_motion(int64_t index, int person) const {
  LF_CHECK(person == 1 || person == 2, "raw_motion: person must be 1 or 2, got {}", person);
  const auto& e = entry(index);
  const auto i = static_cast<size_t>(index % size());
  if (cfg_.cache) return cached_[i][static_cast<size_t>(person - 1)];
  auto raw = load_interhuman_motion(person == 1 ? e.path1 : e.path2);  // (T, 192)
  return e.mirrored ? motion::swap_left_right(raw) : raw;
}

InterHumanItem InterHumanDataset::get(int64_t index, torch::Generator& gen) const {
  const auto& e = entry(index);
  InterHumanItem item;
  item.name = e.name;
  item.text = strip(e.texts[static_cast<size_t>(randint(static_cast<int64_t>(e.texts.size()), gen))]);
  auto m1 = raw_motion(index, 1), m2 = raw_motion(index, 2);  // (T, 192) each
  const double lo = cfg_.speed[0], hi = cfg_.speed[1];
  if (lo == hi) {
    item.speed = lo;  // a fixed speed (1 = off): no draw
  } else {
    item.speed = std::exp(std::log(lo) + lf::rand({1}, gen).item<double>() * (std::log(hi) - std::log(lo)));
  }
  if (item.speed != 1.0) {
    auto s1 = time_stretch(m1, item.speed), s2 = time_stretch(m2, item.speed);  // (T', 192)
    if (s1.size(0) >= kMinProcessFrames) {
      m1 = s1;
      m2 = s2;
    } else {
      item.speed = 1.0;  // too short to stretch: kept as recorded
    }
  }
  const int64_t length = m1.size(0);
  if (length > cfg_.max_length) {
    item.crop_start = randint(length - cfg_.max_length, gen);  // random.choice(range(0, T - 300))
    m1 = m1.slice(0, item.crop_start, item.crop_start + cfg_.max_length);
    m2 = m2.slice(0, item.crop_start, item.crop_start + cfg_.max_length);
  }
  const bool draw_before = lf::rand({1}, gen).item<double>() > kSwapProbability;
  const bool draw_after = lf::rand({1}, gen).item<double>() > kSwapProbability;
  item.swapped_before = cfg_.swap_before && draw_before;
  item.swapped_after = cfg_.swap_after && draw_after;
  if (item.swapped_before) std::swap(m1, m2);

  const auto p1 = motion::process_person(m1);
  const auto p2 = motion::process_person(m2);
  const auto relative = motion::relative_transform(p1, p2);  // (3) [angle, x, z]
  auto f1 = p1.features;                                     // (T-1, 262)
  auto f2 = motion::rigid_transform(relative, p2.features);  // (T-1, 262)
  item.length = f1.size(0);
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  item.motion1 = torch::zeros({cfg_.max_length, motion::kFeatDim}, opts);  // (max_length, 262)
  item.motion2 = torch::zeros({cfg_.max_length, motion::kFeatDim}, opts);
  item.motion1.slice(0, 0, item.length).copy_(f1);
  item.motion2.slice(0, 0, item.length).copy_(f2);
  if (item.swapped_after) std::swap(item.motion1, item.motion2);
  return item;
}

InterHumanBatch InterHumanDataset::get_batch(const std::vector<int64_t>& indices, torch::Generator& gen) const {
  std::vector<InterHumanItem> items;
  items.reserve(indices.size());
  for (auto i : indices) items.push_back(get(i, gen));
  return collate(items);
}

torch::Generator InterHumanDataset::make_generator() const { return lf::make_generator(static_cast<uint64_t>(cfg_.seed)); }

InterHumanBatch collate(const std::vector<InterHumanItem>& items) {
  LF_CHECK(!items.empty(), "collate: no items");
  InterHumanBatch b;
  const int64_t len = items[0].motion1.size(0);
  std::vector<torch::Tensor> motions;
  std::vector<int64_t> lengths;
  for (const auto& it : items) {
    LF_CHECK(it.motion1.size(0) == len && it.motion2.size(0) == len,
             "collate: item '{}' has {} frames, expected {} like the first item", it.name, it.motion1.size(0), len);
    motions.push_back(torch::cat({it.motion1, it.motion2}, -1).to(torch::kFloat32));  // (L, 524)
    lengths.push_back(it.length);
    b.texts.push_back(it.text);
    b.names.push_back(it.name);
  }
  b.motions = torch::stack(motions, 0);                                                // (B, L, 524)
  b.lengths = torch::tensor(lengths, torch::kLong);                                    // (B)
  b.mask = (torch::arange(len, torch::kLong).unsqueeze(0) < b.lengths.unsqueeze(1)).to(torch::kFloat32);  // (B, L)
  return b;
}

}  // namespace lf::data
