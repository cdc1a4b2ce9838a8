// lf/model/blocks.h — the building blocks of InterGen's denoiser (models/blocks.py, layers.py):
// AdaLN, VanillaSelfAttention, VanillaCrossAttention, FFN and TransformerBlock, with submodules
// registered under the checkpoint's names (sa_block.norm.emb_layers.1, ca_block.xf_norm, ...).
//
// Person batching: the denoiser runs both persons through the same weights, so these blocks take
// states of N = k * B rows (k persons stacked person-major: rows [p*B, (p+1)*B) are person p) and
// an embedding of B rows; AdaLN broadcasts the per-sample scale/shift over the k persons without
// copying the embedding.
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "lf/text/clip_text.h"

namespace lf::model {

constexpr double kAdaLNEps = 1e-6;

/// Sets every parameter of m to 0 (upstream zero_module: AdaLN linears, ffn.linear2, out.linear).
void zero_parameters(torch::nn::Module& m);

/// AdaLN: LayerNorm(no affine, eps 1e-6)(h) * (1 + scale) + shift, [scale | shift] =
/// emb_layers(emb) = Linear(SiLU(emb)) (registered as Sequential: emb_layers.1 = the Linear).
class AdaLNImpl : public torch::nn::Module {
 public:
  AdaLNImpl(int64_t latent_dim, int64_t embed_dim);
  /// h (k*B, T, D), emb (B, E) -> (k*B, T, D).
  torch::Tensor forward(const torch::Tensor& h, const torch::Tensor& emb);
  int64_t latent_dim;
  torch::nn::Sequential emb_layers{nullptr};
};
TORCH_MODULE(AdaLN);

struct BlockOptions {
  BlockOptions(int64_t latent_dim, int64_t num_heads, int64_t ff_size)
      : latent_dim_(latent_dim), num_heads_(num_heads), ff_size_(ff_size) {}
  TORCH_ARG(int64_t, latent_dim);
  TORCH_ARG(int64_t, num_heads);
  TORCH_ARG(int64_t, ff_size);
  TORCH_ARG(double, dropout) = 0.1;
  TORCH_ARG(int64_t, embed_dim) = 0;  ///< AdaLN conditioning size; 0 = latent_dim
};

/// sa_block: attention(q = k = v = norm(x, emb)) with add_zero_attn. Returns the branch (no residual).
class VanillaSelfAttentionImpl : public torch::nn::Module {
 public:
  explicit VanillaSelfAttentionImpl(const BlockOptions& o);
  /// x (N, T, D), emb (B, E), key_padding_mask (N, T) bool true = ignore, or undefined -> (N, T, D).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& emb, const torch::Tensor& key_padding_mask);
  AdaLN norm{nullptr};
  lf::text::MultiheadAttention attention{nullptr};
};
TORCH_MODULE(VanillaSelfAttention);

/// ca_block: attention(q = norm(x, emb), k = v = xf_norm(xf, emb)) with add_zero_attn.
class VanillaCrossAttentionImpl : public torch::nn::Module {
 public:
  explicit VanillaCrossAttentionImpl(const BlockOptions& o);
  /// x, xf (N, T, D) (xf = the other person), emb (B, E), key_padding_mask (N, T) -> (N, T, D).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& xf, const torch::Tensor& emb,
                        const torch::Tensor& key_padding_mask);
  AdaLN norm{nullptr}, xf_norm{nullptr};
  lf::text::MultiheadAttention attention{nullptr};
};
TORCH_MODULE(VanillaCrossAttention);

/// ffn: linear2(dropout(GELU_exact(linear1(norm(x, emb))))).
class FFNImpl : public torch::nn::Module {
 public:
  explicit FFNImpl(const BlockOptions& o);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& emb);  // (N, T, D), (B, E) -> (N, T, D)
  AdaLN norm{nullptr};
  torch::nn::Linear linear1{nullptr}, linear2{nullptr};
  torch::nn::Dropout dropout{nullptr};
};
TORCH_MODULE(FFN);

/// TransformerBlock: h1 = x + sa(x); h2 = h1 + ca(h1, other); out = h2 + ffn(h2).
class TransformerBlockImpl : public torch::nn::Module {
 public:
  explicit TransformerBlockImpl(const BlockOptions& o);
  /// x, other (N, T, D), emb (B, E), key_padding_mask (N, T) or undefined -> (N, T, D).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& other, const torch::Tensor& emb,
                        const torch::Tensor& key_padding_mask);
  VanillaSelfAttention sa_block{nullptr};
  VanillaCrossAttention ca_block{nullptr};
  FFN ffn{nullptr};
};
TORCH_MODULE(TransformerBlock);

}  // namespace lf::model
