// tests/eval/control_metrics_test.cpp — control metrics on hand-made cases with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lf/core/error.h"
#include "lf/eval/control_metrics.h"
#include "lf/motion/skeleton.h"
#include "tests/support/testing.h"

namespace le = lf::eval;
using torch::indexing::Slice;

namespace {

torch::Tensor v(double x, double y, double z) { return torch::tensor({x, y, z}, torch::kFloat64); }

/// A circle of radius 2 in the ground plane, y = 0.9 (T, 3).
torch::Tensor circle_path(int64_t T) {
  auto th = torch::linspace(0, 2 * M_PI, T, torch::kFloat64);
  return torch::stack({2 * th.cos(), torch::full({T}, 0.9, torch::kFloat64), 2 * th.sin()}, 1);
}

/// Ground-plane mask: x and z constrained, y free (T, 3).
torch::Tensor xz_mask(int64_t T) {
  auto m = torch::zeros({T, 3}, torch::kBool);
  m.select(1, 0).fill_(true);
  m.select(1, 2).fill_(true);
  return m;
}

/// T frames of a skeleton standing 1 m above the floor with the left foot (10) at height `foot_y`
/// and x positions foot_x (T); everything else still. (T, 22, 3)
torch::Tensor foot_motion(const torch::Tensor& foot_x, double foot_y) {
  const int64_t T = foot_x.size(0);
  torch::manual_seed(0);
  auto j = (torch::rand({1, 22, 3}, torch::kFloat64) + v(0, 1, 0)).expand({T, 22, 3}).clone();
  j.select(1, le::kSkateLeftFoot).select(1, 0).copy_(foot_x);
  j.select(1, le::kSkateLeftFoot).select(1, 1).fill_(foot_y);
  return j;
}

}  // namespace

TEST(TrajectoryErrors, ConstantOffset30cm) {
  constexpr int64_t kT = 60;
  auto target = circle_path(kT);
  // Offset of 0.3 m in the ground plane (diagonal), plus a large y offset that must not count.
  auto root = target + torch::tensor({0.3 / std::sqrt(2.0), 5.0, -0.3 / std::sqrt(2.0)}, torch::kFloat64);
  target.select(1, 1).fill_(std::numeric_limits<double>::quiet_NaN());  // unconstrained y may be NaN
  auto r = le::trajectory_errors(root, target, xz_mask(kT));
  EXPECT_NEAR(r.avg_err_m, 0.3, 1e-12);
  EXPECT_EQ(r.traj_err_50cm, 0.0);
  EXPECT_EQ(r.traj_err_20cm, 1.0);
  EXPECT_EQ(r.loc_err_50cm, 0.0);
  EXPECT_EQ(r.loc_err_20cm, 1.0);
  EXPECT_EQ(r.controlled_frames, kT);
}

TEST(TrajectoryErrors, PartialMaskAndStrictThreshold) {
  constexpr int64_t kT = 20;
  auto target = torch::zeros({kT, 3}, torch::kFloat64);
  auto root = torch::zeros({kT, 3}, torch::kFloat64);
  auto mask = torch::zeros({kT, 3}, torch::kBool);
  mask.index_put_({Slice(0, 10), 0}, true);  // frames 0..9 constrain x only
  root.index_put_({Slice(0, 5), 0}, 0.6);    // e = 0.6
  root.index_put_({Slice(5, 10), 0}, 0.1);   // e = 0.1
  root.index_put_({Slice(5, 10), 2}, 3.0);   // unconstrained z error ignored
  root.index_put_({Slice(10, kT)}, 9.0);     // uncontrolled frames ignored
  auto r = le::trajectory_errors(root, target, mask);
  EXPECT_EQ(r.controlled_frames, 10);
  EXPECT_NEAR(r.avg_err_m, (5 * 0.6 + 5 * 0.1) / 10, 1e-12);
  EXPECT_EQ(r.traj_err_50cm, 1.0);
  EXPECT_EQ(r.traj_err_20cm, 1.0);
  EXPECT_DOUBLE_EQ(r.loc_err_50cm, 0.5);
  EXPECT_DOUBLE_EQ(r.loc_err_20cm, 0.5);
  // Strict ">": an error of exactly 0.5 m is not a failure.
  auto exact = torch::zeros({kT, 3}, torch::kFloat64);
  exact.select(1, 0).fill_(0.5);
  auto r2 = le::trajectory_errors(exact, target, mask);
  EXPECT_EQ(r2.traj_err_50cm, 0.0);
  EXPECT_EQ(r2.loc_err_50cm, 0.0);
  EXPECT_EQ(r2.loc_err_20cm, 1.0);
  EXPECT_THROW(le::trajectory_errors(root, target, torch::zeros({kT, 3}, torch::kBool)), lf::Error);
  EXPECT_THROW(le::trajectory_errors(root, target.narrow(0, 0, 5), mask), lf::Error);
}

TEST(FootSkating, SlidingFootByHand) {
  constexpr int64_t kT = 11;  // 10 transitions
  constexpr double kStep = 0.05;  // m per frame = 1.5 m/s at 30 fps
  // Foot slides during transitions 3, 4, 5 only: speed [0,0,0,1.5,1.5,1.5,0,0,0,0];
  // 5-frame zero-padded average at 3..5 = 0.9 (> 0.5) -> 3 skating transitions of 10.
  auto x = torch::zeros({kT}, torch::kFloat64);
  for (int64_t t = 4; t < kT; ++t) x[t] = kStep * static_cast<double>(std::min<int64_t>(t - 3, 3));
  EXPECT_DOUBLE_EQ(le::foot_skating_ratio(foot_motion(x, 0.01)), 0.3);
  // Foot lifted above 5 cm: no contact, no skating.
  EXPECT_DOUBLE_EQ(le::foot_skating_ratio(foot_motion(x, 0.06)), 0.0);
  // A single 1.5 m/s transition: its window average 0.3 <= 0.5 -> not skating.
  auto x1 = torch::zeros({kT}, torch::kFloat64);
  x1.index_put_({Slice(4, kT)}, kStep);
  EXPECT_DOUBLE_EQ(le::foot_skating_ratio(foot_motion(x1, 0.01)), 0.0);
  // A single 3 m/s transition (0.1 m/frame): average 0.6 -> skating 1/10 at 30 fps, but at
  // 20 fps it is 2 m/s with average 0.4 -> none.
  auto x2 = torch::zeros({kT}, torch::kFloat64);
  x2.index_put_({Slice(4, kT)}, 2 * kStep);
  EXPECT_DOUBLE_EQ(le::foot_skating_ratio(foot_motion(x2, 0.01)), 0.1);
  EXPECT_DOUBLE_EQ(le::foot_skating_ratio(foot_motion(x2, 0.01), 20.0), 0.0);
  // Three 1.5 m/s transitions at 20 fps are 1.0 m/s with averages 0.6 -> still 3 of 10.
  EXPECT_DOUBLE_EQ(le::foot_skating_ratio(foot_motion(x, 0.01), 20.0), 0.3);
  // Right foot skating in other transitions adds up ("either foot").
  auto both = foot_motion(x, 0.01);
  auto right = both.select(1, le::kSkateRightFoot);
  right.select(1, 1).fill_(0.0);
  auto rz = torch::zeros({kT}, torch::kFloat64);
  for (int64_t t = 1; t < kT; ++t) rz[t] = kStep * static_cast<double>(std::min<int64_t>(t, 3));  // transitions 0..2
  right.select(1, 2).copy_(rz);
  EXPECT_DOUBLE_EQ(le::foot_skating_ratio(both), 0.6);
  EXPECT_THROW(le::foot_skating_ratio(both.narrow(0, 0, 1)), lf::Error);
}

TEST(PelvisHeight, IsTheMedianPelvisHeightAboveTheLowestFootJoint) {
  // Standing: pelvis at 0.9 m, feet at 0.05 / 0.10 m (ankles higher): 0.85 m in every frame.
  auto j = torch::zeros({5, 22, 3}, torch::kFloat64);
  j.select(1, 0).select(-1, 1).fill_(0.9);
  for (int64_t f : {7, 8}) j.select(1, f).select(-1, 1).fill_(0.10);    // ankles
  for (int64_t f : {10, 11}) j.select(1, f).select(-1, 1).fill_(0.05);  // feet
  EXPECT_NEAR(le::pelvis_height(j), 0.85, 1e-12);
  // Lifted rigidly by 0.3 m: the same posture, the same height above the feet.
  EXPECT_NEAR(le::pelvis_height(j + torch::tensor({0.0, 0.3, 0.0}, torch::kFloat64)), 0.85, 1e-12);
  // Two of five frames crouched to 0.55 m: the median is still 0.85; three of five: 0.55.
  j[0][0][1] = 0.6;
  j[1][0][1] = 0.6;
  EXPECT_NEAR(le::pelvis_height(j), 0.85, 1e-12);
  j[2][0][1] = 0.6;
  EXPECT_NEAR(le::pelvis_height(j), 0.55, 1e-12);
}

TEST(RootJitter, IsZeroOnAStraightWalkAndTheSizeOfAFrameToFrameJump) {
  constexpr int64_t kT = 20;
  auto j = torch::zeros({kT, 22, 3}, torch::kFloat64);
  // A straight walk at a constant speed: every frame is its window's mean.
  j.select(1, 0).select(-1, 2).copy_(torch::arange(kT, torch::kFloat64) * 0.05);
  EXPECT_NEAR(le::root_jitter(j), 0.0, 1e-12);
  // Every other frame 0.1 m to the side: a window centred on a shifted frame holds 3 shifted frames
  // (mean 0.06, the middle 0.04 off it), one centred on an unshifted frame holds 2 (mean 0.04, the
  // middle 0.04 off): 0.04 everywhere.
  auto shaken = j.clone();
  for (int64_t t = 0; t < kT; t += 2) shaken[t][0][0] = 0.1;
  EXPECT_NEAR(le::root_jitter(shaken), 0.04, 1e-12);
  EXPECT_EQ(le::root_jitter(j.narrow(0, 0, 4)), 0.0);  // shorter than a window
}

TEST(RootSpeed, IsTheMeanHorizontalPelvisSpeedAndIgnoresHeight) {
  constexpr int64_t kT = 31;
  auto j = torch::zeros({kT, 22, 3}, torch::kFloat64);
  // 3 cm a frame along x and 4 cm along z: 5 cm a frame, 1.5 m/s at 30 fps; bobbing up and down
  // (y) is not walking and does not count.
  auto t = torch::arange(kT, torch::kFloat64);
  j.select(1, 0).select(-1, 0).copy_(t * 0.03);
  j.select(1, 0).select(-1, 2).copy_(t * 0.04);
  j.select(1, 0).select(-1, 1).copy_(0.9 + 0.05 * (t * 0.7).sin());
  EXPECT_NEAR(le::root_speed(j), 1.5, 1e-9);
  EXPECT_NEAR(le::root_speed(j, 20.0), 1.0, 1e-9);
  // Standing still from frame 15 on (where it already is): 15 of the 30 transitions move, half the pace.
  auto half = j.clone();
  half.narrow(0, 16, 15).select(1, 0).narrow(-1, 0, 1).fill_(0.45);
  half.narrow(0, 16, 15).select(1, 0).narrow(-1, 2, 1).fill_(0.6);
  EXPECT_NEAR(le::root_speed(half), 0.75, 1e-9);
  EXPECT_THROW(le::root_speed(j.narrow(0, 0, 1)), lf::Error);
}

TEST(RootDistance, IsTheHorizontalPelvisDistanceOverTheFrames) {
  auto a = torch::zeros({3, 22, 3}, torch::kFloat64);
  auto b = a.clone();
  b.select(1, 0).select(-1, 0).copy_(torch::tensor({0.5, 1.0, 3.0}, torch::kFloat64));
  b.select(1, 0).select(-1, 1).fill_(2.0);  // height does not count
  const auto d = le::root_distance(a, b);
  EXPECT_NEAR(d.min_m, 0.5, 1e-12);
  EXPECT_NEAR(d.mean_m, 1.5, 1e-12);
  EXPECT_NEAR(d.max_m, 3.0, 1e-12);
  EXPECT_THROW(le::root_distance(a, b.narrow(0, 0, 2)), lf::Error);
}

TEST(BoneLengthStd, ConstantAndOneVaryingBone) {
  torch::manual_seed(1);
  auto pose = torch::randn({1, 22, 3}, torch::kFloat64);
  auto still = pose.expand({8, 22, 3}).clone();
  EXPECT_NEAR(le::bone_length_std(still), 0.0, 1e-12);
  // Rigid motion (translation) keeps bone lengths.
  auto moving = still + torch::arange(8, torch::kFloat64).view({8, 1, 1}) * 0.1;
  EXPECT_NEAR(le::bone_length_std(moving), 0.0, 1e-12);
  // Head (leaf joint 15) moved 0.2 m along its bone in frame 1: that bone has lengths L, L+0.2
  // (population std 0.1), the other 20 bones 0 -> mean 0.1 / 21.
  auto two = pose.expand({2, 22, 3}).clone();
  auto dir = pose[0][15] - pose[0][12];
  two[1][15] += 0.2 * dir / dir.norm();
  EXPECT_NEAR(le::bone_length_std(two), 0.1 / lf::motion::kNumBones, 1e-12);
}
