// lf/model/denoiser.h — InterGen's denoiser (models/nets.py:InterDenoiser) and its holder
// InterDiffusion (`decoder`, child `net`), plus PositionalEncoding / TimestepEmbedder / FinalLayer.
//
// State names (under decoder.net.): sequence_pos_encoder.pe, embed_timestep.sequence_pos_encoder.pe
// (the SAME module, so one table), embed_timestep.time_embed.{0,2}, motion_embed, text_embed,
// blocks.N.*, out.linear. Both persons go through the same weights; each block updates both from
// the previous layer's states. For speed the two persons are stacked into one 2B batch per block.
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "lf/model/blocks.h"

namespace lf::model {

/// Sinusoidal table, buffer `pe` (max_len, d): pe[p, 2i] = sin(p w_i), pe[p, 2i+1] = cos(p w_i),
/// w_i = exp(2i * -ln(10000) / d). forward adds pe[0:T].
class PositionalEncodingImpl : public torch::nn::Module {
 public:
  PositionalEncodingImpl(int64_t d_model, int64_t max_len);
  torch::Tensor forward(const torch::Tensor& x);  // (N, T, d) -> (N, T, d)
  torch::Tensor pe;                                // (max_len, d)
};
TORCH_MODULE(PositionalEncoding);

/// time_embed(pe[t]) with time_embed = Sequential(Linear(d, d), SiLU, Linear(d, d)).
class TimestepEmbedderImpl : public torch::nn::Module {
 public:
  TimestepEmbedderImpl(int64_t latent_dim, PositionalEncoding shared_pe);
  torch::Tensor forward(const torch::Tensor& t);  // (B,) int64 original timesteps -> (B, d)
  PositionalEncoding sequence_pos_encoder{nullptr};
  torch::nn::Sequential time_embed{nullptr};
};
TORCH_MODULE(TimestepEmbedder);

/// `out`: a single zero-initialised Linear named `linear`.
class FinalLayerImpl : public torch::nn::Module {
 public:
  FinalLayerImpl(int64_t latent_dim, int64_t out_dim);
  torch::Tensor forward(const torch::Tensor& x) { return linear(x); }
  torch::nn::Linear linear{nullptr};
};
TORCH_MODULE(FinalLayer);

struct DenoiserOptions {
  TORCH_ARG(int64_t, input_feats) = 262;  ///< per person; the pair is 2 * input_feats
  TORCH_ARG(int64_t, latent_dim) = 1024;
  TORCH_ARG(int64_t, ff_size) = 2048;
  TORCH_ARG(int64_t, num_layers) = 8;
  TORCH_ARG(int64_t, num_heads) = 8;
  TORCH_ARG(double, dropout) = 0.1;
  TORCH_ARG(int64_t, text_emb_dim) = 768;
  TORCH_ARG(int64_t, max_len) = 5000;
};

class InterDenoiserImpl : public torch::nn::Module {
 public:
  explicit InterDenoiserImpl(const DenoiserOptions& o);
  /// x (B, T, 2F) normalised noisy pair motion [a | b]; t (B,) int64 ORIGINAL timesteps in
  /// [0, max_len); cond (B, C) text condition (zeros = unconditional); mask (B, T) float 1 = valid
  /// frame, 0 = padding, or undefined (no padding). Returns the predicted x0 (B, T, 2F).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t, const torch::Tensor& cond,
                        const torch::Tensor& mask = {});

  DenoiserOptions options;
  PositionalEncoding sequence_pos_encoder{nullptr};
  TimestepEmbedder embed_timestep{nullptr};
  torch::nn::Linear motion_embed{nullptr}, text_embed{nullptr};
  torch::nn::ModuleList blocks{nullptr};
  FinalLayer out{nullptr};
};
TORCH_MODULE(InterDenoiser);

/// `decoder`: holds `net` (the diffusion process itself lives in lf/diffusion).
class InterDiffusionImpl : public torch::nn::Module {
 public:
  explicit InterDiffusionImpl(const DenoiserOptions& o);
  InterDenoiser net{nullptr};
};
TORCH_MODULE(InterDiffusion);

}  // namespace lf::model
