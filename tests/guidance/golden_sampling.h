// tests/guidance/golden_sampling.h — the golden tiny InterGen (random weights, LF_GOLDEN_TINY_ARCHIVE)
// as a DDIM-50 sampling fixture for the guidance tests: one random cond with CFG 3.5, one x_T of
// kGoldenFrames frames, a run with hooks, and the leader's trajectory error of a result.
#pragma once

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <memory>
#include <utility>
#include <vector>

#include "lf/core/random.h"
#include "lf/diffusion/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/eval/control_metrics.h"
#include "lf/guidance/trajectory.h"
#include "lf/io/checkpoint.h"
#include "lf/model/intergen.h"
#include "lf/motion/features.h"
#include "lf/motion/normalizer.h"
#include "tests/support/testing.h"

namespace lf::guidance::test {

constexpr int64_t kGoldenFrames = 60;
constexpr double kGoldenCfgWeight = 3.5;
constexpr uint64_t kGoldenSeed = 7;

inline lf::motion::Normalizer golden_normalizer() {
  return lf::motion::Normalizer::from_files(lf::test::shared_path("golden/intergen-tiny/global_mean.npy"),
                                            lf::test::shared_path("golden/intergen-tiny/global_std.npy"));
}

class GoldenSampling : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = std::make_unique<model::InterGen>(model::ModelConfig::golden_tiny());
    lf::io::load_state_dict(**model_, lf::io::load_tensor_archive(LF_GOLDEN_TINY_ARCHIVE), true);
    (*model_)->eval();
  }
  static void TearDownTestSuite() { model_.reset(); }

  GoldenSampling() : norm_(golden_normalizer()), sched_(diffusion::sampling_schedule(dcfg_)) {
    auto gen = lf::make_generator(kGoldenSeed);
    auto cond = lf::randn({1, (*model_)->config().clip_width}, gen);               // (1, W)
    auto c2 = torch::cat({cond, torch::zeros_like(cond)}, 0);                       // (2, W)
    auto* net = model_.get();
    fn_ = [net, c2](const torch::Tensor& x, const torch::Tensor& t) {
      auto out = (*net)->denoise(torch::cat({x, x}, 0), torch::cat({t, t}, 0), c2);  // (2, T, 524)
      return diffusion::cfg_combine(out, kGoldenCfgWeight);                          // (1, T, 524)
    };
    cond_fn_ = [net, cond](const torch::Tensor& x, const torch::Tensor& t) {
      return (*net)->denoise(x, t, cond);                                            // (1, T, 524)
    };
    x_T_ = lf::randn({1, kGoldenFrames, 2 * lf::motion::kFeatDim}, gen);            // (1, T, 524)
  }

  /// grad_fn_cond: the sampler's SampleOptions.grad_fn_cond (none: hooks get the CFG fn for both).
  torch::Tensor run(std::vector<diffusion::StepHook*> hooks, diffusion::DenoiseFn grad_fn_cond = {}) {
    auto opt = diffusion::sample_options(dcfg_);
    opt.hooks = std::move(hooks);
    opt.grad_fn_cond = std::move(grad_fn_cond);
    return diffusion::sample(sched_, fn_, x_T_, opt, nullptr).x0;                    // (1, T, 524)
  }
  double avg_err(const torch::Tensor& x0, const Trajectory& tr, int64_t person = 0) {
    auto den = norm_.denormalize(x0[0].narrow(-1, person * lf::motion::kFeatDim, lf::motion::kFeatDim));  // (T, 262)
    return lf::eval::trajectory_errors(den.narrow(-1, 0, 3), tr.points, tr.mask).avg_err_m;
  }

  inline static std::unique_ptr<model::InterGen> model_;
  diffusion::DiffusionConfig dcfg_;
  lf::motion::Normalizer norm_;
  diffusion::Schedule sched_;
  diffusion::DenoiseFn fn_;
  diffusion::DenoiseFn cond_fn_;  ///< the conditional branch of fn_ alone
  torch::Tensor x_T_;
};

}  // namespace lf::guidance::test
