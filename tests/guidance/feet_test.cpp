// Tests of the foot-plant term (lf/guidance/feet.h): the slide loss counts exactly the horizontal
// steps of feet below the contact height in two frames in a row, its gradient is exact and never
// vertical, the hook steers only those channels and removes the slide, and a bad config is one
// error naming its field.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <array>
#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/guidance/chain.h"
#include "lf/guidance/feet.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"
#include "tests/support/testing.h"

namespace lf::guidance {
namespace {

constexpr int64_t kLeft = motion::kFootLeft[1], kRight = motion::kFootRight[1];
constexpr double kContact = 0.05;

/// The term on `persons` with one uncapped Polyak pass at both steps of a two-step schedule.
FeetConfig one_pass(const std::string& persons) {
  FeetConfig cfg;
  cfg.enabled = true;
  cfg.persons = persons;
  cfg.window = {1, 0};
  cfg.max_step = 0;
  cfg.iters = 1;
  return cfg;
}

/// The identity normaliser (features are metres) and a two-step schedule (k = 1 at t = 500).
motion::Normalizer identity_normalizer() {
  return motion::Normalizer(torch::zeros({motion::kFeatDim}), torch::ones({motion::kFeatDim}));
}
const std::vector<int64_t> kTwoSteps{0, 500};

/// Step k = 1 of kTwoSteps at x (B, T, 524), through `denoise`.
diffusion::StepState first_step(const torch::Tensor& x, const diffusion::DenoiseFn* denoise) {
  diffusion::StepState s;
  s.k = 1;
  s.t = 500;
  s.x_t = x.clone();
  s.denoise = denoise;
  return s;
}

/// fn() throws an lf::Error whose message names `what`.
template <class Fn>
void expect_error_naming(Fn fn, const std::string& what) {
  try {
    fn();
    ADD_FAILURE() << "no error; expected one naming " << what;
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(FootSlide, CountsTheHorizontalStepsOfFeetPlantedInBothFrames) {
  auto j = torch::zeros({1, 4, motion::kNumJoints, 3}, torch::kFloat64);  // (B, T, 22, 3)
  // Left foot: x 0, 0.1, 0.3, 0.6; heights 0.01, 0.02, 0.2 (lifted), 0.01 -> only the step 0 -> 1 counts.
  const double lx[] = {0, 0.1, 0.3, 0.6}, ly[] = {0.01, 0.02, 0.2, 0.01};
  // Right foot on the floor throughout: z 0, 0.2, 0.2, 0.5, and a vertical move that must not count.
  const double rz[] = {0, 0.2, 0.2, 0.5}, ry[] = {0, 0.04, 0, 0.04};
  for (int t = 0; t < 4; ++t) {
    j[0][t][kLeft][0] = lx[t];
    j[0][t][kLeft][1] = ly[t];
    j[0][t][kRight][2] = rz[t];
    j[0][t][kRight][1] = ry[t];
    j[0][t][0][0] = 5.0 * t;  // the pelvis moves: not a foot
  }
  auto l = foot_slide_loss(j, kContact);
  ASSERT_EQ(l.sizes(), (std::vector<int64_t>{1}));
  EXPECT_NEAR(l.item<double>(), 0.1 * 0.1 + (0.2 * 0.2 + 0 + 0.3 * 0.3), 1e-12);
  // A higher contact height takes the lifted frame in too: + 0.2² + 0.3² of the left foot.
  EXPECT_NEAR(foot_slide_loss(j, 0.25).item<double>(), 0.01 + 0.04 + 0.09 + 0.04 + 0.09, 1e-12);
  EXPECT_THROW(foot_slide_loss(j.squeeze(0), kContact), lf::Error);  // (T, 22, 3): not a batch
}

TEST(FootSlide, ItsGradientIsExactAndNeverLiftsAFoot) {
  auto gen = lf::make_generator(3);
  auto j = (0.03 * lf::randn({2, 6, motion::kNumJoints, 3}, gen)).to(torch::kFloat64);  // feet near the floor
  j.select(3, 1).abs_();
  j.requires_grad_(true);
  auto l = foot_slide_loss(j, kContact);
  auto g = torch::autograd::grad({l.sum()}, {j})[0];
  EXPECT_EQ(g.select(3, 1).abs().max().item<double>(), 0.0);  // the contact test is not differentiated
  EXPECT_GT(g.abs().max().item<double>(), 0.0);
  const double h = 1e-6;
  for (auto [b, t, k, c] : std::vector<std::array<int64_t, 4>>{{0, 2, kLeft, 0}, {1, 3, kRight, 2}, {1, 0, kLeft, 2}}) {
    auto jp = j.detach().clone(), jm = j.detach().clone();
    jp[b][t][k][c] += h;
    jm[b][t][k][c] -= h;
    const double fd = (foot_slide_loss(jp, kContact).sum().item<double>() - foot_slide_loss(jm, kContact).sum().item<double>()) / (2 * h);
    EXPECT_NEAR(g[b][t][k][c].item<double>(), fd, 1e-6) << "b " << b << " t " << t << " joint " << k << " axis " << c;
  }
}

// On an identity denoiser and normaliser the hook's step is the loss's own gradient: it moves only
// the planted feet's x and z channels of the steered person. A planted foot that jumps by d between
// two frames has slide d² and gradient 2d (-1 at the first, +1 at the second): the Polyak step
// (rate 1) moves both by d/4 toward each other, which leaves steps d/4, d/2, d/4, i.e. 3/8 of the slide.
TEST(FootPlant, SteersOnlyThePlantedFeetsHorizontalChannelsAndRemovesTheSlide) {
  const int64_t T = 8;
  auto x = torch::zeros({1, T, motion::kPairDim});                    // (B, T, 524)
  auto feat = x.narrow(-1, 0, motion::kFeatDim);                       // person 1
  const double d = 0.05;
  for (int64_t t = 4; t < T; ++t) feat[0][t][kLeft * 3 + 0] = d;      // a planted foot that jumps at frame 3 -> 4
  x.narrow(-1, motion::kFeatDim, motion::kFeatDim)[0].select(1, kRight * 3 + 2).copy_(torch::arange(T) * 0.03);  // person 2 too
  const FeetConfig cfg = one_pass("1");
  const auto norm = identity_normalizer();
  const auto& map = kTwoSteps;
  FootPlant hook(cfg, norm, map, 1000);
  diffusion::DenoiseFn id = [](const torch::Tensor& xt, const torch::Tensor&) { return xt; };
  auto s = first_step(x, &id);
  const double before = hook.loss(x).item<double>();
  hook.before_model(s);
  const double after = hook.loss(s.x_t).item<double>();
  EXPECT_NEAR(before, d * d, 1e-7);
  EXPECT_NEAR(after / before, 3.0 / 8.0, 1e-4);
  auto moved = (s.x_t - x).abs().sum(std::vector<int64_t>{0, 1}) > 0;                     // (524) channels that changed
  EXPECT_TRUE(moved[kLeft * 3 + 0].item<bool>());
  EXPECT_EQ(moved.sum().item<int64_t>(), 1);                           // not person 2, not y, not z
  ASSERT_EQ(hook.stats().size(), 1u);
  EXPECT_NEAR(hook.stats()[0].steer_loss_before, before, 1e-7);
  // Outside the window nothing happens.
  FeetConfig last = cfg;
  last.window = {0, 0};
  FootPlant late(last, norm, map, 1000);
  diffusion::StepState s2 = s;
  s2.x_t = x.clone();
  late.before_model(s2);
  EXPECT_TRUE(torch::equal(s2.x_t, x));
  EXPECT_TRUE(late.stats().empty());
}

// "follower" is the person pace.leader does not name: with leader 1 the term steers person 2's feet
// only, with leader 2 person 1's, with no single leader no one's (and it leaves x_t as it was).
TEST(FootPlant, TheFollowerIsThePersonTheLeaderDoesNotName) {
  const int64_t T = 6;
  auto x = torch::zeros({1, T, motion::kPairDim});                    // (B, T, 524)
  for (int64_t p = 0; p < 2; ++p)                                       // both people's left feet slide
    x.narrow(-1, p * motion::kFeatDim, motion::kFeatDim)[0].select(1, kLeft * 3 + 0).copy_(torch::arange(T) * 0.02);
  diffusion::DenoiseFn id = [](const torch::Tensor& xt, const torch::Tensor&) { return xt; };
  for (int64_t leader : {0, 1, -1}) {
    FootPlant hook(one_pass("follower"), identity_normalizer(), kTwoSteps, 1000, leader);
    auto s = first_step(x, &id);
    hook.before_model(s);
    auto moved = (s.x_t - x).abs().sum(std::vector<int64_t>{0, 1}) > 0;  // (524)
    const bool p1 = moved.narrow(0, 0, motion::kFeatDim).any().item<bool>();
    const bool p2 = moved.narrow(0, motion::kFeatDim, motion::kFeatDim).any().item<bool>();
    EXPECT_EQ(p1, leader == 1) << "leader " << leader;
    EXPECT_EQ(p2, leader == 0) << "leader " << leader;
  }
}

// feet.text_only: false keeps the term off text-only generations (InterGen's sampler), on with a path.
TEST(GuidanceChainActs, TheFeetTermWithoutTextOnlyActsOnlyWithAPath) {
  GuidanceConfig g;
  g.apply_preset("paper");
  g.adapter.enabled = false;
  g.feet.enabled = true;
  g.feet.text_only = false;
  EXPECT_FALSE(chain_acts(g, false, false));
  EXPECT_TRUE(chain_acts(g, true, false));
  motion::Normalizer norm(torch::zeros({motion::kFeatDim}), torch::ones({motion::kFeatDim}));
  const std::vector<int64_t> map{0, 500};
  EXPECT_EQ(GuidanceChain(g, {}, 1, norm, map, 1000).feet(), nullptr);
  Trajectory path;
  path.points = torch::zeros({6, 3});
  path.mask = torch::ones({6, 3}, torch::kBool);
  EXPECT_NE(GuidanceChain(g, {path}, 1, norm, map, 1000).feet(), nullptr);
  g.feet.text_only = true;
  EXPECT_TRUE(chain_acts(g, false, false));
}

TEST(FootFloor, IsTheLowerFootsSquaredHeightWithAnExactGradient) {
  auto j = torch::zeros({1, 3, motion::kNumJoints, 3}, torch::kFloat64);  // (B, T, 22, 3)
  const double ly[] = {0.04, 0.2, -0.01}, ry[] = {0.1, 0.03, 0.05};      // lower: 0.04, 0.03, -0.01
  for (int t = 0; t < 3; ++t) {
    j[0][t][kLeft][1] = ly[t];
    j[0][t][kRight][1] = ry[t];
    j[0][t][0][1] = 0.9;  // the pelvis: not a foot
  }
  EXPECT_NEAR(foot_floor_loss(j).item<double>(), 0.04 * 0.04 + 0.03 * 0.03 + 0.01 * 0.01, 1e-12);
  j.requires_grad_(true);
  auto g = torch::autograd::grad({foot_floor_loss(j).sum()}, {j})[0];
  EXPECT_NEAR(g[0][1][kLeft][1].item<double>(), 0.0, 1e-12);  // the higher foot of frame 1 carries no body
  const double h = 1e-6;
  for (auto [t, k] : std::vector<std::array<int64_t, 2>>{{0, kLeft}, {1, kRight}, {2, kLeft}}) {
    auto jp = j.detach().clone(), jm = j.detach().clone();
    jp[0][t][k][1] += h;
    jm[0][t][k][1] -= h;
    const double fd = (foot_floor_loss(jp).item<double>() - foot_floor_loss(jm).item<double>()) / (2 * h);
    EXPECT_NEAR(g[0][t][k][1].item<double>(), fd, 1e-6) << "t " << t << " joint " << k;
  }
  EXPECT_THROW(foot_floor_loss(j.detach().squeeze(0)), lf::Error);
}

TEST(FootPlant, ABadSettingIsOneErrorNamingItsField) {
  FeetConfig cfg;
  cfg.persons = "3";
  expect_error_naming([&] { cfg.validate(); }, "feet.persons");
  cfg.persons = "both";
  cfg.rate = 2;
  expect_error_naming([&] { cfg.validate(); }, "rate");
  cfg.rate = 1;
  cfg.window = {0, 0.5};
  expect_error_naming([&] { cfg.validate(); }, "feet.window");
}

// With every text-only term off a text-only generation builds no chain (InterGen's sampler); the
// feet term or the text-only adapter make it act.
TEST(GuidanceChainActs, TextOnlyActsOnlyWithATextOnlyTerm) {
  GuidanceConfig g;
  g.apply_preset("paper");
  EXPECT_FALSE(chain_acts(g, false, false));
  EXPECT_TRUE(chain_acts(g, true, false));
  EXPECT_TRUE(chain_acts(g, false, true));
  g.feet.enabled = true;
  EXPECT_TRUE(chain_acts(g, false, false));
  g.feet.enabled = false;
  g.adapter.text_only = true;
  EXPECT_TRUE(chain_acts(g, false, false));
  g.adapter.enabled = false;
  EXPECT_FALSE(chain_acts(g, false, false));
}


// adapter.steer_weight joins the Pace Controller's steering where it steers, else the feet term's;
// with neither the chain says the weight does nothing (lf generate prints that as a warning). Where
// the Pace Controller steers the feet term's step, the slide rides in its passes and the term
// takes none of its own there.
TEST(GuidanceChainActs, TheSteerWeightFindsAPassOrIsReportedUnused) {
  motion::Normalizer norm(torch::zeros({motion::kFeatDim}), torch::ones({motion::kFeatDim}));
  const std::vector<int64_t> map{0, 500};
  Trajectory path;
  path.points = torch::zeros({6, 3});
  path.mask = torch::ones({6, 3}, torch::kBool);
  GuidanceConfig g;
  g.apply_preset("paper");
  g.adapter.steer_weight = 1;
  g.adapter.text_only = true;
  EXPECT_TRUE(GuidanceChain(g, {}, 1, norm, map, 1000).steer_weight_unused());    // text only, nothing steers
  g.feet.enabled = true;
  EXPECT_FALSE(GuidanceChain(g, {}, 1, norm, map, 1000).steer_weight_unused());   // the feet term's passes
  g.feet.iters = 0;
  EXPECT_TRUE(GuidanceChain(g, {}, 1, norm, map, 1000).steer_weight_unused());
  g.feet.iters = 4;
  g.pace.steer_window = {0, 0};
  g.pace.steer_iters = 2;
  GuidanceChain guided(g, {path}, 1, norm, map, 1000);
  EXPECT_FALSE(guided.steer_weight_unused());
  ASSERT_NE(guided.feet(), nullptr);
  EXPECT_EQ(guided.feet()->steps(), (std::vector<bool>{false, false}));  // its last step is the Pace Controller's
  g.feet.pace_weight = 0;                                                  // ... unless it steers on its own
  EXPECT_EQ(GuidanceChain(g, {path}, 1, norm, map, 1000).feet()->steps(), (std::vector<bool>{true, false}));
}

}  // namespace
}  // namespace lf::guidance
