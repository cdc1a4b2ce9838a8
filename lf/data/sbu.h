// lf/data/sbu.h — the SBU Kinect Interaction v2.0 skeletons (Yun et al., CVPR-W 2012; research use):
// 282 two-person clips, 8 interaction classes, Kinect v1 15-joint skeletons at ~15 fps, read
// straight from the published `sbu_skeleton_pos.tar.gz` (or an unpacked copy), denormalised with
// the dataset's own formula, and mapped onto SMPL-22 (configs/data/sbu_smpl22.yaml): joint map,
// toes derived from the ankles (Kinect has none), per-session floor levelling, smoothing,
// constant bone lengths, resampling to 30 fps.
//
// File layout: sAAsBB/CC/TTT/skeleton_pos.txt — subjects A and B, class CC, take TTT; one line per
// frame: frame number, then person 1's 15 joints × (x, y, z), then person 2's (91 values).
// Normalised values: x_mm = 1280 − 2560·x, y_mm = 960 − 1920·y, z_mm = 10000·z / 7.8125 (camera
// frame, y up, z away from the camera).
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "lf/core/config.h"
#include "lf/data/cleanup.h"

namespace lf::data {

constexpr int64_t kSbuJoints = 15;
constexpr int64_t kSbuClasses = 8;
/// Kinect joint names in file order (the names joint maps use).
extern const std::array<const char*, kSbuJoints> kSbuJointNames;
/// Class CC (1-based) -> name: approaching, departing, kicking, pushing, shaking_hands, hugging,
/// exchanging, punching.
extern const std::array<const char*, kSbuClasses> kSbuClassNames;

struct SbuClip {
  std::string id;        ///< "s01s02/01/001"
  std::string session;   ///< "s01s02" (one camera set-up per subject pair)
  int64_t action = 0;    ///< class CC, 1..8
  int64_t take = 0;
  torch::Tensor joints;  ///< (2, T, 15, 3) float64 metres, camera frame, y up
};

/// Parses one skeleton_pos.txt; `path` ("sAAsBB/CC/TTT/skeleton_pos.txt", possibly with leading
/// folders) gives the id. lf::Error "<path>:<line>: ..." for a row of another value count, a
/// non-number, a class outside 1..8 or an empty file.
SbuClip parse_sbu_skeleton(const std::string& text, const std::string& path);

/// Every clip of the archive `sbu_skeleton_pos.tar.gz` (gzip or plain tar) or of an unpacked
/// folder, sorted by id. lf::Error naming the archive when it holds no skeleton_pos.txt.
std::vector<SbuClip> read_sbu(const std::string& path);

/// SBU -> SMPL-22 (configs/data/sbu_smpl22.yaml).
struct SbuMapConfig : lf::Config {
  std::vector<std::string> joints;  ///< 22 entries over kSbuJointNames (joint_map.h syntax); "derived" for L_Foot / R_Foot
  double source_fps = 15.0;         ///< SBU's capture rate
  double fps = 30.0;                ///< output rate (linear interpolation)
  double toe_forward_m = 0.13;      ///< derived toe: ankle + facing · this ...
  double toe_drop_m = 0.055;        ///< ... − up · this (SMPL's ankle → foot offset)
  bool level_floor = true;          ///< rotate each session so its fitted floor is horizontal
  double smooth_sigma = 1.0;        ///< Gaussian smoothing at the output rate, frames (0 = off)
  bool fix_bone_lengths = true;     ///< per clip and person: median (left/right averaged) bone lengths

  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// Floor plane per session, from the lowest ankle of each person in every frame of its clips
/// (mapped with `cfg`, before levelling).
std::map<std::string, FloorPlane> sbu_session_floors(const std::vector<SbuClip>& clips, const SbuMapConfig& cfg);

/// What the cleaning changed, for the mapping-error report.
struct SbuCleanStats {
  double bone_std_before_m = 0;  ///< mean over bones and persons of the per-clip bone-length std (Kinect jitter)
  double bone_std_after_m = 0;
  double max_move_m = 0;         ///< largest joint displacement made by smoothing + bone fixing
};

/// One clip -> (2, T', 22, 3) float64 metres, Y up, floor levelled (when a plane is given and
/// cfg.level_floor), at cfg.fps.
torch::Tensor sbu_to_smpl22(const SbuClip& clip, const SbuMapConfig& cfg, const FloorPlane* floor = nullptr,
                            SbuCleanStats* stats = nullptr);

}  // namespace lf::data
