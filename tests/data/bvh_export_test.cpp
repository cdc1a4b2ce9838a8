// tests/data/bvh_export_test.cpp — BVH / JSON / NPY export: SMPL-22 joints -> BVH text -> lf::io
// BVH reader -> forward kinematics reproduces the joints within 1 cm on real mocap (CMU two-person
// clip, AIST++ dance), the hierarchy / channels are as documented, the root yaw is recovered, and
// the JSON / InterGen-NPY exports hold the right numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "lf/core/error.h"
#include "lf/data/bvh_export.h"
#include "lf/data/bvh_fk.h"
#include "lf/io/bvh.h"
#include "lf/io/npy.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"
#include "tests/support/testing.h"

namespace lf::data {
namespace {

constexpr double kRoundTripTolM = 0.01;  ///< bound: 1 cm, max over joints and frames
const char* kCmu1 = "data/two_person/cmu_18_01_19_01_walk_shake_hands/derived_smpl22_approx/person1_18_01.npy";
const char* kCmu2 = "data/two_person/cmu_18_01_19_01_walk_shake_hands/derived_smpl22_approx/person2_19_01.npy";
const char* kAist = "data/single_person/aistpp_smpl/derived_smpl22/gBR_sBM_cAll_d04_mBR0_ch01_smpl22_30fps.npy";

torch::Tensor load(const char* rel) { return io::read_npy(test::shared_path(rel)).to(torch::kFloat64); }

/// FK of a parsed BVH, SMPL-22 joints of the character whose names start with `prefix`: (T, 22, 3).
torch::Tensor smpl_joints_of(const io::Bvh& bvh, const std::string& prefix) {
  auto pos = bvh_forward_kinematics(bvh);  // (T, J, 3)
  std::vector<int64_t> idx;
  for (const char* n : motion::kJointNames) {
    const int k = bvh.find_joint(prefix + n);
    EXPECT_GE(k, 0) << prefix + n;
    idx.push_back(std::max(k, 0));
  }
  return pos.index_select(1, torch::tensor(idx));
}

double round_trip_error(const torch::Tensor& joints, const BvhExportOptions& opt = {}) {
  const io::Bvh bvh = io::parse_bvh(bvh_text(joints, opt), "export");
  return (smpl_joints_of(bvh, "") - joints).norm(2, -1).max().item<double>();
}

TEST(BvhExport, RoundTripWithin1cmOnRealMocap) {
  for (const char* rel : {kCmu1, kCmu2, kAist}) {
    const auto j = load(rel);
    const double err = round_trip_error(j);
    std::printf("[ bvh ] %s: T=%lld, max round-trip error %.3f mm\n", rel, static_cast<long long>(j.size(0)),
                err * 1e3);
    EXPECT_LT(err, kRoundTripTolM) << rel;
  }
  // The other rest pose changes only the rotations, not the positions.
  BvhExportOptions down;
  down.rest = "apose_down";
  EXPECT_LT(round_trip_error(load(kCmu1), down), kRoundTripTolM);
}

TEST(BvhExport, AistRoundTripIsNearlyExact) {
  // The AIST++ joints are exact FK of a rigid SMPL skeleton: the fit must reproduce them to ~1e-5 m.
  EXPECT_LT(round_trip_error(load(kAist)), 1e-4);
}

TEST(BvhExport, HierarchyChannelsAndRestPose) {
  const auto j = load(kCmu1);
  const io::Bvh bvh = io::parse_bvh(bvh_text(j), "export");
  ASSERT_EQ(bvh.joints.size(), 22u + 5u);  // 22 joints + end sites of the feet, head and wrists
  EXPECT_EQ(bvh.frames, j.size(0));
  EXPECT_NEAR(bvh.frame_time, 1.0 / 30.0, 1e-8);
  using io::BvhChannel;
  const auto& root = bvh.joints[0];
  EXPECT_EQ(root.name, "Pelvis");
  EXPECT_EQ(root.channels, (std::vector<BvhChannel>{BvhChannel::kXposition, BvhChannel::kYposition,
                                                    BvhChannel::kZposition, BvhChannel::kZrotation,
                                                    BvhChannel::kXrotation, BvhChannel::kYrotation}));
  for (int k = 0; k < motion::kNumJoints; ++k) {
    const int b = bvh.find_joint(motion::kJointNames[k]);
    ASSERT_GE(b, 0);
    const int parent = motion::kParents[k];
    EXPECT_EQ(bvh.joints[b].parent, parent < 0 ? -1 : bvh.find_joint(motion::kJointNames[parent]));
    if (k > 0) {
      EXPECT_EQ(bvh.joints[b].channels,
                (std::vector<BvhChannel>{BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation}));
    }
  }
  // Rest offsets: bone lengths are the clip's mean lengths; T-pose arms along +-X, legs along -Y.
  auto off = [&](const char* n) {
    const auto& o = bvh.joints[bvh.find_joint(n)].offset;
    return torch::tensor({o[0], o[1], o[2]}, torch::kFloat64);
  };
  auto mean_len = [&](int c) { return (j.select(1, c) - j.select(1, motion::kParents[c])).norm(2, -1).mean().item<double>(); };
  EXPECT_NEAR(off("L_Elbow")[0].item<double>(), mean_len(18), 1e-6);
  EXPECT_NEAR(off("R_Elbow")[0].item<double>(), -mean_len(19), 1e-6);
  EXPECT_NEAR(off("L_Knee")[1].item<double>(), -mean_len(4), 1e-6);
  EXPECT_LT(off("L_Knee")[1].item<double>(), -0.3);
  EXPECT_GT(off("L_Hip")[0].item<double>(), 0.03);   // left hip at +X: the pelvis faces +Z at rest
  EXPECT_LT(off("R_Hip")[0].item<double>(), -0.03);
  EXPECT_GT(off("Spine1")[1].item<double>(), 0.05);
}

TEST(BvhExport, RootYawIsRecoveredFromHipsAndSpine) {
  const auto j = load(kCmu1);
  const double yaw = 70.0;
  auto ry = axis_rotation(1, torch::tensor(yaw, torch::kFloat64));  // (3, 3)
  const auto turned = torch::matmul(j, ry.transpose(0, 1));          // p' = R p
  auto root_rot = [](const BvhFit& f) {                               // (T, 3, 3) = Rz Rx Ry
    auto e = f.euler_zxy.select(1, 0);
    return torch::matmul(torch::matmul(axis_rotation(2, e.select(1, 0)), axis_rotation(0, e.select(1, 1))),
                         axis_rotation(1, e.select(1, 2)));
  };
  const auto r0 = root_rot(fit_bvh(j)), r1 = root_rot(fit_bvh(turned));
  EXPECT_TRUE(test::AllClose(r1, torch::matmul(ry, r0), 1e-6));
  // Rotations are solved from the data: the turned clip's root orientation differs by the yaw.
  EXPECT_GT((r1 - r0).abs().max().item<double>(), 0.5);
}

TEST(BvhExport, TwoCharacterFileHoldsBothRoots) {
  const auto a = load(kCmu1), b = load(kCmu2);
  const int64_t T = std::min(a.size(0), b.size(0));
  const auto pair = torch::stack({a.slice(0, 0, T), b.slice(0, 0, T)});  // (2, T, 22, 3)
  const io::Bvh bvh = io::parse_bvh(bvh_text(pair), "pair");
  EXPECT_EQ(bvh.joints.size(), 2u * 27u);
  int roots = 0;
  for (const auto& jt : bvh.joints) roots += jt.parent < 0 && !jt.end_site;
  EXPECT_EQ(roots, 2);
  EXPECT_EQ(bvh.joints[0].name, "p1_Pelvis");
  EXPECT_LT((smpl_joints_of(bvh, "p1_") - pair[0]).norm(2, -1).max().item<double>(), kRoundTripTolM);
  EXPECT_LT((smpl_joints_of(bvh, "p2_") - pair[1]).norm(2, -1).max().item<double>(), kRoundTripTolM);
  // Same world frame: the persons stay apart as in the input (root-to-root ~2 m at the start).
  const double d0 = (pair[0][0][0] - pair[1][0][0]).norm().item<double>();
  const auto fk = bvh_forward_kinematics(bvh);
  const double d1 = (fk[0][bvh.find_joint("p1_Pelvis")] - fk[0][bvh.find_joint("p2_Pelvis")]).norm().item<double>();
  EXPECT_NEAR(d1, d0, kRoundTripTolM);
  EXPECT_GT(d0, 1.0);
}

TEST(BvhExport, JsonHoldsJointsAndBones) {
  const auto a = load(kCmu1).slice(0, 0, 5);
  const auto pair = torch::stack({a, a + 1.0});
  const io::Json js = io::parse_json(joints_json(pair, 30.0).dump(-1), "export.json");
  EXPECT_EQ(js.at("fps").as_number(), 30.0);
  ASSERT_EQ(js.at("joints").size(), 2u);
  ASSERT_EQ(js.at("joints")[1].size(), 5u);
  ASSERT_EQ(js.at("joints")[1][4].size(), 22u);
  EXPECT_NEAR(js.at("joints")[1][4][21][2].as_number(), pair[1][4][21][2].item<double>(), 1e-6);
  EXPECT_NEAR(js.at("joints")[0][0][0][1].as_number(), pair[0][0][0][1].item<double>(), 1e-6);
  ASSERT_EQ(js.at("bones").size(), 21u);
  for (size_t i = 0; i < 21; ++i) {
    const int parent = static_cast<int>(js.at("bones")[i][0].as_int()), child = static_cast<int>(js.at("bones")[i][1].as_int());
    EXPECT_EQ(motion::kParents[child], parent);
  }
}

TEST(BvhExport, IntergenFeaturesFollowThePipeline) {
  const auto a = load(kCmu1), b = load(kCmu2);
  const int64_t T = std::min(a.size(0), b.size(0));
  const auto pair = torch::stack({a.slice(0, 0, T), b.slice(0, 0, T)});
  const auto f = intergen_features(pair);  // (T-1, 2, 262)
  ASSERT_EQ(f.sizes().vec(), (std::vector<int64_t>{T - 1, 2, motion::kFeatDim}));
  const auto pos = motion::positions(f), vel = motion::velocities(f);  // (T-1, 2, 22, 3)
  // Person 1 canonical: root at x = z = 0 on frame 0, floor at y = 0.
  EXPECT_NEAR(pos[0][0][0][0].item<double>(), 0.0, 1e-5);
  EXPECT_NEAR(pos[0][0][0][2].item<double>(), 0.0, 1e-5);
  EXPECT_NEAR(pos.select(1, 0).select(-1, 1).min().item<double>(), 0.0, 1e-5);
  // Velocities are next-frame differences; horizontal distances between the persons are kept (each
  // person is floored separately, as InterGen does, so heights may shift by the floor difference).
  EXPECT_TRUE(test::AllClose(vel.select(1, 0).slice(0, 0, T - 2), (pos.select(1, 0).slice(0, 1) - pos.select(1, 0).slice(0, 0, T - 2)), 1e-5));
  const auto xz = torch::tensor({0, 2});
  const double d_in = (pair[0][3][0] - pair[1][3][0]).index_select(0, xz).norm().item<double>();
  const double d_out = (pos[3][0][0] - pos[3][1][0]).index_select(0, xz).to(torch::kFloat64).norm().item<double>();
  EXPECT_NEAR(d_out, d_in, 1e-4);
  EXPECT_EQ(intergen_features(pair[0]).sizes().vec(), (std::vector<int64_t>{T - 1, motion::kFeatDim}));
  EXPECT_THROW(intergen_features(pair.slice(1, 0, 1)), Error);  // one frame: no velocity
}

TEST(BvhExport, BadInputsAreOneLineErrors) {
  EXPECT_THROW(bvh_text(torch::zeros({10, 21, 3})), Error);
  EXPECT_THROW(fit_bvh(torch::full({4, 22, 3}, NAN)), Error);
  BvhExportOptions o;
  o.rest = "sideways";
  EXPECT_THROW(fit_bvh(load(kCmu1), o), Error);
  test::TempDir dir;
  try {
    read_joints_source({dir.file("missing.npy")});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.npy"), std::string::npos) << e.what();
  }
  io::write_npy(dir.file("bad.npy"), torch::zeros({5, 21, 3}));
  EXPECT_THROW(read_joints_source({dir.file("bad.npy")}), Error);
  EXPECT_THROW(read_joints_source({dir.path()}), Error);  // a folder without joints.npy
  io::write_npy(dir.file("joints.npy"), torch::zeros({2, 6, 22, 3}));
  auto s = read_joints_source({dir.path()});
  EXPECT_EQ(s.joints.sizes().vec(), (std::vector<int64_t>{2, 6, 22, 3}));
  auto two = read_joints_source({test::shared_path(kCmu1), test::shared_path(kCmu2)});
  EXPECT_EQ(two.joints.size(0), 2);
}

}  // namespace
}  // namespace lf::data
