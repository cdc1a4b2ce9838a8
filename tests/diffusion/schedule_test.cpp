// Tests of lf/diffusion/schedule: betas / alphas_cumprod against the upstream goldens (float64),
// space_timesteps (both forms, Python rounding, errors), respacing, derived tables, q_sample.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/diffusion/schedule.h"
#include "lf/io/npy.h"
#include "tests/support/testing.h"

namespace {

using lf::diffusion::Schedule;
namespace ld = lf::diffusion;

using lf::test::golden;

std::vector<int64_t> range_vec(int64_t start, int64_t stop, int64_t step) {
  std::vector<int64_t> v;
  for (int64_t i = start; i < stop; i += step) v.push_back(i);
  return v;
}

/// Expects space_timesteps to throw an lf::Error whose message names the spec.
void expect_spec_error(int64_t n, const std::string& spec) {
  try {
    ld::space_timesteps(n, spec);
    ADD_FAILURE() << "no error for spec \"" << spec << "\" over " << n;
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"" + spec + "\""), std::string::npos) << e.what();
  }
}

TEST(Schedule, CosineBetasMatchUpstreamFloat64) {
  LF_REQUIRE_SHARED();
  auto betas = ld::cosine_betas(1000);
  auto ref = golden("schedule_betas.npy");
  ASSERT_EQ(betas.scalar_type(), torch::kFloat64);
  ASSERT_EQ(ref.scalar_type(), torch::kFloat64);
  double err = lf::test::diff(betas, ref).max_abs;
  std::cout << "[measured] cosine betas max abs err vs golden: " << err << "\n";
  EXPECT_LE(err, 1e-12);
  // spec §4.1 spot values
  EXPECT_NEAR(betas[0].item<double>(), 4.12842248e-05, 1e-13);
  EXPECT_NEAR(betas[997].item<double>(), 0.55555376, 1e-8);
  EXPECT_NEAR(betas[998].item<double>(), 0.74999939, 1e-8);
  EXPECT_EQ(betas[999].item<double>(), 0.999);  // clipped
}

TEST(Schedule, AlphasCumprodMatchUpstreamFloat64) {
  LF_REQUIRE_SHARED();
  Schedule s = ld::make_schedule("cosine", 1000);
  auto ref = golden("schedule_alphas_cumprod.npy");
  double err = lf::test::diff(s.alphas_cumprod, ref).max_abs;
  std::cout << "[measured] alphas_cumprod max abs err vs golden: " << err << "\n";
  EXPECT_LE(err, 1e-12);
  EXPECT_EQ(s.size(), 1000);
  EXPECT_EQ(s.timestep_map.front(), 0);
  EXPECT_EQ(s.timestep_map.back(), 999);
}

TEST(Schedule, Ddim50RespacingMatchesGoldenExactly) {
  LF_REQUIRE_SHARED();
  Schedule base = ld::make_schedule("cosine", 1000);
  auto use = ld::space_timesteps(1000, "ddim50");
  EXPECT_EQ(use, range_vec(0, 1000, 20));
  Schedule r = ld::respace(base, use);
  auto map_ref = golden("ddim_timestep_map.npy");
  ASSERT_EQ(map_ref.scalar_type(), torch::kLong);
  ASSERT_EQ(map_ref.numel(), 50);
  for (int64_t k = 0; k < 50; ++k) EXPECT_EQ(r.timestep_map[k], map_ref[k].item<int64_t>()) << k;
  auto ab_ref = golden("ddim_alphas_cumprod.npy");
  double err = lf::test::diff(r.alphas_cumprod, ab_ref).max_abs;
  std::cout << "[measured] respaced alphas_cumprod max abs err vs golden: " << err << "\n";
  EXPECT_TRUE(torch::equal(r.alphas_cumprod, ab_ref)) << "max abs err " << err;
}

TEST(Schedule, AppendixDSpotValues) {
  Schedule r = ld::respace(ld::make_schedule("cosine", 1000), ld::space_timesteps(1000, "ddim50"));
  // (original t, abar_t) from spec Appendix D (11 significant digits)
  const std::vector<std::pair<int64_t, double>> table = {
      {0, 9.9995871578e-01},   {20, 9.9811422867e-01},  {200, 8.9776291348e-01},
      {400, 6.4598816874e-01}, {500, 4.9228517245e-01}, {600, 3.3933300275e-01},
      {700, 2.0186889490e-01}, {800, 9.3137779670e-02}, {900, 2.3616108794e-02},
      {960, 3.6896114690e-03}, {980, 8.7652938196e-04}};
  for (auto [t, ab] : table) {
    int64_t k = t / 20;
    ASSERT_EQ(r.timestep_map[k], t);
    EXPECT_NEAR(r.alphas_cumprod[k].item<double>(), ab, 6e-11 * ab + 1e-16) << "t=" << t;
  }
}

TEST(Schedule, SpaceTimestepsSectionForm) {
  // Expected lists from guided-diffusion's space_timesteps run in Python.
  std::vector<int64_t> expect_3 = {0,   37,  74,  111, 148, 185, 222, 259, 296, 333, 334, 358,
                                   381, 405, 429, 453, 476, 500, 524, 547, 571, 595, 619, 642,
                                   666, 667, 684, 702, 719, 737, 754, 772, 789, 807, 824, 842,
                                   859, 877, 894, 912, 929, 947, 964, 982, 999};
  EXPECT_EQ(ld::space_timesteps(1000, "10,15,20"), expect_3);
  auto fifty = ld::space_timesteps(1000, "50");
  ASSERT_EQ(fifty.size(), 50u);
  EXPECT_EQ(fifty[1], 20);
  EXPECT_EQ(fifty[2], 41);
  EXPECT_EQ(fifty[48], 979);
  EXPECT_EQ(fifty[49], 999);
  // round(2.5) == 2 in Python (half to even), not 3
  EXPECT_EQ(ld::space_timesteps(6, "3"), (std::vector<int64_t>{0, 2, 5}));
  EXPECT_EQ(ld::space_timesteps(1000, "1000"), range_vec(0, 1000, 1));
  EXPECT_EQ(ld::space_timesteps(1000, " 10 , 15,20"), expect_3);
}

TEST(Schedule, SpaceTimestepsDdimForm) {
  EXPECT_EQ(ld::space_timesteps(1000, "ddim7"),
            (std::vector<int64_t>{0, 143, 286, 429, 572, 715, 858}));  // smallest stride 143
  EXPECT_EQ(ld::space_timesteps(1000, "ddim1000"), range_vec(0, 1000, 1));
  EXPECT_EQ(ld::space_timesteps(1000, "ddim100"), range_vec(0, 1000, 10));
}

TEST(Schedule, SpaceTimestepsImpossibleOrMalformedSpecsNameTheSpec) {
  expect_spec_error(1000, "ddim999");  // strides 1, 2 give 1000, 500
  expect_spec_error(1000, "ddim600");
  expect_spec_error(100, "ddim30");
  expect_spec_error(1000, "ddim0");
  expect_spec_error(1000, "ddim");
  expect_spec_error(1000, "ddimx");
  expect_spec_error(1000, "2000");     // section of 1000 steps cannot hold 2000
  expect_spec_error(10, "3,3,4,1");    // sections 3,3,2,2: third cannot hold 4
  expect_spec_error(1000, "10,,20");
  expect_spec_error(1000, "");
  expect_spec_error(1000, "-5");
  expect_spec_error(1000, "0");        // keeps nothing
  expect_spec_error(1000, "ddim-50");
}

TEST(Schedule, LinearBetasAreGuidedDiffusionLinspace) {
  auto b = ld::linear_betas(1000);
  ASSERT_EQ(b.numel(), 1000);
  EXPECT_EQ(b[0].item<double>(), 0.0001);
  EXPECT_EQ(b[999].item<double>(), 0.02);
  const double step = (0.02 - 0.0001) / 999.0;
  for (int64_t i : {1, 17, 500, 998}) {
    double prod = static_cast<double>(i) * step;
    EXPECT_EQ(b[i].item<double>(), prod + 0.0001) << i;
  }
  auto b100 = ld::linear_betas(100);  // scale = 10
  EXPECT_DOUBLE_EQ(b100[0].item<double>(), 0.001);
  EXPECT_DOUBLE_EQ(b100[99].item<double>(), 0.2);
  EXPECT_TRUE((b100.slice(0, 1) > b100.slice(0, 0, 99)).all().item<bool>());
  EXPECT_THROW(ld::named_betas("quadratic", 10), lf::Error);
  EXPECT_THROW(ld::cosine_betas(0), lf::Error);
}

TEST(Schedule, DerivedTablesSatisfyPosteriorIdentities) {
  Schedule r = ld::respace(ld::make_schedule("cosine", 1000), ld::space_timesteps(1000, "ddim50"));
  auto ab = r.alphas_cumprod, abp = r.alphas_cumprod_prev;
  EXPECT_EQ(abp[0].item<double>(), 1.0);
  EXPECT_TRUE(torch::equal(abp.slice(0, 1), ab.slice(0, 0, 49)));
  // the respaced betas: 1 - abar[t_k] / abar[t_{k-1}]
  EXPECT_TRUE(torch::allclose(r.betas, 1 - ab / abp, 0, 1e-15));
  // posterior mean of a noiseless x_t = sqrt(abar) x0 is sqrt(abar_prev) x0
  EXPECT_TRUE(torch::allclose(r.posterior_mean_coef1 + r.posterior_mean_coef2 * r.sqrt_alphas_cumprod,
                              abp.sqrt(), 0, 1e-14));
  EXPECT_TRUE(torch::allclose(r.posterior_variance, r.betas * (1 - abp) / (1 - ab), 0, 1e-16));
  EXPECT_EQ(r.posterior_variance[0].item<double>(), 0.0);
  EXPECT_EQ(r.posterior_log_variance_clipped[0].item<double>(),
            std::log(r.posterior_variance[1].item<double>()));
  EXPECT_TRUE(torch::allclose(r.sqrt_recip_alphas_cumprod.pow(2) * ab, torch::ones_like(ab), 0, 1e-12));
  EXPECT_TRUE(torch::allclose(r.sqrt_recipm1_alphas_cumprod.pow(2), 1 / ab - 1, 1e-13, 0));
}

TEST(Schedule, RespaceComposesMapsAndRejectsBadIndices) {
  Schedule r = ld::respace(ld::make_schedule("cosine", 1000), ld::space_timesteps(1000, "ddim50"));
  Schedule rr = ld::respace(r, {0, 10, 49});
  EXPECT_EQ(rr.timestep_map, (std::vector<int64_t>{0, 200, 980}));
  EXPECT_NEAR(rr.alphas_cumprod[2].item<double>(), 8.7652938196e-04, 1e-13);
  EXPECT_THROW(ld::respace(r, {5, 3}), lf::Error);
  EXPECT_THROW(ld::respace(r, {0, 50}), lf::Error);
  EXPECT_THROW(ld::respace(r, {}), lf::Error);
}

TEST(Schedule, QSampleUsesFloat32CoefficientsPerSample) {
  Schedule s = ld::make_schedule("cosine", 1000);
  torch::manual_seed(3);
  auto x0 = torch::randn({3, 4, 5});
  auto noise = torch::randn({3, 4, 5});
  auto t = torch::tensor({0, 500, 999}, torch::kLong);
  auto xt = ld::q_sample(s, x0, t, noise);
  ASSERT_EQ(xt.sizes(), x0.sizes());
  for (int64_t b = 0; b < 3; ++b) {
    int64_t tb = t[b].item<int64_t>();
    float a = static_cast<float>(std::sqrt(s.alphas_cumprod[tb].item<double>()));
    float c = static_cast<float>(std::sqrt(1.0 - s.alphas_cumprod[tb].item<double>()));
    auto expect = x0[b] * a + noise[b] * c;
    EXPECT_TRUE(torch::equal(xt[b], expect)) << "sample " << b;
  }
  EXPECT_THROW(ld::q_sample(s, x0, torch::tensor({0, 1}, torch::kLong), noise), lf::Error);
  EXPECT_THROW(ld::q_sample(s, x0, torch::tensor({0, 1, 1000}, torch::kLong), noise), lf::Error);
}

}  // namespace
