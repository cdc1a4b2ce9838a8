// Tests of the Kinematic Synchronization Adapter (lf/guidance/adapter.h) on an overlapping
// real-mocap pair: the separation, the leader left bit for bit, the hook's active steps and carried
// edit, a batch optimised at once, do no harm; the steering loss (its value and gradient); the step
// loop with and without its skip of a clear pass (skip_clear) giving adapt()'s numbers; the CUDA
// graph against eager; lf's CUDA kernels for the optimiser loop against LibTorch's ops.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <utility>
#include <vector>

#include "lf/core/cuda_graph.h"
#include "lf/core/error.h"
#include "lf/diffusion/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/guidance/adapter.h"
#include "lf/guidance/ksa_losses.h"
#include "lf/guidance/pace_controller.h"
#include "lf/io/npy.h"
#include "lf/kernels/adapter_ops.h"
#include "lf/kernels/fused_ops.h"
#include "lf/motion/capsule.h"
#include "lf/motion/features.h"
#include "tests/guidance/golden_sampling.h"
#include "tests/support/testing.h"

namespace lf::guidance {
namespace {

using lf::motion::kFeatDim;
constexpr int64_t kFrames = test::kGoldenFrames;
using test::golden_normalizer;

// ---------------------------------------------------------------- adapter on an overlapping pair

/// A real-mocap leader (the golden clip) with a follower 0.1 m beside it (colliding in every frame)
/// and one 3 m away (clear): normalised pairs (1, T, 524).
std::pair<torch::Tensor, torch::Tensor> hit_and_far_pairs(const lf::motion::Normalizer& norm) {
  auto lead = lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/proc_out_p1.npy")).narrow(0, 0, kFrames);
  auto pair_at = [&](double dx) {
    auto off = torch::zeros({kFrames, 3});
    off.select(-1, 0).fill_(dx);
    return norm.normalize(lf::motion::join_pair(lead, lead + offset_delta(off, true))).unsqueeze(0);
  };
  return {pair_at(0.1), pair_at(3.0)};
}


TEST(AdapterTest, SeparatesAnOverlappingPairAndLeavesTheLeader) {
  auto norm = golden_normalizer();
  auto lead = lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/proc_out_p1.npy")).narrow(0, 0, kFrames);
  auto off = torch::zeros({kFrames, 3});
  off.select(-1, 0).fill_(0.1);
  auto follow = lead + offset_delta(off, true);                                       // leader shifted 0.1 m in x
  auto x0 = norm.normalize(lf::motion::join_pair(lead, follow)).unsqueeze(0);          // (1, T, 524)
  diffusion::DiffusionConfig dc;
  auto sched = diffusion::sampling_schedule(dc);
  AdapterConfig cfg;
  Adapter a(cfg, 0, norm, sched.timestep_map, dc.diffusion_steps);
  AdapterResult r;
  auto out = a.adapt(x0, &r);
  std::printf("[adapter] collision frames before %lld after %lld, S %.4f -> %.4f\n",
              static_cast<long long>(r.collision_frames_before), static_cast<long long>(r.collision_frames_after),
              r.loss_before, r.loss_after);
  EXPECT_EQ(r.collision_frames_before, kFrames);
  EXPECT_LE(r.collision_frames_after * 2, r.collision_frames_before);
  EXPECT_LE(r.loss_after, r.loss_before);
  // Leader channels bit for bit.
  EXPECT_TRUE(torch::equal(out.narrow(-1, 0, kFeatDim), x0.narrow(-1, 0, kFeatDim)));
  // Follower moved rigidly and horizontally: same displacement for every joint, y unchanged.
  auto jb0 = lf::motion::positions(norm.denormalize(x0[0].narrow(-1, kFeatDim, kFeatDim)));
  auto jb1 = lf::motion::positions(norm.denormalize(out[0].narrow(-1, kFeatDim, kFeatDim)));
  auto d = jb1 - jb0;                                                                  // (T, 22, 3)
  EXPECT_TRUE(lf::test::AllClose(d, d.narrow(1, 0, 1).expand_as(d), 1e-4));
  EXPECT_LT(d.select(-1, 1).abs().max().item<double>(), 1e-4);
  // Recount with the capsule test directly.
  auto ja = lf::motion::positions(lead);
  EXPECT_EQ(penetration(ja, jb1, cfg.capsules).colliding.sum().item<int64_t>(), r.collision_frames_after);
  // Through the hook: only at its active steps.
  // The defaults run at the window's first step (t/T = 0.7: k = 35 of the respaced 50) and its last (k = 0).
  EXPECT_EQ(a.active_steps(), (std::vector<int64_t>{35, 0}));
  diffusion::StepState s;
  s.k = 20;  // not an active step
  s.x0 = x0.clone();
  s.x_t = torch::zeros_like(x0);
  s.alpha_bar = 0.25;
  a.after_model(s);
  EXPECT_TRUE(torch::equal(s.x0, x0));
  s.k = 35;
  a.after_model(s);
  EXPECT_TRUE(torch::equal(s.x0, out));
  // carry_edit: x_t moved by sqrt(abar) times the edit, so DDIM keeps the network's noise estimate.
  EXPECT_TRUE(lf::test::AllClose(s.x_t, (out - x0) * 0.5, 1e-6));
  ASSERT_EQ(a.stats().size(), 1u);
  EXPECT_EQ(a.stats()[0].collision_frames_before, kFrames);
  // A batch is optimised at once but each sample as if alone; a sample without collision (the
  // follower 3 m away) is left bit for bit.
  auto far = offset_delta(torch::full({kFrames, 3}, 3.0) * torch::tensor({1.0F, 0.0F, 0.0F}), true);
  auto x_far = norm.normalize(lf::motion::join_pair(lead, lead + far)).unsqueeze(0);  // (1, T, 524)
  AdapterResult rb;
  auto out_b = a.adapt(torch::cat({x0, x_far}, 0), &rb);                              // (2, T, 524)
  EXPECT_TRUE(lf::test::AllClose(out_b.narrow(0, 0, 1), out, 1e-6));
  EXPECT_TRUE(torch::equal(out_b[1], x_far[0]));
  EXPECT_EQ(rb.collision_frames_before, r.collision_frames_before);
  EXPECT_EQ(rb.collision_frames_after, r.collision_frames_after);
  EXPECT_NEAR(rb.loss_after, r.loss_after, 1e-4 * std::max(1.0, r.loss_after));
  // Do no harm: whatever the optimiser does (here absurd 3 m Adam steps that throw the follower
  // around), a sample's colliding frames never grow; if they would, its x0 is kept bit for bit.
  for (double lr : {0.5, 3.0}) {
    AdapterConfig wild = cfg;
    wild.lr = lr;
    Adapter aw(wild, 0, norm, sched.timestep_map, dc.diffusion_steps);
    AdapterResult rw;
    auto ow = aw.adapt(x0, &rw);
    EXPECT_LE(rw.collision_frames_after, rw.collision_frames_before) << "lr " << lr;
    if (rw.collision_frames_after == rw.collision_frames_before) {
      EXPECT_TRUE(torch::equal(ow, x0)) << "lr " << lr;
    }
  }
}

TEST(AdapterTest, TheSteeringLossIsBothHingesPerSampleAndItsGradientIsExact) {
  // steer_loss (AdapterConfig::steer_weight's term): per sample, the capsule hinge plus the
  // same-joint hinge of ksa_losses.h; 0 for the clear pair; finite differences agree with autograd.
  auto norm = golden_normalizer();
  auto [hit, far] = hit_and_far_pairs(norm);
  diffusion::DiffusionConfig dc;
  auto sched = diffusion::sampling_schedule(dc);
  AdapterConfig cfg;
  Adapter a(cfg, 0, norm, sched.timestep_map, dc.diffusion_steps);
  auto l = a.steer_loss(torch::cat({hit, far}, 0));                                   // (2,)
  ASSERT_EQ(l.sizes(), (std::vector<int64_t>{2}));
  auto ja = lf::motion::positions(norm.denormalize(hit[0].narrow(-1, 0, kFeatDim)));     // (T, 22, 3)
  auto jb = lf::motion::positions(norm.denormalize(hit[0].narrow(-1, kFeatDim, kFeatDim)));
  const double want = (capsule_hinge_loss(ja, jb, cfg.capsules, cfg.capsule_margin) +
                       joint_hinge_loss(ja, jb, cfg.delta)).item<double>();
  EXPECT_GT(want, 1.0);
  EXPECT_NEAR(l[0].item<double>(), want, 1e-4 * want);
  EXPECT_EQ(l[1].item<double>(), 0.0);
  // Leader 2: the same pair read the other way round gives the same loss.
  Adapter a2(cfg, 1, norm, sched.timestep_map, dc.diffusion_steps);
  auto swapped = torch::cat({hit.narrow(-1, kFeatDim, kFeatDim), hit.narrow(-1, 0, kFeatDim)}, -1);
  EXPECT_NEAR(a2.steer_loss(swapped)[0].item<double>(), want, 1e-4 * want);
  // The gradient in x0 (both persons), float64, on a few frames; the follower jittered so that no
  // bone is parallel to the leader's copy of it (the closest points of parallel segments are not unique).
  torch::manual_seed(3);
  auto x = hit.narrow(1, 0, 3).to(torch::kFloat64).clone();                              // (1, 3, 524)
  x.narrow(-1, kFeatDim, kFeatDim).add_(0.05 * torch::randn({1, 3, kFeatDim}, torch::kFloat64));
  auto f = [&](const torch::Tensor& y) { return a.steer_loss(y).sum(); };
  ASSERT_GT(f(x).item<double>(), 0.1);                                                   // the hinges act
  EXPECT_LT(lf::test::gradcheck_error(f, x), 1e-5);
}

TEST(AdapterTest, TheStepLoopSkipsAClearPassAndGivesTheSameNumbersEitherWay) {
  // skip_clear (the default) reads once per run whether the pair collides and skips a clear pass;
  // without it nothing is read in the step loop and the optimiser runs anyway (on a clear pair it
  // must leave x0 bit for bit: no NaN from an empty set of frames). Through the hook at an active
  // step both must give adapt()'s x0 and numbers and the same x_t, on a colliding and a clear pair.
  auto norm = golden_normalizer();
  const auto [x_hit, x_far] = hit_and_far_pairs(norm);                               // (1, T, 524) each
  diffusion::DiffusionConfig dc;
  auto sched = diffusion::sampling_schedule(dc);
  AdapterConfig no_read;
  no_read.skip_clear = false;
  Adapter reads(AdapterConfig{}, 0, norm, sched.timestep_map, dc.diffusion_steps);
  Adapter runs(no_read, 0, norm, sched.timestep_map, dc.diffusion_steps);
  const int64_t k = reads.active_steps().front();
  std::vector<AdapterResult> direct;
  for (const auto& x0 : {x_hit, x_far}) {
    diffusion::StepState a, b;
    a.k = b.k = k;
    a.alpha_bar = b.alpha_bar = 0.25;
    a.x0 = x0.clone();
    b.x0 = x0.clone();
    a.x_t = torch::ones_like(x0);
    b.x_t = torch::ones_like(x0);
    reads.after_model(a);
    runs.after_model(b);
    AdapterResult r;
    EXPECT_TRUE(torch::equal(a.x0, reads.adapt(x0, &r)));
    direct.push_back(r);
    EXPECT_TRUE(torch::equal(a.x0, b.x0));
    EXPECT_TRUE(torch::equal(a.x_t, b.x_t));
  }
  ASSERT_EQ(reads.stats().size(), 2u);
  ASSERT_EQ(runs.stats().size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(reads.stats()[i].optimised, runs.stats()[i].optimised) << i;
    EXPECT_EQ(reads.stats()[i].collision_frames_before, runs.stats()[i].collision_frames_before) << i;
    EXPECT_EQ(reads.stats()[i].collision_frames_after, runs.stats()[i].collision_frames_after) << i;
    EXPECT_EQ(reads.stats()[i].loss_after, runs.stats()[i].loss_after) << i;
    EXPECT_EQ(reads.stats()[i].collision_frames_before, direct[i].collision_frames_before) << i;
    EXPECT_EQ(reads.stats()[i].collision_frames_after, direct[i].collision_frames_after) << i;
    EXPECT_DOUBLE_EQ(reads.stats()[i].loss_after, direct[i].loss_after) << i;
  }
  EXPECT_TRUE(reads.stats()[0].optimised);
  EXPECT_EQ(reads.stats()[0].collision_frames_before, kFrames);
  EXPECT_LT(reads.stats()[0].collision_frames_after, kFrames);
  EXPECT_FALSE(reads.stats()[1].optimised);
  EXPECT_EQ(reads.stats()[1].collision_frames_before, 0);
}

TEST(AdapterTest, OnCudaTheGraphedOptimiserGivesTheEagerNumbers) {
  if (!torch::cuda::is_available()) GTEST_SKIP() << "no CUDA device";
  auto norm = golden_normalizer();
  auto lead = lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/proc_out_p1.npy")).narrow(0, 0, kFrames);
  auto off = torch::zeros({kFrames, 3});
  off.select(-1, 0).fill_(0.1);
  auto x0 = norm.normalize(lf::motion::join_pair(lead, lead + offset_delta(off, true))).unsqueeze(0);  // (1, T, 524)
  diffusion::DiffusionConfig dc;
  auto sched = diffusion::sampling_schedule(dc);
  const torch::Device cuda(torch::kCUDA, 0);
  AdapterConfig eager_cfg;
  eager_cfg.cuda_graph = false;
  AdapterResult re, rc, rg;
  auto cpu = Adapter(eager_cfg, 0, norm, sched.timestep_map, dc.diffusion_steps).adapt(x0, &rc);
  auto eager = Adapter(eager_cfg, 0, norm, sched.timestep_map, dc.diffusion_steps).adapt(x0.to(cuda), &re).cpu();
  Adapter graphed(AdapterConfig{}, 0, norm, sched.timestep_map, dc.diffusion_steps);
  for (int pass = 0; pass < 3; ++pass) {  // capture, then replays
    auto g = graphed.adapt(x0.to(cuda), &rg).cpu();
    EXPECT_LT((g - eager).abs().max().item<double>(), 1e-5) << "pass " << pass;
    EXPECT_EQ(rg.collision_frames_after, re.collision_frames_after);
    EXPECT_NEAR(rg.loss_after, re.loss_after, 1e-4 * std::max(1.0, re.loss_after));
  }
  ASSERT_NE(graphed.graph_status(), nullptr);
  if (lf::cuda_graphs_built()) {
    EXPECT_TRUE(graphed.graph_status()->failure.empty()) << graphed.graph_status()->failure;
    EXPECT_GE(graphed.graph_status()->replays, 3);
  }
  // The step loop's skip_clear on CUDA: a clear pair (the follower 3 m away) replays nothing and is
  // left as it is.
  auto far = torch::zeros({kFrames, 3});
  far.select(-1, 0).fill_(3.0);
  auto x_far = norm.normalize(lf::motion::join_pair(lead, lead + offset_delta(far, true))).unsqueeze(0);
  diffusion::StepState s;
  s.k = graphed.active_steps().front();
  s.alpha_bar = 0.25;
  s.x0 = x_far.to(cuda);
  s.x_t = torch::zeros_like(s.x0);
  const auto replays = graphed.graph_status()->replays;
  graphed.after_model(s);
  EXPECT_EQ(graphed.graph_status()->replays, replays);
  EXPECT_TRUE(torch::equal(s.x0.cpu(), x_far));
  // CUDA = CPU up to float32 summation order.
  EXPECT_LT((eager - cpu).abs().max().item<double>(), 1e-3);
  EXPECT_EQ(re.collision_frames_after, rc.collision_frames_after);
}

// lf's kernels for the optimiser loop (adapter.kernels: auto, lf/kernels/adapter_ops.h) against
// LibTorch's ops on the same device: a batch of three pairs (the follower 0.1 m and 0.25 m beside
// the leader in every frame, and one walking through it, colliding in the middle frames only), the
// smoothed offsets of every frame and the colliding frames' own, with and without the velocity term.
// The bound is the problem's own conditioning: the velocity hinge (cos > velocity_margin) switches
// its gradient on and off, so LibTorch's result itself moves when its input moves by float
// rounding (1e-7 relative: on the CPU, 0.3 mm at most with the defaults, 5.6 cm on a few frames of
// the colliding-frames-only variant, whose frames are optimised each on its own; 3e-7 m without
// the hinge). The kernels must stay within twice that, plus a floor, where a wrong term moves the
// follower by decimetres.
TEST(AdapterTest, OnCudaLfsKernelsForTheLoopGiveLibTorchsNumbers) {
  if (!torch::cuda::is_available() || !lf::kernels::lf_kernels_built()) GTEST_SKIP() << "needs CUDA and lf's CUDA kernels";
  const torch::Device cuda(torch::kCUDA, 0);
  const lf::test::NoTf32CuDnn no_tf32;  // LibTorch's Gaussian filter in fp32, as lf's kernels
  auto norm = golden_normalizer();
  const auto norm_d = norm.to(cuda);
  auto lead = lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/proc_out_p1.npy")).narrow(0, 0, kFrames);
  auto pair_with = [&](const torch::Tensor& off) {  // off (T, 3): the follower's offset from the leader
    return norm.normalize(lf::motion::join_pair(lead, lead + offset_delta(off, true)));  // (T, 524)
  };
  auto beside = [&](double dx) {
    auto off = torch::zeros({kFrames, 3});
    off.select(-1, 0).fill_(dx);
    return pair_with(off);
  };
  auto through = torch::zeros({kFrames, 3});
  through.select(-1, 0).copy_(torch::linspace(-1.5, 1.5, kFrames));
  through.select(-1, 2).fill_(0.05);
  const auto x0 = torch::stack({beside(0.1), beside(0.25), pair_with(through)}).to(cuda);  // (3, T, 524)
  diffusion::DiffusionConfig dc;
  auto sched = diffusion::sampling_schedule(dc);
  // The follower's displacement in metres (3, T, 22, 3) from x to its edit.
  auto moved = [&](const torch::Tensor& edited, const torch::Tensor& x) {
    return lf::motion::positions(norm_d.denormalize(edited.narrow(-1, kFeatDim, kFeatDim))) -
           lf::motion::positions(norm_d.denormalize(x.narrow(-1, kFeatDim, kFeatDim)));
  };
  struct Variant { const char* what; std::function<void(AdapterConfig&)> set; };
  const std::vector<Variant> variants{
      {"defaults", [](AdapterConfig&) {}},
      {"colliding frames only", [](AdapterConfig& c) { c.frames = "colliding"; }},
      {"no velocity term, sigma 2", [](AdapterConfig& c) { c.lambda_velocity = 0; c.smooth_sigma = 2; }},
      {"plain cosines, 25 iterations", [](AdapterConfig& c) { c.velocity_margin = -1; c.iters = 25; c.lr = 0.02; }},
  };
  torch::manual_seed(11);
  for (const auto& v : variants) {
    AdapterConfig cfg;
    cfg.cuda_graph = false;
    v.set(cfg);
    auto torch_cfg = cfg;
    torch_cfg.kernels = "torch";
    AdapterResult rk, rt, rn;
    const int64_t before = lf::kernels::adapter_loop_runs();
    auto got = Adapter(cfg, 0, norm, sched.timestep_map, dc.diffusion_steps).adapt(x0, &rk);
    EXPECT_EQ(lf::kernels::adapter_loop_runs() - before, 1) << v.what;
    auto want = Adapter(torch_cfg, 0, norm, sched.timestep_map, dc.diffusion_steps).adapt(x0, &rt);
    EXPECT_EQ(lf::kernels::adapter_loop_runs() - before, 1) << v.what << ": torch ran lf's kernels";
    const auto dk = moved(got, x0), dt = moved(want, x0);
    // LibTorch against itself with its input moved by float rounding (two draws, the larger).
    double sens_max = 0, sens_mean = 0, sens_loss = 0;
    for (int draw = 0; draw < 2; ++draw) {
      const auto xn = x0 * (1 + 1e-7 * torch::randn_like(x0));
      const auto dn = moved(Adapter(torch_cfg, 0, norm, sched.timestep_map, dc.diffusion_steps).adapt(xn, &rn), xn);
      sens_max = std::max(sens_max, (dn - dt).abs().max().item<double>());
      sens_mean = std::max(sens_mean, (dn - dt).abs().mean().item<double>());
      sens_loss = std::max(sens_loss, std::abs(rn.loss_after - rt.loss_after));
    }
    const double edit = dt.abs().max().item<double>(), max_diff = (dk - dt).abs().max().item<double>();
    const double mean_diff = (dk - dt).abs().mean().item<double>();
    std::printf("[adapter kernels] %s: edit %.4f m; kernel - LibTorch max %.3g m, mean %.3g m (LibTorch at 1e-7 input "
                "noise: %.3g, %.3g); S after %.6g / %.6g (noise: %.3g)\n",
                v.what, edit, max_diff, mean_diff, sens_max, sens_mean, rk.loss_after, rt.loss_after, sens_loss);
    EXPECT_GT(edit, 0.05) << v.what << ": the adapter moved the follower";
    EXPECT_LT(max_diff, 2 * sens_max + 5e-5) << v.what;
    EXPECT_LT(mean_diff, 2 * sens_mean + 2e-6) << v.what;
    EXPECT_TRUE(torch::equal(got.narrow(-1, 0, kFeatDim), x0.narrow(-1, 0, kFeatDim))) << v.what;
    EXPECT_EQ(rk.collision_frames_before, rt.collision_frames_before) << v.what;
    EXPECT_NEAR(rk.collision_frames_after, rt.collision_frames_after, 1) << v.what;
    EXPECT_LE(std::abs(rk.loss_after - rt.loss_after), 2 * sens_loss + 1e-4 * std::max(1.0, std::abs(rt.loss_after)))
        << v.what;
  }
  // On the CPU the loop is LibTorch's ops whatever the setting.
  const int64_t before = lf::kernels::adapter_loop_runs();
  Adapter(AdapterConfig{}, 0, norm, sched.timestep_map, dc.diffusion_steps).adapt(x0.cpu());
  EXPECT_EQ(lf::kernels::adapter_loop_runs(), before);
}

TEST(AdapterTest, OffCudaTheLoopIsLibTorchsOps) {
  AdapterConfig cfg;
  EXPECT_EQ(cfg.kernels, "auto") << "the default: lf's kernels where they apply";
  const auto ja = torch::randn({1, 4, 22, 3});
  const std::vector<torch::Tensor> in{ja, ja + 0.1, torch::ones({1, 4}), torch::zeros({1, 4, 3}), torch::ones({1, 4, 3}),
                                      torch::ones({21, 21})};
  EXPECT_FALSE(lf::kernels::adapter_loop_applies(lf::kernels::AdapterLoopParams{}, in));
  EXPECT_THROW(lf::kernels::adapter_loop(lf::kernels::AdapterLoopParams{}, in), lf::Error);
  cfg.kernels = "gpu";
  EXPECT_THROW(cfg.validate(), lf::Error);
}

}  // namespace
}  // namespace lf::guidance
