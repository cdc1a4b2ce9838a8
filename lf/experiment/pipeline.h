// lf/experiment/pipeline.h — InterGen text-to-motion sampling: binds lf::model (the network) to
// lf::diffusion (the sampler) through a DenoiseFn with classifier-free guidance on a doubled
// batch (cond rows, then all-zero cond rows, as the reference does), plus text encoding and
// denormalisation. Guidance hooks (lf::diffusion::StepHook) are passed through unchanged.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lf/diffusion/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/model/config.h"
#include "lf/model/intergen.h"
#include "lf/motion/normalizer.h"
#include "lf/text/tokenizer.h"

namespace lf::experiment {

class InterGenPipeline {
 public:
  /// Builds the network for `cfg` on `device`. `checkpoint` is a tensor archive written by
  /// scripts/convert_intergen.py (or lf's own); it is loaded strictly (every tensor by name; a
  /// missing, unexpected or mis-shaped tensor is an lf::Error listing all of them). An empty
  /// path leaves the weights as initialised (tests only).
  InterGenPipeline(const model::ModelConfig& cfg, const std::string& checkpoint, torch::Device device);

  /// Loads the CLIP BPE vocabulary (needed by encode_texts).
  void set_tokenizer(const std::string& bpe_gz_path);
  bool has_tokenizer() const { return tokenizer_.has_value(); }

  /// texts -> tokens (N, L) int64 (clip.tokenize, truncate=True).
  torch::Tensor tokenize(const std::vector<std::string>& texts) const;
  /// tokens (N, L) int64 -> cond (N, W) on the pipeline's device.
  torch::Tensor encode_tokens(const torch::Tensor& tokens);
  torch::Tensor encode_texts(const std::vector<std::string>& texts) { return encode_tokens(tokenize(texts)); }

  /// The CFG denoiser for a fixed cond (B, W): x (B, T, F), t (B,) -> x0 (B, T, F).
  /// weight 1 runs only the conditional branch (no doubled batch).
  diffusion::DenoiseFn cfg_denoiser(const torch::Tensor& cond, double cfg_weight);

  /// Full DDIM/DDPM sampling from x_T (B, T, F) normalised; result x0 normalised (B, T, F).
  diffusion::SampleResult sample(const torch::Tensor& cond, const torch::Tensor& x_T,
                                 const diffusion::DiffusionConfig& dcfg, diffusion::SampleOptions opt,
                                 torch::Generator* gen);

  model::InterGen& net() { return net_; }
  torch::Device device() const { return device_; }

 private:
  model::InterGen net_{nullptr};
  torch::Device device_;
  std::optional<text::ClipTokenizer> tokenizer_;
  int64_t context_length_;
};

}  // namespace lf::experiment
