// tests/data/bvh_smpl_test.cpp — BVH forward kinematics and the BVH -> SMPL-22 mapping on the
// real clips in ../shared/data: the CMU two-person pair (distance profile, agreement with the
// derived SMPL-22 npy) and the AIST++ SMPL BVH (exact FK at 30 fps), plus small synthetic checks.
#include <gtest/gtest.h>

#include <cmath>

#include "lf/core/error.h"
#include "lf/data/bvh_fk.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/io/bvh.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "tests/support/testing.h"

namespace {

using lf::io::Bvh;
using lf::test::shared_path;
using lf::test::source_path;

const char* kCmuDir = "data/two_person/cmu_18_01_19_01_walk_shake_hands/";

lf::data::BvhSmplConfig load_map(const std::string& rel) {
  lf::data::BvhSmplConfig cfg;
  lf::io::load_config(source_path(rel), cfg);
  return cfg;
}

/// Horizontal (xz, Y up) root-to-root distance per frame: (T).
torch::Tensor root_distance(const torch::Tensor& pair /*(2, T, 22, 3)*/) {
  auto d = pair.select(0, 0).select(1, 0) - pair.select(0, 1).select(1, 0);  // (T, 3)
  return torch::sqrt(d.select(1, 0).pow(2) + d.select(1, 2).pow(2));
}

TEST(Bvh, ReadsTheRealCmuAndAistFiles) {
  Bvh cmu = lf::io::read_bvh(shared_path("data/two_person/cmu_18_01_19_01_walk_shake_hands/18_01.bvh"));
  int ends = 0;
  for (const auto& j : cmu.joints) ends += j.end_site ? 1 : 0;
  EXPECT_EQ(static_cast<int>(cmu.joints.size()) - ends, 31);
  EXPECT_EQ(cmu.frames, 304);
  EXPECT_NEAR(1.0 / cmu.frame_time, 120.0, 0.01);
  EXPECT_EQ(cmu.num_channels(), 6 + 30 * 3);
  EXPECT_EQ(cmu.motion.size(0), 304);
  EXPECT_NEAR(cmu.motion[0][0].item<double>(), 9.2465, 1e-12);

  Bvh aist = lf::io::read_bvh(shared_path("data/single_person/aistpp_smpl/template_smpl24.bvh"));
  EXPECT_EQ(aist.frames, 720);
  EXPECT_EQ(aist.joints[0].name, "Hips");
  EXPECT_EQ(aist.num_channels(), 6 + 21 * 3);
  EXPECT_NEAR(aist.motion[0][0].item<double>(), -0.159536, 1e-12);

  Bvh hop = lf::io::read_bvh(shared_path("data/single_person/cmu_131_bvh11/scaled_131_03.bvh"));
  EXPECT_EQ(hop.frames, 1248);
}

TEST(BvhFk, TwoJointChainByHand) {
  // Frame 0: root rotated +90 deg about Z, so child offset (0,1,0) -> (-1,0,0); the child is
  // rotated +90 about X, so the end site offset (0,0.5,0) -> Rz*Rx*(0,.5,0) = (0,0,.5).
  // Root position channels replace the root OFFSET (1,2,3) by default, add to it on request.
  const char* text =
      "HIERARCHY\nROOT A\n{\n OFFSET 1 2 3\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      " JOINT B\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Xrotation Zrotation Yrotation\n  End Site\n  {\n   OFFSET 0 0.5 0\n  }\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0 90 0 0 90 0 0\n0.5 0 0 0 0 0 0 0 0\n";
  Bvh b = lf::io::parse_bvh(text, "chain.bvh");
  auto p = lf::data::bvh_forward_kinematics(b);  // (2, 3, 3)
  ASSERT_EQ(p.sizes().vec(), (std::vector<int64_t>{2, 3, 3}));
  auto m = [](std::vector<double> v) { return torch::tensor(v, torch::kFloat64).reshape({3, 3}); };
  EXPECT_TRUE(lf::test::AllClose(p[0], m({0, 0, 0, -1, 0, 0, -1, 0, 0.5}), 1e-12));
  EXPECT_TRUE(lf::test::AllClose(p[1], m({0.5, 0, 0, 0.5, 1, 0, 0.5, 1.5, 0}), 1e-12));
  lf::data::FkOptions add;
  add.position_adds_to_offset = true;
  auto q = lf::data::bvh_forward_kinematics(b, add);
  EXPECT_TRUE(lf::test::AllClose(q[0], m({1, 2, 3, 0, 2, 3, 0, 2, 3.5}), 1e-12));
  EXPECT_TRUE(lf::test::AllClose(q[1], m({1.5, 2, 3, 1.5, 3, 3, 1.5, 3.5, 3}), 1e-12));
}

TEST(BvhFk, RotationOrderIsIntrinsicInListedOrder) {
  // Same angles, orders ZXY vs YXZ, must give R = Rz*Rx*Ry vs Ry*Rx*Rz applied to the offset.
  auto make = [](const char* order) {
    std::string t = std::string("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 ") + order +
                    "\n End Site\n {\n  OFFSET 0.3 1 -0.2\n }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n30 -50 70\n";
    return lf::data::bvh_forward_kinematics(lf::io::parse_bvh(t, order))[0][1];  // (3)
  };
  auto v = torch::tensor({0.3, 1.0, -0.2}, torch::kFloat64).unsqueeze(-1);
  auto deg = [](double d) { return torch::tensor(d, torch::kFloat64); };
  using lf::data::axis_rotation;
  auto zxy = torch::matmul(torch::matmul(axis_rotation(2, deg(30)), axis_rotation(0, deg(-50))), axis_rotation(1, deg(70)));
  auto yxz = torch::matmul(torch::matmul(axis_rotation(1, deg(30)), axis_rotation(0, deg(-50))), axis_rotation(2, deg(70)));
  EXPECT_TRUE(lf::test::AllClose(make("Zrotation Xrotation Yrotation"), torch::matmul(zxy, v).squeeze(-1), 1e-12));
  EXPECT_TRUE(lf::test::AllClose(make("Yrotation Xrotation Zrotation"), torch::matmul(yxz, v).squeeze(-1), 1e-12));
  EXPECT_GT((make("Zrotation Xrotation Yrotation") - make("Yrotation Xrotation Zrotation")).abs().max().item<double>(), 0.1);
  // Right-handed: +90 about Z takes +X to +Y.
  auto rz = axis_rotation(2, deg(90));
  EXPECT_NEAR(rz[1][0].item<double>(), 1.0, 1e-12);
}

TEST(BvhToSmpl, ResampleDecimatesOrInterpolates) {
  auto x = torch::arange(10, torch::kFloat64).reshape({10, 1}) * 2.0;  // value = 2 * frame
  auto dec = lf::data::resample_frames(x, 120.0005, 30.0);
  EXPECT_EQ(dec.size(0), 3);  // frames 0, 4, 8
  EXPECT_DOUBLE_EQ(dec[2][0].item<double>(), 16.0);
  auto lin = lf::data::resample_frames(x, 25.0, 10.0);  // times 0, .1, ... ,.3 s <= 9/25 s -> 4 frames
  ASSERT_EQ(lin.size(0), 4);
  EXPECT_NEAR(lin[1][0].item<double>(), 5.0, 1e-12);   // frame 2.5
  EXPECT_NEAR(lin[3][0].item<double>(), 15.0, 1e-12);  // frame 7.5
}

TEST(BvhToSmpl, ConfigAndJointMapErrorsNameTheProblem) {
  lf::data::BvhSmplConfig cfg = load_map("configs/data/cmu_smpl22.yaml");
  EXPECT_EQ(cfg.joints.size(), 22u);
  auto bad = cfg;
  bad.joints.pop_back();
  EXPECT_THROW(bad.validate(), lf::Error);
  bad = cfg;
  bad.joints[6] = "Spine+";
  try {
    bad.validate();
    FAIL();
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("joints[6] (Spine2)"), std::string::npos) << e.what();
  }
  Bvh aist = lf::io::read_bvh(shared_path("data/single_person/aistpp_smpl/template_smpl24.bvh"));
  try {
    lf::data::resolve_joint_map(aist, cfg);  // CMU names on the SMPL BVH
    FAIL();
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint map entry 10 (L_Foot) 'LeftToeBase': no joint named 'LeftToeBase'"), std::string::npos) << e.what();
  }
}

TEST(BvhToSmpl, AistSmplBvhMatchesExactFkNpy) {
  Bvh b = lf::io::read_bvh(shared_path("data/single_person/aistpp_smpl/template_smpl24.bvh"));
  auto cfg = load_map("configs/data/smpl_bvh_smpl22.yaml");
  auto joints = lf::data::bvh_to_smpl22(b, cfg);  // (360, 22, 3)
  auto ref = lf::io::read_npy(
      shared_path("data/single_person/aistpp_smpl/derived_smpl22/gBR_sBM_cAll_d04_mBR0_ch01_smpl22_30fps.npy"));
  ASSERT_EQ(joints.sizes().vec(), ref.sizes().vec());
  const double err = (joints - ref.to(torch::kFloat64)).abs().max().item<double>();
  RecordProperty("max_abs_err_m", std::to_string(err));
  std::printf("AIST++ FK vs derived npy: max abs err %.3g m\n", err);
  EXPECT_LT(err, 1e-4);
}

TEST(BvhToSmpl, CmuPairDistanceProfileAsRecorded) {
  auto cfg = load_map("configs/data/cmu_smpl22.yaml");
  std::vector<Bvh> pair = {lf::io::read_bvh(shared_path(std::string(kCmuDir) + "18_01.bvh")),
                           lf::io::read_bvh(shared_path(std::string(kCmuDir) + "19_01.bvh"))};
  auto j = lf::data::bvh_characters_to_smpl22(pair, cfg);  // (2, 76, 22, 3)
  ASSERT_EQ(j.sizes().vec(), (std::vector<int64_t>{2, 76, 22, 3}));
  auto d = root_distance(j);
  const double start = d[0].item<double>(), closest = d.min().item<double>(), end = d[-1].item<double>();
  std::printf("CMU root distance: start %.4f closest %.4f end %.4f m\n", start, closest, end);
  EXPECT_NEAR(start, 1.98, 0.05);
  EXPECT_NEAR(closest, 0.74, 0.05);
  EXPECT_NEAR(end, 1.78, 0.05);
}

TEST(BvhToSmpl, CmuMappingMatchesDerivedApproxNpy) {
  auto cfg = load_map("configs/data/cmu_smpl22.yaml");
  const char* bvhs[] = {"18_01.bvh", "19_01.bvh"};
  const char* npys[] = {"derived_smpl22_approx/person1_18_01.npy", "derived_smpl22_approx/person2_19_01.npy"};
  for (int p = 0; p < 2; ++p) {
    auto j = lf::data::bvh_to_smpl22(lf::io::read_bvh(shared_path(std::string(kCmuDir) + bvhs[p])), cfg);
    auto ref = lf::io::read_npy(shared_path(std::string(kCmuDir) + npys[p])).to(torch::kFloat64);  // (76, 22, 3)
    ASSERT_EQ(j.sizes().vec(), ref.sizes().vec());
    auto err = (j - ref).norm(2, -1).amax(0);  // (22) worst per joint
    double worst_plain = 0, worst_mid = 0;
    for (int k = 0; k < 22; ++k) {
      const bool mid = cfg.joints[k].find('+') != std::string::npos;
      double e = err[k].item<double>();
      (mid ? worst_mid : worst_plain) = std::max(mid ? worst_mid : worst_plain, e);
    }
    std::printf("person %d: worst plain joint %.3g m, worst midpoint joint %.3g m\n", p + 1, worst_plain, worst_mid);
    // Observed 1.3e-5 .. 1.6e-5 m: the derived file used exactly this joint map.
    EXPECT_LT(worst_plain, 1e-4);
    EXPECT_LT(worst_mid, 1e-4);
  }
}

}  // namespace
