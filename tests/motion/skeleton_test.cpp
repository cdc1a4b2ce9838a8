// Tests of lf/motion/skeleton: SMPL-22 tables, bones derived from the chains, mirror map.
#include <gtest/gtest.h>

#include <set>

#include "lf/core/error.h"
#include "lf/motion/skeleton.h"

namespace lm = lf::motion;

TEST(Skeleton, BonesFollowTheChainsAndAgreeWithParents) {
  const auto& b = lm::bones();
  ASSERT_EQ(static_cast<int64_t>(b.size()), lm::kNumBones);
  std::set<int> children;
  for (const auto& [parent, child] : b) {
    EXPECT_EQ(lm::kParents[child], parent) << "bone " << parent << "->" << child;
    children.insert(child);
  }
  // every non-root joint is the child of exactly one bone
  EXPECT_EQ(static_cast<int64_t>(children.size()), lm::kNumJoints - 1);
  EXPECT_EQ(children.count(0), 0u);
  EXPECT_EQ(b.front(), lm::Bone(0, 2));
  EXPECT_EQ(b.back(), lm::Bone(18, 20));
}

TEST(Skeleton, NamesAndIndices) {
  EXPECT_EQ(lm::joint_index("Pelvis"), 0);
  EXPECT_EQ(lm::joint_index("R_Hip"), 2);
  EXPECT_EQ(lm::joint_index("R_Wrist"), 21);
  EXPECT_EQ(lm::joint_index("L_Foot"), lm::kFootLeft[1]);
  EXPECT_EQ(lm::joint_index("R_Shoulder"), lm::kFaceJoints[2]);
  EXPECT_THROW(lm::joint_index("Tail"), lf::Error);
}

TEST(Skeleton, MirrorMapIsAnInvolutionSwappingLeftAndRightNames) {
  for (int j = 0; j < lm::kNumJoints; ++j) {
    int m = lm::mirror_joint(j);
    EXPECT_EQ(lm::mirror_joint(m), j);
    std::string a = lm::kJointNames[j], b = lm::kJointNames[m];
    if (a[0] == 'L' && a[1] == '_') {
      EXPECT_EQ(b, "R_" + a.substr(2));
    } else if (a[0] == 'R' && a[1] == '_') {
      EXPECT_EQ(b, "L_" + a.substr(2));
    } else {
      EXPECT_EQ(m, j) << a;
    }
  }
  EXPECT_THROW(lm::mirror_joint(22), lf::Error);
}
