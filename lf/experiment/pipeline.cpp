#include "lf/experiment/pipeline.h"

#include "lf/core/error.h"
#include "lf/io/checkpoint.h"

namespace lf::experiment {

InterGenPipeline::InterGenPipeline(const model::ModelConfig& cfg, const std::string& checkpoint,
                                   torch::Device device)
    : device_(device), context_length_(cfg.clip_context_length) {
  net_ = model::InterGen(cfg);
  if (!checkpoint.empty()) {
    auto sd = io::load_tensor_archive(checkpoint);
    try {
      io::load_state_dict(*net_, sd, /*strict=*/true);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: checkpoint does not match the model config: {}", checkpoint, e.what()));
    }
  }
  net_->eval();
  net_->to(device_);
}

void InterGenPipeline::set_tokenizer(const std::string& bpe_gz_path) {
  tokenizer_.emplace(text::ClipTokenizer::from_file(bpe_gz_path));
}

torch::Tensor InterGenPipeline::tokenize(const std::vector<std::string>& texts) const {
  LF_CHECK(tokenizer_.has_value(), "no CLIP vocabulary loaded: set the vocab path (bpe_simple_vocab_16e6.txt.gz)");
  return tokenizer_->tokenize(texts, context_length_, /*truncate=*/true);
}

torch::Tensor InterGenPipeline::encode_tokens(const torch::Tensor& tokens) {
  torch::NoGradGuard no_grad;
  return net_->encode_text(tokens.to(torch::kInt64).to(device_));  // (N, W)
}

diffusion::DenoiseFn InterGenPipeline::cfg_denoiser(const torch::Tensor& cond, double cfg_weight) {
  auto c = cond.to(device_);
  if (cfg_weight == 1.0) {
    return [this, c](const torch::Tensor& x, const torch::Tensor& t) {
      return net_->denoise(x, t.to(device_), c);
    };
  }
  auto c2 = torch::cat({c, torch::zeros_like(c)}, 0);  // (2B, W): cond rows then uncond rows
  return [this, c2, cfg_weight](const torch::Tensor& x, const torch::Tensor& t) {
    auto out = net_->denoise(torch::cat({x, x}, 0), torch::cat({t, t}, 0).to(device_), c2);  // (2B, T, F)
    return diffusion::cfg_combine(out, cfg_weight);                                         // (B, T, F)
  };
}

diffusion::SampleResult InterGenPipeline::sample(const torch::Tensor& cond, const torch::Tensor& x_T,
                                                 const diffusion::DiffusionConfig& dcfg,
                                                 diffusion::SampleOptions opt, torch::Generator* gen) {
  LF_CHECK_SHAPE(x_T, {cond.size(0), -1, 2 * net_->config().input_dim}, "initial noise x_T");
  auto schedule = diffusion::sampling_schedule(dcfg);
  auto base = diffusion::sample_options(dcfg);
  opt.method = base.method;
  opt.eta = base.eta;
  return diffusion::sample(schedule, cfg_denoiser(cond, dcfg.cfg_weight), x_T.to(device_), opt, gen);
}

}  // namespace lf::experiment
