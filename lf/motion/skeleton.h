// lf/motion/skeleton.h — the SMPL-22 body skeleton used by InterGen (spec §1.1, §1.3): joint
// names and parents, the kinematic chains of the loss / renderer, the face and foot joints of
// the preprocessing, the left/right chains of the mirror augmentation, and the 21 bones.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lf::motion {

constexpr int64_t kNumJoints = 22;
constexpr int64_t kRootJoint = 0;  ///< the pelvis, root of the kinematic tree
constexpr int64_t kNumRotJoints = kNumJoints - 1;  ///< 6D rotations cover joints 1..21 (no root)
constexpr int64_t kNumBones = 21;

/// SMPL order: 0 Pelvis, 1 L_Hip, 2 R_Hip, ... 21 R_Wrist.
extern const std::array<const char*, kNumJoints> kJointNames;
/// SMPL parents; -1 for the root.
constexpr std::array<int, kNumJoints> kParents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7,
                                                  8,  9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
/// utils/paramUtil.py:t2m_kinematic_chain: right leg, left leg, spine+head, right arm, left arm.
extern const std::vector<std::vector<int>> kKinematicChain;

/// utils/utils.py:face_joint_indx = r_hip, l_hip, r_shoulder, l_shoulder.
constexpr std::array<int, 4> kFaceJoints = {2, 1, 17, 16};
constexpr int kRightHip = 2, kLeftHip = 1;
/// Foot joints: (ankle, foot) per side; contacts are stored in the order L_Ankle, L_Foot, R_Ankle, R_Foot.
constexpr std::array<int, 2> kFootLeft = {7, 10};
constexpr std::array<int, 2> kFootRight = {8, 11};
/// Contact height thresholds in metres for (ankle, foot).
constexpr std::array<double, 2> kFootHeightThresh = {0.12, 0.05};

/// Mirror chains of utils/utils.py:swap_left_right_position (body joints only).
constexpr std::array<int, 8> kRightChain = {2, 5, 8, 11, 14, 17, 19, 21};
constexpr std::array<int, 8> kLeftChain = {1, 4, 7, 10, 13, 16, 18, 20};

/// A bone = (parent joint, child joint) of consecutive joints in a kinematic chain.
using Bone = std::pair<int, int>;
/// The 21 bones of kKinematicChain, chain by chain, root side first.
const std::vector<Bone>& bones();

/// The joint swapped with `j` by mirroring (itself for the spine joints).
int mirror_joint(int j);
/// Index of a joint by SMPL name ("L_Hip"); throws lf::Error naming the unknown name.
int joint_index(const std::string& name);

}  // namespace lf::motion
