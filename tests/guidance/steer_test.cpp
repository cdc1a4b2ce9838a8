// Tests of reconstruction guidance (lf/guidance/steer.h) and the Pace Controller's steering of x_t
// through the network (pace.steer_*): the Polyak step's exact share on a linear denoiser, its cap,
// per-sample independence, the sampler handing hooks a differentiable denoiser, and on the golden
// tiny InterGen the network's own x0 meeting the path better when steered (no x0 edit at all).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/diffusion/sampler.h"
#include "lf/guidance/chain.h"
#include "lf/guidance/shapes.h"
#include "lf/guidance/steer.h"
#include "tests/guidance/golden_sampling.h"
#include "tests/support/testing.h"

namespace lf::guidance {
namespace {

constexpr int64_t kFrames = test::kGoldenFrames;
constexpr uint64_t kSeed = test::kGoldenSeed;

torch::Tensor per_sample_sq(const torch::Tensor& x0, const torch::Tensor& c) {  // (B, T, F) -> (B,)
  return (x0 - c).pow(2).sum({1, 2});
}

TEST(Steer, PolyakStepOnALinearDenoiserRemovesTheExpectedShare) {
  // x0 = a x, L = |a x - c|²: one step of x -= r L / |g|² g leaves (1 - r/2)² L exactly, per sample.
  const double a = 2.0, r = 0.5;
  auto gen = lf::make_generator(1);
  auto x = lf::randn({2, 4, 3}, gen), c = lf::randn({2, 4, 3}, gen);
  c[1].copy_(a * x[1]);                                          // sample 1 already meets its loss
  diffusion::DenoiseFn fn = [a](const torch::Tensor& xt, const torch::Tensor&) { return a * xt; };
  auto loss = [&](const torch::Tensor& x0) { return per_sample_sq(x0, c); };
  auto t = torch::zeros({2}, torch::kLong);
  auto res = steer_through_network(fn, x, t, loss, r, 1, 0);
  const double before = per_sample_sq(a * x, c)[0].item<double>();
  const double after = per_sample_sq(a * res.x_t, c)[0].item<double>();
  EXPECT_NEAR(after / before, std::pow(1 - r / 2, 2), 1e-5);
  EXPECT_TRUE(torch::equal(res.x_t[1], x[1]));                   // zero gradient: no step
  EXPECT_NEAR(res.loss_before, before, 1e-4 * before);
  // Two iterations compound: (1 - r/2)^4.
  auto res2 = steer_through_network(fn, x, t, loss, r, 2, 0);
  EXPECT_NEAR(per_sample_sq(a * res2.x_t, c)[0].item<double>() / before, std::pow(1 - r / 2, 4), 1e-5);
  EXPECT_NEAR(res2.loss_before, res.loss_before, 1e-6 * before);  // both start at x
  EXPECT_EQ(steer_through_network(fn, x, t, loss, r, 0, 0).loss_before, 0.0);  // no iteration: nothing evaluated
  EXPECT_THROW(steer_through_network(fn, x, t, loss, -0.1, 1, 0), lf::Error);
}

TEST(Steer, TheCapBoundsTheStepsRmsPerEntry) {
  auto gen = lf::make_generator(2);
  auto x = lf::randn({1, 5, 4}, gen), c = 10 * lf::randn({1, 5, 4}, gen);
  diffusion::DenoiseFn fn = [](const torch::Tensor& xt, const torch::Tensor&) { return xt; };
  auto loss = [&](const torch::Tensor& x0) { return per_sample_sq(x0, c); };
  const double cap = 0.01;
  auto res = steer_through_network(fn, x, torch::zeros({1}, torch::kLong), loss, 1.0, 1, cap);
  const double rms = (res.x_t - x).pow(2).mean().sqrt().item<double>();
  EXPECT_NEAR(rms, cap, 1e-6);
  // The direction is still the gradient's: x moved toward c.
  EXPECT_LT(per_sample_sq(res.x_t, c).item<double>(), per_sample_sq(x, c).item<double>());
}

class SteerGolden : public test::GoldenSampling {
 protected:
  /// The final x0 and the chain's stats with steering only: the x0 optimisation is off, so the
  /// returned x0 is the network's own prediction.
  std::pair<torch::Tensor, std::vector<StepStats>> steered_run(int64_t steer_iters, const Trajectory& tr,
                                                               const std::string& branch = "cfg",
                                                               diffusion::DenoiseFn grad_fn_cond = {}) {
    GuidanceConfig g;
    g.apply_preset("paper");
    g.adapter.enabled = false;
    g.pace.opt_iters = 0;
    g.pace.window_unit = "step";
    g.pace.window = {0, 0};              // the replacement only at the last step, in both runs
    g.pace.steer_window = {49, 0};       // to the last step: the returned x0 is a steered prediction
    g.pace.steer_iters = steer_iters;
    g.pace.steer_rate = 0.8;
    g.pace.steer_max_step = 0;
    g.pace.steer_branch = branch;
    GuidanceChain chain(g, {tr}, 1, norm_, sched_.timestep_map, dcfg_.diffusion_steps, kSeed);
    auto x0 = run({&chain}, std::move(grad_fn_cond));                                // (1, T, 524)
    return {x0, chain.stats()};
  }
};

TEST_F(SteerGolden, TheNetworksOwnX0MeetsThePathWhenSteered) {
  for (const auto& tr : {circle(1.0, kFrames), line(2.0, kFrames)}) {
    auto [plain, st0] = steered_run(0, tr);
    auto [steered, st] = steered_run(2, tr);
    const double off = avg_err(plain, tr), on = avg_err(steered, tr);
    std::printf("[steer] avg_err unsteered %.4f m  steered %.4f m\n", off, on);
    EXPECT_LT(on, 0.5 * off);
    int64_t n = 0;
    double before = 0, after = 0;        // after: the model's own x0 at the steered x_t
    for (const auto& s : st) {
      if (!s.steered) continue;
      ++n;
      EXPECT_GT(s.steer_loss_before, 0);
      before += s.steer_loss_before;
      after += s.steer_loss_after;
    }
    EXPECT_EQ(n, 50);                    // k = 49 .. 0
    EXPECT_LT(after, 0.5 * before);
    for (const auto& s : st0) EXPECT_FALSE(s.steered);
  }
}

TEST_F(SteerGolden, TheConditionalBranchAloneSteersToo) {
  // steer_branch "cond": every gradient goes through the sampler's grad_fn_cond (the conditional
  // branch, half the CFG pair's work) and none through the CFG pair; the network's x0 meets the path
  // better than unsteered, though on these random weights far less than through the CFG pair (5.73
  // -> 4.89 m against 2.39 m: the combination's Jacobian is not the branch's). "cfg" never calls it.
  const auto tr = circle(1.0, kFrames);
  int64_t cond_calls = 0;
  diffusion::DenoiseFn counted = [&](const torch::Tensor& x, const torch::Tensor& t) {
    ++cond_calls;
    return cond_fn_(x, t);
  };
  auto [plain, st0] = steered_run(0, tr);
  auto [steered, st] = steered_run(2, tr, "cond", counted);
  EXPECT_EQ(cond_calls, 2 * 50);                              // 2 iterations x 50 steered steps
  const double off = avg_err(plain, tr), on = avg_err(steered, tr);
  std::printf("[steer] avg_err unsteered %.4f m  steered through the cond branch %.4f m\n", off, on);
  EXPECT_LT(on, 0.9 * off);
  cond_calls = 0;
  steered_run(1, tr, "cfg", counted);
  EXPECT_EQ(cond_calls, 0);
  GuidanceConfig g;
  g.pace.steer_branch = "uncond";
  EXPECT_THROW(g.pace.validate(), lf::Error);
}

TEST_F(SteerGolden, SpreadStepsAndAMissingDenoiserAreHandled) {
  EXPECT_EQ(spread_steps({true, true, true, true, true}, 3), (std::vector<int64_t>{4, 2, 0}));
  EXPECT_EQ(spread_steps({false, true, true, false}, 0), (std::vector<int64_t>{2, 1}));
  GuidanceConfig g;
  g.apply_preset("paper");
  g.pace.steer_iters = 1;
  auto tr = circle(1.0, kFrames);
  PaceController pc(g.pace, make_targets({tr}, "1", 1), norm_, sched_.timestep_map, dcfg_.diffusion_steps);
  diffusion::StepState s;
  s.k = 10;                              // inside the default steer_window {0.5, 0.0} (t = 200)
  s.t = sched_.timestep_map[40];
  s.x_t = x_T_.clone();
  EXPECT_THROW(pc.before_model(s), lf::Error);  // no differentiable denoiser given
  g.pace.steer_rate = 1.5;
  EXPECT_THROW(g.pace.validate(), lf::Error);
}

}  // namespace
}  // namespace lf::guidance
