// lf/motion/bone_lengths.h — measurements of SMPL-22 joint tensors that the data cleaning, the
// held-out comparison and the guidance share: bone lengths along the tree (lf::motion::kParents) and
// re-imposing them (constant bones for Kinect skeletons in lf/data; the Pace Controller's skeleton
// term in lf/guidance), and the height of the lowest foot joint (floor contact: lf heldout's floor
// and floating numbers, the Pace Controller's floor term).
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

/// Height (y) of the lowest of the four foot joints (ankles kFootLeft[0] / kFootRight[0], feet
/// [1]) per frame: joints (..., 22, 3) -> (...).
torch::Tensor lowest_foot_height(const torch::Tensor& joints);

}  // namespace lf::motion
