#include "lf/diffusion/sampler.h"

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/core/timer.h"

namespace lf::diffusion {
namespace {

/// Entry k of a float64 table cast to float32 (upstream's _extract_into_tensor(...).float()),
/// as a 0-dim CPU float32 tensor so every later scalar op is a float32 torch op as upstream.
torch::Tensor entry_f32(const torch::Tensor& table, int64_t k) {
  return table[k].to(torch::kFloat32);
}

/// A 0-dim float32 CPU coefficient as a (1, ..., 1) tensor of x's rank, dtype and device (never a
/// CPU scalar operand, so no backend turns a division into a reciprocal multiplication). Filled on
/// the device from the value: a host-to-device copy would synchronise every step on CUDA.
torch::Tensor like(const torch::Tensor& c, const torch::Tensor& x) {
  std::vector<int64_t> ones(static_cast<size_t>(x.dim()), 1);
  return torch::full(ones, c.item<float>(), torch::TensorOptions().dtype(torch::kFloat32).device(x.device()))
      .to(x.scalar_type());
}

/// ddim_sample: eps = (sqrt(1/abar) x - x0) / sqrt(1/abar - 1);
/// x_prev = x0 sqrt(abar_prev) + sqrt(1 - abar_prev - sigma^2) eps + [k > 0] sigma noise.
torch::Tensor ddim_step(const Schedule& s, int64_t k, double eta, const torch::Tensor& x,
                        const torch::Tensor& x0, const torch::Tensor& noise) {
  auto recip = like(entry_f32(s.sqrt_recip_alphas_cumprod, k), x);
  auto recipm1 = like(entry_f32(s.sqrt_recipm1_alphas_cumprod, k), x);
  auto scaled = recip * x;                   // (B, T, F)
  auto eps = (scaled - x0) / recipm1;        // (B, T, F)

  auto ab = entry_f32(s.alphas_cumprod, k);         // float32 abar_t
  auto abp = entry_f32(s.alphas_cumprod_prev, k);   // float32 abar_{t-1}
  auto sigma = torch::sqrt((1 - abp) / (1 - ab)) * static_cast<float>(eta);
  sigma = sigma * torch::sqrt(1 - ab / abp);        // (eta * sqrt(..)) * sqrt(..), float32
  auto c_x0 = like(torch::sqrt(abp), x);
  auto c_eps = like(torch::sqrt((1 - abp) - sigma * sigma), x);
  auto first = x0 * c_x0;
  auto second = c_eps * eps;
  auto mean = first + second;                // (B, T, F)
  if (!noise.defined() || k == 0) return mean;      // nonzero_mask = 0 at k = 0
  return mean + like(sigma, x) * noise;
}

/// p_sample (START_X, FIXED_SMALL): mean = coef1 x0 + coef2 x_t; x_prev = mean + [k > 0] exp(0.5 logvar) noise.
torch::Tensor ddpm_step(const Schedule& s, int64_t k, const torch::Tensor& x, const torch::Tensor& x0,
                        const torch::Tensor& noise) {
  auto c1 = like(entry_f32(s.posterior_mean_coef1, k), x);
  auto c2 = like(entry_f32(s.posterior_mean_coef2, k), x);
  auto first = c1 * x0;
  auto second = c2 * x;
  auto mean = first + second;                // (B, T, F)
  if (k == 0) return mean;
  auto std = torch::exp(entry_f32(s.posterior_log_variance_clipped, k) * 0.5f);
  return mean + like(std, x) * noise;
}

}  // namespace

torch::Tensor cfg_combine(const torch::Tensor& out, double weight) {
  LF_CHECK(out.dim() >= 1 && out.size(0) % 2 == 0, "cfg_combine: expected a doubled batch (2B, ...) "
           "[cond; uncond], got shape {}", detail::shape_str(out.sizes().vec()));
  const int64_t b = out.size(0) / 2;
  auto cond = out.slice(0, 0, b) * weight;          // (B, ...)
  auto uncond = out.slice(0, b) * (1.0 - weight);   // (B, ...)
  return cond + uncond;
}

SampleResult sample(const Schedule& respaced, const DenoiseFn& fn, torch::Tensor x_T,
                    const SampleOptions& opt, torch::Generator* gen) {
  LF_CHECK(opt.method == "ddim" || opt.method == "ddpm",
           "sampler: method got \"{}\", expected one of ddim, ddpm", opt.method);
  LF_CHECK(opt.eta >= 0.0 && opt.eta <= 1.0, "sampler: eta got {}, expected a number in [0, 1]", opt.eta);
  LF_CHECK(x_T.defined() && x_T.dim() >= 1 && x_T.is_floating_point(),
           "sampler: x_T must be a floating-point tensor (B, T, F)");
  LF_CHECK(respaced.size() >= 1 && respaced.alphas_cumprod.defined(), "sampler: empty schedule");
  LF_CHECK(static_cast<bool>(fn), "sampler: no denoise function given");
  const bool ddim = opt.method == "ddim";
  const bool noisy = !ddim || opt.eta > 0.0;
  LF_CHECK(!noisy || gen != nullptr, "sampler: method {} with eta {} needs a random generator",
           opt.method, opt.eta);

  torch::NoGradGuard no_grad;
  Timer timer;
  const int64_t S = respaced.size();
  const int64_t B = x_T.size(0);
  auto abar = respaced.alphas_cumprod.accessor<double, 1>();
  auto abar_prev = respaced.alphas_cumprod_prev.accessor<double, 1>();

  SampleResult result;
  torch::Tensor x = x_T;
  for (int64_t it = 0; it < S; ++it) {
    StepState st;
    st.iteration = it;
    st.k = S - 1 - it;
    st.t = respaced.timestep_map[st.k];
    st.alpha_bar = abar[st.k];
    st.alpha_bar_prev = abar_prev[st.k];
    st.x_t = x;
    st.denoise = opt.grad_fn ? &opt.grad_fn : &fn;
    st.denoise_cond = opt.grad_fn_cond ? &opt.grad_fn_cond : st.denoise;
    for (StepHook* h : opt.hooks) h->before_model(st);
    LF_CHECK(st.x_t.sizes() == x_T.sizes(), "sampler: a hook changed x_t's shape to {} (expected {})",
             detail::shape_str(st.x_t.sizes().vec()), detail::shape_str(x_T.sizes().vec()));

    auto t = torch::full({B}, st.t, torch::TensorOptions().dtype(torch::kLong).device(x.device()));
    st.x0 = fn(st.x_t, t);  // (B, T, F)
    LF_CHECK(st.x0.defined() && st.x0.sizes() == st.x_t.sizes(),
             "sampler: the model returned shape {} for x_t of shape {}",
             st.x0.defined() ? detail::shape_str(st.x0.sizes().vec()) : std::string("(undefined)"),
             detail::shape_str(st.x_t.sizes().vec()));
    for (StepHook* h : opt.hooks) h->after_model(st);

    torch::Tensor noise;  // upstream draws randn_like(x) in every step, also where it is masked
    if (noisy) noise = lf::randn(st.x_t.sizes(), *gen, st.x_t.device()).to(st.x_t.scalar_type());
    st.x_prev = ddim ? ddim_step(respaced, st.k, opt.eta, st.x_t, st.x0, noise)
                     : ddpm_step(respaced, st.k, st.x_t, st.x0, noise);
    x = st.x_prev;
    result.x0 = st.x0;
    result.steps_run = it + 1;
    if (opt.on_step && !opt.on_step(st)) break;
  }
  result.seconds = timer.seconds();
  return result;
}

}  // namespace lf::diffusion
