// tests/guidance/group_test.cpp — LeaderGroup on a hand-made batch of three pairs: the leader half of
// x_t becomes pair 0's before the model, of x0 the pairs' mean after it; followers closer than the
// minimum distance are pushed apart horizontally, half each; one pair alone is left as it is.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "lf/core/random.h"
#include "lf/guidance/group.h"
#include "lf/motion/features.h"

namespace lf::guidance {
namespace {

using lf::motion::kFeatDim;

lf::motion::Normalizer identity() { return lf::motion::Normalizer(torch::zeros({kFeatDim}), torch::ones({kFeatDim})); }

TEST(LeaderGroup, OneLeaderAcrossThePairsAndFollowersKeptApart) {
  auto gen = lf::make_generator(5);
  const int64_t K = 3, T = 6;
  LeaderGroup g(0, identity(), 0.5, 0);
  lf::diffusion::StepState s;
  s.alpha_bar = 0.36;
  s.x_t = lf::randn({K, T, 2 * kFeatDim}, gen);
  s.x0 = torch::zeros({K, T, 2 * kFeatDim});
  auto x0 = s.x0.view({K, T, 2, kFeatDim});
  for (int64_t k = 0; k < K; ++k) x0[k].select(1, 0).fill_(static_cast<double>(k));  // leaders differ: 0, 1, 2
  // Followers' pelvises: at x = 0, 0.2 and 3 m: the first two are too close.
  x0[1].select(1, 1).select(-1, 0).fill_(0.2);
  x0[2].select(1, 1).select(-1, 0).fill_(3.0);
  const auto x_t0 = s.x_t.view({K, T, 2, kFeatDim})[0].select(1, 0).clone();
  g.before_model(s);
  for (int64_t k = 0; k < K; ++k) EXPECT_TRUE(torch::equal(s.x_t.view({K, T, 2, kFeatDim})[k].select(1, 0), x_t0)) << k;
  g.after_model(s);
  auto out = s.x0.view({K, T, 2, kFeatDim});
  for (int64_t k = 0; k < K; ++k) EXPECT_NEAR(out[k][0][0][5].item<double>(), 1.0, 1e-6) << k;  // the mean leader
  // Followers 0 and 1 (0.2 m apart) move 0.15 m each, apart along x; follower 2 is left where it was.
  EXPECT_NEAR(out[0][0][1][0].item<double>(), -0.15, 1e-6);
  EXPECT_NEAR(out[1][0][1][0].item<double>(), 0.35, 1e-6);
  EXPECT_NEAR(out[2][0][1][0].item<double>(), 3.0, 1e-6);
  // The leader's x_t is one again after the carried edit.
  auto xt = s.x_t.view({K, T, 2, kFeatDim});
  EXPECT_TRUE(torch::equal(xt[1].select(1, 0), xt[0].select(1, 0)));
  EXPECT_TRUE(torch::equal(xt[2].select(1, 0), xt[0].select(1, 0)));
}

TEST(LeaderGroup, OnePairIsLeftAsItIs) {
  LeaderGroup g(1, identity());
  lf::diffusion::StepState s;
  s.alpha_bar = 0.5;
  s.x_t = torch::ones({1, 4, 2 * kFeatDim});
  s.x0 = torch::ones({1, 4, 2 * kFeatDim});
  const auto xt = s.x_t.clone(), x0 = s.x0.clone();
  g.before_model(s);
  g.after_model(s);
  EXPECT_TRUE(torch::equal(s.x_t, xt));
  EXPECT_TRUE(torch::equal(s.x0, x0));
}

}  // namespace
}  // namespace lf::guidance
