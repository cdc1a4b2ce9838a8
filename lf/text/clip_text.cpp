#include "lf/text/clip_text.h"

#include <cmath>
#include <limits>

#include "lf/core/error.h"
#include "lf/kernels/fused_ops.h"

namespace lf::text {

// ---- MultiheadAttention ------------------------------------------------------------------------

MultiheadAttentionImpl::MultiheadAttentionImpl(const MultiheadAttentionOptions& o) : options(o) {
  const int64_t E = o.embed_dim();
  LF_CHECK(E > 0 && o.num_heads() > 0 && E % o.num_heads() == 0,
           "MultiheadAttention: embed_dim {} must be a positive multiple of num_heads {}", E, o.num_heads());
  LF_CHECK(o.dropout() >= 0 && o.dropout() < 1, "MultiheadAttention: dropout {} must be in [0, 1)", o.dropout());
  in_proj_weight = register_parameter("in_proj_weight", torch::empty({3 * E, E}));
  in_proj_bias = register_parameter("in_proj_bias", torch::empty({3 * E}));
  out_proj = register_module("out_proj", torch::nn::Linear(E, E));
  reset_parameters();
}

void MultiheadAttentionImpl::reset_parameters() {
  torch::NoGradGuard no_grad;
  torch::nn::init::xavier_uniform_(in_proj_weight);
  in_proj_bias.zero_();
  out_proj->bias.zero_();
}

torch::Tensor MultiheadAttentionImpl::forward(const torch::Tensor& query, const torch::Tensor& kv,
                                              const torch::Tensor& key_padding_mask,
                                              const torch::Tensor& attn_mask) {
  return forward_projected(query, kv, key_padding_mask, attn_mask).to(query.scalar_type());
}

torch::Tensor MultiheadAttentionImpl::forward_projected(const torch::Tensor& query, const torch::Tensor& kv,
                                                        const torch::Tensor& key_padding_mask,
                                                        const torch::Tensor& attn_mask) {
  const int64_t E = options.embed_dim(), H = options.num_heads(), hd = E / H;
  LF_CHECK_SHAPE(query, {-1, -1, E}, "MultiheadAttention query");
  LF_CHECK_SHAPE(kv, {query.size(0), -1, E}, "MultiheadAttention key/value");
  const int64_t B = query.size(0), Tq = query.size(1), Tk = kv.size(1);

  torch::Tensor q, k, v;  // each (B, T, E), in the projection weights' dtype
  const auto wt = in_proj_weight.scalar_type();
  if (query.is_same(kv)) {
    auto qkv = torch::linear(query.to(wt), in_proj_weight, in_proj_bias).chunk(3, -1);  // 3 x (B, Tq, E)
    q = qkv[0], k = qkv[1], v = qkv[2];
  } else {
    q = torch::linear(query.to(wt), in_proj_weight.narrow(0, 0, E), in_proj_bias.narrow(0, 0, E));
    auto kvp = torch::linear(kv.to(wt), in_proj_weight.narrow(0, E, 2 * E), in_proj_bias.narrow(0, E, 2 * E)).chunk(2, -1);
    k = kvp[0], v = kvp[1];
  }
  // Heads: (B, H, T, hd); q scaled before the product, as torch.nn.functional.multi_head_attention_forward.
  q = q.view({B, Tq, H, hd}).transpose(1, 2);
  k = k.view({B, Tk, H, hd}).transpose(1, 2);
  v = v.view({B, Tk, H, hd}).transpose(1, 2);
  if (options.lse_zero_slot() && options.fused() && options.add_zero_attn() && !key_padding_mask.defined() &&
      !attn_mask.defined() && q.is_cuda() && !torch::GradMode::is_enabled()) {
    auto merged = zero_slot_attention(q, k, v, 1.0 / std::sqrt(static_cast<double>(hd)));  // (B, Tq, E)
    if (merged.defined()) return lf::kernels::fast_linear(out_proj, merged.to(out_proj->weight.scalar_type()));
  }
  int64_t keys = Tk;
  torch::Tensor kpm = key_padding_mask, mask = attn_mask;
  if (options.add_zero_attn()) {
    // One all-zero key and value after the projections: score 0, contributes exp(0) to the sum.
    auto zero = torch::zeros({B, H, 1, hd}, k.options());
    k = torch::cat({k, zero}, 2);  // (B, H, Tk+1, hd)
    v = torch::cat({v, zero}, 2);
    keys += 1;
    if (kpm.defined()) kpm = torch::cat({kpm, torch::zeros({B, 1}, kpm.options())}, 1);  // (B, Tk+1)
    if (mask.defined()) mask = torch::constant_pad_nd(mask, {0, 1}, 0);                // (Tq, Tk+1)
  }
  if (mask.defined()) LF_CHECK_SHAPE(mask, {Tq, keys}, "MultiheadAttention attn_mask");
  if (kpm.defined()) {
    LF_CHECK_SHAPE(kpm, {B, keys}, "MultiheadAttention key_padding_mask");
    LF_CHECK(kpm.scalar_type() == torch::kBool, "MultiheadAttention key_padding_mask must be bool (true = ignore)");
  }
  torch::Tensor out;  // (B, H, Tq, hd)
#if LF_HAVE_SDPA
  if (options.fused() && !(options.dropout() > 0 && is_training())) {
    // One additive mask (B or 1, 1, Tq or 1, keys) in the activations' dtype: -inf where ignored.
    torch::Tensor add;
    if (mask.defined()) add = mask.to(q.scalar_type()).view({1, 1, Tq, keys});
    if (kpm.defined()) {
      auto pad = torch::zeros({B, 1, 1, keys}, q.options())
                     .masked_fill(kpm.view({B, 1, 1, keys}), -std::numeric_limits<float>::infinity());
      add = add.defined() ? add + pad : pad;
    }
    const c10::optional<at::Tensor> add_opt = add.defined() ? c10::optional<at::Tensor>(add) : c10::nullopt;
    out = at::scaled_dot_product_attention(q, k, v, add_opt, 0.0, false, 1.0 / std::sqrt(static_cast<double>(hd)));
  }
#endif
  if (!out.defined()) {
    auto scores = torch::matmul(q / std::sqrt(static_cast<double>(hd)), k.transpose(-2, -1));  // (B, H, Tq, keys)
    if (mask.defined()) scores = scores + mask;
    if (kpm.defined()) scores = scores.masked_fill(kpm.view({B, 1, 1, keys}), -std::numeric_limits<float>::infinity());
    auto probs = torch::softmax(scores, -1);
    if (options.dropout() > 0 && is_training()) probs = torch::dropout(probs, options.dropout(), true);
    out = torch::matmul(probs, v);
  }
  auto merged = out.transpose(1, 2).reshape({B, Tq, E}).to(out_proj->weight.scalar_type());  // (B, Tq, E)
  return lf::kernels::fast_linear(out_proj, merged);  // (B, Tq, E), weights' dtype
}

torch::Tensor zero_slot_attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v, double scale,
                                  SdpBackend backend) {
#if LF_HAVE_SDPA_LSE
  if (!q.is_cuda() || (q.scalar_type() != torch::kBFloat16 && q.scalar_type() != torch::kHalf)) return {};
  if (backend == SdpBackend::kChoice)
    backend = static_cast<SdpBackend>(at::_fused_sdp_choice(q, k, v, c10::nullopt, 0.0, false, scale, false));
  torch::Tensor o, lse;  // (B, H, Tq, hd), (B, H, Tq[, 1]) fp32
  if (backend == SdpBackend::kCudnn) {
    auto r = at::_scaled_dot_product_cudnn_attention(q, k, v, c10::nullopt, /*compute_log_sumexp=*/true, 0.0, false,
                                                     false, scale);
    o = std::get<0>(r), lse = std::get<1>(r);
  } else if (backend == SdpBackend::kFlash) {
    auto r = at::_scaled_dot_product_flash_attention(q, k, v, 0.0, false, false, scale);
    o = std::get<0>(r), lse = std::get<1>(r);
  } else {
    return {};
  }
  return lf::kernels::zero_slot_scale(o, lse);  // (B, Tq, H * hd)
#else
  (void)q, (void)k, (void)v, (void)scale, (void)backend;
  return {};
#endif
}

// ---- CLIP text transformer -----------------------------------------------------------------------

torch::Tensor quick_gelu(const torch::Tensor& x) { return x * torch::sigmoid(kQuickGeluAlpha * x); }

torch::Tensor causal_mask(int64_t length, const torch::TensorOptions& options) {
  return torch::full({length, length}, -std::numeric_limits<float>::infinity(), options).triu(1);  // (L, L)
}

ClipMlpImpl::ClipMlpImpl(int64_t width, int64_t hidden) {
  c_fc = register_module("c_fc", torch::nn::Linear(width, hidden));
  c_proj = register_module("c_proj", torch::nn::Linear(hidden, width));
}

torch::Tensor ClipMlpImpl::forward(const torch::Tensor& x) { return c_proj(quick_gelu(c_fc(x))); }

namespace {
torch::nn::LayerNorm clip_layer_norm(int64_t width) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({width}).eps(kClipLayerNormEps));
}
}  // namespace

ResidualAttentionBlockImpl::ResidualAttentionBlockImpl(int64_t width, int64_t heads, int64_t mlp_hidden) {
  attn = register_module("attn", MultiheadAttention(MultiheadAttentionOptions(width, heads)));
  ln_1 = register_module("ln_1", clip_layer_norm(width));
  mlp = register_module("mlp", ClipMlp(width, mlp_hidden));
  ln_2 = register_module("ln_2", clip_layer_norm(width));
}

torch::Tensor ResidualAttentionBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& attn_mask) {
  auto h = ln_1(x);                           // (B, L, W)
  auto y = x + attn(h, h, torch::Tensor(), attn_mask);     // pre-norm causal self-attention
  return y + mlp(ln_2(y));                    // (B, L, W)
}

ClipTransformerImpl::ClipTransformerImpl(const ClipTextOptions& o) : options(o) {
  LF_CHECK(o.layers() >= 0 && o.width() > 0 && o.heads() > 0 && o.width() % o.heads() == 0,
           "ClipTransformer: width {} must be a multiple of heads {} (layers {})", o.width(), o.heads(), o.layers());
  resblocks = register_module("resblocks", torch::nn::ModuleList());
  for (int64_t i = 0; i < o.layers(); ++i)
    resblocks->push_back(ResidualAttentionBlock(o.width(), o.heads(), o.mlp_ratio() * o.width()));
}

torch::Tensor ClipTransformerImpl::forward(const torch::Tensor& x) {
  LF_CHECK_SHAPE(x, {-1, -1, options.width()}, "ClipTransformer input");
  const auto mask = causal_mask(x.size(1), x.options());  // (L, L)
  torch::Tensor h = x;
  for (const auto& block : *resblocks) h = block->as<ResidualAttentionBlockImpl>()->forward(h, mask);
  return h;  // (B, L, W)
}

}  // namespace lf::text
