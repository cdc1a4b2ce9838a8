// Tests of the Pace Controller, the Kinematic Synchronization Adapter and the GuidanceChain
// (lf/guidance/pace_controller.h, adapter.h, chain.h): feature-space edits, windows, configs, and
// end-to-end DDIM-50 sampling with the golden tiny InterGen (trajectory error with / without the
// controller on three shapes; bit-identity with every term disabled). The adapter's tests are in
// adapter_test.cpp.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "lf/core/config.h"
#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/diffusion/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/eval/control_metrics.h"
#include "lf/motion/capsule.h"
#include "lf/guidance/chain.h"
#include "lf/guidance/shapes.h"
#include "lf/io/checkpoint.h"
#include "lf/io/npy.h"
#include "lf/model/intergen.h"
#include "lf/motion/features.h"
#include "lf/motion/normalizer.h"
#include "tests/guidance/golden_sampling.h"
#include "tests/support/testing.h"

namespace lf::guidance {
namespace {

using lf::motion::kFeatDim;
constexpr int64_t kFrames = test::kGoldenFrames;
constexpr uint64_t kSeed = test::kGoldenSeed;

using test::golden_normalizer;

// ---------------------------------------------------------------- unit: edits, windows, configs

TEST(OffsetDelta, RigidMovesAllJointsAndKeepsVelocitiesConsistent) {
  auto gen = lf::make_generator(1);
  auto feat = lf::randn({5, kFeatDim}, gen);                                        // (T, 262)
  // Make the velocities consistent with the positions first: v[t] = p[t+1] - p[t].
  auto pos = lf::motion::positions(feat).clone();                                   // (T, 22, 3)
  auto vel = torch::cat({pos.narrow(0, 1, 4) - pos.narrow(0, 0, 4), torch::zeros({1, 22, 3})}, 0);
  lf::motion::velocities(feat).copy_(vel);
  auto off = lf::randn({5, 3}, gen);
  auto moved = feat + offset_delta(off, /*rigid=*/true);
  auto p2 = lf::motion::positions(moved), v2 = lf::motion::velocities(moved);
  EXPECT_TRUE(lf::test::AllClose(p2 - pos, off.unsqueeze(1).expand({5, 22, 3}), 1e-5));
  EXPECT_TRUE(lf::test::AllClose(v2.narrow(0, 0, 4), p2.narrow(0, 1, 4) - p2.narrow(0, 0, 4), 1e-5));
  EXPECT_TRUE(torch::equal(moved.narrow(-1, 132, 130), feat.narrow(-1, 132, 130)));
  // The last frame has no next one: its velocity changes at the rate of the frame before (a jump to
  // "no change" there made the carried edit blow up the sequence's end on the built-in model).
  EXPECT_TRUE(lf::test::AllClose(v2[4] - vel[4], (off[4] - off[3]).unsqueeze(0).expand({22, 3}), 1e-5));
  auto root_only = offset_delta(off, /*rigid=*/false);
  EXPECT_TRUE(torch::equal(root_only.narrow(-1, 0, 3), off));
  EXPECT_EQ(root_only.narrow(-1, 3, kFeatDim - 3).abs().sum().item<double>(), 0.0);
}

TEST(PaceLoss, GradientIsAutogradsAndSgdConvergesGeometrically) {
  auto gen = lf::make_generator(3);
  auto root = lf::randn({2, 9, 3}, gen), tgt = lf::randn({2, 9, 3}, gen), off0 = lf::randn({2, 9, 3}, gen);
  auto mask = (lf::rand({2, 9, 3}, gen) > 0.3).to(torch::kFloat32);
  auto off = off0.clone().requires_grad_(true);
  pace_loss(root, off, tgt, mask).backward();
  EXPECT_TRUE(lf::test::AllClose(pace_loss_grad(root, off0, tgt, mask), off.grad(), 1e-6));
  // The controller feeds this gradient to SGD: the constrained residual shrinks by |1 - 2 lr| per
  // iteration, unconstrained entries never move.
  const double lr = 0.4;
  auto o = torch::zeros_like(root);
  for (int i = 0; i < 3; ++i) o = o - lr * pace_loss_grad(root, o, tgt, mask);
  const double shrink = std::pow(1 - 2 * lr, 3);
  EXPECT_TRUE(lf::test::AllClose((root + o - tgt) * mask, (root - tgt) * mask * shrink, 1e-5));
  EXPECT_EQ((o * (1 - mask)).abs().max().item<double>(), 0.0);
}

TEST(Window, FractionOfDdim50IsTheMidStage) {
  diffusion::DiffusionConfig dc;
  auto sched = diffusion::sampling_schedule(dc);
  auto in = window_steps({0.7, 0.3}, "fraction", sched.timestep_map, dc.diffusion_steps);
  ASSERT_EQ(in.size(), 50u);
  for (int64_t k = 0; k < 50; ++k) EXPECT_EQ(in[k], k >= 15 && k <= 35) << "k=" << k;
  auto steps = window_steps({40, 30}, "step", sched.timestep_map, dc.diffusion_steps);
  for (int64_t k = 0; k < 50; ++k) EXPECT_EQ(steps[k], k >= 30 && k <= 40) << "k=" << k;
  EXPECT_THROW(window_steps({0.3, 0.7}, "fraction", sched.timestep_map, 1000), lf::Error);
  EXPECT_THROW(window_steps({1.5, 0.3}, "fraction", sched.timestep_map, 1000), lf::Error);
  AdapterConfig mid;
  mid.window = {0.7, 0.3};
  mid.num_steps = 3;
  Adapter a(mid, 0, golden_normalizer(), sched.timestep_map, dc.diffusion_steps);
  EXPECT_EQ(a.active_steps(), (std::vector<int64_t>{35, 25, 15}));
  // The default acts until the end: the window's first step and the last.
  Adapter d(AdapterConfig{}, 0, golden_normalizer(), sched.timestep_map, dc.diffusion_steps);
  EXPECT_EQ(d.active_steps(), (std::vector<int64_t>{35, 0}));
  AdapterConfig six;  // 6 steps spread evenly down to the last
  six.num_steps = 6;
  Adapter e(six, 0, golden_normalizer(), sched.timestep_map, dc.diffusion_steps);
  EXPECT_EQ(e.active_steps(), (std::vector<int64_t>{35, 28, 21, 14, 7, 0}));
}

TEST(GuidanceConfigTest, ValidationAndKeys) {
  GuidanceConfig g;
  auto keys = lf::list_keys(g);
  EXPECT_NE(std::find(keys.begin(), keys.end(), "pace.opt_iters"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "adapter.capsules.head_radius"), keys.end());
  g.pace.window = {0.2, 0.5};
  EXPECT_THROW(lf::validate_all(g), lf::Error);
  g.pace.window = {0.7, 0.3};
  g.pace.leader = "both";
  diffusion::DiffusionConfig dc;
  auto sched = diffusion::sampling_schedule(dc);
  std::vector<Trajectory> two{line(1.0, kFrames), line(1.0, kFrames)};
  // The adapter needs one follower.
  EXPECT_THROW(GuidanceChain(g, two, 1, golden_normalizer(), sched.timestep_map, 1000), lf::Error);
  g.adapter.enabled = false;
  EXPECT_NO_THROW(GuidanceChain(g, two, 1, golden_normalizer(), sched.timestep_map, 1000));
  EXPECT_THROW(GuidanceChain(g, {two[0]}, 1, golden_normalizer(), sched.timestep_map, 1000), lf::Error);
}

// ---------------------------------------------------------------- golden tiny model, DDIM-50

/// The projection settings (lf's defaults before the carried edit; the "projection" variant of
/// configs/ablate/walk_guidance_leader*.yaml): x0 projected onto the path at every step without
/// carrying the edit into x_t, per-frame offsets, velocities edited on the returned x0 only; the
/// adapter on the colliding frames at 3 mid steps. The golden tiny model has random weights, so its
/// x0 is metres off any path and jitters by metres per frame: a carried edit with velocity
/// channels makes its DDIM update diverge (defaults are for trained networks, docs/guidance.md).
GuidanceConfig projection_config() {
  GuidanceConfig g;
  g.apply_preset("paper");
  g.pace.carry_edit = false;
  g.pace.smooth_sigma = 0;
  g.pace.late_scale = 1;
  g.pace.edit_velocity = "final";
  g.pace.noise = "fresh";
  g.pace.turn_weight = 0;
  g.adapter.frames = "colliding";
  g.adapter.carry_edit = false;
  g.adapter.window = {0.7, 0.3};
  g.adapter.num_steps = 3;
  return g;
}

using PaceGolden = test::GoldenSampling;

TEST_F(PaceGolden, EveryTermDisabledIsBitIdenticalToUnguided) {
  GuidanceConfig g0;
  g0.pace.enabled = false;
  g0.adapter.enabled = false;
  g0.feet.enabled = false;
  GuidanceChain chain(g0, {circle(1.0, kFrames)}, 1, norm_, sched_.timestep_map, dcfg_.diffusion_steps);
  EXPECT_TRUE(chain.empty());
  auto plain = run({});
  auto hooked = run({&chain});
  EXPECT_TRUE(torch::equal(plain, hooked));
  EXPECT_TRUE(chain.stats().empty());
}

struct Shape {
  const char* name;
  Trajectory traj;
};

std::vector<Shape> shapes() {
  return {{"circle", circle(1.0, kFrames)}, {"zigzag", zigzag(2.0, 0.5, 4, kFrames)}, {"line", line(2.0, kFrames)}};
}

TEST_F(PaceGolden, ControllerCutsTheLeaderTrajectoryError) {
  auto plain = run({});
  for (const auto& sh : shapes()) {
    for (const std::string mode : {"rigid", "root"}) {
      GuidanceConfig g = projection_config();
      g.adapter.enabled = false;
      g.pace.mode = mode;
      GuidanceChain chain(g, {sh.traj}, 1, norm_, sched_.timestep_map, dcfg_.diffusion_steps, kSeed);
      auto guided = run({&chain});
      const double off = avg_err(plain, sh.traj), on = avg_err(guided, sh.traj);
      std::printf("[pace] %-6s %-5s avg_err off %.4f m  on %.6f m  ratio %.1f\n", sh.name, mode.c_str(), off, on,
                  off / on);
      EXPECT_LE(on, 0.05) << sh.name << " " << mode;
      EXPECT_GE(off / on, 10.0) << sh.name << " " << mode;
      auto st = chain.stats();
      ASSERT_EQ(st.size(), 50u);  // opt_steps "all": one record per step
      int64_t replaced = 0;
      for (const auto& s : st) replaced += s.replaced;
      EXPECT_EQ(replaced, 21);    // k = 15..35
      EXPECT_LE(st.back().traj_err_after_m, st.back().traj_err_before_m);
    }
  }
}

TEST_F(PaceGolden, CleanTargetAndSgdAlsoWork) {
  auto tr = circle(1.0, kFrames);
  auto plain = run({});
  GuidanceConfig g = projection_config();
  g.adapter.enabled = false;
  g.pace.noised_target = false;
  g.pace.optimizer = "sgd";
  g.pace.opt_lr = 0.25;
  GuidanceChain chain(g, {tr}, 1, norm_, sched_.timestep_map, dcfg_.diffusion_steps);
  auto guided = run({&chain});
  const double off = avg_err(plain, tr), on = avg_err(guided, tr);
  std::printf("[pace] circle clean+sgd avg_err off %.4f on %.6f\n", off, on);
  EXPECT_LE(on, 0.05);
  EXPECT_GE(off / on, 10.0);
}

TEST_F(PaceGolden, WindowOnlyAndAdamVariantsAreMeasured) {
  // The paper's literal schedule (replacement and optimisation only for 0.7T >= t >= 0.3T) leaves
  // the late steps free; with the random-weight tiny model the root drifts off again. Measured, and
  // required only to beat unguided sampling.
  auto tr = circle(1.0, kFrames);
  const double off = avg_err(run({}), tr);
  for (const std::string variant : {"window", "adam"}) {
    GuidanceConfig g = projection_config();
    g.adapter.enabled = false;
    if (variant == "window") g.pace.opt_steps = "window";
    if (variant == "adam") {
      g.pace.optimizer = "adam";
      g.pace.opt_lr = 0.05;
    }
    GuidanceChain chain(g, {tr}, 1, norm_, sched_.timestep_map, dcfg_.diffusion_steps, kSeed);
    const double on = avg_err(run({&chain}), tr);
    std::printf("[pace] circle rigid %-6s avg_err off %.4f m  on %.4f m\n", variant.c_str(), off, on);
    EXPECT_LT(on, off) << variant;
  }
}

TEST_F(PaceGolden, LeaderTwoIsGuidedAndPersonOneIsNot) {
  auto tr = line(2.0, kFrames, 1.0);
  GuidanceConfig g = projection_config();
  g.adapter.enabled = false;
  g.pace.leader = "2";
  GuidanceChain chain(g, {tr}, 1, norm_, sched_.timestep_map, dcfg_.diffusion_steps);
  auto guided = run({&chain});
  auto plain = run({});
  EXPECT_LE(avg_err(guided, tr, 1), 0.05);
  EXPECT_GT(avg_err(plain, tr, 1), 10 * avg_err(guided, tr, 1));
  EXPECT_GT(avg_err(guided, tr, 0), 0.2);  // person 1 was not pulled onto the path
}

TEST_F(PaceGolden, FullChainRunsAndKeepsTheTrajectory) {
  auto tr = circle(1.0, kFrames);
  GuidanceConfig g = projection_config();
  GuidanceChain chain(g, {tr}, 1, norm_, sched_.timestep_map, dcfg_.diffusion_steps);
  auto guided = run({&chain});
  EXPECT_LE(avg_err(guided, tr), 0.05);
  int64_t adapter_records = 0;
  for (const auto& s : chain.stats()) adapter_records += s.term == "adapter";
  EXPECT_EQ(adapter_records, 3);
}

}  // namespace
}  // namespace lf::guidance
