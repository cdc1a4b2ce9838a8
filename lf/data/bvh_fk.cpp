// lf/data/bvh_fk.cpp — batched (over frames) BVH forward kinematics in float64 torch ops.
#include "lf/data/bvh_fk.h"

#include <cmath>

#include "lf/core/error.h"

namespace lf::data {

torch::Tensor axis_rotation(int axis, const torch::Tensor& degrees) {
  LF_INTERNAL_ASSERT(axis >= 0 && axis < 3, "axis {}", axis);
  const auto rad = degrees.to(torch::kFloat64) * (M_PI / 180.0);
  const auto c = torch::cos(rad), s = torch::sin(rad);
  const auto one = torch::ones_like(c), zero = torch::zeros_like(c);
  std::vector<torch::Tensor> m;
  if (axis == 0) {
    m = {one, zero, zero, zero, c, -s, zero, s, c};
  } else if (axis == 1) {
    m = {c, zero, s, zero, one, zero, -s, zero, c};
  } else {
    m = {c, -s, zero, s, c, zero, zero, zero, one};
  }
  auto sizes = c.sizes().vec();
  sizes.push_back(3);
  sizes.push_back(3);
  return torch::stack(m, -1).reshape(sizes);  // (..., 3, 3)
}

torch::Tensor bvh_forward_kinematics(const io::Bvh& bvh, const FkOptions& opt) {
  const int64_t frames = bvh.frames;
  const int64_t num_joints = static_cast<int64_t>(bvh.joints.size());
  LF_CHECK(num_joints > 0, "{}: BVH has no joints", bvh.path);
  LF_CHECK(bvh.motion.defined() && bvh.motion.dim() == 2 && bvh.motion.size(0) == frames &&
               bvh.motion.size(1) == bvh.num_channels(),
           "{}: motion tensor must be ({}, {}), got {}", bvh.path, frames, bvh.num_channels(),
           bvh.motion.defined() ? ::lf::detail::shape_str(bvh.motion.sizes().vec()) : std::string("undefined"));
  const auto opts = torch::TensorOptions().dtype(torch::kFloat64);
  const auto motion = bvh.motion.to(torch::kFloat64);  // (F, C)
  std::vector<torch::Tensor> world_rot(num_joints), world_pos(num_joints);
  const auto eye = torch::eye(3, opts).expand({frames, 3, 3});
  for (int64_t j = 0; j < num_joints; ++j) {
    const auto& joint = bvh.joints[j];
    auto t = torch::tensor({joint.offset[0], joint.offset[1], joint.offset[2]}, opts).expand({frames, 3}).clone();
    torch::Tensor r = eye;  // (F, 3, 3)
    for (size_t k = 0; k < joint.channels.size(); ++k) {
      const auto ch = joint.channels[k];
      const auto v = motion.select(1, joint.channel_start + static_cast<int64_t>(k));  // (F)
      const int axis = io::channel_axis(ch);
      if (io::is_rotation(ch)) {
        r = torch::matmul(r, axis_rotation(axis, v));
      } else {
        if (opt.position_adds_to_offset) {
          t.select(1, axis).add_(v);
        } else {
          t.select(1, axis).copy_(v);
        }
      }
    }
    if (joint.parent < 0) {
      world_rot[j] = r;
      world_pos[j] = t;
    } else {
      LF_INTERNAL_ASSERT(joint.parent < j, "parent after child in {}", bvh.path);
      const auto& pr = world_rot[joint.parent];
      world_pos[j] = world_pos[joint.parent] + torch::matmul(pr, t.unsqueeze(-1)).squeeze(-1);
      world_rot[j] = torch::matmul(pr, r);
    }
  }
  return torch::stack(world_pos, 1);  // (F, J, 3)
}

}  // namespace lf::data
