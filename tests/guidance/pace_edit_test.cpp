// tests/guidance/pace_edit_test.cpp — the Pace Controller's per-step x0 edit as a tensor function
// (lf/guidance/pace_edit.h): what each flag and term does to a leader placed off its path, and on
// CUDA that the graphed edit gives the eager numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "lf/core/cuda_graph.h"
#include "lf/core/error.h"
#include "lf/guidance/pace_controller.h"
#include "lf/guidance/pace_edit.h"
#include "lf/io/npy.h"
#include "lf/kernels/fused_ops.h"
#include "lf/kernels/pace_ops.h"
#include "lf/motion/features.h"
#include "lf/motion/normalizer.h"
#include "tests/support/testing.h"

namespace lf::guidance {
namespace {

using lf::motion::kFeatDim;
constexpr int64_t kFrames = 40;
constexpr double kOffM = 0.3;      // the leader's root is this far (x) from its path in every frame
constexpr double kSqrtAbar = 0.6;

struct Case {
  lf::motion::Normalizer norm = lf::motion::Normalizer::from_files(
      lf::test::shared_path("golden/intergen-tiny/global_mean.npy"), lf::test::shared_path("golden/intergen-tiny/global_std.npy"));
  torch::Tensor x0, x_t, points, mask;
  Case() {
    auto lead = lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/proc_out_p1.npy")).narrow(0, 0, kFrames);
    x0 = norm.normalize(lf::motion::join_pair(lead, lead)).unsqueeze(0);          // (1, T, 524)
    x_t = torch::randn_like(x0);
    auto root = lead.narrow(-1, 0, 3).clone();                                    // (T, 3)
    root.select(-1, 0).add_(kOffM);
    points = torch::stack({root, root}).unsqueeze(0);                             // (1, 2, T, 3)
    mask = torch::zeros_like(points, torch::kBool);
    mask.select(1, 0).fill_(true);                                                // person 1 leads
  }
  TensorList inputs(const torch::Device& d = torch::kCPU) const {
    return {x0.to(d), x_t.to(d), torch::full({1}, kSqrtAbar, torch::TensorOptions().device(d)), points.to(d), mask.to(d),
            norm.mean().to(d), norm.std().to(d)};
  }
  torch::Tensor leader(const torch::Tensor& x) const { return norm.denormalize(x.narrow(-1, 0, kFeatDim)); }  // (1, T, 262)
};

PaceControllerConfig plain() {  // the offset alone: no smoothing, no body or turn terms
  PaceControllerConfig c;
  c.smooth_sigma = 0;
  c.turn_weight = 0;
  c.bone_weight = 0;
  c.floor_weight = 0;
  return c;
}

TEST(PaceEdit, TheOffsetMovesTheWholeLeaderOntoThePathAndCarriesIntoXt) {
  Case k;
  auto cfg = plain();
  const auto out = pace_edit(cfg, {0}, PaceEditFlags{}, k.inputs());
  // SGD lr 0.4 x 10 leaves (1 - 0.8)^10 of the residual: the root lands on the path ...
  const double keep = std::pow(1.0 - 2.0 * cfg.opt_lr, static_cast<double>(cfg.opt_iters));
  auto moved = lf::motion::positions(k.leader(out[0])) - lf::motion::positions(k.leader(k.x0));  // (1, T, 22, 3)
  EXPECT_NEAR(moved.select(-1, 0).mean().item<double>(), kOffM * (1 - keep), 1e-5);     // ... every joint with it (rigid)
  EXPECT_LT((moved.select(-1, 0) - moved.select(-1, 0).mean()).abs().max().item<double>(), 1e-5);
  EXPECT_LT(moved.narrow(-1, 1, 2).abs().max().item<double>(), 1e-5);
  // ... the follower is untouched, the error sums fall from 0.3 m to ~0 ...
  EXPECT_TRUE(torch::equal(out[0].narrow(-1, kFeatDim, kFeatDim), k.x0.narrow(-1, kFeatDim, kFeatDim)));
  auto sums = out[2];                                                               // (2, 4)
  EXPECT_NEAR(sums[0][2].item<double>() / sums[0][3].item<double>(), kOffM, 1e-5);
  EXPECT_LT(sums[1][2].item<double>() / sums[1][3].item<double>(), 1e-4);
  // ... and x_t moves by sqrt(abar) times the edit; without carry_edit it stays.
  EXPECT_LT((out[1] - (k.x_t + (out[0] - k.x0) * kSqrtAbar)).abs().max().item<double>(), 1e-6);
  cfg.carry_edit = false;
  EXPECT_TRUE(torch::equal(pace_edit(cfg, {0}, PaceEditFlags{}, k.inputs())[1], k.x_t));
}

TEST(PaceEdit, TheFlagsScaleTheLateOffsetKeepVelocitiesAndGateTheBodyTerms) {
  Case k;
  auto cfg = plain();
  cfg.late_scale = 0.25;
  auto root_x = [&](const torch::Tensor& x) { return k.leader(x).select(-1, 0).mean().item<double>(); };
  const auto full = pace_edit(cfg, {0}, PaceEditFlags{}, k.inputs())[0];
  PaceEditFlags late;
  late.late = true;
  const auto scaled = pace_edit(cfg, {0}, late, k.inputs())[0];
  EXPECT_NEAR(root_x(scaled) - root_x(k.x0), 0.25 * (root_x(full) - root_x(k.x0)), 1e-5);
  // A constant offset changes no velocity; a ramp does, unless edit_velocity is off.
  auto vel = [&](const torch::Tensor& x) { return lf::motion::velocities(k.leader(x)); };
  auto ramp = k;
  ramp.points = k.points.clone();  // Case copies share tensors
  ramp.points.select(1, 0).select(-1, 0).add_(torch::linspace(0, 0.5, kFrames));
  const auto with_vel = pace_edit(cfg, {0}, PaceEditFlags{}, ramp.inputs())[0];
  PaceEditFlags no_vel;
  no_vel.edit_velocity = false;
  const auto without = pace_edit(cfg, {0}, no_vel, ramp.inputs())[0];
  EXPECT_GT((vel(with_vel) - vel(k.x0)).abs().max().item<double>(), 1e-3);
  EXPECT_LT((vel(without) - vel(k.x0)).abs().max().item<double>(), 1e-5);
  // The skeleton and floor terms act only with flags.body.
  cfg.bone_weight = 0.5;
  cfg.floor_weight = 0.25;
  PaceEditFlags no_body;
  no_body.body = false;
  const auto gated = pace_edit(cfg, {0}, no_body, k.inputs())[0];
  const auto body = pace_edit(cfg, {0}, PaceEditFlags{}, k.inputs())[0];
  EXPECT_LT((gated - full).abs().max().item<double>(), 1e-6);
  EXPECT_GT((body - full).abs().max().item<double>(), 1e-3);
}

// A leader whose own walk heads along +x, with its left toe planted (static in the world), and a
// path along +z at the same speed. Carried onto the path by the offset alone, the planted toe slides
// at the sum of the two velocity vectors (sqrt 2 x the speed); with the turn term the body first
// turns to face along the path, and the toe then stays where it is.
TEST(PaceEdit, TheTurnTermFacesTheWalkAlongThePathSoAPlantedFootStays) {
  constexpr int64_t T = 41, kToe = 10;
  constexpr double kRate = 0.03;  // m/frame: 0.9 m/s
  auto feat = torch::zeros({1, T, kFeatDim});
  auto t = torch::arange(T, torch::kFloat32);
  auto pos = lf::motion::positions(feat);                                          // (1, T, 22, 3) view
  pos.select(-1, 1).fill_(0.9);
  pos.select(-1, 0).copy_((t * kRate).unsqueeze(-1).expand({T, 22}).unsqueeze(0));  // every joint with the root ...
  pos.select(2, kToe).select(-1, 0).fill_(kRate * (T - 1) / 2.0);                 // ... but the toe, planted
  pos.select(2, kToe).select(-1, 1).fill_(0.02);
  auto x0 = torch::cat({feat, feat}, -1);                                          // (1, T, 524); stats 0 / 1
  auto root = pos.select(2, 0)[0];                                                 // (T, 3)
  auto path = torch::stack({torch::zeros({T}), torch::full({T}, 0.9f), t * kRate}, -1);  // along +z
  auto points = torch::stack({path, path}).unsqueeze(0);                           // (1, 2, T, 3)
  auto mask = torch::zeros_like(points, torch::kBool);
  mask.select(1, 0).select(-1, 0).fill_(true);
  mask.select(1, 0).select(-1, 2).fill_(true);
  const TensorList in{x0, x0, torch::full({1}, kSqrtAbar), points, mask, torch::zeros({kFeatDim}), torch::ones({kFeatDim})};
  auto toe_speed = [&](const torch::Tensor& x) {  // mean horizontal toe displacement per frame, inner frames
    auto toe = lf::motion::positions(x.narrow(-1, 0, kFeatDim))[0].select(1, kToe).narrow(0, 10, T - 20);
    auto d = toe.narrow(0, 1, toe.size(0) - 1) - toe.narrow(0, 0, toe.size(0) - 1);
    return d.index_select(-1, torch::tensor({0, 2})).norm(2, -1).mean().item<double>();
  };
  auto cfg = plain();
  const auto carried = pace_edit(cfg, {0}, PaceEditFlags{}, in)[0];
  cfg.turn_weight = 1;
  cfg.turn_sigma = 3;
  cfg.turn_max_step = M_PI;  // the whole quarter turn at once
  const auto turned = pace_edit(cfg, {0}, PaceEditFlags{}, in)[0];
  EXPECT_NEAR(toe_speed(carried), kRate * std::sqrt(2.0), 1e-4);
  EXPECT_LT(toe_speed(turned), 0.05 * kRate);
  // Both put the root on the path; the turn changes the body about the root, not the root.
  for (const auto& x : {carried, turned}) {
    auto r = lf::motion::positions(x.narrow(-1, 0, kFeatDim))[0].select(1, 0);    // (T, 3)
    EXPECT_LT((r - path).index_select(-1, torch::tensor({0, 2})).abs().max().item<double>(), 1e-5);
  }
  // The toe, 0.6 m ahead of the root at frame 0 along +x, is 0.6 m ahead along +z after the turn.
  auto toe0 = lf::motion::positions(turned.narrow(-1, 0, kFeatDim))[0][10][kToe] - path[10];
  EXPECT_NEAR(toe0[0].item<double>(), 0.0, 1e-4);
  EXPECT_NEAR(toe0[2].item<double>(), kRate * ((T - 1) / 2.0 - 10), 1e-4);
  // Half the weight turns half the way (45 degrees at an inner frame); a leader standing still
  // has no heading of its own and is not turned.
  cfg.turn_weight = 0.5;
  auto half = turn_delta(feat, path.unsqueeze(0), torch::ones({1, T, 1}), cfg, true);
  auto rel = (pos.select(2, kToe) - pos.select(2, 0))[0][20];                      // (3)
  auto moved = lf::motion::positions(half)[0][20][kToe];
  const double a = M_PI / 4;
  EXPECT_NEAR(moved[0].item<double>(), rel[0].item<double>() * (std::cos(a) - 1), 1e-5);
  EXPECT_NEAR(moved[2].item<double>(), rel[0].item<double>() * std::sin(a), 1e-5);
  cfg.turn_max_step = 0.1;  // ... and a step turns at most turn_max_step
  auto capped = lf::motion::positions(turn_delta(feat, path.unsqueeze(0), torch::ones({1, T, 1}), cfg, true))[0][20][kToe];
  EXPECT_NEAR(capped[2].item<double>(), rel[0].item<double>() * std::sin(0.1), 1e-5);
  auto still = feat.clone();
  lf::motion::positions(still).select(-1, 0).fill_(1.0);
  EXPECT_LT(turn_delta(still, path.unsqueeze(0), torch::ones({1, T, 1}), cfg, true).abs().max().item<double>(), 1e-7);
}

TEST(PaceEdit, OnCudaTheGraphedEditGivesTheEagerNumbers) {
  if (!torch::cuda::is_available()) GTEST_SKIP() << "no CUDA device";
  Case k;
  const torch::Device cuda(torch::kCUDA, 0);
  PaceControllerConfig cfg;  // the defaults: smoothing, skeleton and floor terms
  const auto cpu = pace_edit(cfg, {0}, PaceEditFlags{}, k.inputs());
  const auto eager = pace_edit(cfg, {0}, PaceEditFlags{}, k.inputs(cuda));
  std::shared_ptr<GraphStatus> status;
  auto fn = graphed_pace_edit(cfg, {0}, PaceEditFlags{}, cuda, status);
  for (int pass = 0; pass < 3; ++pass) {  // capture, then replays
    const auto g = fn(k.inputs(cuda));
    for (size_t i = 0; i < g.size(); ++i)
      EXPECT_LT((g[i] - eager[i]).abs().max().item<double>(), 1e-5) << "output " << i << ", pass " << pass;
  }
  ASSERT_NE(status, nullptr);
  if (lf::cuda_graphs_built()) {
    EXPECT_TRUE(status->failure.empty()) << status->failure;
    EXPECT_GE(status->replays, 2);
  }
  for (size_t i = 0; i < cpu.size(); ++i)  // CUDA = CPU up to float32 summation order
    EXPECT_LT((eager[i].cpu() - cpu[i]).abs().max().item<double>(), 1e-3) << "output " << i;
}

// lf's kernels for the edit (pace.kernels: auto, lf/kernels/pace_ops.h) against LibTorch's ops on the
// same device, over the flags and config fields it covers, a batch whose samples are constrained
// on different frames (the masked filter's edges) and two lengths (the median of an even and an
// odd count).
TEST(PaceEdit, OnCudaLfsKernelEditGivesLibTorchsNumbers) {
  if (!torch::cuda::is_available() || !lf::kernels::lf_kernels_built()) GTEST_SKIP() << "needs CUDA and lf's CUDA kernels";
  const torch::Device cuda(torch::kCUDA, 0);
  Case k;
  torch::NoGradGuard ng;
  const lf::test::NoTf32CuDnn no_tf32;  // LibTorch's Gaussian filter in fp32, as lf's kernels
  for (int64_t T : {kFrames, int64_t{27}}) {
    constexpr int64_t kB = 3;
    auto x0 = k.x0.narrow(1, 0, T).repeat({kB, 1, 1}) + 0.05 * torch::randn({kB, T, 2 * kFeatDim});  // (B, T, 524)
    auto points = k.points.narrow(2, 0, T).repeat({kB, 1, 1, 1}) + 0.1 * torch::randn({kB, 2, T, 3});
    auto mask = torch::rand({kB, 2, T, 3}) > 0.3;                                    // ragged per sample
    mask.select(0, 2).narrow(1, 0, T / 2).fill_(false);                              // sample 2: the first half free
    const TensorList in{x0.to(cuda), torch::randn_like(x0).to(cuda), torch::full({1}, kSqrtAbar).to(cuda),
                        points.to(cuda), mask.to(cuda), k.norm.mean().to(cuda), k.norm.std().to(cuda)};
    struct Variant { const char* what; std::vector<int64_t> leaders; PaceEditFlags flags; std::function<void(PaceControllerConfig&)> set; };
    PaceEditFlags no_floor;
    no_floor.floor = false;
    PaceEditFlags late = no_floor, still = no_floor, nobody = no_floor;
    late.late = true;
    still.edit_velocity = false;
    nobody.body = false;
    const std::vector<Variant> variants{
        {"defaults, leader 1", {0}, no_floor, [](PaceControllerConfig&) {}},
        {"leader 2", {1}, no_floor, [](PaceControllerConfig&) {}},
        {"both lead", {0, 1}, no_floor, [](PaceControllerConfig&) {}},
        {"late, scaled", {0}, late, [](PaceControllerConfig& c) { c.late_scale = 0.4; }},
        {"velocities kept", {0}, still, [](PaceControllerConfig&) {}},
        {"no body terms", {1}, nobody, [](PaceControllerConfig&) {}},
        {"root mode, no carry", {0}, no_floor, [](PaceControllerConfig& c) { c.mode = "root"; c.carry_edit = false; }},
        {"sigma 2, lr 0.1, bone 0.3", {0, 1}, no_floor,
         [](PaceControllerConfig& c) { c.smooth_sigma = 2; c.opt_lr = 0.1; c.bone_weight = 0.3; }},
    };
    for (const auto& v : variants) {
      PaceControllerConfig cfg;
      cfg.kernels = "auto";
      v.set(cfg);
      auto torch_cfg = cfg;
      torch_cfg.kernels = "torch";
      const int64_t before = lf::kernels::fused_pace_edit_launches();
      EXPECT_FALSE(pace_edit_on_lf_kernels(torch_cfg, v.leaders, v.flags, in)) << v.what;
      const auto got = pace_edit(cfg, v.leaders, v.flags, in);
      ASSERT_EQ(lf::kernels::fused_pace_edit_launches() - before, 1) << v.what << ": pace_edit ran lf's kernels";
      const auto want = pace_edit(torch_cfg, v.leaders, v.flags, in);
      EXPECT_EQ(lf::kernels::fused_pace_edit_launches() - before, 1) << v.what << ": torch ran LibTorch's ops";
      const auto edit = (want[0] - in[0]).abs().max().item<double>();
      EXPECT_GT(edit, 1e-2) << v.what << ": the edit moved x0";
      for (size_t i = 0; i < 3; ++i) {
        const double scale = want[i].abs().max().item<double>();
        EXPECT_LT((got[i] - want[i]).abs().max().item<double>(), 2e-5 * scale + 1e-6)
            << v.what << ", T " << T << ", output " << i;
      }
    }
    // What the kernel leaves to LibTorch's ops.
    PaceControllerConfig adam, turn, floor;
    for (auto* c : {&adam, &turn, &floor}) c->kernels = "auto";
    adam.optimizer = "adam";
    turn.turn_weight = 0.5;
    const int64_t before = lf::kernels::fused_pace_edit_launches();
    EXPECT_FALSE(pace_edit_on_lf_kernels(adam, {0}, no_floor, in));
    EXPECT_FALSE(pace_edit_on_lf_kernels(turn, {0}, no_floor, in));
    EXPECT_FALSE(pace_edit_on_lf_kernels(floor, {0}, PaceEditFlags{}, in)) << "the floor term at this step";
    EXPECT_EQ(lf::kernels::fused_pace_edit_launches(), before);
  }
}

TEST(PaceEdit, OffCudaTheEditIsLibTorchsOps) {
  Case k;
  PaceControllerConfig cfg;
  EXPECT_EQ(cfg.kernels, "auto") << "the default: lf's kernels where they apply";
  EXPECT_FALSE(pace_edit_on_lf_kernels(cfg, {0}, PaceEditFlags{}, k.inputs()));
  cfg.kernels = "gpu";
  EXPECT_THROW(cfg.validate(), lf::Error);
}

}  // namespace
}  // namespace lf::guidance
