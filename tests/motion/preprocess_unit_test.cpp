// Property tests of lf/motion/preprocess on synthetic motion: canonical frame, floor, contacts,
// the two-person transform, mirroring and the caption swap.
#include <gtest/gtest.h>

#include <cmath>

#include "lf/core/error.h"
#include "lf/motion/features.h"
#include "lf/motion/preprocess.h"
#include "lf/motion/rotation.h"
#include "lf/motion/skeleton.h"
#include "tests/support/testing.h"

namespace lm = lf::motion;
using lf::test::AllClose;

namespace {

class Preprocess : public lf::test::SeedingFixture {};

/// A walking-ish Y-up body: random joint cloud with the hips on the x axis (left = +x),
/// turned by `yaw` about +Y, translated by `shift`, moving forward; (T, 22, 3) float32.
torch::Tensor synthetic_yup(int64_t T, double yaw, std::array<double, 3> shift) {
  auto base = torch::rand({lm::kNumJoints, 3}) * 0.4 + torch::tensor({-0.2f, 0.3f, -0.2f});
  base[lm::kLeftHip] = torch::tensor({0.1f, 0.9f, 0.0f});
  base[lm::kRightHip] = torch::tensor({-0.1f, 0.9f, 0.0f});
  base[0] = torch::tensor({0.0f, 0.95f, 0.0f});
  auto t = torch::arange(T, torch::kFloat32).reshape({T, 1, 1});
  auto walk = torch::tensor({0.0f, 0.0f, 0.02f}).reshape({1, 1, 3});
  auto jitter = 0.002 * torch::randn({T, lm::kNumJoints, 3});
  auto local = base.unsqueeze(0) + t * walk + jitter;  // faces +Z
  auto q = lm::quat_from_yaw(torch::tensor(static_cast<float>(yaw)));
  auto shift_t = torch::tensor({float(shift[0]), float(shift[1]), float(shift[2])});
  return lm::qrot(q, local) + shift_t;
}

}  // namespace

TEST_F(Preprocess, CanonicalFrameFloorAndLayout) {
  const int64_t T = 20;
  auto yup = synthetic_yup(T, 1.1, {2.0, 0.3, -1.5});
  auto rot = 0.1 * torch::randn({T, lm::kNumRotJoints, 6});
  auto raw = lm::make_raw(lm::yup_to_raw_zup(yup), rot);
  ASSERT_EQ(raw.sizes(), (torch::IntArrayRef{T, lm::kRawDim}));
  auto p = lm::process_person(raw);
  ASSERT_EQ(p.features.sizes(), (torch::IntArrayRef{T - 1, lm::kFeatDim}));
  EXPECT_EQ(p.features.scalar_type(), torch::kFloat32);
  EXPECT_EQ(p.root_pos_init_xz.scalar_type(), torch::kFloat64);
  auto pos = lm::positions(p.features);  // (T-1, 22, 3)
  // root xz at the origin at frame 0
  EXPECT_NEAR(pos[0][0][0].item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(pos[0][0][2].item<double>(), 0.0, 1e-6);
  // facing +Z: the hip vector r - l points along -X at frame 0
  auto across = pos[0][lm::kRightHip] - pos[0][lm::kLeftHip];
  EXPECT_LT(across[0].item<double>(), -0.15);
  EXPECT_NEAR(across[2].item<double>(), 0.0, 1e-6);
  // the body walks forward, i.e. +Z, after the turn
  EXPECT_GT(pos[T - 2][0][2].item<double>(), 0.3);
  // floor: min over all frames+joints (features drop the last frame, so >= 0 here)
  EXPECT_GE(pos.select(-1, 1).min().item<double>(), -1e-7);
  // root_pos_init_xz is the world root xz of frame 0 (Y-up), y zeroed
  EXPECT_TRUE(AllClose(p.root_pos_init_xz, torch::tensor({yup[0][0][0].item<double>(), 0.0, yup[0][0][2].item<double>()}), 1e-6));
  // velocities are the forward differences, rotations are copied untouched
  auto vel = lm::velocities(p.features);
  EXPECT_TRUE(AllClose(vel.slice(0, 0, T - 2), pos.slice(0, 1) - pos.slice(0, 0, -1), 1e-6));
  EXPECT_TRUE(torch::equal(lm::rotations6d(p.features), rot.slice(0, 0, T - 1)));
  // yaw of the root quaternion undoes the world yaw: q = rotation by -1.1 about +Y
  EXPECT_TRUE(AllClose(p.root_quat_init.abs(), lm::quat_from_yaw(torch::tensor(-1.1)).abs(), 0.02));
}

TEST_F(Preprocess, FootContactsUseHeightAndSpeed) {
  const int64_t T = 6;
  auto yup = torch::zeros({T, lm::kNumJoints, 3});
  yup.select(-1, 1).fill_(1.0);
  yup[0].select(-1, 1).fill_(0.0);  // floor = 0 from frame 0
  yup.select(1, lm::kLeftHip).select(-1, 0).fill_(0.1);
  yup.select(1, lm::kRightHip).select(-1, 0).fill_(-0.1);
  // left ankle low and still; left foot low but fast (0.04 m/frame -> 0.0016 m^2 > 0.001);
  // right ankle still but too high (0.13 > 0.12); right foot still at 0.04 < 0.05
  yup.select(1, 7).select(-1, 1).fill_(0.10);
  yup.select(1, 10).select(-1, 1).fill_(0.02);
  yup.select(1, 10).select(-1, 2).copy_(torch::arange(T, torch::kFloat32) * 0.04);
  yup.select(1, 8).select(-1, 1).fill_(0.13);
  yup.select(1, 11).select(-1, 1).fill_(0.04);
  auto p = lm::process_person(lm::make_raw(lm::yup_to_raw_zup(yup)));
  auto c = lm::contacts(p.features);  // (T-1, 4) = L_Ankle, L_Foot, R_Ankle, R_Foot
  auto expected = torch::tensor({1.0f, 0.0f, 0.0f, 1.0f}).expand({T - 1, 4});
  EXPECT_TRUE(torch::equal(c.slice(0, 1), expected.slice(0, 1))) << c;
  // a larger threshold turns the fast foot into a contact
  auto c2 = lm::contacts(lm::process_person(lm::make_raw(lm::yup_to_raw_zup(yup)), 0.002).features);
  EXPECT_EQ(c2[2][1].item<float>(), 1.0f);
}

TEST_F(Preprocess, RelativeAndRigidTransformPutPerson2InPerson1Frame) {
  const int64_t T = 12;
  auto y1 = synthetic_yup(T, 0.4, {0.5, 0.0, 0.2});
  auto y2 = synthetic_yup(T, -2.3, {-1.0, 0.05, 1.7});
  auto p1 = lm::process_person(lm::make_raw(lm::yup_to_raw_zup(y1)));
  auto p2 = lm::process_person(lm::make_raw(lm::yup_to_raw_zup(y2)));
  auto rel = lm::relative_transform(p1, p2);
  ASSERT_EQ(rel.sizes(), (torch::IntArrayRef{3}));
  auto f2 = lm::rigid_transform(rel, p2.features);
  // expected: person 2 floored on its own, then person 1's xz shift and rotation
  auto floored = y2.clone();
  floored.select(-1, 1).sub_(y2.select(-1, 1).min());
  auto root_xz = p1.root_pos_init_xz.to(torch::kFloat32);
  auto expected = lm::qrot(p1.root_quat_init, floored - root_xz).slice(0, 0, T - 1);
  EXPECT_TRUE(AllClose(lm::positions(f2), expected, 2e-5));
  auto expected_vel = lm::qrot(p1.root_quat_init, floored.slice(0, 1) - floored.slice(0, 0, -1));
  EXPECT_TRUE(AllClose(lm::velocities(f2), expected_vel, 2e-5));
  EXPECT_TRUE(torch::equal(f2.slice(-1, lm::kRot.begin), p2.features.slice(-1, lm::kRot.begin)));
  // the same person twice: relative = 0, rigid_transform = identity
  auto rel_self = lm::relative_transform(p1, p1);
  EXPECT_TRUE(AllClose(rel_self, torch::zeros({3}), 1e-7));
  EXPECT_TRUE(AllClose(lm::rigid_transform(rel_self, p1.features), p1.features, 1e-7));
  // batched: relative (2, 3) over features (2, T-1, 262)
  auto both = torch::stack({p2.features, p2.features});
  auto rels = torch::stack({rel, torch::zeros({3})});
  auto out = lm::rigid_transform(rels, both);
  EXPECT_TRUE(AllClose(out[0], f2, 1e-7));
  EXPECT_TRUE(AllClose(out[1], p2.features, 1e-7));
  EXPECT_THROW(lm::rigid_transform(torch::zeros({4}), p2.features), lf::Error);
}

TEST_F(Preprocess, MirrorSwapsSidesAndIsAnInvolution) {
  auto raw = torch::randn({5, lm::kRawDim});
  auto m = lm::swap_left_right(raw);
  EXPECT_TRUE(torch::equal(lm::swap_left_right(m), raw));
  auto pos = raw.slice(1, 0, 66).reshape({5, 22, 3}), mpos = m.slice(1, 0, 66).reshape({5, 22, 3});
  EXPECT_TRUE(torch::equal(mpos.select(1, 1).select(-1, 0), -pos.select(1, 2).select(-1, 0)));  // L_Hip <- R_Hip
  EXPECT_TRUE(torch::equal(mpos.select(1, 21).slice(-1, 1), pos.select(1, 20).slice(-1, 1)));
  EXPECT_TRUE(torch::equal(mpos.select(1, 15).select(-1, 0), -pos.select(1, 15).select(-1, 0)));  // head stays
  auto rot = raw.slice(1, 66).reshape({5, 21, 6}), mrot = m.slice(1, 66).reshape({5, 21, 6});
  // joint 16 (L_Shoulder, rotation index 15) <- joint 17 (index 16), comps [1,2,4] negated
  auto sign = torch::tensor({1.0f, -1.0f, -1.0f, 1.0f, -1.0f, 1.0f});
  EXPECT_TRUE(torch::equal(mrot.select(1, 15), rot.select(1, 16) * sign));
  EXPECT_TRUE(torch::equal(mrot.select(1, 2), rot.select(1, 2) * sign));  // Spine1 (joint 3) stays
  // mirroring a rotation matrix = conjugation by diag(-1, 1, 1)
  auto R = lm::rot6d_to_matrix(rot.select(1, 2));
  auto D = torch::diag(torch::tensor({-1.0f, 1.0f, 1.0f}));
  EXPECT_TRUE(AllClose(lm::rot6d_to_matrix(mrot.select(1, 2)), torch::matmul(torch::matmul(D, R), D), 1e-6));
  EXPECT_THROW(lm::swap_left_right(torch::zeros({5, 191})), lf::Error);
}

TEST(PreprocessText, SwapLeftRightTextReproducesUpstream) {
  EXPECT_EQ(lm::swap_left_right_text("one raises the left hand, the other the right hand"),
            "one raises the right hand, the other the left hand");
  EXPECT_EQ(lm::swap_left_right_text("they turn clockwise"), "they turn counterclockwise");
  // upstream quirk: "counterclockwise" contains "clockwise"
  EXPECT_EQ(lm::swap_left_right_text("they turn counterclockwise"), "they turn countercounterclockwise");
  EXPECT_EQ(lm::swap_left_right_text("leftright leftover"), "rightleft rightover");
  EXPECT_EQ(lm::swap_left_right_text("Left stays"), "Left stays");  // case-sensitive like str.replace
  EXPECT_EQ(lm::swap_left_right_text("tmp"), "right");              // the temp token leaks, as upstream
  EXPECT_EQ(lm::swap_left_right_text(""), "");
}

TEST(PreprocessAxes, YupZupAreInverse) {
  auto j = torch::randn({4, 22, 3});
  auto z = lm::yup_to_raw_zup(j);
  EXPECT_TRUE(torch::equal(z.select(-1, 1), -j.select(-1, 2)));
  EXPECT_TRUE(torch::equal(z.select(-1, 2), j.select(-1, 1)));
  EXPECT_TRUE(torch::equal(lm::raw_zup_to_yup(z), j));
  EXPECT_THROW(lm::process_person(torch::zeros({1, 192})), lf::Error);
  EXPECT_THROW(lm::process_person(torch::zeros({4, 190})), lf::Error);
}
