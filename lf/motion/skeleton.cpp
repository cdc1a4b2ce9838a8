// lf/motion/skeleton.cpp — SMPL-22 tables and the derived bone list / mirror map.
#include "lf/motion/skeleton.h"

#include "lf/core/error.h"

namespace lf::motion {

const std::array<const char*, kNumJoints> kJointNames = {
    "Pelvis",     "L_Hip",      "R_Hip",      "Spine1",   "L_Knee",   "R_Knee",
    "Spine2",     "L_Ankle",    "R_Ankle",    "Spine3",   "L_Foot",   "R_Foot",
    "Neck",       "L_Collar",   "R_Collar",   "Head",     "L_Shoulder", "R_Shoulder",
    "L_Elbow",    "R_Elbow",    "L_Wrist",    "R_Wrist"};

const std::vector<std::vector<int>> kKinematicChain = {
    {0, 2, 5, 8, 11}, {0, 1, 4, 7, 10}, {0, 3, 6, 9, 12, 15}, {9, 14, 17, 19, 21}, {9, 13, 16, 18, 20}};

const std::vector<Bone>& bones() {
  static const std::vector<Bone> list = [] {
    std::vector<Bone> out;
    for (const auto& chain : kKinematicChain)
      for (size_t i = 1; i < chain.size(); ++i) out.emplace_back(chain[i - 1], chain[i]);
    LF_INTERNAL_ASSERT(static_cast<int64_t>(out.size()) == kNumBones, "got {} bones", out.size());
    return out;
  }();
  return list;
}

int mirror_joint(int j) {
  LF_CHECK(j >= 0 && j < kNumJoints, "mirror_joint: joint index {} out of range [0, {})", j, kNumJoints);
  for (size_t i = 0; i < kLeftChain.size(); ++i) {
    if (kLeftChain[i] == j) return kRightChain[i];
    if (kRightChain[i] == j) return kLeftChain[i];
  }
  return j;
}

int joint_index(const std::string& name) {
  for (int j = 0; j < kNumJoints; ++j)
    if (name == kJointNames[j]) return j;
  LF_CHECK(false, "joint_index: unknown SMPL-22 joint name '{}' (expected e.g. 'Pelvis', 'L_Hip')", name);
  return -1;
}

}  // namespace lf::motion
