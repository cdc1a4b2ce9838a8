// lf/diffusion/config.h — DiffusionConfig, the user-facing settings of the diffusion process and
// its sampler (InterGen names: DIFFUSION_STEPS, BETA_SCHEDULER, STRATEGY, CFG_WEIGHT), and the
// helpers that turn it into a respaced Schedule and SampleOptions.
#pragma once

#include <cstdint>
#include <string>

#include "lf/core/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/diffusion/schedule.h"

namespace lf::diffusion {

struct DiffusionConfig : lf::Config {
  int64_t diffusion_steps = 1000;
  std::string beta_schedule = "cosine";
  std::string strategy = "ddim50";
  std::string sampler = "ddim";
  double eta = 0.0;
  double cfg_weight = 3.5;

  void visit_fields(lf::FieldVisitor& v) override;
  /// strategy must be a valid space_timesteps spec for diffusion_steps.
  void validate() const override;
};

/// respace(make_schedule(beta_schedule, diffusion_steps), space_timesteps(diffusion_steps, strategy)).
Schedule sampling_schedule(const DiffusionConfig& cfg);

/// SampleOptions with method = sampler and eta (no hooks, no on_step).
SampleOptions sample_options(const DiffusionConfig& cfg);

}  // namespace lf::diffusion
