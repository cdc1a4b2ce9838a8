// Tests of lf/motion/normalizer on the real InterHuman stats (../shared/data/stats) and parity of
// denormalize with the golden MotionNormalizer().backward output.
#include <gtest/gtest.h>

#include <vector>

#include "lf/core/error.h"
#include "lf/io/npy.h"
#include "lf/motion/features.h"
#include "lf/motion/normalizer.h"
#include "tests/support/testing.h"

namespace lm = lf::motion;
using lf::test::AllClose;

namespace {
lm::Normalizer real_stats() {
  return lm::Normalizer::from_files(lf::test::shared_path("data/stats/interhuman_262/global_mean.npy"),
                                    lf::test::shared_path("data/stats/interhuman_262/global_std.npy"));
}
}  // namespace

TEST(Normalizer, RoundTripOnRealStats) {
  torch::manual_seed(0);
  auto n = real_stats();
  ASSERT_EQ(n.mean().sizes(), (torch::IntArrayRef{262}));
  // the documented smallest std (spec §1.8): 0.0074034533 at dim 67
  EXPECT_EQ(n.std().argmin().item<int64_t>(), 67);
  EXPECT_NEAR(n.std().min().item<double>(), 0.0074034533, 1e-9);
  auto x = torch::randn({3, 7, 2, 262});
  auto z = n.normalize(x);
  // person b uses the same statistics as person a
  EXPECT_TRUE(AllClose(z.select(2, 1), (x.select(2, 1) - n.mean()) / n.std(), 1e-5));
  EXPECT_TRUE(AllClose(n.denormalize(z), x, 1e-5));
  // (..., 524) is treated as two persons
  auto flat = x.reshape({3, 7, 524});
  EXPECT_TRUE(AllClose(n.normalize(flat), z.reshape({3, 7, 524}), 0));
  // normalised data mean is ~0 where x == mean
  EXPECT_TRUE(AllClose(n.normalize(n.mean()), torch::zeros({262}), 0));
  // float64 input stays float64
  EXPECT_EQ(n.denormalize(z.to(torch::kFloat64)).scalar_type(), torch::kFloat64);
  // to(device): the same statistics there (on a CUDA build with a GPU, also on the GPU).
  std::vector<torch::Device> devices{torch::kCPU};
  if (torch::cuda::is_available()) devices.emplace_back(torch::kCUDA);
  for (auto d : devices) {
    auto nd = n.to(d);
    EXPECT_EQ(nd.mean().device().type(), d.type());  // cuda:0 for the kCUDA asked for
    EXPECT_EQ(nd.std().device().type(), d.type());
    EXPECT_TRUE(AllClose(nd.denormalize(z.to(d)).cpu(), n.denormalize(z), 1e-6));
    EXPECT_TRUE(AllClose(nd.normalize(x.to(d)).cpu(), z, 1e-6));
  }
}

TEST(Normalizer, DenormalizeMatchesUpstreamBackward) {
  auto n = lm::Normalizer::from_files(lf::test::shared_path("golden/intergen-tiny/global_mean.npy"),
                                      lf::test::shared_path("golden/intergen-tiny/global_std.npy"));
  auto out = lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/ddim_out.npy"));  // (2, 12, 524)
  auto expected = lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/ddim_out_denorm.npy"));
  auto got = n.denormalize(lm::split_pair(out));
  auto d = lf::test::diff(got, expected);
  RecordProperty("ddim_out_denorm_max_abs_err", fmt::format("{:.3e}", d.max_abs));
  EXPECT_LE(d.max_abs, 1e-6);
}

TEST(Normalizer, RejectsBadInput) {
  EXPECT_THROW(lm::Normalizer(torch::zeros({262}), torch::zeros({262})), lf::Error);  // std = 0
  EXPECT_THROW(lm::Normalizer(torch::zeros({261}), torch::ones({261})), lf::Error);
  auto n = lm::Normalizer(torch::zeros({262}), torch::ones({262}));
  EXPECT_THROW(n.normalize(torch::zeros({4, 263})), lf::Error);
  lf::test::TempDir tmp;
  lf::io::write_npy(tmp.file("bad.npy"), torch::ones({100}));
  EXPECT_THROW(lm::Normalizer::from_files(tmp.file("bad.npy"), tmp.file("bad.npy")), lf::Error);
}
