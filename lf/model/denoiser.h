// lf/model/denoiser.h — InterGen's denoiser (models/nets.py:InterDenoiser) and its holder
// InterDiffusion (`decoder`, child `net`), plus PositionalEncoding / TimestepEmbedder / FinalLayer.
//
// State names (under decoder.net.): sequence_pos_encoder.pe, embed_timestep.sequence_pos_encoder.pe
// (the SAME module, so one table), embed_timestep.time_embed.{0,2}, motion_embed, text_embed,
// blocks.N.*, out.linear. Both persons go through the same weights; each block updates both from
// the previous layer's states. For speed the two persons are stacked into one 2B batch per block.
#pragma once

#include <torch/torch.h>

#include <utility>
#include <vector>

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

  /// The block stack on the embedded pair h (2B, T, D) = [a; b], emb (B, D), key_padding_mask (2B, T)
  /// or undefined -> (2B, T, D): each block's forward_pair, or, where the blocks take lf's fused
  /// path (inference fast mode on CUDA), that path with every block's four AdaLN products in one
  /// product (adaln_products) and each block's last residual add done by the next block's first
  /// AdaLN pass.
  torch::Tensor forward_blocks(const torch::Tensor& h, const torch::Tensor& emb, const torch::Tensor& key_padding_mask);
  /// Every AdaLN's [scale | shift] of every block in one product: emb (B, D) -> (B, L * 4 * 2D) fp32,
  /// block i's AdaLN j (TransformerBlockImpl::pair_adalns' order) at columns (4i + j) * 2D. The
  /// weights are stacked once per device and stacked again when any of them changes (its storage
  /// or its version counter: an in-place load or optimiser step); a stack baked into a captured
  /// CUDA graph is not, so capture after the weights are final (the pipeline drops its graphs on
  /// set_inference).
  torch::Tensor adaln_products(const torch::Tensor& emb);

  DenoiserOptions options;
  PositionalEncoding sequence_pos_encoder{nullptr};
  TimestepEmbedder embed_timestep{nullptr};
  torch::nn::Linear motion_embed{nullptr}, text_embed{nullptr};
  torch::nn::ModuleList blocks{nullptr};
  FinalLayer out{nullptr};

 private:
  struct AdaLNStack {
    torch::Tensor weight, bias;  ///< (L * 8D, E), (L * 8D)
    std::vector<std::pair<const void*, int64_t>> signature;  ///< each source tensor's data and version
  };
  AdaLNStack adaln_stack_;  ///< not a parameter or buffer: a copy of the AdaLN linears, rebuilt on change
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
