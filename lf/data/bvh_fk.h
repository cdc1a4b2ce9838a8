// lf/data/bvh_fk.h — forward kinematics of a parsed BVH (lf/io/bvh.h): world positions of every
// joint (end sites included) for every frame, float64, in BVH units.
//
// Convention: a joint's local translation is its OFFSET, except that each position channel it
// has (on any joint) replaces that axis of the offset (Blender's importer and the AIST++ exporter
// read root positions as absolute; FkOptions::position_adds_to_offset switches to OFFSET + value).
// Its local rotation is the product of its rotation channels in the order listed, intrinsic:
// R = R_c1 * R_c2 * R_c3 (degrees, right-handed). World: G_j = G_parent(j) * [R_j | t_j].
#pragma once

#include <torch/torch.h>

#include "lf/io/bvh.h"

namespace lf::data {

struct FkOptions {
  bool position_adds_to_offset = false;  ///< true: t = OFFSET + position channels
};

/// (frames, joints, 3) float64 world positions in BVH units, joints in Bvh::joints order.
torch::Tensor bvh_forward_kinematics(const io::Bvh& bvh, const FkOptions& opt = {});

/// (..., 3, 3) float64 rotation about axis 0/1/2 (X/Y/Z) by `degrees` (...).
torch::Tensor axis_rotation(int axis, const torch::Tensor& degrees);

}  // namespace lf::data
