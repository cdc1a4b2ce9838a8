// lf/text/clip_text.h — the CLIP text tower as InterGen embeds it (openai/CLIP clip/model.py,
// text side only) and the multi-head attention every lf transformer uses.
//
// State-dict names are those inside InterGen's checkpoint, so tensors map by name:
//   clip_transformer.resblocks.N.attn.{in_proj_weight, in_proj_bias, out_proj.weight, out_proj.bias}
//   clip_transformer.resblocks.N.{ln_1, ln_2}.{weight, bias}
//   clip_transformer.resblocks.N.mlp.{c_fc, c_proj}.{weight, bias}
// Blocks are pre-norm, with QuickGELU (x * sigmoid(1.702 x)), LayerNorm eps 1e-5 and an additive
// causal mask that is rebuilt on every call (it is not a state tensor). fp32 by default (a bf16
// copy runs in bf16: lf/model/inference.h) and device-agnostic (the mask follows the input's device).
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include <torch/version.h>

/// libtorch >= 2.1 has at::scaled_dot_product_attention with an explicit scale (fused kernels).
#if TORCH_VERSION_MAJOR > 2 || (TORCH_VERSION_MAJOR == 2 && TORCH_VERSION_MINOR >= 1)
#define LF_HAVE_SDPA 1
#else
#define LF_HAVE_SDPA 0
#endif
/// libtorch >= 2.5: the fused kernels' private ops that return the log-sum-exp (flash, cuDNN) and
/// the dispatcher's backend choice with the signature used here.
#if TORCH_VERSION_MAJOR > 2 || (TORCH_VERSION_MAJOR == 2 && TORCH_VERSION_MINOR >= 5)
#define LF_HAVE_SDPA_LSE 1
#else
#define LF_HAVE_SDPA_LSE 0
#endif

namespace lf::text {

constexpr double kClipLayerNormEps = 1e-5;
constexpr double kQuickGeluAlpha = 1.702;

// ---- MultiheadAttention ------------------------------------------------------------------------

/// Same semantics as torch.nn.MultiheadAttention(embed_dim, num_heads, dropout, add_zero_attn,
/// batch_first=True, no bias_k/bias_v, kdim == vdim == embed_dim), with the packed parameters
/// `in_proj_weight` (3E, E) [q; k; v], `in_proj_bias` (3E) and `out_proj` Linear(E, E).
struct MultiheadAttentionOptions {
  MultiheadAttentionOptions(int64_t embed_dim, int64_t num_heads) : embed_dim_(embed_dim), num_heads_(num_heads) {}
  TORCH_ARG(int64_t, embed_dim);
  TORCH_ARG(int64_t, num_heads);
  TORCH_ARG(double, dropout) = 0.0;       ///< on the attention probabilities, training only
  TORCH_ARG(bool, add_zero_attn) = false; ///< append an all-zero key/value after the projections
  /// Inference: one fused scaled_dot_product_attention call instead of matmul -> softmax -> matmul
  /// (libtorch >= 2.1; same semantics, zero slot included; ignored where unavailable or in training).
  TORCH_ARG(bool, fused) = false;
  /// Inference on CUDA with fused, add_zero_attn, bf16/fp16 activations, no masks and no autograd
  /// (libtorch >= 2.5): one fused attention call over the real keys (the backend libtorch would
  /// choose, flash or cuDNN), then out * sigmoid(logsumexp), which is the softmax with the zero
  /// key/value slot (exp(0) in the denominator, 0 in the numerator), instead of copying K and V
  /// with the slot appended (inference.kernels: auto; zero_slot_attention below).
  TORCH_ARG(bool, lse_zero_slot) = false;
};

/// Whether this libtorch has the fused attention call (MultiheadAttentionOptions::fused).
constexpr bool fused_attention_available() { return LF_HAVE_SDPA != 0; }

/// Fused-attention backends, numbered as libtorch's sdp::SDPBackend (at::_fused_sdp_choice).
enum class SdpBackend : int64_t { kChoice = -2, kMath = 0, kFlash = 1, kEfficient = 2, kCudnn = 3 };

/// softmax(q k^T * scale) over [the real keys, one key/value of zeros] times [v, 0], heads merged:
/// q, k, v (B, H, T, hd) bf16/fp16 on CUDA -> (B, Tq, H * hd), from one flash or cuDNN call that
/// returns the log-sum-exp (then * sigmoid(lse), lf::kernels::zero_slot_scale). `backend` kChoice
/// takes libtorch's choice for these inputs. Undefined where that backend cannot run here
/// (another choice, or libtorch < 2.5): the caller then appends the slot itself.
torch::Tensor zero_slot_attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v, double scale,
                                  SdpBackend backend = SdpBackend::kChoice);

class MultiheadAttentionImpl : public torch::nn::Module {
 public:
  explicit MultiheadAttentionImpl(const MultiheadAttentionOptions& options);

  /// query (B, Tq, E); kv (B, Tk, E) (pass the same tensor for self-attention: one packed matmul);
  /// key_padding_mask (B, Tk) bool, true = ignore, or undefined; attn_mask (Tq, Tk) additive float,
  /// or undefined. Returns (B, Tq, E) in the query's dtype. With bf16 projection weights (inference
  /// fast mode) the projections and the attention run in bf16, the result is cast back.
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& kv,
                        const torch::Tensor& key_padding_mask = {}, const torch::Tensor& attn_mask = {});
  /// forward() without the final cast: (B, Tq, E) in the projection weights' dtype, for a caller that
  /// adds it to an fp32 residual (type promotion upcasts it exactly, with no separate cast pass).
  torch::Tensor forward_projected(const torch::Tensor& query, const torch::Tensor& kv,
                                  const torch::Tensor& key_padding_mask = {}, const torch::Tensor& attn_mask = {});

  void reset_parameters();

  MultiheadAttentionOptions options;
  torch::Tensor in_proj_weight;  // (3E, E)
  torch::Tensor in_proj_bias;    // (3E)
  torch::nn::Linear out_proj{nullptr};
};
TORCH_MODULE(MultiheadAttention);

// ---- CLIP text transformer -----------------------------------------------------------------------

struct ClipTextOptions {
  ClipTextOptions(int64_t width, int64_t layers, int64_t heads) : width_(width), layers_(layers), heads_(heads) {}
  TORCH_ARG(int64_t, width);
  TORCH_ARG(int64_t, layers);
  TORCH_ARG(int64_t, heads);
  TORCH_ARG(int64_t, mlp_ratio) = 4;  ///< c_fc width = mlp_ratio * width
};

/// `mlp`: c_fc -> QuickGELU -> c_proj.
class ClipMlpImpl : public torch::nn::Module {
 public:
  ClipMlpImpl(int64_t width, int64_t hidden);
  torch::Tensor forward(const torch::Tensor& x);  // (B, L, W) -> (B, L, W)
  torch::nn::Linear c_fc{nullptr}, c_proj{nullptr};
};
TORCH_MODULE(ClipMlp);

/// CLIP ResidualAttentionBlock: x + attn(ln_1(x), causal); x + mlp(ln_2(x)).
class ResidualAttentionBlockImpl : public torch::nn::Module {
 public:
  ResidualAttentionBlockImpl(int64_t width, int64_t heads, int64_t mlp_hidden);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& attn_mask);  // (B, L, W), (L, L)
  MultiheadAttention attn{nullptr};
  torch::nn::LayerNorm ln_1{nullptr};
  ClipMlp mlp{nullptr};
  torch::nn::LayerNorm ln_2{nullptr};
};
TORCH_MODULE(ResidualAttentionBlock);

/// CLIP `Transformer` (registered as `clip_transformer` by InterGen): `resblocks.N`.
class ClipTransformerImpl : public torch::nn::Module {
 public:
  explicit ClipTransformerImpl(const ClipTextOptions& options);
  /// x (B, L, W) -> (B, L, W), causal self-attention over L positions.
  torch::Tensor forward(const torch::Tensor& x);
  ClipTextOptions options;
  torch::nn::ModuleList resblocks;
};
TORCH_MODULE(ClipTransformer);

/// Additive causal mask (L, L): -inf above the diagonal, 0 elsewhere (CLIP build_attention_mask).
torch::Tensor causal_mask(int64_t length, const torch::TensorOptions& options);

/// QuickGELU: x * sigmoid(1.702 x).
torch::Tensor quick_gelu(const torch::Tensor& x);

}  // namespace lf::text
