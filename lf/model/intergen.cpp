#include "lf/model/intergen.h"

#include "lf/core/error.h"

namespace lf::model {
namespace {
constexpr double kTokenEmbeddingStd = 0.02;       // CLIP initialize_parameters
constexpr double kPositionalEmbeddingStd = 0.01;

torch::nn::LayerNorm layer_norm(int64_t width) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({width}).eps(kTextEncLayerNormEps));
}
}  // namespace

// ---- clipTransEncoder ----------------------------------------------------------------------------

TransformerEncoderLayerImpl::TransformerEncoderLayerImpl(const TransformerEncoderOptions& o) : dropout_p(o.dropout()) {
  self_attn = register_module(
      "self_attn", lf::text::MultiheadAttention(lf::text::MultiheadAttentionOptions(o.d_model(), o.nhead()).dropout(o.dropout())));
  linear1 = register_module("linear1", torch::nn::Linear(o.d_model(), o.dim_feedforward()));
  linear2 = register_module("linear2", torch::nn::Linear(o.dim_feedforward(), o.d_model()));
  norm1 = register_module("norm1", layer_norm(o.d_model()));
  norm2 = register_module("norm2", layer_norm(o.d_model()));
}

torch::Tensor TransformerEncoderLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& key_padding_mask) {
  const bool drop = is_training() && dropout_p > 0;
  auto sa = self_attn(x, x, key_padding_mask);  // (B, L, W); the text path passes no mask
  if (drop) sa = torch::dropout(sa, dropout_p, true);
  auto h = norm1(x + sa);
  auto ff = torch::gelu(linear1(h));  // exact GELU
  if (drop) ff = torch::dropout(ff, dropout_p, true);
  ff = linear2(ff);
  if (drop) ff = torch::dropout(ff, dropout_p, true);
  return norm2(h + ff);  // (B, L, W)
}

TransformerEncoderImpl::TransformerEncoderImpl(const TransformerEncoderOptions& o) {
  layers = register_module("layers", torch::nn::ModuleList());
  for (int64_t i = 0; i < o.num_layers(); ++i) layers->push_back(TransformerEncoderLayer(o));
}

torch::Tensor TransformerEncoderImpl::forward(const torch::Tensor& x, const torch::Tensor& key_padding_mask) {
  torch::Tensor h = x;
  for (const auto& layer : *layers) h = layer->as<TransformerEncoderLayerImpl>()->forward(h, key_padding_mask);
  return h;
}

// ---- InterGen ------------------------------------------------------------------------------------

DenoiserOptions denoiser_options(const ModelConfig& cfg) {
  return DenoiserOptions()
      .input_feats(cfg.input_dim)
      .latent_dim(cfg.latent_dim)
      .ff_size(cfg.ff_size)
      .num_layers(cfg.num_layers)
      .num_heads(cfg.num_heads)
      .dropout(cfg.dropout)
      .text_emb_dim(cfg.clip_width)
      .max_len(cfg.max_len);
}

InterGenImpl::InterGenImpl(const ModelConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  const int64_t W = cfg.clip_width;
  // Registration order = upstream state_dict order (own parameter first, then children).
  positional_embedding = register_parameter("positional_embedding", torch::empty({cfg.clip_context_length, W}));
  decoder = register_module("decoder", InterDiffusion(denoiser_options(cfg)));
  token_embedding = register_module("token_embedding", torch::nn::Embedding(cfg.clip_vocab_size, W));
  clip_transformer = register_module(
      "clip_transformer", lf::text::ClipTransformer(lf::text::ClipTextOptions(W, cfg.clip_layers, cfg.clip_heads)));
  ln_final = register_module("ln_final", layer_norm(W));
  clipTransEncoder = register_module(
      "clipTransEncoder",
      TransformerEncoder(TransformerEncoderOptions(W, cfg.text_enc_heads, cfg.text_enc_ff_size, cfg.text_enc_layers)
                             .dropout(cfg.dropout)));
  clip_ln = register_module("clip_ln", layer_norm(W));
  {
    torch::NoGradGuard no_grad;
    torch::nn::init::normal_(token_embedding->weight, 0.0, kTokenEmbeddingStd);
    torch::nn::init::normal_(positional_embedding, 0.0, kPositionalEmbeddingStd);
  }
  // Frozen CLIP parts, as upstream set_requires_grad(..., False).
  for (auto& p : clip_transformer->parameters()) p.set_requires_grad(false);
  for (auto& p : token_embedding->parameters()) p.set_requires_grad(false);
  for (auto& p : ln_final->parameters()) p.set_requires_grad(false);
  eval();
}

torch::Tensor InterGenImpl::checked_tokens(const torch::Tensor& tokens) const {
  LF_CHECK(tokens.defined() && tokens.dim() == 2, "InterGen: tokens must be (B, L) CLIP ids, got {}",
           tokens.defined() ? lf::detail::shape_str(tokens.sizes().vec()) : "undefined");
  LF_CHECK(!tokens.is_floating_point() && !tokens.is_complex(), "InterGen: tokens must be integer ids, got {}",
           c10::toString(tokens.scalar_type()));
  LF_CHECK(tokens.size(1) >= 1 && tokens.size(1) <= cfg_.clip_context_length,
           "InterGen: tokens have {} positions, expected 1..{} (clip_context_length)", tokens.size(1),
           cfg_.clip_context_length);
  auto ids = tokens.to(positional_embedding.device(), torch::kLong);
  if (ids.numel() > 0) {
    const int64_t lo = ids.min().item<int64_t>(), hi = ids.max().item<int64_t>();
    LF_CHECK(lo >= 0 && hi < cfg_.clip_vocab_size, "InterGen: token ids must be in [0, {}), got [{}, {}]",
             cfg_.clip_vocab_size, lo, hi);
  }
  return ids;
}

torch::Tensor InterGenImpl::clip_features(const torch::Tensor& tokens) {
  auto ids = checked_tokens(tokens);                                              // (B, L)
  auto x = token_embedding(ids) + positional_embedding.narrow(0, 0, ids.size(1));  // (B, L, W)
  return ln_final(clip_transformer(x));                                           // (B, L, W)
}

torch::Tensor InterGenImpl::encode_text(const torch::Tensor& tokens) {
  auto ids = checked_tokens(tokens);                                  // (B, L)
  auto feats = clip_ln(clipTransEncoder(clip_features(ids)));         // (B, L, W)
  const int64_t B = feats.size(0), W = feats.size(2);
  auto eot = ids.argmax(-1).view({B, 1, 1}).expand({B, 1, W});        // EOT = the largest id
  return feats.gather(1, eot).squeeze(1);                             // (B, W)
}

torch::Tensor InterGenImpl::denoise(const torch::Tensor& x, const torch::Tensor& t, const torch::Tensor& cond,
                                    const torch::Tensor& mask) {
  return decoder->net->forward(x, t, cond, mask);
}

}  // namespace lf::model
