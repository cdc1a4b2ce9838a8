// lf/data/sbu.cpp — SBU Kinect Interaction reading and mapping (see sbu.h).
#include "lf/data/sbu.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/core/strings.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/data/joint_map.h"
#include "lf/io/atomic_file.h"
#include "lf/io/gzip.h"
#include "lf/io/tar.h"
#include "lf/motion/skeleton.h"
#include "lf/motion/temporal.h"

namespace lf::data {

const std::array<const char*, kSbuJoints> kSbuJointNames = {
    "head",      "neck",       "torso",     "left_shoulder", "left_elbow",  "left_hand",  "right_shoulder", "right_elbow",
    "right_hand", "left_hip", "left_knee", "left_foot",     "right_hip", "right_knee", "right_foot"};
const std::array<const char*, kSbuClasses> kSbuClassNames = {"approaching",   "departing", "kicking",    "pushing",
                                                             "shaking_hands", "hugging",   "exchanging", "punching"};

namespace {

constexpr const char* kSkeletonFile = "skeleton_pos.txt";
constexpr const char* kDerived = "derived";
constexpr int64_t kValuesPerRow = 1 + 2 * kSbuJoints * 3;
// The dataset README's denormalisation (millimetres).
constexpr double kXOffsetMm = 1280, kXScaleMm = 2560, kYOffsetMm = 960, kYScaleMm = 1920;
constexpr double kZScaleMm = 10000 / 7.8125;
constexpr double kMmPerM = 1000;
constexpr int kLeftAnkle = 7, kRightAnkle = 8, kLeftToe = 10, kRightToe = 11;

std::vector<std::string> kinect_names() { return {kSbuJointNames.begin(), kSbuJointNames.end()}; }

/// The 22 entries with "derived" toes replaced by their ankles (the toe rule is applied after).
std::vector<std::string> resolved_entries(const SbuMapConfig& cfg) {
  auto e = cfg.joints;
  if (e[kLeftToe] == kDerived) e[kLeftToe] = e[kLeftAnkle];
  if (e[kRightToe] == kDerived) e[kRightToe] = e[kRightAnkle];
  return e;
}

/// (P, T, 15, 3) camera-frame Kinect joints -> (P, T, 22, 3) mapped SMPL-22 (toes derived).
torch::Tensor map_joints(const torch::Tensor& kinect, const SbuMapConfig& cfg) {
  auto W = joint_map_matrix(resolved_entries(cfg), kinect_names(), "SBU (configs/data/sbu_smpl22.yaml)");
  auto j = apply_joint_map(W, kinect);                                      // (P, T, 22, 3)
  auto fwd = facing_xz(j);                                                  // (P, T, 3)
  auto up = torch::tensor({0.0, 1.0, 0.0}, j.options());
  for (auto [toe, ankle] : {std::pair{kLeftToe, kLeftAnkle}, std::pair{kRightToe, kRightAnkle}}) {
    if (cfg.joints[static_cast<size_t>(toe)] != kDerived) continue;
    j.select(-2, toe).copy_(j.select(-2, ankle) + fwd * cfg.toe_forward_m - up * cfg.toe_drop_m);
  }
  return j;
}

}  // namespace

SbuClip parse_sbu_skeleton(const std::string& text, const std::string& path) {
  // Id from the last four path components: sAAsBB/CC/TTT/skeleton_pos.txt
  auto parts = split(path, "/");
  LF_CHECK(parts.size() >= 4 && parts.back() == kSkeletonFile,
           "{}: expected a path ending in sAAsBB/CC/TTT/{}", path, kSkeletonFile);
  SbuClip clip;
  const auto& sess = parts[parts.size() - 4];
  const auto& cls = parts[parts.size() - 3];
  const auto& take = parts[parts.size() - 2];
  clip.session = sess;
  clip.id = sess + "/" + cls + "/" + take;
  char* end = nullptr;
  clip.action = std::strtol(cls.c_str(), &end, 10);
  LF_CHECK(end && *end == '\0' && clip.action >= 1 && clip.action <= kSbuClasses,
           "{}: class folder '{}' is not a number in 1..{}", path, cls, kSbuClasses);
  clip.take = std::strtol(take.c_str(), &end, 10);
  LF_CHECK(end && *end == '\0', "{}: take folder '{}' is not a number", path, take);

  std::vector<double> vals;
  std::istringstream in(text);
  std::string line;
  int64_t lineno = 0, rows = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const auto cells = split(line, ",");
    LF_CHECK(static_cast<int64_t>(cells.size()) == kValuesPerRow, "{}:{}: got {} values, expected {} (frame number, "
             "then 2 persons x 15 joints x 3)", path, lineno, cells.size(), kValuesPerRow);
    for (size_t i = 1; i < cells.size(); ++i) {
      const double v = std::strtod(cells[i].c_str(), &end);
      LF_CHECK(!cells[i].empty() && end && *end == '\0' && std::isfinite(v), "{}:{}: value {} '{}' is not a number",
               path, lineno, i + 1, cells[i]);
      vals.push_back(v);
    }
    ++rows;
  }
  LF_CHECK(rows >= 2, "{}: got {} frames, expected at least 2", path, rows);
  auto raw = torch::tensor(vals, torch::kFloat64).view({rows, 2, kSbuJoints, 3});  // (T, 2, 15, 3) normalised
  auto x = (kXOffsetMm - kXScaleMm * raw.select(-1, 0)) / kMmPerM;
  auto y = (kYOffsetMm - kYScaleMm * raw.select(-1, 1)) / kMmPerM;
  auto z = (kZScaleMm * raw.select(-1, 2)) / kMmPerM;
  clip.joints = torch::stack({x, y, z}, -1).permute({1, 0, 2, 3}).contiguous();    // (2, T, 15, 3) metres
  return clip;
}

std::vector<SbuClip> read_sbu(const std::string& path) {
  std::vector<SbuClip> clips;
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) {
    for (const auto& e : fs::recursive_directory_iterator(path))
      if (e.is_regular_file() && e.path().filename() == kSkeletonFile)
        clips.push_back(parse_sbu_skeleton(io::read_file(e.path().string()),
                                           fs::relative(e.path(), path).generic_string()));
  } else {
    LF_CHECK(fs::exists(path), "{}: SBU skeleton archive not found (expected sbu_skeleton_pos.tar.gz or its unpacked "
             "folder)", path);
    for (const auto& m : io::read_tar(io::read_file_maybe_gzip(path), path)) {
      const auto name = fs::path(m.path).filename().string();
      if (name == kSkeletonFile) clips.push_back(parse_sbu_skeleton(m.content, path + ":" + m.path));
    }
  }
  LF_CHECK(!clips.empty(), "{}: no sAAsBB/CC/TTT/{} found", path, kSkeletonFile);
  std::sort(clips.begin(), clips.end(), [](const SbuClip& a, const SbuClip& b) { return a.id < b.id; });
  return clips;
}

void SbuMapConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("joints", joints, {"Kinect joint expression per SMPL-22 joint (\"A\", \"A+B\", \"A*w+B*w\"); \"derived\" for "
                             "L_Foot / R_Foot = ankle + facing * toe_forward_m - up * toe_drop_m"});
  v.field("source_fps", source_fps, {"capture rate of the skeletons", lf::Range{1, 1000}});
  v.field("fps", fps, {"output frame rate", lf::Range{1, 1000}});
  v.field("toe_forward_m", toe_forward_m, {"derived toe: metres ahead of the ankle", lf::Range{0, 0.5}});
  v.field("toe_drop_m", toe_drop_m, {"derived toe: metres below the ankle", lf::Range{0, 0.5}});
  v.field("level_floor", level_floor, {"rotate each session so its fitted floor plane is horizontal"});
  v.field("smooth_sigma", smooth_sigma, {"Gaussian smoothing sigma at the output rate, frames (0 = off)", lf::Range{0, 10}});
  v.field("fix_bone_lengths", fix_bone_lengths, {"constant bone lengths per clip and person (medians, left/right averaged)"});
}

void SbuMapConfig::validate() const {
  LF_CHECK(static_cast<int64_t>(joints.size()) == motion::kNumJoints, "joints: got {} entries, expected {} (SMPL-22 order)",
           joints.size(), motion::kNumJoints);
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i] == kDerived) {
      LF_CHECK(static_cast<int>(i) == kLeftToe || static_cast<int>(i) == kRightToe,
               "joints[{}] ({}): \"derived\" is only for L_Foot and R_Foot (toes from the ankles)", i,
               motion::kJointNames[i]);
      continue;
    }
    parse_joint_expr(joints[i], fmt::format("joints[{}] ({})", i, motion::kJointNames[i]));
  }
}

std::map<std::string, FloorPlane> sbu_session_floors(const std::vector<SbuClip>& clips, const SbuMapConfig& cfg) {
  cfg.validate();
  std::map<std::string, std::vector<torch::Tensor>> pts;
  for (const auto& c : clips) {
    auto j = map_joints(c.joints, cfg);                                           // (2, T, 22, 3)
    auto ankles = j.index_select(2, torch::tensor({kLeftAnkle, kRightAnkle}, torch::kLong));  // (2, T, 2, 3)
    auto idx = ankles.select(-1, 1).argmin(-1);                                   // (2, T) lower ankle
    auto low = ankles.gather(2, idx.unsqueeze(-1).unsqueeze(-1).expand({-1, -1, 1, 3})).squeeze(2);  // (2, T, 3)
    pts[c.session].push_back(low.reshape({-1, 3}));
  }
  std::map<std::string, FloorPlane> out;
  for (auto& [s, v] : pts) out[s] = fit_floor_plane(torch::cat(v));
  return out;
}

torch::Tensor sbu_to_smpl22(const SbuClip& clip, const SbuMapConfig& cfg, const FloorPlane* floor, SbuCleanStats* stats) {
  cfg.validate();
  LF_CHECK(clip.joints.defined() && clip.joints.dim() == 4 && clip.joints.size(0) == 2 &&
               clip.joints.size(2) == kSbuJoints && clip.joints.size(3) == 3,
           "SBU clip {}: joints must be (2, T, 15, 3), got {}", clip.id, shape_of(clip.joints));
  auto j = map_joints(clip.joints, cfg);                                           // (2, T, 22, 3)
  if (floor && cfg.level_floor) j = level_floor(j, *floor);
  std::vector<torch::Tensor> persons;
  SbuCleanStats st;
  for (int64_t p = 0; p < 2; ++p) {
    auto x = resample_frames(j[p], cfg.source_fps, cfg.fps);                       // (T', 22, 3)
    const auto before = x.clone();
    st.bone_std_before_m += tree_bone_lengths(x).std(0, /*unbiased=*/false).mean().item<double>() / 2;
    x = motion::gaussian_filter(x, cfg.smooth_sigma, 0);
    if (cfg.fix_bone_lengths) x = fix_bone_lengths(x, median_bone_lengths(x));
    st.bone_std_after_m += tree_bone_lengths(x).std(0, /*unbiased=*/false).mean().item<double>() / 2;
    st.max_move_m = std::max(st.max_move_m, (x - before).norm(2, -1).max().item<double>());
    persons.push_back(x);
  }
  if (stats) *stats = st;
  return torch::stack(persons);                                                    // (2, T', 22, 3)
}

}  // namespace lf::data
