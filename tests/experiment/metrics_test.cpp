// tests/experiment/metrics_test.cpp — report.json metrics (lf/experiment/metrics.h) on pairs built
// from real mocap with known answers: a leader offset from its target by a fixed distance, a
// far-apart pair (no penetration) vs an overlapping one, averaging over samples, and the
// guidance step summary.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "lf/core/error.h"
#include "lf/eval/control_metrics.h"
#include "lf/experiment/metrics.h"
#include "lf/io/npy.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

constexpr char kPosePath[] =
    "data/two_person/cmu_18_01_19_01_walk_shake_hands/derived_smpl22_approx/person1_18_01.npy";
constexpr int64_t kT = 40;

torch::Tensor v3(double x, double y, double z) { return torch::tensor({x, y, z}, torch::kFloat32); }

class MetricsTest : public ::testing::Test {
 protected:
  torch::Tensor a_ = io::read_npy(test::shared_path(kPosePath)).to(torch::kFloat32).slice(0, 0, kT);  // (T, 22, 3)
  /// The leader's target: its own root path shifted by `off`, all coordinates constrained.
  LeaderTarget target(int64_t person, const torch::Tensor& root, const torch::Tensor& off) const {
    LeaderTarget t;
    t.person = person;
    t.trajectory.points = (root + off).contiguous();
    t.trajectory.mask = torch::ones({kT, 3}, torch::kBool);
    return t;
  }
};

TEST_F(MetricsTest, FarPairWithOffsetLeader) {
  auto b = a_ + v3(3.0, 0, 0);
  auto joints = torch::stack({a_, b});  // (2, T, 22, 3)
  // Person 2 leads; its target is 0.3 m away (x) for every frame: avg 0.3, 20 cm fails everywhere.
  auto m = pair_metrics(joints, {target(1, b.select(1, 0), v3(0.3, 0, 0))}, motion::CapsuleConfig{});
  EXPECT_NEAR(m.at("avg_err_m").as_number(), 0.3, 1e-5);
  EXPECT_EQ(m.at("traj_err_50cm").as_number(), 0.0);
  EXPECT_EQ(m.at("traj_err_20cm").as_number(), 1.0);
  EXPECT_EQ(m.at("loc_err_50cm").as_number(), 0.0);
  EXPECT_EQ(m.at("loc_err_20cm").as_number(), 1.0);
  ASSERT_EQ(m.at("leaders").as_array().size(), 1u);
  EXPECT_EQ(m.at("leaders")[0].at("person").as_int(), 2);
  EXPECT_EQ(m.at("leaders")[0].at("controlled_frames").as_int(), kT);
  EXPECT_EQ(m.at("frames").as_int(), kT);
  EXPECT_EQ(m.at("penetration_frames").as_int(), 0);
  EXPECT_EQ(m.at("max_penetration_m").as_number(), 0.0);
  // Per-person physics metrics equal lf::eval's on each person (a rigid shift changes neither).
  for (int64_t p = 0; p < 2; ++p) {
    EXPECT_NEAR(m.at("foot_skating_ratio")[p].as_number(), eval::foot_skating_ratio(a_), 1e-12);
    EXPECT_NEAR(m.at("bone_length_std_m")[p].as_number(), eval::bone_length_std(a_), 1e-6);
  }
  // No leaders: no trajectory keys.
  auto plain = pair_metrics(joints, {}, motion::CapsuleConfig{});
  EXPECT_FALSE(plain.contains("avg_err_m"));
  EXPECT_FALSE(plain.contains("leaders"));
  EXPECT_TRUE(plain.contains("penetration_frames"));
}

TEST_F(MetricsTest, OverlappingPairAndBothLeadersAndSampleMeans) {
  auto near = torch::stack({a_, a_ + v3(0.1, 0, 0)});  // every frame penetrates (thickest bones 0.14 m)
  auto far = torch::stack({a_, a_ + v3(3.0, 0, 0)});
  auto m = pair_metrics(near, {}, motion::CapsuleConfig{});
  EXPECT_EQ(m.at("penetration_frames").as_int(), kT);
  EXPECT_DOUBLE_EQ(m.at("penetration_ratio").as_number(), 1.0);
  EXPECT_GE(m.at("max_penetration_m").as_number(), 0.18 - 1e-6);
  // Both persons lead: errors 0.1 and 0.5 -> mean 0.3; 50 cm is strict, so 0.5 does not fail it.
  std::vector<LeaderTarget> both = {target(0, a_.select(1, 0), v3(0, 0, 0.1)),
                                    target(1, far[1].select(1, 0), v3(0, 0.5, 0))};
  auto mb = pair_metrics(far, both, motion::CapsuleConfig{});
  EXPECT_NEAR(mb.at("avg_err_m").as_number(), 0.3, 1e-5);
  EXPECT_NEAR(mb.at("leaders")[0].at("avg_err_m").as_number(), 0.1, 1e-5);
  EXPECT_NEAR(mb.at("leaders")[1].at("avg_err_m").as_number(), 0.5, 1e-5);
  EXPECT_EQ(mb.at("traj_err_20cm").as_number(), 0.5);  // person 2 fails, person 1 does not
  // Two samples (near, far): means over samples, each sample's values kept.
  auto g = generation_metrics(torch::stack({near, far}), {}, motion::CapsuleConfig{});
  EXPECT_DOUBLE_EQ(g.at("penetration_frames").as_number(), kT / 2.0);
  ASSERT_EQ(g.at("per_sample").as_array().size(), 2u);
  EXPECT_EQ(g.at("per_sample")[1].at("penetration_frames").as_int(), 0);
  // One sample: exactly pair_metrics, no per_sample.
  auto g1 = generation_metrics(near.unsqueeze(0), {}, motion::CapsuleConfig{});
  EXPECT_EQ(g1.dump(), m.dump());
  EXPECT_THROW(pair_metrics(near.slice(1, 0, 5), both, motion::CapsuleConfig{}), lf::Error);  // length mismatch
  EXPECT_THROW(pair_metrics(a_, {}, motion::CapsuleConfig{}), lf::Error);                     // not a pair
}

TEST(GuidanceStats, StepsAndTotals) {
  std::vector<guidance::StepStats> s(3);
  s[0].term = "pace", s[0].iteration = 0, s[0].optimised = true, s[0].traj_err_before_m = 2.0, s[0].traj_err_after_m = 0.5;
  s[1].term = "pace", s[1].iteration = 1, s[1].replaced = true, s[1].traj_err_before_m = 0.4;
  s[2].term = "adapter", s[2].iteration = 1, s[2].optimised = true, s[2].collision_frames_before = 9,
  s[2].collision_frames_after = 2;
  auto j = guidance_stats_json(s);
  ASSERT_EQ(j.at("steps").as_array().size(), 3u);
  EXPECT_FALSE(j.at("steps")[2].contains("traj_err_before_m"));
  EXPECT_FALSE(j.at("steps")[0].contains("collision_frames_before"));
  EXPECT_EQ(j.at("pace").at("replaced_steps").as_int(), 1);
  EXPECT_EQ(j.at("pace").at("optimised_steps").as_int(), 1);
  EXPECT_EQ(j.at("pace").at("traj_err_first_m").as_number(), 2.0);
  EXPECT_EQ(j.at("pace").at("traj_err_last_m").as_number(), 0.4);  // step 1 was not optimised
  EXPECT_EQ(j.at("adapter").at("collision_frames_before").as_int(), 9);
  EXPECT_EQ(j.at("adapter").at("collision_frames_after").as_int(), 2);
  EXPECT_FALSE(guidance_stats_json({}).contains("pace"));
}

}  // namespace
}  // namespace lf::experiment
