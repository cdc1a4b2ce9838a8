#include "lf/diffusion/config.h"

#include "lf/core/error.h"

namespace lf::diffusion {
namespace {
constexpr double kMaxDiffusionSteps = 100000;  // a sanity bound for the float64 tables
}  // namespace

void DiffusionConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("diffusion_steps", diffusion_steps,
          {"number of steps T of the training diffusion process", lf::Range{1, kMaxDiffusionSteps}});
  v.field("beta_schedule", beta_schedule,
          {"noise schedule of the betas (guided-diffusion names)", {}, {"cosine", "linear"}});
  v.field("strategy", strategy,
          {"timestep respacing for sampling: \"ddimN\" (N steps at an integer stride) or "
           "comma-separated step counts per section, e.g. \"10,15,20\""});
  v.field("sampler", sampler,
          {"sampling loop: ddim (deterministic for eta 0) or ddpm (ancestral)", {}, {"ddim", "ddpm"}});
  v.field("eta", eta, {"DDIM eta: 0 = deterministic, 1 = DDPM-like noise", lf::Range{0, 1}});
  v.field("cfg_weight", cfg_weight,
          {"classifier-free guidance weight s: s * cond + (1 - s) * uncond (1 = no guidance)"});
}

void DiffusionConfig::validate() const {
  try {
    (void)space_timesteps(diffusion_steps, strategy);
  } catch (const lf::Error& e) {
    LF_CHECK(false, "strategy: got \"{}\", expected a respacing of diffusion_steps = {}: {}", strategy,
             diffusion_steps, e.what());
  }
}

Schedule sampling_schedule(const DiffusionConfig& cfg) {
  cfg.validate();
  return respace(make_schedule(cfg.beta_schedule, cfg.diffusion_steps),
                 space_timesteps(cfg.diffusion_steps, cfg.strategy));
}

SampleOptions sample_options(const DiffusionConfig& cfg) {
  SampleOptions opt;
  opt.method = cfg.sampler;
  opt.eta = cfg.eta;
  return opt;
}

}  // namespace lf::diffusion
