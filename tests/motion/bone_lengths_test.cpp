// tests/motion/bone_lengths_test.cpp — fix_bone_lengths, rebuilt one tree depth per pass, against the
// joint-by-joint definition (bone_lengths.h), batched as the Pace Controller's skeleton term calls it.
#include <gtest/gtest.h>

#include "lf/motion/bone_lengths.h"
#include "lf/motion/skeleton.h"

namespace {

namespace lm = lf::motion;
constexpr int kLeftKnee = 4;  // SMPL-22: pelvis 0 -> left hip 1 -> left knee 4

/// p'_0 = p_0, p'_j = p'_parent + L_j · unit(p_j − p_parent), joint by joint from the pelvis out.
torch::Tensor fix_joint_by_joint(const torch::Tensor& joints, const torch::Tensor& lengths) {
  std::vector<torch::Tensor> out(static_cast<size_t>(lm::kNumJoints));
  out[0] = joints.select(-2, 0);
  for (int j = 1; j < lm::kNumJoints; ++j) {
    const int p = lm::kParents[static_cast<size_t>(j)];
    auto d = joints.select(-2, j) - joints.select(-2, p);                        // (..., 3)
    auto n = d.norm(2, -1, true);
    auto unit = torch::where(n > 1e-12, d / n.clamp_min(1e-12), torch::zeros_like(d));
    out[static_cast<size_t>(j)] = out[static_cast<size_t>(p)] + unit * lengths.select(-1, j - 1).unsqueeze(-1);
  }
  return torch::stack(out, -2);                                                  // (..., 22, 3)
}

TEST(BoneLengths, DepthByDepthRebuildIsTheJointByJointDefinition) {
  torch::manual_seed(3);
  for (auto dtype : {torch::kFloat32, torch::kFloat64}) {
    auto joints = torch::randn({2, 7, lm::kNumJoints, 3}, dtype);                // (B, T, 22, 3)
    auto lengths = torch::rand({2, 1, lm::kNumBones}, dtype) * 0.4 + 0.05;       // (B, 1, 21)
    auto fixed = lm::fix_bone_lengths(joints, lengths);
    ASSERT_EQ(fixed.sizes(), joints.sizes());
    EXPECT_EQ(fixed.scalar_type(), dtype);
    // Same sums in the same order: equal to the last bit.
    EXPECT_TRUE(torch::equal(fixed, fix_joint_by_joint(joints, lengths)));
    auto err = (lm::tree_bone_lengths(fixed) - lengths).abs().max().item<double>();
    EXPECT_LT(err, dtype == torch::kFloat64 ? 1e-12 : 1e-5);
    EXPECT_TRUE(torch::equal(fixed.select(-2, 0), joints.select(-2, 0)));      // the pelvis stays
  }
}

TEST(BoneLengths, AZeroLengthBoneKeepsItsParentsPositionAndTheChildrenFollow) {
  auto joints = torch::randn({5, lm::kNumJoints, 3}, torch::kFloat64);
  joints.select(-2, lm::kLeftHip).copy_(joints.select(-2, 0));                  // pelvis -> left hip: length 0
  auto lengths = torch::full({lm::kNumBones}, 0.3, torch::kFloat64);
  auto fixed = lm::fix_bone_lengths(joints, lengths);
  EXPECT_TRUE(torch::equal(fixed.select(-2, lm::kLeftHip), fixed.select(-2, 0)));
  EXPECT_TRUE(torch::equal(fixed, fix_joint_by_joint(joints, lengths)));
  // The knee below it is still 0.3 m from the (unmoved) hip.
  auto knee = (fixed.select(-2, kLeftKnee) - fixed.select(-2, lm::kLeftHip)).norm(2, -1);
  EXPECT_LT((knee - 0.3).abs().max().item<double>(), 1e-12);
}

TEST(BoneLengths, LowestFootIsTheMinimumOverTheFourFootJoints) {
  auto joints = torch::ones({3, lm::kNumJoints, 3});
  joints.select(-1, 1).fill_(0.5);
  joints[0][lm::kFootLeft[1]][1] = -0.1;
  joints[1][lm::kFootRight[0]][1] = 0.2;
  joints[2][0][1] = -1.0;                                                        // the pelvis is not a foot
  auto low = lm::lowest_foot_height(joints);
  EXPECT_FLOAT_EQ(low[0].item<float>(), -0.1f);
  EXPECT_FLOAT_EQ(low[1].item<float>(), 0.2f);
  EXPECT_FLOAT_EQ(low[2].item<float>(), 0.5f);
}

}  // namespace
