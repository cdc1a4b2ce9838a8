// lf/motion/bone_lengths.h — bone lengths along the SMPL-22 tree (lf::motion::kParents) and
// re-imposing them: used by the data cleaning (constant bones for Kinect skeletons, lf/data) and by
// the Pace Controller's skeleton term (the leader's bones kept at their own lengths while its root is
// steered, lf/guidance).
#pragma once

#include <torch/torch.h>

namespace lf::motion {

/// Bone lengths along kParents: joints (..., 22, 3) -> (..., 21), entry j-1 = |p_j − p_parent(j)|.
torch::Tensor tree_bone_lengths(const torch::Tensor& joints);

/// Keeps every bone's direction per frame and gives it length `lengths` (..., 21) (broadcast against
/// joints' leading dims), rebuilding the joints from the pelvis outwards: p'_0 = p_0,
/// p'_j = p'_parent + L_j · unit(p_j − p_parent). joints (..., 22, 3) -> (..., 22, 3), same dtype.
/// A zero-length bone keeps its parent's position.
torch::Tensor fix_bone_lengths(const torch::Tensor& joints, const torch::Tensor& lengths);

}  // namespace lf::motion
