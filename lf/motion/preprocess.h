// lf/motion/preprocess.h — InterGen's data pipeline on raw InterHuman-style motion:
// process_motion_np (spec §1.4), the two-person canonicalisation relative + rigid_transform
// (§1.5), the left/right mirror augmentation of motion and text (§1.3), and the axis conversion
// from Y-up joints to the raw Z-up layout. Arithmetic follows upstream's numpy/torch dtypes
// (float32, with the float64 steps where numpy upcasts), so results match its goldens to ~1e-7.
//
// Raw layout (T, 192): 22 joint positions (x,y,z) in the raw Z-up frame (66) | 21 local 6D
// rotations of joints 1..21 (126).
#pragma once

#include <torch/torch.h>

#include <string>

namespace lf::motion {

constexpr int64_t kRawDim = 192;
constexpr int64_t kRawPosDim = 66;
constexpr double kDefaultFeetThre = 0.001;  ///< squared per-frame foot displacement, m^2

struct ProcessedPerson {
  torch::Tensor features;          ///< (T-1, 262) float32, canonical frame of this person
  torch::Tensor root_quat_init;    ///< (4) float32 (w,x,y,z): rotation that made frame 0 face +Z
  torch::Tensor root_pos_init_xz;  ///< (3) float64: floored frame-0 root position with y = 0
};

/// process_motion_np(raw, feet_thre, 0, 22): raw (T, 192) (T >= 2; cast to float32 as
/// load_motion does) -> Y-up, floored (min y over all frames+joints), frame-0 root xz at the
/// origin, rotated to face +Z, foot contacts (h = [0.12, 0.05] m, |dp|^2 < feet_thre),
/// velocities, last frame dropped; 6D rotations copied untouched.
ProcessedPerson process_person(const torch::Tensor& raw, double feet_thre = kDefaultFeetThre);

/// [angle, x, z] (3) float32 placing person 2 in person 1's canonical frame: angle =
/// atan2(r.y, r.w) with r = q2 * inv(q1) (HALF the relative yaw), xz = qrot(q1, pos2 - pos1).
torch::Tensor relative_transform(const ProcessedPerson& p1, const ProcessedPerson& p2);

/// Applies `relative` (3) (or (*R, 3) with *R a prefix of feat's leading dims) to features
/// (..., 262): with q = (cos a, 0, sin a, 0), p <- qrot(inv(q), p), p.xz += [x, z];
/// v <- qrot(inv(q), v); rotations and contacts unchanged. Returns a new tensor (..., 262).
torch::Tensor rigid_transform(const torch::Tensor& relative, const torch::Tensor& feat);

/// Mirror augmentation on raw (..., 192): x *= -1 and left/right joints swapped; 6D
/// components [1,2,4] negated and the left/right rotation joints swapped.
torch::Tensor swap_left_right(const torch::Tensor& raw);
/// The mirrored caption, exactly as InterHumanDataset builds it: left<->right via "tmp", then
/// clockwise -> tmp, counterclockwise -> clockwise, tmp -> counterclockwise (so an original
/// "counterclockwise" becomes "countercounterclockwise", and any "tmp" becomes "right").
std::string swap_left_right_text(const std::string& text);

/// Y-up joints (..., 3) -> raw Z-up: (x, y, z) -> (x, -z, y) (inverse of the pipeline's step 2).
torch::Tensor yup_to_raw_zup(const torch::Tensor& joints);
/// Raw Z-up (..., 3) -> Y-up: (x, y, z) -> (x, z, -y) (upstream's trans_matrix).
torch::Tensor raw_zup_to_yup(const torch::Tensor& joints);
/// Raw (T, 192) from Z-up joints (T, 22, 3) and 6D rotations (T, 21, 6); an undefined
/// `rot6d` means the identity rotation for every joint.
torch::Tensor make_raw(const torch::Tensor& joints_zup, const torch::Tensor& rot6d = {});

}  // namespace lf::motion
