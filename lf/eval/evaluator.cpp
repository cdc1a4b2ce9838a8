#include "lf/eval/evaluator.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include "lf/core/error.h"

namespace lf::eval {
namespace {

torch::nn::LayerNorm layer_norm(int64_t width) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({width}).eps(kEvalLayerNormEps));
}

/// x / ||x||_2 (last dim) * scale, as InterCLIP normalises both embeddings.
torch::Tensor scale_to_norm(const torch::Tensor& x, const torch::Tensor& scale) {
  return x / x.norm(2, -1, /*keepdim=*/true) * scale;  // (B, E)
}

std::vector<int64_t> to_vector(const torch::Tensor& t) {
  auto c = t.to(torch::kCPU, torch::kLong).contiguous();
  return std::vector<int64_t>(c.data_ptr<int64_t>(), c.data_ptr<int64_t>() + c.numel());
}

}  // namespace

// ---- EvaluatorConfig -----------------------------------------------------------------------------

void EvaluatorConfig::visit_fields(lf::FieldVisitor& v) {
  const lf::Range positive{1, {}};
  v.field("num_layers", num_layers, {"post-norm layers of the motion encoder transformer", positive});
  v.field("num_heads", num_heads, {"attention heads of the motion encoder", positive});
  v.field("latent_dim", latent_dim, {"motion encoder width", positive});
  v.field("ff_size", ff_size, {"feed-forward width of the motion encoder", positive});
  v.field("input_dim", input_dim, {"per-person motion features after dropping the 4 foot contacts (258)", positive});
  v.field("dropout", dropout, {"dropout of both encoders (training only)", lf::Range{0, 0.99}});
  v.field("max_len", max_len, {"length of the motion encoder's sinusoidal PE table (frames + 1)", positive});
  v.field("clip_width", clip_width, {"width of the CLIP token/positional embedding and textTransEncoder", positive});
  v.field("clip_vocab_size", clip_vocab_size, {"CLIP token vocabulary size", positive});
  v.field("clip_context_length", clip_context_length, {"CLIP context length (tokens per prompt)", positive});
  v.field("text_enc_layers", text_enc_layers, {"post-norm layers of textTransEncoder", lf::Range{0, {}}});
  v.field("text_enc_heads", text_enc_heads, {"attention heads of textTransEncoder", positive});
  v.field("text_enc_ff_size", text_enc_ff_size, {"feed-forward width of textTransEncoder (upstream: FF_SIZE)", positive});
  v.field("emb_dim", emb_dim, {"embedding size of both encoders (512)", positive});
}

void EvaluatorConfig::validate() const {
  LF_CHECK(latent_dim % num_heads == 0, "evaluator.latent_dim: got {}, expected a multiple of evaluator.num_heads ({})",
           latent_dim, num_heads);
  LF_CHECK(latent_dim % 2 == 0, "evaluator.latent_dim: got {}, expected an even number (sin/cos PE)", latent_dim);
  LF_CHECK(clip_width % text_enc_heads == 0,
           "evaluator.clip_width: got {}, expected a multiple of evaluator.text_enc_heads ({})", clip_width,
           text_enc_heads);
}

EvaluatorConfig EvaluatorConfig::released() { return EvaluatorConfig{}; }

EvaluatorConfig EvaluatorConfig::golden_tiny() {
  EvaluatorConfig c;
  c.num_layers = 2;
  c.num_heads = 4;
  c.latent_dim = 64;
  c.ff_size = 128;
  c.clip_width = 8;
  c.text_enc_layers = 2;
  c.text_enc_heads = 2;
  c.text_enc_ff_size = 128;
  return c;
}

// ---- MotionEncoder --------------------------------------------------------------------------------

MotionEncoderImpl::MotionEncoderImpl(const EvaluatorConfig& cfg) {
  const int64_t D = cfg.latent_dim;
  query_token = register_parameter("query_token", torch::randn({1, D}));
  embed_motion = register_module("embed_motion", torch::nn::Linear(2 * cfg.input_dim, D));
  sequence_pos_encoder = register_module("sequence_pos_encoder", lf::model::PositionalEncoding(D, cfg.max_len));
  transformer = register_module(
      "transformer",
      lf::model::TransformerEncoder(
          lf::model::TransformerEncoderOptions(D, cfg.num_heads, cfg.ff_size, cfg.num_layers).dropout(cfg.dropout)));
  out_ln = register_module("out_ln", layer_norm(D));
  out = register_module("out", torch::nn::Linear(D, cfg.emb_dim));
}

torch::Tensor MotionEncoderImpl::forward(const torch::Tensor& x, const torch::Tensor& valid) {
  const int64_t B = x.size(0);
  auto x_emb = embed_motion(x);                                                    // (B, T, D)
  auto emb = torch::cat({query_token.unsqueeze(0).expand({B, 1, -1}), x_emb}, 1);  // (B, T+1, D)
  auto token_valid = torch::ones({B, 1}, valid.options());
  auto key_padding_mask = torch::cat({token_valid, valid}, 1).logical_not();       // (B, T+1) true = ignore
  auto h = sequence_pos_encoder(emb);                                              // (B, T+1, D)
  h = out_ln(transformer(h, key_padding_mask));
  return out(h.select(1, 0));  // (B, emb_dim): the query token's row
}

// ---- InterCLIP ------------------------------------------------------------------------------------

InterCLIPImpl::InterCLIPImpl(const EvaluatorConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  const int64_t W = cfg.clip_width;
  positional_embedding = register_parameter("positional_embedding", torch::zeros({cfg.clip_context_length, W}));
  latent_scale = register_parameter("latent_scale", torch::ones({1}));
  motion_encoder = register_module("motion_encoder", MotionEncoder(cfg));
  token_embedding = register_module("token_embedding", torch::nn::Embedding(cfg.clip_vocab_size, W));
  textTransEncoder = register_module(
      "textTransEncoder",
      lf::model::TransformerEncoder(
          lf::model::TransformerEncoderOptions(W, cfg.text_enc_heads, cfg.text_enc_ff_size, cfg.text_enc_layers)
              .dropout(cfg.dropout)));
  text_ln = register_module("text_ln", layer_norm(W));
  out = register_module("out", torch::nn::Linear(W, cfg.emb_dim));
  for (auto& p : token_embedding->parameters()) p.set_requires_grad(false);  // upstream set_requires_grad(False)
  eval();
}

torch::Tensor InterCLIPImpl::checked_lens(const torch::Tensor& motions, const torch::Tensor& lens) const {
  const int64_t pair_dim = 2 * (cfg_.input_dim + kFootContactDims);
  LF_CHECK(motions.defined() && motions.dim() == 3 && motions.size(2) == pair_dim,
           "InterCLIP: motions must be (B, T, {}) raw pair features, got {}", pair_dim,
           motions.defined() ? lf::detail::shape_str(motions.sizes().vec()) : "undefined");
  LF_CHECK(motions.size(0) >= 1 && motions.size(1) >= 1, "InterCLIP: motions must have B >= 1 and T >= 1, got {}",
           lf::detail::shape_str(motions.sizes().vec()));
  LF_CHECK(motions.size(1) + 1 <= cfg_.max_len, "InterCLIP: {} frames exceed the PE table ({} positions incl. the query)",
           motions.size(1), cfg_.max_len);
  LF_CHECK(lens.defined() && lens.dim() == 1 && lens.size(0) == motions.size(0),
           "InterCLIP: lens must be ({},) valid lengths, got {}", motions.size(0),
           lens.defined() ? lf::detail::shape_str(lens.sizes().vec()) : "undefined");
  LF_CHECK(!lens.is_floating_point() && !lens.is_complex(), "InterCLIP: lens must be integers, got {}",
           c10::toString(lens.scalar_type()));
  auto l = lens.to(torch::kCPU, torch::kLong);
  LF_CHECK(l.min().item<int64_t>() >= 0, "InterCLIP: lens must be >= 0, got min {}", l.min().item<int64_t>());
  return l;
}

torch::Tensor InterCLIPImpl::encode_motion(const torch::Tensor& motions, const torch::Tensor& lens) {
  auto l = checked_lens(motions, lens);  // (B,)
  const int64_t B = motions.size(0), T = motions.size(1);
  const auto device = latent_scale.device();
  // Drop the 4 foot contacts of each person: (B, T, 2, 262) -> (B, T, 2 * 258).
  auto x = motions.to(device, torch::kFloat)
               .reshape({B, T, 2, -1})
               .narrow(3, 0, cfg_.input_dim)
               .reshape({B, T, 2 * cfg_.input_dim});
  auto frames = torch::arange(T, torch::TensorOptions().dtype(torch::kLong).device(device));
  auto valid = frames.unsqueeze(0) < l.to(device).unsqueeze(1);  // (B, T) bool: frame < len
  return scale_to_norm(motion_encoder(x, valid), latent_scale);   // (B, emb_dim)
}

torch::Tensor InterCLIPImpl::encode_text(const torch::Tensor& tokens) {
  LF_CHECK(tokens.defined() && tokens.dim() == 2, "InterCLIP: tokens must be (B, L) CLIP ids, got {}",
           tokens.defined() ? lf::detail::shape_str(tokens.sizes().vec()) : "undefined");
  LF_CHECK(!tokens.is_floating_point() && !tokens.is_complex(), "InterCLIP: tokens must be integer ids, got {}",
           c10::toString(tokens.scalar_type()));
  LF_CHECK(tokens.size(0) >= 1 && tokens.size(1) >= 1 && tokens.size(1) <= cfg_.clip_context_length,
           "InterCLIP: tokens must be (B >= 1, 1..{}) ids, got {}", cfg_.clip_context_length,
           lf::detail::shape_str(tokens.sizes().vec()));
  auto ids = tokens.to(positional_embedding.device(), torch::kLong);  // (B, L)
  const int64_t lo = ids.min().item<int64_t>(), hi = ids.max().item<int64_t>();
  LF_CHECK(lo >= 0 && hi < cfg_.clip_vocab_size, "InterCLIP: token ids must be in [0, {}), got [{}, {}]",
           cfg_.clip_vocab_size, lo, hi);
  const int64_t B = ids.size(0), L = ids.size(1), W = cfg_.clip_width;
  torch::Tensor x;
  {
    torch::NoGradGuard no_grad;  // upstream: token/positional embedding under no_grad
    x = token_embedding(ids) + positional_embedding.narrow(0, 0, L);  // (B, L, W)
  }
  auto feats = text_ln(textTransEncoder(x));                            // (B, L, W)
  auto eot = ids.argmax(-1).view({B, 1, 1}).expand({B, 1, W});          // EOT = the largest id
  return scale_to_norm(out(feats.gather(1, eot).squeeze(1)), latent_scale);  // (B, emb_dim)
}

torch::Tensor length_order(const torch::Tensor& lens) {
  LF_CHECK(lens.defined() && lens.dim() == 1, "length_order: lens must be (B,), got {}",
           lens.defined() ? lf::detail::shape_str(lens.sizes().vec()) : "undefined");
  auto l = to_vector(lens);
  std::vector<int64_t> idx(l.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int64_t a, int64_t b) { return l[a] < l[b]; });
  std::reverse(idx.begin(), idx.end());  // [::-1]
  return torch::tensor(idx, torch::kLong);  // (B,)
}

CoEmbeddings InterCLIPImpl::co_embeddings(const torch::Tensor& motions, const torch::Tensor& lens,
                                          const torch::Tensor& tokens) {
  LF_CHECK(tokens.defined() && tokens.dim() == 2 && tokens.size(0) == motions.size(0),
           "InterCLIP: co_embeddings needs one token row per motion ({}), got tokens {}", motions.size(0),
           tokens.defined() ? lf::detail::shape_str(tokens.sizes().vec()) : "undefined");
  CoEmbeddings r;
  r.motion_emb = motion_embeddings(motions, lens);
  r.order = length_order(lens);
  r.text_emb = encode_text(tokens).index_select(0, r.order.to(positional_embedding.device()));  // (B, emb_dim)
  return r;
}

torch::Tensor InterCLIPImpl::motion_embeddings(const torch::Tensor& motions, const torch::Tensor& lens) {
  auto l = checked_lens(motions, lens);
  auto order = length_order(l);                                                       // (B,)
  const int64_t T = motions.size(1);
  const int64_t padded = std::min(T, l.max().item<int64_t>());                         // longest min(T, len)
  auto m = motions.index_select(0, order.to(motions.device())).narrow(1, 0, std::max<int64_t>(padded, 1));
  return encode_motion(m, l.index_select(0, order));  // (B, emb_dim), sorted rows
}

}  // namespace lf::eval
