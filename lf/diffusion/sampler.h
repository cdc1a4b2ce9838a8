// lf/diffusion/sampler.h — the sampling loops for an x0-predicting denoiser (ModelMeanType.START_X,
// clip_denoised=False): DDIM (guided-diffusion's ddim_sample_loop_progressive / ddim_sample, any eta)
// and ancestral DDPM (p_sample, FIXED_SMALL posterior variance), with step hooks for guidance,
// classifier-free-guidance combination, and early stopping. The loops never print.
//
// The network is called with ORIGINAL timesteps (schedule.timestep_map[k]) as a (B,) int64 tensor,
// exactly what upstream's _WrappedModel feeds it. The result is the pred_xstart of the final step.
// The float32 coefficient recipe of upstream is reproduced bit for bit (see docs/diffusion.md).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lf/diffusion/schedule.h"

namespace lf::diffusion {

/// What a hook sees at one sampling step.
struct StepState {
  int64_t iteration = 0;        ///< 0 .. S-1 in loop order
  int64_t k = 0;                ///< respaced index, S-1-iteration
  int64_t t = 0;                ///< original timestep timestep_map[k] (what the net sees)
  double alpha_bar = 0;         ///< abar of the respaced step k (float64)
  double alpha_bar_prev = 0;    ///< abar of step k-1 (1 for k = 0)
  torch::Tensor x_t;            ///< (B, T, F) normalised; before_model may replace / edit it
  torch::Tensor x0;             ///< (B, T, F) model prediction, set after the model call; after_model may edit it
  torch::Tensor x_prev;         ///< (B, T, F) the step's output x_{t-1}; set only for on_step
  /// A differentiable denoiser for hooks that steer x_t through the network (SampleOptions.grad_fn,
  /// else the loop's own); called with x_t and a (B,) int64 t on x_t's device. Not owned.
  const std::function<torch::Tensor(const torch::Tensor&, const torch::Tensor&)>* denoise = nullptr;
  /// The conditional branch alone (SampleOptions.grad_fn_cond, else `denoise`): half the work of a
  /// differentiated CFG pair, for hooks that accept its gradient in place of the combination's. Not owned.
  const std::function<torch::Tensor(const torch::Tensor&, const torch::Tensor&)>* denoise_cond = nullptr;
};

/// Guidance plugs in here. Both callbacks run for every model call, in hook order.
class StepHook {
 public:
  virtual ~StepHook() = default;
  /// Before the model call: may edit state.x_t (the edited x_t is used by the model AND the update).
  virtual void before_model(StepState&) {}
  /// After the model call: may edit state.x0 (used by the update and returned at the last step)
  /// and state.x_t (the update then uses the edited x_t: DDIM derives its noise estimate from x_t
  /// and x0, so moving x_t by sqrt(abar) times an x0 edit keeps the network's estimate).
  virtual void after_model(StepState&) {}
};

/// x_t (B, T, F), t (B,) int64 original timesteps -> predicted x0 (B, T, F).
using DenoiseFn = std::function<torch::Tensor(const torch::Tensor& x_t, const torch::Tensor& t)>;

/// Classifier-free guidance on a doubled batch: out (2B, ...) = [cond; uncond] ->
/// w * out[:B] + (1 - w) * out[B:], (B, ...).
torch::Tensor cfg_combine(const torch::Tensor& out, double weight);

struct SampleOptions {
  std::string method = "ddim";   ///< "ddim" | "ddpm"
  double eta = 0;                ///< DDIM eta in [0, 1]; 0 = deterministic
  std::vector<StepHook*> hooks;  ///< not owned; called in order
  std::function<bool(const StepState&)> on_step;  ///< after each step; return false to stop
  DenoiseFn grad_fn;             ///< StepState::denoise: the loop's fn without what blocks autograd (CUDA graphs)
  DenoiseFn grad_fn_cond;        ///< StepState::denoise_cond: grad_fn's conditional branch only (no CFG doubling)
};

struct SampleResult {
  torch::Tensor x0;        ///< (B, T, F) pred_xstart of the last step run
  int64_t steps_run = 0;   ///< model calls made (S unless on_step stopped early)
  double seconds = 0;      ///< wall time of the loop
};

/// Runs the loop over `respaced` from x_T (B, T, F) float32 (any device). The loop runs under
/// torch::NoGradGuard; a hook that needs gradients opens its own torch::AutoGradMode(true).
/// Noise (DDPM, or DDIM with eta > 0) is drawn with lf::randn from `gen` (CPU) once per step,
/// like upstream's randn_like in every step; `gen` may be null only when no noise is needed.
SampleResult sample(const Schedule& respaced, const DenoiseFn& fn, torch::Tensor x_T,
                    const SampleOptions& opt, torch::Generator* gen);

}  // namespace lf::diffusion
