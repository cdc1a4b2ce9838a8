// lf/motion/bone_lengths.cpp — tree bone lengths, their re-imposition, the lowest foot (see bone_lengths.h).
#include "lf/motion/bone_lengths.h"

#include <vector>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/motion/skeleton.h"

namespace lf::motion {
namespace {

constexpr double kTiny = 1e-12;  ///< a bone shorter than this has no direction

void check_joints22(const torch::Tensor& j, const char* what) {
  LF_CHECK(j.defined() && j.dim() >= 2 && j.size(-2) == kNumJoints && j.size(-1) == 3,
           "{}: got joints of shape {}, expected (..., 22, 3)", what, shape_of(j));
}

}  // namespace

torch::Tensor tree_bone_lengths(const torch::Tensor& joints) {
  check_joints22(joints, "tree_bone_lengths");
  std::vector<int64_t> child, parent;
  for (int j = 1; j < kNumJoints; ++j) {
    child.push_back(j);
    parent.push_back(kParents[static_cast<size_t>(j)]);
  }
  auto c = joints.index_select(-2, torch::tensor(child, torch::kLong).to(joints.device()));
  auto p = joints.index_select(-2, torch::tensor(parent, torch::kLong).to(joints.device()));
  return (c - p).pow(2).sum(-1).sqrt();                                          // (..., 21)
}

torch::Tensor fix_bone_lengths(const torch::Tensor& joints, const torch::Tensor& lengths) {
  check_joints22(joints, "fix_bone_lengths");
  LF_CHECK(lengths.defined() && lengths.dim() >= 1 && lengths.size(-1) == kNumBones,
           "fix_bone_lengths: got lengths of shape {}, expected (..., 21)", shape_of(lengths));
  auto len = lengths.to(joints.dtype());
  std::vector<torch::Tensor> out(static_cast<size_t>(kNumJoints));
  out[0] = joints.select(-2, 0);                                                 // (..., 3)
  for (int j = 1; j < kNumJoints; ++j) {                                        // parents precede children
    const int p = kParents[static_cast<size_t>(j)];
    auto d = joints.select(-2, j) - joints.select(-2, p);                        // (..., 3)
    auto n = d.norm(2, -1, true);                                                // (..., 1)
    auto unit = torch::where(n > kTiny, d / n.clamp_min(kTiny), torch::zeros_like(d));
    out[static_cast<size_t>(j)] = out[static_cast<size_t>(p)] + unit * len.select(-1, j - 1).unsqueeze(-1);
  }
  return torch::stack(out, -2);                                                  // (..., 22, 3)
}

torch::Tensor lowest_foot_height(const torch::Tensor& joints) {
  check_joints22(joints, "lowest_foot_height");
  auto feet = torch::tensor({kFootLeft[0], kFootLeft[1], kFootRight[0], kFootRight[1]}, torch::kLong).to(joints.device());
  return std::get<0>(joints.index_select(-2, feet).select(-1, 1).min(-1));    // (...)
}

}  // namespace lf::motion
