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

#include <array>
#include <cstdint>
#include <utility>

#include "lf/text/clip_text.h"

namespace lf::model {

constexpr double kAdaLNEps = 1e-6;

/// Sets every parameter of m to 0 (upstream zero_module: AdaLN linears, ffn.linear2, out.linear).
void zero_parameters(torch::nn::Module& m);

/// AdaLN's normalisation: LayerNorm with no affine, eps 1e-6, over the last dim (fp32 stays fp32).
torch::Tensor adaln_normalise(const torch::Tensor& h);

/// AdaLN: LayerNorm(no affine, eps 1e-6)(h) * (1 + scale) + shift, [scale | shift] =
/// emb_layers(emb) = Linear(SiLU(emb)) (registered as Sequential: emb_layers.1 = the Linear).
class AdaLNImpl : public torch::nn::Module {
 public:
  AdaLNImpl(int64_t latent_dim, int64_t embed_dim);
  /// h (k*B, T, D), emb (B, E) -> (k*B, T, D).
  torch::Tensor forward(const torch::Tensor& h, const torch::Tensor& emb);
  /// The modulation of an already normalised state: normed = adaln_normalise(h) (k*B, T, D), emb
  /// (B, E) -> (k*B, T, D) in `dtype`; with swap_persons (k = 2) row block p of the result is the
  /// modulated block 1 - p, i.e. forward() of the persons swapped. Outside autograd the result is
  /// written by the multiply-add itself (no copy for the swap; on CUDA no cast pass either: the fp32
  /// math is rounded to `dtype` on store); the values are those of forward() + .to(dtype), bit for bit.
  torch::Tensor modulate(const torch::Tensor& normed, const torch::Tensor& emb, c10::ScalarType dtype,
                         bool swap_persons = false);
  int64_t latent_dim;
  torch::nn::Sequential emb_layers{nullptr};
  /// emb_layers.1, the same module (registered there only): [scale | shift] = emb_linear(SiLU(emb)).
  torch::nn::Linear emb_linear{nullptr};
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
  /// The persons-stacked form the denoiser uses: h (2B, T, D) = [a; b] attends to xf = the block
  /// input with its persons swapped, given as normed_input = adaln_normalise(block input) (the
  /// self-attention's AdaLN normalises the same tensor); the swap is written by xf_norm's
  /// modulation, and the result stays in the attention's dtype (bf16 in inference fast mode).
  torch::Tensor forward_pair(const torch::Tensor& h, const torch::Tensor& normed_input, const torch::Tensor& emb,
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
  /// forward() in linear2's dtype (no cast back), the AdaLN written in linear1's.
  torch::Tensor forward_projected(const torch::Tensor& x, const torch::Tensor& emb);
  /// The layers after the AdaLN: xn = norm(x, emb) in linear1's dtype -> (N, T, D) in linear2's.
  /// tanh_gelu (lf's kernels): linear1 and GELU's tanh form as one product (fused_ops.h).
  torch::Tensor forward_modulated(const torch::Tensor& xn, bool tanh_gelu = false);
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
  /// forward(x, other = x's persons swapped) for the denoiser's stacked pair x (2B, T, D) = [a; b],
  /// equal to it bit for bit, with less memory traffic: no copy of the swapped state, one LayerNorm
  /// of x for the self-attention's AdaLN and the cross-attention's xf_norm, the AdaLNs written
  /// straight in the attention / feed-forward dtype and the branches added to the residual without a
  /// cast pass (docs/benchmarks.md).
  torch::Tensor forward_pair(const torch::Tensor& x, const torch::Tensor& emb, const torch::Tensor& key_padding_mask);
  /// Inference fast mode on CUDA (inference.kernels: auto, set by apply_inference): forward_pair
  /// runs its three AdaLNs through lf's fused kernel (lf/kernels/fused_ops.h) where it applies: one
  /// pass for the block input's two modulations, one each for the residual add + AdaLN after the
  /// two attentions; the feed-forward's first product and GELU (tanh form) in one cuBLASLt call.
  /// Not bit for bit (a two-pass LayerNorm in registers, GELU's tanh form): within bf16's rounding.
  bool lf_kernels = false;
  VanillaSelfAttention sa_block{nullptr};
  VanillaCrossAttention ca_block{nullptr};
  FFN ffn{nullptr};

  /// The fused path's four AdaLNs, in its order: sa_block.norm, ca_block.xf_norm, ca_block.norm, ffn.norm.
  static constexpr size_t kPairAdaLNs = 4;
  using PairModulations = std::array<torch::Tensor, kPairAdaLNs>;
  std::array<AdaLNImpl*, kPairAdaLNs> pair_adalns() const;
  /// Whether forward_pair takes the fused path for x (2B, T, D): lf_kernels set, lf's kernel built
  /// for x's shape and device, no autograd, every attention and feed-forward layer in bf16.
  bool fused_pair_applies(const torch::Tensor& x) const;
  /// Each AdaLN's [scale | shift] (B, 2D) fp32 for forward_pair_fused: SiLU(emb) once, one product each.
  PairModulations pair_modulations(const torch::Tensor& emb);
  /// The fused path in pieces, for a stack of blocks (InterDenoiser::forward_blocks): the block's
  /// input is x (2B, T, D) fp32 plus `pending` (bf16, the previous block's feed-forward branch, added
  /// here by the first AdaLN pass) or x alone (pending undefined); mods as pair_modulations (or
  /// views of one stacked product: unit column stride, one row stride). Returns {h2 (2B, T, D) fp32,
  /// the feed-forward branch (2B, T, D) bf16}: the block's output is their sum, left to the caller.
  std::pair<torch::Tensor, torch::Tensor> forward_pair_fused(const torch::Tensor& x, const torch::Tensor& pending,
                                                             const PairModulations& mods,
                                                             const torch::Tensor& key_padding_mask);
};
TORCH_MODULE(TransformerBlock);

}  // namespace lf::model
