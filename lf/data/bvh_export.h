// lf/data/bvh_export.h — exports of SMPL-22 joint motion for other tools, and the joint sources
// that `lf render` / `lf export` accept:
//   BVH   the SMPL-22 hierarchy (lf/motion/skeleton.h names), rest offsets fitted to the motion's own
//         bone lengths, per-joint rotations solved from the positions, root translation, ZXY
//         channels (Zrotation Xrotation Yrotation), metres, Y up, one or several characters (ROOTs)
//   JSON  {"fps", "joints": [person][frame][22][3], "bones": [[parent, child], ...]} for web viewers
//   NPY   InterGen's (T-1, 2, 262) pair layout (lf/motion/features.h) via its own preprocessing
//
// Rotation solve (see docs/outputs.md): the pelvis and spine3 frames, which carry three children
// each, are least-squares rigid fits (Kabsch) of their fitted child offsets to the observed child
// joints (this recovers the root yaw / facing from the hips and spine, which InterGen's positions do
// not store); every other joint gets the smallest rotation (swing, no twist relative to its parent)
// that points its rest bone at the observed child, measured from the reconstructed parent position
// so that errors do not accumulate down the chains.
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lf/io/json.h"

namespace lf::data {

constexpr double kExportFps = 30.0;

struct BvhExportOptions {
  double fps = kExportFps;
  /// Rest pose of the single-child bones: "tpose" (arms along +-X) or "apose_down" (arms hanging,
  /// HumanML3D's raw offset directions). Legs, spine and head point along -Y / +Y in both.
  std::string rest = "tpose";
  /// Joint name prefix per character in multi-character files ("p1_", "p2_", ... when empty).
  std::vector<std::string> prefixes;
  int precision = 6;  ///< decimals written for positions (metres) and angles (degrees)
};

/// The fitted skeleton and motion of one character.
struct BvhFit {
  std::array<std::array<double, 3>, 22> offsets{};  ///< rest OFFSET of each joint from its parent, metres (root: 0)
  torch::Tensor root_position;                       ///< (T, 3) float64 metres, world
  torch::Tensor euler_zxy;                           ///< (T, 22, 3) float64 degrees: (Z, X, Y) of R = Rz Rx Ry
};

/// Fits one character: joints (T, 22, 3) metres (any float dtype, finite, T >= 1).
BvhFit fit_bvh(const torch::Tensor& joints, const BvhExportOptions& opt = {});

/// BVH text of one or several characters (one ROOT each, sharing the frame count and rate).
/// joints: (T, 22, 3) or (P, T, 22, 3).
std::string bvh_text(const torch::Tensor& joints, const BvhExportOptions& opt = {});

/// Writes bvh_text atomically.
void write_bvh(const std::string& path, const torch::Tensor& joints, const BvhExportOptions& opt = {});

/// The web-viewer JSON of joints (P, T, 22, 3) (or (T, 22, 3)) at `fps`.
io::Json joints_json(const torch::Tensor& joints, double fps = kExportFps);

/// InterGen's layout from joints (2, T, 22, 3) metres, Y up (T >= 2): each person through
/// process_person (floor, origin, face +Z, velocities, foot contacts; identity 6D rotations: joint
/// positions do not determine SMPL's local rotations), person 2 placed in person 1's canonical
/// frame (relative_transform + rigid_transform). Returns (T-1, 2, 262) float32; one person
/// ((T, 22, 3) or (1, T, 22, 3)) gives (T-1, 262).
torch::Tensor intergen_features(const torch::Tensor& joints);

/// What `lf render` / `lf export` read: a folder written by `lf generate` (joints.npy, report.json,
/// motion.npy; a sample_<k> folder uses its parent's report.json) or one or two joints .npy files.
struct JointsSource {
  torch::Tensor joints;  ///< (P, T, 22, 3) float32 metres, Y up; P = 1 or 2
  torch::Tensor motion;  ///< (T, 2, 262) float32 from the folder's motion.npy (undefined otherwise)
  std::string caption;   ///< report.json "text" (empty for .npy input)
  std::string folder;    ///< the generation folder ("" for .npy input)
  std::string name;      ///< stem for default output names (folder or first file name)
  int64_t leader = -1;   ///< 0 / 1 from report.json config.guidance.pace.leader when guided, else -1
};

/// inputs: {folder} or {a.npy} with (T, 22, 3) / (2, T, 22, 3), or {a.npy, b.npy} each (T, 22, 3)
/// (cut to the shorter). Each bad input is one lf::Error naming the path and what was expected.
JointsSource read_joints_source(const std::vector<std::string>& inputs);

}  // namespace lf::data
