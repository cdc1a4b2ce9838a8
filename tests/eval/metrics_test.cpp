// lf/eval/metrics.h: every value of the golden metrics.json (upstream tools/eval.py on fixed
// embeddings and index draws) within 1e-4 relative, plus properties that hold for any input.
#include <torch/torch.h>

#include <cmath>
#include <set>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/eval/metrics.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "tests/support/testing.h"

namespace {

namespace ev = lf::eval;

constexpr double kRelTol = 1e-4;  // every metrics.json value within 1e-4 relative
constexpr int64_t kPairedRows = 192;  // metric_text_emb rows (2 batches of 96)

using lf::test::golden;
const lf::io::Json& metrics_json() {
  static const lf::io::Json j = lf::io::read_json(lf::test::shared_path("golden/intergen-tiny/metrics.json"));
  return j;
}
double expected(const std::string& key) { return metrics_json().at(key).as_number(); }

::testing::AssertionResult RelNear(const char* what, double got, double want) {
  const double rel = std::abs(got - want) / std::max(std::abs(want), 1e-300);
  std::printf("[ parity   ] %s: got %.10g, expected %.10g, rel %.3g\n", what, got, want, rel);
  if (rel <= kRelTol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": " << got << " vs " << want << " (rel " << rel << ")";
}

// ---- golden: metrics.json ---------------------------------------------------------------------

TEST(MetricsGolden, RPrecisionAndMMDistPerBatchAndOverall) {
  auto text = golden("metric_text_emb.npy"), gen = golden("metric_gen_emb.npy").narrow(0, 0, kPairedRows);
  auto r = ev::matching_score(text, gen);
  ASSERT_EQ(r.per_batch.size(), 2u);
  EXPECT_EQ(r.samples, kPairedRows);
  const auto& pb = metrics_json().at("per_batch");
  for (size_t b = 0; b < 2; ++b) {
    EXPECT_TRUE(RelNear("per_batch trace", r.per_batch[b].trace, pb[b].at("trace").as_number()));
    for (int64_t k = 0; k < ev::kTopK; ++k)  // counts are integers: exact
      EXPECT_EQ(r.per_batch[b].top_k_counts[k], pb[b].at("top_k_counts")[k].as_int()) << "batch " << b << " k " << k;
  }
  const auto& rp = metrics_json().at("r_precision");
  for (int64_t k = 0; k < ev::kTopK; ++k) EXPECT_TRUE(RelNear("r_precision", r.r_precision[k], rp[k].as_number()));
  EXPECT_TRUE(RelNear("mm_dist", r.mm_dist, expected("mm_dist")));
}

TEST(MetricsGolden, FidAndItsTerms) {
  auto f = ev::fid(golden("metric_gt_emb.npy"), golden("metric_gen_emb.npy"));  // (mu_gt, sigma_gt, mu_gen, sigma_gen)
  const auto& t = metrics_json().at("fid_terms");
  EXPECT_TRUE(RelNear("fid", f.fid, expected("fid")));
  EXPECT_TRUE(RelNear("diff_dot_diff", f.diff_dot_diff, t.at("diff_dot_diff").as_number()));
  EXPECT_TRUE(RelNear("trace_sigma_gt", f.trace_sigma1, t.at("trace_sigma_gt").as_number()));
  EXPECT_TRUE(RelNear("trace_sigma_gen", f.trace_sigma2, t.at("trace_sigma_gen").as_number()));
  EXPECT_TRUE(RelNear("trace_covmean", f.trace_covmean, t.at("trace_covmean").as_number()));
}

TEST(MetricsGolden, DiversityWithTheReferenceDraws) {
  auto idx = golden("metric_div_idx.npy");  // (2, 2, 300): [gen|gt][first|second]
  ASSERT_EQ(idx.size(2), ev::kDiversityTimes);
  EXPECT_TRUE(RelNear("diversity_gen", ev::diversity(golden("metric_gen_emb.npy"), idx[0][0], idx[0][1]),
                      expected("diversity_gen")));
  EXPECT_TRUE(RelNear("diversity_gt", ev::diversity(golden("metric_gt_emb.npy"), idx[1][0], idx[1][1]),
                      expected("diversity_gt")));
}

TEST(MetricsGolden, MultiModalityWithTheReferenceDraws) {
  auto idx = golden("metric_mm_idx.npy");  // (2, 10)
  EXPECT_TRUE(RelNear("multimodality", ev::multimodality(golden("metric_mm_emb.npy"), idx[0], idx[1]),
                      expected("multimodality")));
}

TEST(MetricsGolden, MetricStatisticsExample) {
  const auto& ex = metrics_json().at("metric_statistics_example");
  const auto& values = ex.at("values");
  for (size_t col = 0; col < ex.at("mean").size(); ++col) {
    std::vector<double> v;
    for (size_t i = 0; i < values.size(); ++i) v.push_back(values[i][col].as_number());
    ASSERT_EQ(static_cast<int64_t>(v.size()), ex.at("replication_times").as_int());
    auto ci = ev::ci95(v);
    EXPECT_TRUE(RelNear("ci mean", ci.mean, ex.at("mean")[col].as_number()));
    EXPECT_TRUE(RelNear("ci half width", ci.half_width, ex.at("conf_interval")[col].as_number()));
  }
}

// ---- properties --------------------------------------------------------------------------------

torch::Tensor random_emb(int64_t n, int64_t d, uint64_t seed) {
  auto g = lf::make_generator(seed);
  return lf::randn({n, d}, g);
}

TEST(MetricsProperty, FidOfASetWithItselfIsZeroAndFidIsSymmetric) {
  auto a = random_emb(300, 16, 1), b = random_emb(300, 16, 2) * 1.5 + 0.3;
  auto self = ev::fid(a, a);
  EXPECT_NEAR(self.fid, 0.0, 1e-8 * self.trace_sigma1);
  auto ab = ev::fid(a, b), ba = ev::fid(b, a);
  EXPECT_GT(ab.fid, 1.0);  // clearly different sets
  EXPECT_NEAR(ab.fid, ba.fid, 1e-9 * ab.fid);
}

TEST(MetricsProperty, FrechetDistanceOfKnownGaussians) {
  // Non-commuting 2x2 covariances: tr sqrtm(S1 S2) = sqrt(tr(S1 S2) + 2 sqrt(det S1 det S2)).
  ev::ActivationStats s1{torch::tensor({1.0, 2.0}, torch::kFloat64),
                         torch::tensor({2.0, 0.5, 0.5, 1.0}, torch::kFloat64).view({2, 2})};
  ev::ActivationStats s2{torch::tensor({0.0, -1.0}, torch::kFloat64),
                         torch::tensor({1.0, -0.3, -0.3, 3.0}, torch::kFloat64).view({2, 2})};
  const double tr12 = 2.0 * 1.0 + 0.5 * -0.3 + 0.5 * -0.3 + 1.0 * 3.0;  // tr(S1 S2)
  const double det1 = 2.0 - 0.25, det2 = 3.0 - 0.09;
  const double tr_sqrt = std::sqrt(tr12 + 2 * std::sqrt(det1 * det2));
  const double want = (1.0 + 9.0) + 3.0 + 4.0 - 2 * tr_sqrt;
  auto f = ev::frechet_distance(s1, s2);
  EXPECT_NEAR(f.trace_covmean, tr_sqrt, 1e-12);
  EXPECT_NEAR(f.fid, want, 1e-12);
  EXPECT_NEAR(f.diff_dot_diff, 10.0, 1e-15);
}

TEST(MetricsProperty, SqrtmPsdSquaresBack) {
  auto x = random_emb(50, 8, 3).to(torch::kFloat64);
  auto s = x.t().matmul(x) / 49.0;
  auto r = ev::sqrtm_psd(s);
  EXPECT_TRUE(lf::test::AllClose(r.matmul(r), s, 1e-10));
  EXPECT_TRUE(lf::test::AllClose(r, r.t(), 1e-12));
}

TEST(MetricsProperty, ActivationStatisticsScaleBySixAndUseDdofOne) {
  auto e = torch::tensor({0.0f, 1.0f, 2.0f}).view({3, 1});
  auto s = ev::activation_statistics(e);
  EXPECT_NEAR(s.mu.item<double>(), 6.0, 1e-12);               // mean of 0, 6, 12
  EXPECT_NEAR(s.sigma.item<double>(), 72.0 / 2.0, 1e-12);     // (36 + 0 + 36) / (3 - 1)
}

TEST(MetricsProperty, DiversityOfIdenticalEmbeddingsIsZeroAndHalvesTheDistance) {
  auto same = torch::ones({400, 8});
  auto g = lf::make_generator(7);
  EXPECT_EQ(ev::diversity(same, g), 0.0);
  // Two points 1 apart: 6 * 1 / 2 = 3 for every pair (0, 1).
  auto two = torch::tensor({0.0f, 1.0f}).view({2, 1});
  EXPECT_NEAR(ev::diversity(two, torch::tensor({0, 1}), torch::tensor({1, 0})), 3.0, 1e-12);
  EXPECT_THROW(ev::diversity(torch::ones({300, 8}), g), lf::Error);  // needs N > 300
  EXPECT_THROW(ev::diversity(two, torch::tensor({0, 2}), torch::tensor({1, 0})), lf::Error);  // index 2 of 2 rows
}

TEST(MetricsProperty, MultiModalityIsUnscaledMeanPairDistance) {
  auto e = torch::zeros({2, 30, 4});
  e.select(1, 1).fill_(1.0);  // repeat 1 differs from repeat 0 by (1,1,1,1): distance 2
  EXPECT_NEAR(ev::multimodality(e, torch::tensor({0, 1}), torch::tensor({1, 2})), 2.0, 1e-12);
  auto g = lf::make_generator(3);
  EXPECT_EQ(ev::multimodality(torch::ones({5, 30, 4}), g), 0.0);
}

TEST(MetricsProperty, RPrecisionIsOneForIdenticalWellSeparatedEmbeddings) {
  auto e = torch::eye(96) * 5.0;  // 96 separated points; text == motion
  auto r = ev::matching_score(e, e);
  for (double v : r.r_precision) EXPECT_EQ(v, 1.0);
  EXPECT_NEAR(r.mm_dist, 0.0, 1e-5);
  // 1-D rows text_i = 10 i, motion_i = 10 i + 6: for i >= 1 motion_{i-1} (distance 4) is nearer
  // than the own motion (6), so only row 0 is a top-1 hit and every row a top-2 hit.
  auto text = torch::arange(96, torch::kFloat64).mul(10.0).view({96, 1});
  auto shifted = ev::matching_score(text, text + 6.0);
  EXPECT_NEAR(shifted.r_precision[0], 1.0 / 96.0, 1e-15);
  EXPECT_EQ(shifted.r_precision[1], 1.0);
  EXPECT_EQ(shifted.per_batch[0].top_k_counts[0], 1);
  EXPECT_NEAR(shifted.mm_dist, 6.0, 1e-9);
}

TEST(MetricsProperty, PartialLastBatchIsDroppedLikeTheDataLoader) {
  auto t = random_emb(100, 8, 4), m = random_emb(100, 8, 5);
  auto dropped = ev::matching_score(t, m);
  EXPECT_EQ(dropped.samples, 96);
  EXPECT_EQ(dropped.per_batch.size(), 1u);
  auto kept = ev::matching_score(t, m, ev::kEvalBatchSize, /*drop_last=*/false);
  EXPECT_EQ(kept.samples, 100);
  ASSERT_EQ(kept.per_batch.size(), 2u);
  EXPECT_EQ(kept.per_batch[1].size, 4);
  EXPECT_NEAR(kept.mm_dist, (kept.per_batch[0].trace + kept.per_batch[1].trace) / 100.0, 1e-12);
  EXPECT_THROW(ev::matching_score(t.narrow(0, 0, 50), m.narrow(0, 0, 50)), lf::Error);  // no full batch
  EXPECT_THROW(ev::matching_score(t, m.narrow(0, 0, 99)), lf::Error);                    // unpaired
}

TEST(MetricsProperty, DistanceMatrixMatchesDirectNorms) {
  auto a = random_emb(5, 7, 8), b = random_emb(4, 7, 9);
  auto d = ev::euclidean_distance_matrix(a, b);
  auto direct = (a.unsqueeze(1) - b.unsqueeze(0)).norm(2, 2);
  EXPECT_TRUE(lf::test::AllClose(d, direct, 1e-5));
}

TEST(MetricsProperty, Ci95ByHand) {
  auto ci = ev::ci95({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(ci.mean, 2.5);
  EXPECT_NEAR(ci.half_width, 1.96 * std::sqrt(1.25) / 2.0, 1e-15);  // population std sqrt(1.25), sqrt(4) = 2
  EXPECT_NEAR(ci.lo(), 2.5 - ci.half_width, 1e-15);
  EXPECT_EQ(ev::ci95({3.0}).half_width, 0.0);
  EXPECT_THROW(ev::ci95({}), lf::Error);
}

TEST(MetricsProperty, ChoiceWithoutReplacementIsDistinctAndSeeded) {
  auto g1 = lf::make_generator(11), g2 = lf::make_generator(11);
  auto a = ev::choice_without_replacement(528, 300, g1), b = ev::choice_without_replacement(528, 300, g2);
  EXPECT_TRUE(torch::equal(a, b));
  std::set<int64_t> uniq(a.data_ptr<int64_t>(), a.data_ptr<int64_t>() + a.numel());
  EXPECT_EQ(uniq.size(), 300u);
  EXPECT_LT(*uniq.rbegin(), 528);
  EXPECT_THROW(ev::choice_without_replacement(10, 11, g1), lf::Error);
}

}  // namespace
