// lf/data/mocap_set.cpp — configs, sources, splits and pairs of the mocap training set (see
// mocap_set.h); writing the folder and the report live in mocap_set_write.cpp.
#include "lf/data/mocap_set.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/core/strings.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/data/mocap_set_detail.h"
#include "lf/data/pairing.h"
#include "lf/data/sbu.h"
#include "lf/io/atomic_file.h"
#include "lf/io/bvh.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/skeleton.h"

namespace fs = std::filesystem;

namespace lf::data {
namespace {

constexpr double kDegToRad = kPi / 180.0;
constexpr const char* kCaptionSep = "|";
constexpr double kHalf = 0.5;

/// Reproducible draws (std::mt19937_64's raw output is fixed by the standard; the conversion is ours).
struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t seed) : g(seed) {}
  double uniform() { return static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int64_t index(int64_t n) { return std::min<int64_t>(n - 1, static_cast<int64_t>(uniform() * static_cast<double>(n))); }
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (int64_t i = static_cast<int64_t>(v.size()) - 1; i > 0; --i) std::swap(v[static_cast<size_t>(i)], v[static_cast<size_t>(index(i + 1))]);
  }
};

std::vector<std::string> read_labels(const fs::path& file) {
  std::vector<std::string> out;
  for (const auto& line : split(io::read_file(file.string()), "\n"))
    if (!line.empty()) out.push_back(strip_dataset_prefix(line));
  LF_CHECK(!out.empty(), "{}: no labels", file.string());
  return out;
}

const std::string& label_at(const std::vector<std::string>& labels, const io::Json& j, const char* key,
                            const std::string& file) {
  LF_CHECK(j.is_object() && j.contains(key), "{}: expected {{\"content\": i, \"style\": j}}, no '{}'", file, key);
  const int64_t i = j.at(key).as_int();
  LF_CHECK(i >= 0 && i < static_cast<int64_t>(labels.size()), "{}: {} {} is outside the {} labels", file, key, i,
           labels.size());
  return labels[static_cast<size_t>(i)];
}

/// Split of each element of `groups` (sizes): test / val counts per group, the rest train.
std::vector<Split> split_group(int64_t n, const SplitConfig& s, Rng& rng) {
  int64_t n_test = static_cast<int64_t>(std::lround(s.test_fraction * static_cast<double>(n)));
  int64_t n_val = static_cast<int64_t>(std::lround(s.val_fraction * static_cast<double>(n)));
  if (s.test_fraction > 0 && n >= 4) n_test = std::max<int64_t>(n_test, 1);
  if (n - n_test - n_val < 1) n_val = std::max<int64_t>(0, n - n_test - 1);
  std::vector<Split> out(static_cast<size_t>(n), Split::kTrain);
  for (int64_t i = 0; i < n_test; ++i) out[static_cast<size_t>(i)] = Split::kTest;
  for (int64_t i = 0; i < n_val; ++i) out[static_cast<size_t>(n_test + i)] = Split::kVal;
  rng.shuffle(out);
  return out;
}

}  // namespace

const char* split_name(Split s) { return s == Split::kTrain ? "train" : s == Split::kVal ? "val" : "test"; }

void BandaiNamcoSourceConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("folders", folders, {"Bandai-Namco dataset folders (*.bvh.gz, *.json, content_label.txt, style_label.txt)"});
  v.field("joint_map", joint_map, {"BVH -> SMPL-22 joint map YAML"});
  v.field("partners", partners, {"pairs built with each clip as person 1", lf::Range{1, 20}});
  v.field("min_frames", min_frames, {"clips shorter than this (30 fps frames) are skipped", lf::Range{2, {}}});
}

void SbuSourceConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("archive", archive, {"sbu_skeleton_pos.tar.gz or its unpacked folder (empty = not used)"});
  v.field("joint_map", joint_map, {"SBU -> SMPL-22 map YAML (lf::data::SbuMapConfig)"});
}

void RealPairsConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("clips", clips, {"'a.bvh+b.bvh' pairs: two characters in one world frame and on one clock"});
  v.field("captions", captions, {"one entry per clip; alternatives separated by ' | '"});
  v.field("joint_maps", joint_maps, {"BVH -> SMPL-22 joint map YAML: one per clip or one for all"});
  v.field("contact", contact, {"1 when the clip's people touch, one per clip (empty = none)", lf::Range{0, 1}});
}

void RealPairsConfig::validate() const {
  LF_CHECK(captions.size() == clips.size(), "real_pairs.captions: got {} entries for {} clips, expected one per clip",
           captions.size(), clips.size());
  LF_CHECK(clips.empty() || joint_maps.size() == 1 || joint_maps.size() == clips.size(),
           "real_pairs.joint_maps: got {} entries for {} clips, expected 1 or one per clip", joint_maps.size(),
           clips.size());
  LF_CHECK(contact.empty() || contact.size() == clips.size(),
           "real_pairs.contact: got {} entries for {} clips, expected none or one per clip", contact.size(), clips.size());
}

void SplitConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("test_fraction", test_fraction, {"held-out share of each content's clips / of the SBU sessions", lf::Range{0, 0.5}});
  v.field("val_fraction", val_fraction, {"validation share, like test_fraction", lf::Range{0, 0.5}});
  v.field("seed", seed, {"seed of the split and of the pairing draws", lf::Range{0, {}}});
}

void SplitConfig::validate() const {
  LF_CHECK(test_fraction + val_fraction < 1, "split: test_fraction + val_fraction = {} leaves no training data",
           test_fraction + val_fraction);
}

void PairingConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("side_distance", side_distance, {"[min, max] metres between the roots, side by side", lf::Range{0.2, 10}});
  v.field("follow_distance", follow_distance, {"[min, max] metres, one behind the other", lf::Range{0.2, 10}});
  v.field("facing_distance", facing_distance, {"[min, max] metres, face to face", lf::Range{0.2, 10}});
  v.field("yaw_jitter_deg", yaw_jitter_deg, {"partner heading jitter in [-x, x] degrees", lf::Range{0, 90}});
  v.field("clearance_m", clearance_m, {"capsule gap both bodies keep in every frame", lf::Range{0, 1}});
  v.field("distance_step_m", distance_step_m, {"distance added after a placement that collides", lf::Range{0, 2}});
  v.field("tries", tries, {"placements tried before a pair is dropped", lf::Range{1, 100}});
}

void PairingConfig::validate() const {
  for (const auto* r : {&side_distance, &follow_distance, &facing_distance})
    LF_CHECK(r->size() == 2 && (*r)[0] <= (*r)[1], "pairing: distances are [min, max] with min <= max, got {} values",
             r->size());
}

void MocapSetConfig::visit_fields(lf::FieldVisitor& v) {
  v.group("bandai_namco", bandai_namco, "single-person Bandai-Namco clips, paired");
  v.group("sbu", sbu, "SBU Kinect two-person interactions");
  v.group("real_pairs", real_pairs, "two-person BVH pairs (e.g. CMU 18_01 + 19_01)");
  v.group("split", split, "held-out split");
  v.group("pairing", pairing, "placing a partner clip");
  v.group("capsules", capsules, "body capsules of the clearance check");
  v.field("reference_skeleton", reference_skeleton, {"t2m_tgt_offsets JSON with SMPL bone lengths (mapping-error report; empty = skip)"});
}

void MocapSetConfig::validate() const {
  LF_CHECK(!bandai_namco.folders.empty() || !sbu.archive.empty() || !real_pairs.clips.empty(),
           "dataset: no source given (bandai_namco.folders, sbu.archive and real_pairs.clips are all empty)");
}

std::vector<BnClip> load_bandai_namco(const BandaiNamcoSourceConfig& cfg, std::vector<std::string>& warnings,
                                      const BuildProgress& progress) {
  BvhSmplConfig map;
  io::load_config(cfg.joint_map, map);
  std::vector<fs::path> files;
  std::map<fs::path, std::pair<std::vector<std::string>, std::vector<std::string>>> labels;
  for (const auto& folder : cfg.folders) {
    LF_CHECK(fs::is_directory(folder), "bandai_namco.folders: '{}' is not a folder", folder);
    labels[folder] = {read_labels(fs::path(folder) / "content_label.txt"), read_labels(fs::path(folder) / "style_label.txt")};
    std::vector<fs::path> here;
    for (const auto& e : fs::directory_iterator(folder))
      if (e.path().string().size() > 7 && e.path().string().substr(e.path().string().size() - 7) == ".bvh.gz")
        here.push_back(e.path());
    std::sort(here.begin(), here.end());
    LF_CHECK(!here.empty(), "bandai_namco.folders: '{}' holds no .bvh.gz clips", folder);
    files.insert(files.end(), here.begin(), here.end());
  }
  std::vector<BnClip> clips;
  for (size_t i = 0; i < files.size(); ++i) {
    if (progress) progress("Bandai-Namco clips", static_cast<int64_t>(i), static_cast<int64_t>(files.size()));
    const auto& f = files[i];
    const auto& lab = labels.at(f.parent_path());
    auto stem = f.filename().string();
    stem = stem.substr(0, stem.size() - 7);
    const auto json_path = (f.parent_path() / (stem + ".json")).string();
    const auto j = io::parse_json(io::read_file(json_path), json_path);
    BnClip c;
    c.name = stem;
    c.content = label_at(lab.first, j, "content", json_path);
    c.style = label_at(lab.second, j, "style", json_path);
    LF_CHECK(is_known_content(c.content), "{}: content '{}' has no prompt (lf/data/prompts.cpp)", json_path, c.content);
    c.joints = bvh_to_smpl22(io::read_bvh(f.string()), map);  // (T, 22, 3) Y up, metres
    if (c.joints.size(0) < cfg.min_frames) {
      warnings.push_back(fmt::format("{}: {} frames, fewer than bandai_namco.min_frames = {}; skipped", f.string(),
                                     c.joints.size(0), cfg.min_frames));
      continue;
    }
    clips.push_back(std::move(c));
  }
  return clips;
}

void assign_bn_splits(std::vector<BnClip>& clips, const SplitConfig& s) {
  std::map<std::string, std::vector<size_t>> by_content;
  for (size_t i = 0; i < clips.size(); ++i) by_content[clips[i].content].push_back(i);
  Rng rng(static_cast<uint64_t>(s.seed));
  for (auto& [content, idx] : by_content) {
    const auto sp = split_group(static_cast<int64_t>(idx.size()), s, rng);
    for (size_t k = 0; k < idx.size(); ++k) clips[idx[k]].split = sp[k];
  }
}

std::map<std::string, Split> sbu_session_splits(const std::vector<std::string>& sessions, const SplitConfig& s) {
  Rng rng(static_cast<uint64_t>(s.seed) + 1);
  const auto sp = split_group(static_cast<int64_t>(sessions.size()), s, rng);
  std::map<std::string, Split> out;
  for (size_t i = 0; i < sessions.size(); ++i) out[sessions[i]] = sp[i];
  return out;
}

std::vector<PairPlan> plan_bn_pairs(const std::vector<BnClip>& clips, const BandaiNamcoSourceConfig& cfg,
                                    const PairingConfig& pc, uint64_t seed) {
  Rng rng(seed + 2);
  std::vector<PairPlan> plans;
  for (size_t a = 0; a < clips.size(); ++a) {
    const auto& A = clips[a];
    // Candidate partners: same split; same content for locomotion and dances, any gesture otherwise.
    std::vector<size_t> cand;
    for (size_t b = 0; b < clips.size(); ++b) {
      const auto& B = clips[b];
      if (B.split != A.split) continue;
      const bool ok = is_locomotion(A.content) || A.content.rfind("dance", 0) == 0
                          ? B.content == A.content
                          : !is_locomotion(B.content) && !is_attack(B.content) && B.content.rfind("dance", 0) != 0;
      if (ok && (b != a || A.content.rfind("dance", 0) == 0)) cand.push_back(b);
    }
    if (cand.empty()) cand.push_back(a);
    for (int64_t k = 0; k < cfg.partners; ++k) {
      PairPlan p;
      p.a = a;
      p.b = cand[static_cast<size_t>(rng.index(static_cast<int64_t>(cand.size())))];
      p.k = k;
      const auto& range = is_locomotion(A.content) ? (k % 2 == 0 ? pc.side_distance : pc.follow_distance) : pc.facing_distance;
      p.formation = is_locomotion(A.content) ? (k % 2 == 0 ? Formation::kSideBySide : Formation::kFollowing) : Formation::kFacing;
      p.opt.formation = p.formation;
      p.opt.distance = rng.uniform(range[0], range[1]);
      p.opt.side = rng.uniform() < kHalf ? 1.0 : -1.0;
      p.opt.yaw_jitter = rng.uniform(-pc.yaw_jitter_deg, pc.yaw_jitter_deg) * kDegToRad;
      p.opt.clearance_m = pc.clearance_m;
      p.opt.distance_step_m = pc.distance_step_m;
      p.opt.tries = pc.tries;
      p.opt.align_travel = is_locomotion(A.content);
      const int64_t la = A.joints.size(0), lb = clips[p.b].joints.size(0);
      p.offset_b = lb > la ? rng.index(lb - la + 1) : 0;
      p.mirror_b = p.b == a;  // a dance paired with itself dances as its mirror image
      plans.push_back(p);
    }
  }
  return plans;
}

std::vector<std::string> split_captions(const std::string& s, const std::string& what) {
  auto caps = split(s, kCaptionSep);
  for (const auto& c : caps) LF_CHECK(!c.empty(), "{}: empty caption in '{}'", what, s);
  return caps;
}

}  // namespace lf::data
