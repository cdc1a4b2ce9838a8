// lf/diffusion/schedule.h — the diffusion noise schedule: beta schedules (cosine / linear, float64
// exactly as guided-diffusion's get_named_beta_schedule), timestep respacing (space_timesteps +
// SpacedDiffusion), the derived float64 coefficient tables of GaussianDiffusion.__init__ (posterior
// mean / variance for FIXED_SMALL, sqrt(1/abar), ...), and the forward process q_sample.
//
// Every table is a CPU float64 tensor of length S (the schedule's number of steps). Like upstream's
// _extract_into_tensor, consumers cast a table entry to float32 only when they apply it.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace lf::diffusion {

/// guided-diffusion's cosine schedule ("improved DDPM"): beta_i = min(1 - abar((i+1)/N)/abar(i/N),
/// 0.999) with abar(t) = cos((t + 0.008) / 1.008 * pi / 2)^2. (N) float64.
torch::Tensor cosine_betas(int64_t num_steps);

/// guided-diffusion's linear schedule: linspace(scale*1e-4, scale*0.02, N), scale = 1000/N. (N) float64.
torch::Tensor linear_betas(int64_t num_steps);

/// "cosine" or "linear"; any other name is an lf::Error naming it.
torch::Tensor named_betas(const std::string& name, int64_t num_steps);

/// guided-diffusion's space_timesteps: the sorted set of kept original timesteps.
///   "ddimN"      the smallest integer stride i in [1, num_steps) with len(range(0, num_steps, i)) == N
///   "a,b,c,..."  num_steps split into equal sections (the first num_steps % n one step longer), each
///                section sampled at round(j * (size-1)/(count-1)) (Python round: half to even)
/// A single number ("50") is the one-section form. Impossible or malformed specs throw lf::Error
/// naming the spec.
std::vector<int64_t> space_timesteps(int64_t num_steps, const std::string& spec);

/// A (possibly respaced) diffusion process with GaussianDiffusion's coefficient tables.
/// All tensors (S) float64 on the CPU.
struct Schedule {
  torch::Tensor betas;
  torch::Tensor alphas_cumprod;                  ///< cumprod(1 - betas)
  torch::Tensor alphas_cumprod_prev;             ///< [1, abar_0, ..., abar_{S-2}]
  torch::Tensor sqrt_alphas_cumprod;
  torch::Tensor sqrt_one_minus_alphas_cumprod;
  torch::Tensor sqrt_recip_alphas_cumprod;       ///< sqrt(1 / abar)
  torch::Tensor sqrt_recipm1_alphas_cumprod;     ///< sqrt(1 / abar - 1)
  torch::Tensor posterior_variance;              ///< beta (1 - abar_prev) / (1 - abar)   (FIXED_SMALL)
  torch::Tensor posterior_log_variance_clipped;  ///< log([pv_1, pv_1, pv_2, ...])
  torch::Tensor posterior_mean_coef1;            ///< beta sqrt(abar_prev) / (1 - abar)
  torch::Tensor posterior_mean_coef2;            ///< (1 - abar_prev) sqrt(alpha) / (1 - abar)
  /// Respaced index k -> original timestep (identity for an unspaced schedule). What the network sees.
  std::vector<int64_t> timestep_map;

  int64_t size() const { return static_cast<int64_t>(timestep_map.size()); }
};

/// GaussianDiffusion.__init__: every table from betas ((S) float64, each in (0, 1]); identity map.
Schedule schedule_from_betas(const torch::Tensor& betas);

/// named_betas(name, num_steps) + schedule_from_betas.
Schedule make_schedule(const std::string& name, int64_t num_steps);

/// SpacedDiffusion: keep `use_timesteps` (indices into `base`, sorted unique, non-empty); new betas
/// 1 - abar[t_k] / abar[t_{k-1}] (abar[t_{-1}] = 1), tables recomputed from them, and
/// timestep_map[k] = base.timestep_map[t_k].
Schedule respace(const Schedule& base, const std::vector<int64_t>& use_timesteps);

/// Forward process x_t = sqrt(abar_t) x0 + sqrt(1 - abar_t) noise, coefficients cast to float32 per
/// sample. x0, noise (B, ...) float32; t (B,) int64 respaced indices into `s`. Returns (B, ...).
torch::Tensor q_sample(const Schedule& s, const torch::Tensor& x0, const torch::Tensor& t,
                       const torch::Tensor& noise);

/// Table entries `table[t]` cast to float32, shaped (B, 1, ..., 1) to broadcast against a tensor of
/// rank `rank` on `device` (upstream's _extract_into_tensor). t (B,) int64.
torch::Tensor extract(const torch::Tensor& table, const torch::Tensor& t, int64_t rank,
                      torch::Device device);

}  // namespace lf::diffusion
