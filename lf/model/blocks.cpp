#include "lf/model/blocks.h"

#include "lf/core/error.h"

namespace lf::model {

void zero_parameters(torch::nn::Module& m) {
  torch::NoGradGuard no_grad;
  for (auto& p : m.parameters()) p.zero_();
}

AdaLNImpl::AdaLNImpl(int64_t latent, int64_t embed_dim) : latent_dim(latent) {
  emb_layers = register_module(
      "emb_layers", torch::nn::Sequential(torch::nn::SiLU(), torch::nn::Linear(embed_dim, 2 * latent)));
  zero_parameters(*emb_layers);  // zero_module() as upstream: the block starts as identity
}

torch::Tensor AdaLNImpl::forward(const torch::Tensor& h, const torch::Tensor& emb) {
  const int64_t B = emb.size(0), N = h.size(0), T = h.size(1), D = latent_dim;
  LF_CHECK_SHAPE(h, {-1, -1, D}, "AdaLN input");
  LF_INTERNAL_ASSERT(N % B == 0, "AdaLN: {} state rows are not a multiple of {} embedding rows", N, B);
  auto ss = emb_layers->forward(emb).chunk(2, -1);                   // scale, shift: (B, D) each
  auto scale = (1 + ss[0]).view({1, B, 1, D});
  auto shift = ss[1].view({1, B, 1, D});
  auto normed = torch::layer_norm(h, {D}, {}, {}, kAdaLNEps).view({N / B, B, T, D});  // (k, B, T, D)
  return torch::addcmul(shift, normed, scale).view({N, T, D});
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

FFNImpl::FFNImpl(const BlockOptions& o) {
  norm = register_module("norm", AdaLN(o.latent_dim(), embed_dim_of(o)));
  linear1 = register_module("linear1", torch::nn::Linear(o.latent_dim(), o.ff_size()));
  dropout = register_module("dropout", torch::nn::Dropout(o.dropout()));
  linear2 = register_module("linear2", torch::nn::Linear(o.ff_size(), o.latent_dim()));
  zero_parameters(*linear2);
}

torch::Tensor FFNImpl::forward(const torch::Tensor& x, const torch::Tensor& emb) {
  // In linear1's dtype (bf16 in inference fast mode) up to linear2's output, which returns to x's.
  auto hidden = torch::gelu(linear1(norm(x, emb).to(linear1->weight.scalar_type())));  // (N, T, ff), exact erf GELU
  if (is_training()) hidden = dropout(hidden);
  return linear2(hidden.to(linear2->weight.scalar_type())).to(x.scalar_type());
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

}  // namespace lf::model
