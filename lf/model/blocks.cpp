#include "lf/model/blocks.h"

#include "lf/core/error.h"
#include "lf/kernels/fused_ops.h"

namespace lf::model {

using lf::kernels::fused_adaln;
using lf::kernels::fused_adaln_applies;
using lf::kernels::Modulation;

void zero_parameters(torch::nn::Module& m) {
  torch::NoGradGuard no_grad;
  for (auto& p : m.parameters()) p.zero_();
}

AdaLNImpl::AdaLNImpl(int64_t latent, int64_t embed_dim) : latent_dim(latent) {
  emb_linear = torch::nn::Linear(embed_dim, 2 * latent);
  emb_layers = register_module("emb_layers", torch::nn::Sequential(torch::nn::SiLU(), emb_linear));
  zero_parameters(*emb_layers);  // zero_module() as upstream: the block starts as identity
}

torch::Tensor adaln_normalise(const torch::Tensor& h) {
  return torch::layer_norm(h, {h.size(-1)}, {}, {}, kAdaLNEps);  // (..., D)
}

torch::Tensor AdaLNImpl::forward(const torch::Tensor& h, const torch::Tensor& emb) {
  LF_CHECK_SHAPE(h, {-1, -1, latent_dim}, "AdaLN input");
  return modulate(adaln_normalise(h), emb, h.scalar_type());
}

torch::Tensor AdaLNImpl::modulate(const torch::Tensor& normed, const torch::Tensor& emb, c10::ScalarType dtype,
                                  bool swap_persons) {
  const int64_t B = emb.size(0), N = normed.size(0), T = normed.size(1), D = latent_dim;
  LF_CHECK_SHAPE(normed, {-1, -1, D}, "AdaLN input");
  LF_INTERNAL_ASSERT(N % B == 0, "AdaLN: {} state rows are not a multiple of {} embedding rows", N, B);
  const int64_t k = N / B;
  LF_INTERNAL_ASSERT(!swap_persons || k == 2, "AdaLN: swapping persons needs 2 person blocks, got {}", k);
  auto ss = emb_layers->forward(emb).chunk(2, -1);  // scale, shift: (B, D) each
  auto scale = (1 + ss[0]).view({1, B, 1, D});
  auto shift = ss[1].view({1, B, 1, D});
  auto n4 = normed.view({k, B, T, D});              // (k, B, T, D)
  // out= has no autograd, and libtorch's CPU kernels cannot store fp32 math into a bf16 output
  // (an internal assert in 1.13): plain ops + a cast there.
  const bool store_cast = dtype == normed.scalar_type() || normed.is_cuda();
  if (torch::GradMode::is_enabled() || !store_cast) {
    auto src = swap_persons ? torch::cat({n4.narrow(0, 1, 1), n4.narrow(0, 0, 1)}, 0) : n4;
    return torch::addcmul(shift, src, scale).to(dtype).view({N, T, D});
  }
  // The multiply-add computes in fp32 and rounds once on store: the values of addcmul + .to(dtype).
  auto out = torch::empty({k, B, T, D}, normed.options().dtype(dtype));
  if (!swap_persons) {
    torch::addcmul_out(out, shift, n4, scale);
  } else {
    for (int64_t p = 0; p < k; ++p) {
      auto dst = out.select(0, p);  // (B, T, D)
      torch::addcmul_out(dst, shift.select(0, 0), n4.select(0, k - 1 - p), scale.select(0, 0));
    }
  }
  return out.view({N, T, D});
}

namespace {
lf::text::MultiheadAttention zero_attn_mha(const BlockOptions& o) {
  return lf::text::MultiheadAttention(
      lf::text::MultiheadAttentionOptions(o.latent_dim(), o.num_heads()).dropout(o.dropout()).add_zero_attn(true));
}
int64_t embed_dim_of(const BlockOptions& o) { return o.embed_dim() > 0 ? o.embed_dim() : o.latent_dim(); }
}  // namespace

VanillaSelfAttentionImpl::VanillaSelfAttentionImpl(const BlockOptions& o) {
  norm = register_module("norm", AdaLN(o.latent_dim(), embed_dim_of(o)));
  attention = register_module("attention", zero_attn_mha(o));
}

torch::Tensor VanillaSelfAttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& emb,
                                                const torch::Tensor& key_padding_mask) {
  auto xn = norm(x, emb);  // (N, T, D)
  return attention(xn, xn, key_padding_mask);
}

VanillaCrossAttentionImpl::VanillaCrossAttentionImpl(const BlockOptions& o) {
  norm = register_module("norm", AdaLN(o.latent_dim(), embed_dim_of(o)));
  xf_norm = register_module("xf_norm", AdaLN(o.latent_dim(), embed_dim_of(o)));
  attention = register_module("attention", zero_attn_mha(o));
}

torch::Tensor VanillaCrossAttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& xf,
                                                 const torch::Tensor& emb, const torch::Tensor& key_padding_mask) {
  return attention(norm(x, emb), xf_norm(xf, emb), key_padding_mask);  // (N, T, D)
}

torch::Tensor VanillaCrossAttentionImpl::forward_pair(const torch::Tensor& h, const torch::Tensor& normed_input,
                                                      const torch::Tensor& emb, const torch::Tensor& key_padding_mask) {
  const auto dtype = attention->in_proj_weight.scalar_type();
  auto q = norm->modulate(adaln_normalise(h), emb, dtype);                     // (2B, T, D): [a; b]
  auto kv = xf_norm->modulate(normed_input, emb, dtype, /*swap_persons=*/true);  // (2B, T, D): [b; a]
  return attention->forward_projected(q, kv, key_padding_mask);               // (2B, T, D), dtype
}

FFNImpl::FFNImpl(const BlockOptions& o) {
  norm = register_module("norm", AdaLN(o.latent_dim(), embed_dim_of(o)));
  linear1 = register_module("linear1", torch::nn::Linear(o.latent_dim(), o.ff_size()));
  dropout = register_module("dropout", torch::nn::Dropout(o.dropout()));
  linear2 = register_module("linear2", torch::nn::Linear(o.ff_size(), o.latent_dim()));
  zero_parameters(*linear2);
}

torch::Tensor FFNImpl::forward(const torch::Tensor& x, const torch::Tensor& emb) {
  // In linear1's dtype (bf16 in inference fast mode) up to linear2's output, which returns to x's.
  auto hidden = torch::gelu(lf::kernels::fast_linear(linear1, norm(x, emb).to(linear1->weight.scalar_type())));  // (N, T, ff), exact erf GELU
  if (is_training()) hidden = dropout(hidden);
  return lf::kernels::fast_linear(linear2, hidden.to(linear2->weight.scalar_type())).to(x.scalar_type());
}

torch::Tensor FFNImpl::forward_projected(const torch::Tensor& x, const torch::Tensor& emb) {
  return forward_modulated(norm->modulate(adaln_normalise(x), emb, linear1->weight.scalar_type()));
}

torch::Tensor FFNImpl::forward_modulated(const torch::Tensor& xn, bool tanh_gelu) {
  auto hidden = tanh_gelu && !is_training() ? lf::kernels::linear_gelu_tanh(linear1, xn)  // (N, T, ff)
                                            : torch::gelu(lf::kernels::fast_linear(linear1, xn));
  if (is_training()) hidden = dropout(hidden);
  return lf::kernels::fast_linear(linear2, hidden.to(linear2->weight.scalar_type()));  // (N, T, D), linear2's dtype
}

TransformerBlockImpl::TransformerBlockImpl(const BlockOptions& o) {
  sa_block = register_module("sa_block", VanillaSelfAttention(o));
  ca_block = register_module("ca_block", VanillaCrossAttention(o));
  ffn = register_module("ffn", FFN(o));
}

torch::Tensor TransformerBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& other,
                                            const torch::Tensor& emb, const torch::Tensor& key_padding_mask) {
  auto h1 = x + sa_block(x, emb, key_padding_mask);                // (N, T, D)
  auto h2 = h1 + ca_block(h1, other, emb, key_padding_mask);
  return h2 + ffn(h2, emb);
}

torch::Tensor TransformerBlockImpl::forward_pair(const torch::Tensor& x, const torch::Tensor& emb,
                                                 const torch::Tensor& key_padding_mask) {
  LF_INTERNAL_ASSERT(x.size(0) == 2 * emb.size(0), "TransformerBlock::forward_pair: {} rows for {} samples",
                     x.size(0), emb.size(0));
  if (fused_pair_applies(x)) {
    auto [h2, branch] = forward_pair_fused(x, {}, pair_modulations(emb), key_padding_mask);
    return lf::kernels::residual_add(h2, branch);  // (2B, T, D) fp32
  }
  // x is normalised once: the self-attention's AdaLN and the cross-attention's xf_norm (the other
  // person's block input) both start from it. Each branch comes back in its layers' dtype; adding it
  // to the fp32 residual upcasts it exactly.
  auto& sa = *sa_block;
  auto normed = adaln_normalise(x);                                                // (2B, T, D)
  auto xn = sa.norm->modulate(normed, emb, sa.attention->in_proj_weight.scalar_type());
  auto h1 = x + sa.attention->forward_projected(xn, xn, key_padding_mask);        // (2B, T, D)
  auto h2 = h1 + ca_block->forward_pair(h1, normed, emb, key_padding_mask);
  return h2 + ffn->forward_projected(h2, emb);
}

std::array<AdaLNImpl*, TransformerBlockImpl::kPairAdaLNs> TransformerBlockImpl::pair_adalns() const {
  return {sa_block->norm.ptr().get(), ca_block->xf_norm.ptr().get(), ca_block->norm.ptr().get(), ffn->norm.ptr().get()};
}

bool TransformerBlockImpl::fused_pair_applies(const torch::Tensor& x) const {
  const auto bf16 = torch::kBFloat16;
  return lf_kernels && fused_adaln_applies(x, /*swapped_second=*/true) &&
         sa_block->attention->in_proj_weight.scalar_type() == bf16 &&
         sa_block->attention->out_proj->weight.scalar_type() == bf16 &&
         ca_block->attention->in_proj_weight.scalar_type() == bf16 &&
         ca_block->attention->out_proj->weight.scalar_type() == bf16 && ffn->linear1->weight.scalar_type() == bf16 &&
         ffn->linear2->weight.scalar_type() == bf16;
}

TransformerBlockImpl::PairModulations TransformerBlockImpl::pair_modulations(const torch::Tensor& emb) {
  const auto silu_emb = torch::silu(emb);  // (B, E): the input of all four AdaLN linears
  PairModulations out;
  const auto adalns = pair_adalns();
  for (size_t j = 0; j < kPairAdaLNs; ++j) {
    const auto& lin = adalns[j]->emb_linear;
    out[j] = torch::addmm(lin->bias, silu_emb, lin->weight.t());  // (B, 2D): [scale | shift]
  }
  return out;
}

std::pair<torch::Tensor, torch::Tensor> TransformerBlockImpl::forward_pair_fused(const torch::Tensor& x,
                                                                                 const torch::Tensor& pending,
                                                                                 const PairModulations& mods,
                                                                                 const torch::Tensor& key_padding_mask) {
  auto& sa = *sa_block;
  auto& ca = *ca_block;
  const int64_t D = x.size(2);
  const auto bf16 = x.options().dtype(torch::kBFloat16);
  auto modulation = [&](const torch::Tensor& ss) {  // ss (B, 2D): scale, shift as views of it
    return Modulation{ss.narrow(1, 0, D), ss.narrow(1, D, D), torch::empty(x.sizes(), bf16)};
  };
  // h0 = x (+ pending) -> sa's AdaLN (xn) and xf_norm's, persons swapped (xf): (2B, T, D) bf16 each.
  const auto xn = modulation(mods[0]), xf = modulation(mods[1]);
  auto h0 = x;
  if (pending.defined()) {
    h0 = torch::empty_like(x);
    fused_adaln(x, pending, h0, xn, xf, kAdaLNEps);
  } else {
    fused_adaln(x, {}, {}, xn, xf, kAdaLNEps);
  }
  auto o1 = sa.attention->forward_projected(xn.out, xn.out, key_padding_mask);  // (2B, T, D) bf16
  // h1 = h0 + o1 (fp32) and ca's AdaLN of it (q).
  auto h1 = torch::empty_like(x);
  const auto q = modulation(mods[2]);
  fused_adaln(h0, o1, h1, q, {}, kAdaLNEps);
  auto o2 = ca.attention->forward_projected(q.out, xf.out, key_padding_mask);   // (2B, T, D) bf16
  auto h2 = torch::empty_like(x);
  const auto f = modulation(mods[3]);
  fused_adaln(h1, o2, h2, f, {}, kAdaLNEps);
  return {h2, ffn->forward_modulated(f.out, /*tanh_gelu=*/true)};  // (2B, T, D) fp32, (2B, T, D) bf16
}

}  // namespace lf::model
