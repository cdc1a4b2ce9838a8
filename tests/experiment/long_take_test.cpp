// tests/experiment/long_take_test.cpp — long takes (lf/experiment/long_take.h): the window frame
// transforms, the overlap inpainting hook on a hand-made step, the jump measure, and on the built-in
// model a 330-frame take in three windows whose seams stay within the model's own frame-to-frame
// range when inpainted, and not when the windows are generated independently (cross-faded).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lf/core/random.h"
#include "lf/experiment/long_take.h"
#include "lf/motion/features.h"
#include "tests/experiment/builtin_config.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

using motion::kFeatDim;

TEST(LongTake, WindowFramesRoundTripAndPutPersonOneAtTheOriginFacingZ) {
  auto gen = make_generator(3);
  auto m = lf::randn({2, 20, 2, kFeatDim}, gen);  // (N, T, 2, 262)
  WindowFrame w{torch::tensor({1.5, -0.3}, torch::kFloat64), torch::tensor({-2.0, 4.0}, torch::kFloat64),
                torch::tensor({0.7, -2.5}, torch::kFloat64)};
  EXPECT_LT((to_world(to_window(m, w), w) - m).abs().max().item<double>(), 1e-5);
  // Rotations and foot contacts are not touched; positions and velocities are.
  auto wm = to_window(m, w);
  EXPECT_TRUE(torch::equal(wm.slice(-1, 132), m.slice(-1, 132)));
  EXPECT_GT((wm.slice(-1, 0, 132) - m.slice(-1, 0, 132)).abs().max().item<double>(), 0.1);
  auto f = frame_at(m, 7);
  auto c = frame_at(to_window(m, f), 7);
  EXPECT_LT(c.origin_x.abs().max().item<double>(), 1e-5);
  EXPECT_LT(c.origin_z.abs().max().item<double>(), 1e-5);
  EXPECT_LT(c.yaw.abs().max().item<double>(), 1e-5);
}

TEST(LongTake, TheInpaintingHookPinsTheOverlapAndMovesTheRestToIt) {
  const int64_t O = 4, T = 10, F = 2 * kFeatDim;
  auto known = torch::zeros({1, O, F});
  motion::positions(known.view({1, O, 2, kFeatDim}).select(2, 0)).select(-2, 0).select(-1, 0).fill_(2.0);  // p1's root at x = 2
  OverlapInpaint hook(known, motion::Normalizer(torch::zeros({kFeatDim}), torch::ones({kFeatDim})), 1);
  diffusion::StepState s;
  s.alpha_bar = 0.25;
  s.x_t = torch::zeros({1, T, F});
  s.x0 = torch::zeros({1, T, F});
  hook.before_model(s);
  // Frame 0 is all known (noised to abar), the last overlap frame a quarter known.
  auto root_x = [&](const torch::Tensor& x, int64_t f, int64_t p) { return x[0][f][p * kFeatDim].item<double>(); };
  EXPECT_NE(root_x(s.x_t, 0, 0), 0.0);
  EXPECT_EQ(root_x(s.x_t, O, 0), 0.0);
  hook.after_model(s);
  EXPECT_DOUBLE_EQ(root_x(s.x0, 0, 0), 2.0);  // weight 1: the known value
  // Mean gap over the overlap is 2 m in x: every later frame moves by it, y does not.
  EXPECT_NEAR(root_x(s.x0, T - 1, 0), 2.0, 1e-6);
  EXPECT_NEAR(root_x(s.x0, T - 1, 1), 0.0, 1e-6);  // person 2: no gap
  EXPECT_EQ(s.x0[0][T - 1][1].item<double>(), 0.0);
  EXPECT_NEAR(s.x_t[0][T - 1][0].item<double>(), 2.0 * 0.5, 1e-6);  // x_t carries sqrt(abar) of the edit
}

// The hand-over weight: e = 1 is the linear ramp 1 -> 1/O; with e = 2, two compounding steps (the
// known frames blended into what the last step made of them) give exactly the linear ramp.
TEST(LongTake, TheRampExponentSpreadsTheCompoundedHandOver) {
  const int64_t O = 6, T = 8, F = 2 * kFeatDim;
  auto known = torch::zeros({1, O, F});
  motion::positions(known.view({1, O, 2, kFeatDim}).select(2, 1)).select(-2, 0).select(-1, 1).fill_(1.0);  // p2 root y = 1
  const motion::Normalizer unit(torch::zeros({kFeatDim}), torch::ones({kFeatDim}));
  auto weights = [&](double e, int applications) {  // known's share of p2's root height per overlap frame
    OverlapInpaint hook(known, unit, 1, e);
    diffusion::StepState s;
    s.alpha_bar = 0.25;
    s.x_t = torch::zeros({1, T, F});
    s.x0 = torch::zeros({1, T, F});
    for (int k = 0; k < applications; ++k) hook.after_model(s);  // the model returning x0 unchanged
    return s.x0[0].slice(0, 0, O).select(-1, kFeatDim + 1).clone();  // (O,)
  };
  auto linear = 1.0 - torch::arange(O, torch::kFloat32) / static_cast<double>(O);
  EXPECT_TRUE(torch::allclose(weights(1, 1), linear, 1e-6, 1e-6));
  auto once = weights(2, 1);
  EXPECT_NEAR(once[O - 1].item<double>(), 1 - std::sqrt(1 - 1.0 / O), 1e-6);
  EXPECT_LT(once[O - 1].item<double>(), linear[O - 1].item<double>());
  EXPECT_TRUE(torch::allclose(weights(2, 2), linear, 1e-5, 1e-6));
  // With e = 1 the same two steps leave the known frames 1 - (1 - r)^2 of the overlap: more than r.
  EXPECT_GT(weights(1, 2)[O - 1].item<double>(), linear[O - 1].item<double>() + 0.1);
}

TEST(LongTake, FrameJumpsFindTheJump) {
  auto j = torch::zeros({1, 2, 12, 22, 3});
  j.select(2, 7).select(-1, 0).fill_(0.5);  // every joint jumps 0.5 m at frame 7 and back at 8
  auto jumps = frame_jumps(j, 30.0);
  EXPECT_NEAR(jumps.first[0][7].item<double>(), 0.5, 1e-6);
  EXPECT_NEAR(jumps.first[0][8].item<double>(), 0.5, 1e-6);
  EXPECT_EQ(jumps.first[0][6].item<double>(), 0.0);
  // Root speed 0 -> 15 m/s (into frame 7) -> 15 (out of it) -> 0: changes 15, 0, 15.
  EXPECT_NEAR(jumps.second[0][7].item<double>(), 15.0, 1e-5);
  EXPECT_NEAR(jumps.second[0][8].item<double>(), 0.0, 1e-5);
  EXPECT_NEAR(jumps.second[0][9].item<double>(), 15.0, 1e-5);
}

GenerateConfig builtin(const std::vector<std::string>& sets) { return test::builtin_config(sets); }

TEST(LongTake, OnTheBuiltInModelInpaintedSeamsStayWithinItsOwnRange) {
  const std::vector<std::string> base = {"length=330", "diffusion.strategy=ddim10", "text=two people walk forward side by side"};
  for (int seed : {0, 1}) {
    auto on_cfg = builtin(base);
    on_cfg.seed = seed;
    auto off_cfg = on_cfg;
    off_cfg.long_take.inpaint = false;
    auto on = generate(on_cfg);
    auto off = generate(off_cfg);
    ASSERT_EQ(on.motion.sizes(), (std::vector<int64_t>{1, 330, 2, kFeatDim}));
    const auto& lt = on.metrics.at("long_take");
    ASSERT_EQ(lt.at("windows").as_array().size(), 3u);  // [0, 150), [120, 270), [240, 330)
    ASSERT_EQ(lt.at("seams").as_array().size(), 2u);
    for (const auto& sm : lt.at("seams").as_array()) {
      EXPECT_TRUE(sm.at("within_own_range").as_bool()) << lt.dump(2);
      EXPECT_LT(sm.at("joint_jump_m").as_number(), 0.1) << lt.dump(2);
    }
    // Independent windows cross-faded instead: the pair slides through each overlap.
    const auto skate = [](const GenerateResult& r) {
      const auto& s = r.metrics.at("foot_skating_ratio");
      return s[0].as_number() + s[1].as_number();
    };
    EXPECT_LT(skate(on), skate(off)) << seed;
    EXPECT_FALSE(off.metrics.at("long_take").at("inpaint").as_bool());
  }
}

}  // namespace
}  // namespace lf::experiment
