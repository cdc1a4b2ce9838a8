// Tests of lf/motion/features: the 262 slices and the 524 pair helpers.
#include <gtest/gtest.h>

#include "lf/core/error.h"
#include "lf/motion/features.h"

namespace lm = lf::motion;

TEST(Features, SlicesTileTheVector) {
  EXPECT_EQ(lm::kPos.begin, 0);
  EXPECT_EQ(lm::kPos.end, lm::kVel.begin);
  EXPECT_EQ(lm::kVel.end, lm::kRot.begin);
  EXPECT_EQ(lm::kRot.end, lm::kContact.begin);
  EXPECT_EQ(lm::kContact.end, lm::kFeatDim);
  EXPECT_EQ(lm::kRot.size(), 21 * 6);
  EXPECT_EQ(lm::kPairDim, 524);
}

TEST(Features, ViewsPickTheRightChannels) {
  auto f = torch::arange(2 * 3 * 262, torch::kFloat32).reshape({2, 3, 262});
  auto p = lm::positions(f);
  ASSERT_EQ(p.sizes(), (torch::IntArrayRef{2, 3, 22, 3}));
  EXPECT_EQ(p[1][2][4][2].item<float>(), f[1][2][4 * 3 + 2].item<float>());
  auto v = lm::velocities(f);
  EXPECT_EQ(v[0][1][21][0].item<float>(), f[0][1][66 + 63].item<float>());
  auto r = lm::rotations6d(f);
  ASSERT_EQ(r.sizes(), (torch::IntArrayRef{2, 3, 21, 6}));
  EXPECT_EQ(r[0][0][20][5].item<float>(), f[0][0][257].item<float>());
  auto c = lm::contacts(f);
  EXPECT_EQ(c[1][0][0].item<float>(), f[1][0][258].item<float>());
  auto back = lm::make_features(p, v, r, c);
  EXPECT_TRUE(torch::equal(back, f));
  EXPECT_THROW(lm::positions(torch::zeros({3, 261})), lf::Error);
}

TEST(Features, PairSplitJoinRoundTrip) {
  auto x = torch::randn({4, 5, 524});
  auto s = lm::split_pair(x);
  ASSERT_EQ(s.sizes(), (torch::IntArrayRef{4, 5, 2, 262}));
  EXPECT_TRUE(torch::equal(s.select(-2, 1), x.slice(-1, 262)));
  EXPECT_TRUE(torch::equal(lm::join_pair(s), x));
  EXPECT_TRUE(torch::equal(lm::join_pair(s.select(-2, 0), s.select(-2, 1)), x));
  EXPECT_THROW(lm::split_pair(torch::zeros({2, 262})), lf::Error);
  EXPECT_THROW(lm::join_pair(torch::zeros({2, 262}), torch::zeros({3, 262})), lf::Error);
}
