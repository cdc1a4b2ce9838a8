#include "lf/eval/metrics.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

#include "lf/core/error.h"
#include "lf/core/shapes.h"

namespace lf::eval {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// CPU copy of an embedding tensor with `dims` dimensions, floating and finite.
torch::Tensor checked_emb(const torch::Tensor& e, int64_t dims, const char* what) {
  LF_CHECK(e.defined() && e.dim() == dims, "{}: expected a {}-D embedding tensor, got {}", what, dims, shape_of(e));
  LF_CHECK(e.is_floating_point(), "{}: embeddings must be floating point, got {}", what, c10::toString(e.scalar_type()));
  auto c = e.detach().to(torch::kCPU).contiguous();
  LF_CHECK(torch::isfinite(c).all().item<bool>(), "{}: embeddings contain NaN or Inf", what);
  return c;
}

/// emb * scale in the embeddings' own precision (numpy: float32 * 6 stays float32), then float64.
torch::Tensor scaled64(const torch::Tensor& emb, double scale) { return (emb * scale).to(torch::kFloat64); }

torch::Tensor checked_indices(const torch::Tensor& idx, int64_t n, const char* what) {
  LF_CHECK(idx.defined() && idx.dim() == 1 && idx.numel() >= 1, "{}: indices must be a non-empty (K,) tensor, got {}",
           what, shape_of(idx));
  LF_CHECK(!idx.is_floating_point(), "{}: indices must be integers, got {}", what, c10::toString(idx.scalar_type()));
  auto i = idx.to(torch::kCPU, torch::kLong);
  const int64_t lo = i.min().item<int64_t>(), hi = i.max().item<int64_t>();
  LF_CHECK(lo >= 0 && hi < n, "{}: indices must be in [0, {}), got [{}, {}]", what, n, lo, hi);
  return i;
}

/// Symmetric eigen-decomposition of a float64 (D, D) tensor.
Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen_sym(const torch::Tensor& sym) {
  auto c = sym.to(torch::kCPU, torch::kFloat64).contiguous();
  const int64_t D = c.size(0);
  Eigen::MatrixXd m = Eigen::Map<const RowMatrix>(c.data_ptr<double>(), D, D);
  m = 0.5 * (m + m.transpose());  // exact symmetry for the solver
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
  LF_CHECK(es.info() == Eigen::Success, "sqrtm_psd: the symmetric eigen-solve of a ({0}, {0}) matrix failed", D);
  return es;
}

Eigen::MatrixXd sqrt_from(const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>& es) {
  Eigen::VectorXd s = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * s.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

torch::Tensor euclidean_distance_matrix(const torch::Tensor& a, const torch::Tensor& b) {
  auto x = checked_emb(a, 2, "euclidean_distance_matrix"), y = checked_emb(b, 2, "euclidean_distance_matrix");
  LF_CHECK(x.size(1) == y.size(1), "euclidean_distance_matrix: widths differ, {} vs {}", shape_of(x), shape_of(y));
  y = y.to(x.scalar_type());
  auto d1 = -2 * x.matmul(y.t());              // (N1, N2)
  auto d2 = x.square().sum(1, /*keepdim=*/true);  // (N1, 1)
  auto d3 = y.square().sum(1);                  // (N2)
  return (d1 + d2 + d3).clamp_min(0).sqrt();    // (N1, N2)
}

MatchingResult matching_score(const torch::Tensor& text_emb, const torch::Tensor& motion_emb, int64_t batch_size,
                              bool drop_last) {
  auto t = checked_emb(text_emb, 2, "matching_score text"), m = checked_emb(motion_emb, 2, "matching_score motion");
  LF_CHECK(t.sizes() == m.sizes(), "matching_score: text {} and motion {} embeddings must be paired row by row",
           shape_of(t), shape_of(m));
  LF_CHECK(batch_size >= 1, "matching_score: batch_size must be >= 1, got {}", batch_size);
  const int64_t N = t.size(0);
  const int64_t full = N / batch_size, tail = N % batch_size;
  const int64_t batches = full + ((!drop_last && tail > 0) ? 1 : 0);
  LF_CHECK(batches >= 1, "matching_score: {} rows give no batch of {} (drop_last drops the partial one)", N,
           batch_size);
  MatchingResult r;
  double trace_sum = 0;
  for (int64_t bi = 0; bi < batches; ++bi) {
    const int64_t start = bi * batch_size, size = std::min(batch_size, N - start);
    auto dist = euclidean_distance_matrix(t.narrow(0, start, size), m.narrow(0, start, size));  // (n, n)
    MatchingBatch mb;
    mb.size = size;
    auto own = dist.diagonal().unsqueeze(1);                                        // (n, 1)
    auto j = torch::arange(size, torch::kLong);
    auto before = j.unsqueeze(0) < j.unsqueeze(1);                                  // (n, n): column j < row i
    // Position of column i in row i's stable ascending argsort.
    auto rank = (dist < own).sum(1) + ((dist == own) & before).sum(1);              // (n,)
    for (int64_t k = 0; k < kTopK; ++k) mb.top_k_counts[k] = (rank <= k).sum().item<int64_t>();
    mb.trace = own.to(torch::kFloat64).sum().item<double>();
    trace_sum += mb.trace;
    for (int64_t k = 0; k < kTopK; ++k) r.r_precision[k] += static_cast<double>(mb.top_k_counts[k]);
    r.samples += size;
    r.per_batch.push_back(mb);
  }
  for (auto& v : r.r_precision) v /= static_cast<double>(r.samples);
  r.mm_dist = trace_sum / static_cast<double>(r.samples);
  return r;
}

ActivationStats activation_statistics(const torch::Tensor& emb, double emb_scale) {
  auto e = checked_emb(emb, 2, "activation_statistics");
  LF_CHECK(e.size(0) >= 2, "activation_statistics: need at least 2 embeddings for a covariance, got {}", e.size(0));
  auto x = scaled64(e, emb_scale);        // (N, D)
  ActivationStats s;
  s.mu = x.mean(0);                       // (D)
  auto xc = x - s.mu;                     // (N, D)
  s.sigma = xc.t().matmul(xc) / static_cast<double>(e.size(0) - 1);  // (D, D), ddof 1 as np.cov
  return s;
}

torch::Tensor sqrtm_psd(const torch::Tensor& sym) {
  LF_CHECK(sym.defined() && sym.dim() == 2 && sym.size(0) == sym.size(1), "sqrtm_psd: expected a square matrix, got {}",
           shape_of(sym));
  Eigen::MatrixXd r = sqrt_from(eigen_sym(sym));
  const int64_t D = sym.size(0);
  auto out = torch::empty({D, D}, torch::kFloat64);
  Eigen::Map<RowMatrix>(out.data_ptr<double>(), D, D) = r;
  return out;
}

FidTerms frechet_distance(const ActivationStats& s1, const ActivationStats& s2) {
  LF_CHECK(s1.mu.defined() && s2.mu.defined() && s1.mu.dim() == 1 && s1.mu.sizes() == s2.mu.sizes(),
           "frechet_distance: mean vectors differ in shape ({} vs {})", shape_of(s1.mu), shape_of(s2.mu));
  const int64_t D = s1.mu.size(0);
  for (const auto* s : {&s1.sigma, &s2.sigma})
    LF_CHECK(s->defined() && s->dim() == 2 && s->size(0) == D && s->size(1) == D,
             "frechet_distance: covariance must be ({0}, {0}), got {1}", D, shape_of(*s));
  FidTerms f;
  auto diff = s1.mu.to(torch::kFloat64) - s2.mu.to(torch::kFloat64);
  f.diff_dot_diff = diff.dot(diff).item<double>();
  f.trace_sigma1 = s1.sigma.to(torch::kFloat64).trace().item<double>();
  f.trace_sigma2 = s2.sigma.to(torch::kFloat64).trace().item<double>();
  // tr sqrtm(S1 S2) = tr sqrt(R S2 R) with R = S1^(1/2): R S2 R is symmetric PSD and similar to S1 S2.
  Eigen::MatrixXd root1 = sqrt_from(eigen_sym(s1.sigma));
  auto s2c = s2.sigma.to(torch::kCPU, torch::kFloat64).contiguous();
  Eigen::MatrixXd m2 = Eigen::Map<const RowMatrix>(s2c.data_ptr<double>(), D, D);
  Eigen::MatrixXd inner = root1 * m2 * root1;
  inner = 0.5 * (inner + inner.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(inner, Eigen::EigenvaluesOnly);
  LF_CHECK(es.info() == Eigen::Success, "frechet_distance: eigen-solve of the ({0}, {0}) covariance product failed", D);
  f.trace_covmean = es.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  f.fid = f.diff_dot_diff + f.trace_sigma1 + f.trace_sigma2 - 2 * f.trace_covmean;
  return f;
}

FidTerms fid(const torch::Tensor& gt_emb, const torch::Tensor& gen_emb, double emb_scale) {
  return frechet_distance(activation_statistics(gt_emb, emb_scale), activation_statistics(gen_emb, emb_scale));
}

double diversity(const torch::Tensor& emb, const torch::Tensor& first, const torch::Tensor& second, double emb_scale) {
  auto e = checked_emb(emb, 2, "diversity");
  auto f = checked_indices(first, e.size(0), "diversity first"), s = checked_indices(second, e.size(0), "diversity second");
  LF_CHECK(f.numel() == s.numel(), "diversity: first ({}) and second ({}) index counts differ", f.numel(), s.numel());
  auto x = scaled64(e, emb_scale);                                          // (N, D)
  auto half = (x.index_select(0, f) - x.index_select(0, s)) / 2.0;          // (K, D)
  return half.norm(2, 1).mean().item<double>();
}

double diversity(const torch::Tensor& emb, torch::Generator& gen, int64_t times, double emb_scale) {
  LF_CHECK(emb.defined() && emb.dim() == 2, "diversity: expected (N, D) embeddings, got {}", shape_of(emb));
  LF_CHECK(emb.size(0) > times && times >= 1, "diversity: need more than {} embeddings, got {}", times, emb.size(0));
  auto f = choice_without_replacement(emb.size(0), times, gen);
  auto s = choice_without_replacement(emb.size(0), times, gen);
  return diversity(emb, f, s, emb_scale);
}

double multimodality(const torch::Tensor& emb, const torch::Tensor& first, const torch::Tensor& second) {
  auto e = checked_emb(emb, 3, "multimodality");
  const int64_t R = e.size(1);
  auto f = checked_indices(first, R, "multimodality first"), s = checked_indices(second, R, "multimodality second");
  LF_CHECK(f.numel() == s.numel(), "multimodality: first ({}) and second ({}) index counts differ", f.numel(), s.numel());
  auto x = e.to(torch::kFloat64);                                           // (I, R, D)
  auto d = x.index_select(1, f) - x.index_select(1, s);                     // (I, K, D)
  return d.norm(2, 2).mean().item<double>();
}

double multimodality(const torch::Tensor& emb, torch::Generator& gen, int64_t times) {
  LF_CHECK(emb.defined() && emb.dim() == 3, "multimodality: expected (items, repeats, D) embeddings, got {}",
           shape_of(emb));
  LF_CHECK(emb.size(1) > times && times >= 1, "multimodality: need more than {} repeats per item, got {}", times,
           emb.size(1));
  auto f = choice_without_replacement(emb.size(1), times, gen);
  auto s = choice_without_replacement(emb.size(1), times, gen);
  return multimodality(emb, f, s);
}

torch::Tensor choice_without_replacement(int64_t n, int64_t count, torch::Generator& gen) {
  LF_CHECK(n >= 1 && count >= 0 && count <= n, "choice_without_replacement: cannot draw {} of {} without replacement",
           count, n);
  return torch::randperm(n, gen, torch::TensorOptions().dtype(torch::kLong)).narrow(0, 0, count);  // (count,)
}

Interval ci95(const std::vector<double>& values) {
  LF_CHECK(!values.empty(), "ci95: no values (expected one per replication)");
  const double n = static_cast<double>(values.size());
  double sum = 0;
  for (double v : values) sum += v;
  Interval r;
  r.mean = sum / n;
  double ss = 0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.half_width = kCi95Z * std::sqrt(ss / n) / std::sqrt(n);  // population std (ddof 0)
  return r;
}

}  // namespace lf::eval
