// lf/eval/metrics.h — the InterGen evaluation metrics on InterCLIP embeddings (tools/eval.py +
// utils/metrics.py, spec §5.2): R-precision top-1/2/3 and MM Dist over batches of 96, FID,
// Diversity, MultiModality, and the 20-replication mean ± 95% confidence interval.
//
// Embeddings are (N, 512) tensors (any float dtype, CPU or GPU; copied to CPU float64 here, so
// results are float64). Random index draws are explicit arguments (to reproduce a reference
// run exactly, e.g. the golden metric_div_idx.npy / metric_mm_idx.npy) or come from a seeded
// generator (lf::make_generator). Definitions: docs/evaluation.md "Metrics".
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <vector>

namespace lf::eval {

constexpr int64_t kEvalBatchSize = 96;    ///< tools/eval.py: "batch_size is fixed to 96!!"
constexpr double kEmbScale = 6.0;         ///< utils/metrics.py emb_scale (FID and Diversity only)
constexpr int64_t kDiversityTimes = 300;  ///< pairs drawn for Diversity
constexpr int64_t kMMNumTimes = 10;       ///< pairs drawn per item for MultiModality
constexpr int64_t kMMNumRepeats = 30;     ///< generations per MultiModality item
constexpr int64_t kMMNumSamples = 100;    ///< MultiModality items
constexpr int64_t kReplicationTimes = 20; ///< replications of the whole protocol
constexpr int64_t kTopK = 3;              ///< R-precision top-1/2/3
constexpr double kCi95Z = 1.96;           ///< get_metric_statistics

/// euclidean_distance_matrix: dist[i, j] = sqrt(-2 a_i·b_j + |a_i|² + |b_j|²), computed in the
/// inputs' precision like numpy (float32 embeddings give float32 distances), the radicand
/// clamped at 0 (upstream would give NaN for a rounding-negative radicand). a (N1, D), b (N2, D)
/// -> (N1, N2), same dtype as a, on the CPU.
torch::Tensor euclidean_distance_matrix(const torch::Tensor& a, const torch::Tensor& b);

/// One batch of evaluate_matching_score.
struct MatchingBatch {
  double trace = 0;                         ///< Σ_i dist[i, i]
  std::array<int64_t, kTopK> top_k_counts{}; ///< rows whose own index is among the k nearest (k = 1..3)
  int64_t size = 0;
};

struct MatchingResult {
  std::array<double, kTopK> r_precision{};  ///< top_k_counts / samples
  double mm_dist = 0;                        ///< Σ traces / samples
  int64_t samples = 0;                       ///< rows used (the dropped tail excluded)
  std::vector<MatchingBatch> per_batch;
};

/// evaluate_matching_score over paired rows text[i] <-> motion[i] (N, D), in loader order:
/// consecutive batches of `batch_size`; per batch the distance matrix, its trace and the stable
/// argsort rank of each row's own index (ties: lower index first). drop_last = true (the
/// reference: DataLoader(drop_last=True)) ignores the trailing N % batch_size rows; false scores
/// them as one smaller batch. Throws if no batch remains or shapes disagree.
MatchingResult matching_score(const torch::Tensor& text_emb, const torch::Tensor& motion_emb,
                              int64_t batch_size = kEvalBatchSize, bool drop_last = true);

/// calculate_activation_statistics: mu (D) and sigma (D, D) (np.cov, rowvar=False, ddof 1) of
/// emb * 6, float64. emb (N, D), N >= 2.
struct ActivationStats {
  torch::Tensor mu;     ///< (D) float64
  torch::Tensor sigma;  ///< (D, D) float64
};
ActivationStats activation_statistics(const torch::Tensor& emb, double emb_scale = kEmbScale);

/// The pieces of calculate_frechet_distance(mu1, sigma1, mu2, sigma2).
struct FidTerms {
  double diff_dot_diff = 0;  ///< |mu1 - mu2|²
  double trace_sigma1 = 0;
  double trace_sigma2 = 0;
  double trace_covmean = 0;  ///< tr sqrtm(sigma1 sigma2)
  double fid = 0;            ///< diff_dot_diff + trace_sigma1 + trace_sigma2 - 2 trace_covmean
};

/// Fréchet distance of two Gaussians. tr sqrtm(S1 S2) is computed in float64 with Eigen as
/// tr sqrt(S1^½ S2 S1^½) (similar to S1 S2 for PSD S1, S2; symmetric eigen-solves, eigenvalues
/// clamped at 0), which equals the real part scipy.linalg.sqrtm's trace takes.
FidTerms frechet_distance(const ActivationStats& s1, const ActivationStats& s2);

/// evaluate_fid: frechet_distance(stats(gt * 6), stats(gen * 6)).
FidTerms fid(const torch::Tensor& gt_emb, const torch::Tensor& gen_emb, double emb_scale = kEmbScale);

/// Principal square root of a symmetric PSD matrix (D, D) float64 (eigenvalues clamped at 0).
torch::Tensor sqrtm_psd(const torch::Tensor& sym);

/// calculate_diversity with given draws: mean_k ||(6 a[first_k] - 6 a[second_k]) / 2||.
/// emb (N, D); first, second (K,) int64 indices in [0, N).
double diversity(const torch::Tensor& emb, const torch::Tensor& first, const torch::Tensor& second,
                 double emb_scale = kEmbScale);
/// Same with draws of `times` indices without replacement (twice) from `gen`; N > times.
double diversity(const torch::Tensor& emb, torch::Generator& gen, int64_t times = kDiversityTimes,
                 double emb_scale = kEmbScale);

/// calculate_multimodality with given draws: emb (I, R, D) (items, repeats) unscaled;
/// first, second (K,) int64 in [0, R) -> mean over items and k of ||a[:, first_k] - a[:, second_k]||.
double multimodality(const torch::Tensor& emb, const torch::Tensor& first, const torch::Tensor& second);
/// Same with `times` draws without replacement (twice) from `gen`; R > times.
double multimodality(const torch::Tensor& emb, torch::Generator& gen, int64_t times = kMMNumTimes);

/// `count` distinct indices in [0, n) in random order (np.random.choice(n, count, replace=False)
/// semantics; not numpy's stream). Returns (count,) int64.
torch::Tensor choice_without_replacement(int64_t n, int64_t count, torch::Generator& gen);

/// get_metric_statistics: mean and 1.96 σ / √n with σ = population std (np.std, ddof 0) and
/// n = values.size() (the reference divides by √replication_times = √20 with 20 values).
struct Interval {
  double mean = 0;
  double half_width = 0;  ///< the "CInterval"
  double lo() const { return mean - half_width; }
  double hi() const { return mean + half_width; }
};
Interval ci95(const std::vector<double>& values);

}  // namespace lf::eval
