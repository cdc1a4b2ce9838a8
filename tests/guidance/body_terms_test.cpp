// tests/guidance/body_terms_test.cpp — the Pace Controller's skeleton and floor terms
// (pace.bone_weight, pace.floor_weight, pace.body_min_step, pace.floor_max_step;
// lf/guidance/pace_controller.h) on a real mocap leader that was stretched and lifted: the skeleton
// term restores the sample's own (median) bone lengths without moving the root, the floor term puts
// the lowest foot joint on y = 0, both act only at steps k >= body_min_step (the floor term also only
// at k <= floor_max_step), the follower is left bit for bit, and a partial weight is a partial step.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "lf/diffusion/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/eval/control_metrics.h"
#include "lf/guidance/pace_controller.h"
#include "lf/io/npy.h"
#include "lf/motion/features.h"
#include "lf/motion/normalizer.h"
#include "tests/support/testing.h"

namespace lf::guidance {
namespace {

using lf::motion::kFeatDim;
constexpr int64_t kFrames = 60;
constexpr double kLiftM = 0.2;

struct Case {
  lf::motion::Normalizer norm = lf::motion::Normalizer::from_files(
      lf::test::shared_path("golden/intergen-tiny/global_mean.npy"), lf::test::shared_path("golden/intergen-tiny/global_std.npy"));
  torch::Tensor lead, follow, x0;  // (T, 262) x 2 denormalised; (1, T, 524) normalised
  Case() {
    follow = lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/proc_out_p1.npy")).narrow(0, 0, kFrames).to(torch::kFloat32);
    lead = follow.clone();
    // Stretch every joint away from the root by a per-frame factor and lift the body 0.2 m.
    auto pos = lf::motion::positions(lead);                                              // (T, 22, 3) view
    auto root = pos.narrow(1, 0, 1).clone();                                             // (T, 1, 3)
    auto f = 1 + 0.1 * torch::sin(torch::arange(kFrames, torch::kFloat32) * 0.7).view({kFrames, 1, 1});
    pos.copy_(root + (pos - root) * f);
    pos.select(-1, 1).add_(kLiftM);
    x0 = norm.normalize(lf::motion::join_pair(lead, follow)).unsqueeze(0);                 // (1, T, 524)
  }
  /// The controller with the leader's own root path as target (the path offset is ~0).
  PaceController controller(PaceControllerConfig cfg) const {
    auto root = lf::motion::positions(lead).select(1, 0);                                  // (T, 3)
    auto points = torch::stack({root, root}).unsqueeze(0);                                 // (1, 2, T, 3)
    auto mask = torch::zeros_like(points, torch::kBool);
    mask.select(1, 0).select(-1, 0).fill_(true);
    mask.select(1, 0).select(-1, 2).fill_(true);
    diffusion::DiffusionConfig dc;
    auto sched = diffusion::sampling_schedule(dc);
    cfg.smooth_sigma = 0;
    return PaceController(cfg, {points, mask}, norm, sched.timestep_map, dc.diffusion_steps);
  }
  torch::Tensor run(PaceControllerConfig cfg, int64_t k) const {
    auto pc = controller(cfg);
    diffusion::StepState s;
    s.k = k;
    s.x0 = x0.clone();
    s.x_t = torch::zeros_like(x0);
    s.alpha_bar = 0.5;
    pc.after_model(s);
    return s.x0;
  }
  torch::Tensor leader_joints(const torch::Tensor& x) const {
    return lf::motion::positions(norm.denormalize(x[0].narrow(-1, 0, kFeatDim)));         // (T, 22, 3)
  }
};

double lowest_foot_max_abs(const torch::Tensor& j) {
  auto feet = j.index_select(1, torch::tensor({7, 8, 10, 11}, torch::kLong)).select(-1, 1);  // (T, 4)
  return std::get<0>(feet.min(-1)).abs().max().item<double>();
}

TEST(PaceBodyTerms, SkeletonAndFloorRestoreBonesAndContactWithoutMovingTheRootOnTheFloorPlane) {
  Case c;
  const auto before = c.leader_joints(c.x0);
  const double bones_before = lf::eval::bone_length_std(before), bones_follower = lf::eval::bone_length_std(lf::motion::positions(c.follow));
  ASSERT_GT(bones_before, 5 * bones_follower);  // the stretch is there
  ASSERT_GT(lowest_foot_max_abs(before), 0.1);  // so is the lift
  PaceControllerConfig cfg;
  cfg.bone_weight = 1;
  cfg.floor_weight = 1;
  const auto out = c.run(cfg, 0);
  const auto after = c.leader_joints(out);
  EXPECT_LT(lf::eval::bone_length_std(after), 1e-3);
  EXPECT_LT(lowest_foot_max_abs(after), 1e-3);
  EXPECT_NEAR(lf::eval::foot_contact_ratio(after), 1.0, 1e-12);
  EXPECT_EQ(lf::eval::foot_contact_ratio(before), 0.0);  // lifted 0.2 m: no contact, so it cannot "skate"
  // The root keeps its floor-plane position; the follower is left bit for bit.
  EXPECT_TRUE(lf::test::AllClose(after.select(1, 0).index_select(-1, torch::tensor({0, 2})),
                                 before.select(1, 0).index_select(-1, torch::tensor({0, 2})), 1e-4));
  EXPECT_TRUE(torch::equal(out.narrow(-1, kFeatDim, kFeatDim), c.x0.narrow(-1, kFeatDim, kFeatDim)));
}

TEST(PaceBodyTerms, PartialWeightIsAPartialStepAndLateStepsAreLeftToTheNetwork) {
  Case c;
  const auto before = c.leader_joints(c.x0);
  PaceControllerConfig cfg;
  cfg.bone_weight = 0.5;
  const double half = lf::eval::bone_length_std(c.leader_joints(c.run(cfg, 0)));
  const double full_before = lf::eval::bone_length_std(before);
  EXPECT_GT(half, 0.3 * full_before);
  EXPECT_LT(half, 0.7 * full_before);
  // body_min_step: at k below it the terms do nothing (only the path edit, ~0 here, remains).
  cfg.bone_weight = 1;
  cfg.floor_weight = 1;
  cfg.body_min_step = 5;
  const auto late = c.leader_joints(c.run(cfg, 4));
  EXPECT_NEAR(lf::eval::bone_length_std(late), full_before, 1e-4);
  EXPECT_GT(lowest_foot_max_abs(late), 0.1);
  const auto early = c.leader_joints(c.run(cfg, 5));
  EXPECT_LT(lf::eval::bone_length_std(early), 1e-3);
}

TEST(PaceBodyTerms, FloorMaxStepLeavesTheHeightToTheNetworkBeforeTheLastSteps) {
  Case c;
  PaceControllerConfig cfg;
  cfg.bone_weight = 0;
  cfg.floor_weight = 1;
  cfg.floor_max_step = 0;  // the returned x0 only
  const auto before = c.leader_joints(c.x0);
  const auto mid = c.leader_joints(c.run(cfg, 3));
  EXPECT_GT(lowest_foot_max_abs(mid), 0.1);  // still lifted: no floor term at k = 3
  EXPECT_TRUE(lf::test::AllClose(mid.select(-1, 1), before.select(-1, 1), 1e-4));
  const auto last = c.leader_joints(c.run(cfg, 0));
  EXPECT_LT(lowest_foot_max_abs(last), 1e-3);  // on the floor at k = 0
  // Moved down rigidly: the posture (the pelvis above its feet) is what the network gave.
  EXPECT_NEAR(lf::eval::pelvis_height(last), lf::eval::pelvis_height(before), 1e-4);
  cfg.floor_max_step = 3;
  EXPECT_LT(lowest_foot_max_abs(c.leader_joints(c.run(cfg, 3))), 1e-3);
}

}  // namespace
}  // namespace lf::guidance
