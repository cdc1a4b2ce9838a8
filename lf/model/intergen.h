// lf/model/intergen.h — the InterGen network (models/intergen.py:InterGen): the CLIP text tower
// (token_embedding, positional_embedding, clip_transformer, ln_final), clipTransEncoder
// (post-norm nn.TransformerEncoder), clip_ln and the denoiser holder `decoder` (decoder.net).
// State names equal the released checkpoint's keys minus "model."; load them with
// lf::io::load_tensor_archive + lf::io::load_state_dict (docs/model.md).
//
// The module is constructed in eval() mode (dropout off); call train() to train. No grad mode is
// set inside: wrap inference calls in torch::NoGradGuard / torch::InferenceMode. fp32,
// device-agnostic (move with ->to(device)).
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "lf/model/config.h"
#include "lf/model/denoiser.h"
#include "lf/text/clip_text.h"

namespace lf::model {

constexpr double kTextEncLayerNormEps = 1e-5;

struct TransformerEncoderOptions {
  TransformerEncoderOptions(int64_t d_model, int64_t nhead, int64_t dim_feedforward, int64_t num_layers)
      : d_model_(d_model), nhead_(nhead), dim_feedforward_(dim_feedforward), num_layers_(num_layers) {}
  TORCH_ARG(int64_t, d_model);
  TORCH_ARG(int64_t, nhead);
  TORCH_ARG(int64_t, dim_feedforward);
  TORCH_ARG(int64_t, num_layers);
  TORCH_ARG(double, dropout) = 0.1;
};

/// nn.TransformerEncoderLayer(batch_first, norm_first=False, activation="gelu"):
/// x = norm1(x + self_attn(x, kpm)); x = norm2(x + linear2(dropout(gelu(linear1(x))))). The text path
/// passes no mask; InterCLIP's motion encoder (lf::eval) passes its padding mask.
class TransformerEncoderLayerImpl : public torch::nn::Module {
 public:
  explicit TransformerEncoderLayerImpl(const TransformerEncoderOptions& o);
  /// key_padding_mask (B, L) bool, true = ignore, or undefined (attend everywhere, as the text path).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& key_padding_mask = {});  // (B, L, W)
  double dropout_p;
  lf::text::MultiheadAttention self_attn{nullptr};
  torch::nn::Linear linear1{nullptr}, linear2{nullptr};
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
};
TORCH_MODULE(TransformerEncoderLayer);

/// nn.TransformerEncoder without final norm: `layers.N`.
class TransformerEncoderImpl : public torch::nn::Module {
 public:
  explicit TransformerEncoderImpl(const TransformerEncoderOptions& o);
  /// key_padding_mask (B, L) bool, true = ignore, or undefined (attend everywhere, as the text path).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& key_padding_mask = {});  // (B, L, W)
  torch::nn::ModuleList layers{nullptr};
};
TORCH_MODULE(TransformerEncoder);

class InterGenImpl : public torch::nn::Module {
 public:
  explicit InterGenImpl(const ModelConfig& cfg);

  /// tokens (B, L) int64 CLIP ids (L <= clip_context_length; [SOT] ... [EOT] 0-padded) ->
  /// cond (B, W): clipTransEncoder + clip_ln output at each row's EOT (= argmax token).
  torch::Tensor encode_text(const torch::Tensor& tokens);
  /// tokens (B, L) int64 -> ln_final output of the CLIP text tower (B, L, W).
  torch::Tensor clip_features(const torch::Tensor& tokens);
  /// x (B, T, 2 * input_dim) normalised noisy pair motion, t (B,) int64 original timesteps,
  /// cond (B, W) (zeros = unconditional), mask (B, T) float 1 = valid or undefined.
  /// Returns predicted x0 (B, T, 2 * input_dim).
  torch::Tensor denoise(const torch::Tensor& x, const torch::Tensor& t, const torch::Tensor& cond,
                        const torch::Tensor& mask = {});

  const ModelConfig& config() const { return cfg_; }

  torch::Tensor positional_embedding;  // (context, W)
  InterDiffusion decoder{nullptr};
  torch::nn::Embedding token_embedding{nullptr};
  lf::text::ClipTransformer clip_transformer{nullptr};
  torch::nn::LayerNorm ln_final{nullptr};
  TransformerEncoder clipTransEncoder{nullptr};  // NOLINT(readability-identifier-naming): checkpoint name
  torch::nn::LayerNorm clip_ln{nullptr};

 private:
  torch::Tensor checked_tokens(const torch::Tensor& tokens) const;  // validated, int64
  ModelConfig cfg_;
};
TORCH_MODULE(InterGen);

/// Denoiser options for a model config (text_emb_dim = clip_width).
DenoiserOptions denoiser_options(const ModelConfig& cfg);

}  // namespace lf::model
