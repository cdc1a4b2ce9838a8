#include "lf/model/config.h"

#include "lf/core/error.h"

namespace lf::model {

void ModelConfig::visit_fields(lf::FieldVisitor& v) {
  const lf::Range positive{1, {}};
  v.field("num_layers", num_layers, {"number of denoiser TransformerBlocks (shared by both persons)", positive});
  v.field("num_heads", num_heads, {"attention heads of the denoiser's self/cross attention", positive});
  v.field("latent_dim", latent_dim, {"denoiser width (motion/text/time embeddings, blocks)", positive});
  v.field("ff_size", ff_size, {"hidden width of the denoiser FFN", positive});
  v.field("input_dim", input_dim, {"per-person motion feature size (262; the pair is 2x)", positive});
  v.field("dropout", dropout, {"dropout of attention probabilities and FFN (training only)", lf::Range{0, 0.99}});
  v.field("max_len", max_len, {"length of the sinusoidal PE table (frames and timesteps must be below it)", positive});
  v.field("clip_width", clip_width, {"CLIP text tower width (= text condition size)", positive});
  v.field("clip_layers", clip_layers, {"CLIP text transformer blocks", lf::Range{0, {}}});
  v.field("clip_heads", clip_heads, {"CLIP text attention heads", positive});
  v.field("clip_vocab_size", clip_vocab_size, {"CLIP token vocabulary size", positive});
  v.field("clip_context_length", clip_context_length, {"CLIP context length (tokens per prompt)", positive});
  v.field("text_enc_layers", text_enc_layers, {"post-norm layers of clipTransEncoder", lf::Range{0, {}}});
  v.field("text_enc_heads", text_enc_heads, {"attention heads of clipTransEncoder", positive});
  v.field("text_enc_ff_size", text_enc_ff_size, {"feed-forward width of clipTransEncoder", positive});
}

void ModelConfig::validate() const {
  LF_CHECK(latent_dim % num_heads == 0, "model.latent_dim: got {}, expected a multiple of model.num_heads ({})",
           latent_dim, num_heads);
  LF_CHECK(clip_width % clip_heads == 0, "model.clip_width: got {}, expected a multiple of model.clip_heads ({})",
           clip_width, clip_heads);
  LF_CHECK(clip_width % text_enc_heads == 0,
           "model.clip_width: got {}, expected a multiple of model.text_enc_heads ({})", clip_width, text_enc_heads);
  LF_CHECK(latent_dim % 2 == 0, "model.latent_dim: got {}, expected an even number (sin/cos PE)", latent_dim);
}

ModelConfig ModelConfig::released() { return ModelConfig{}; }

ModelConfig ModelConfig::golden_tiny() {
  ModelConfig c;
  c.num_layers = 2;
  c.num_heads = 4;
  c.latent_dim = 64;
  c.ff_size = 128;
  c.clip_width = 64;
  c.clip_layers = 2;
  c.clip_heads = 4;
  c.text_enc_layers = 2;
  c.text_enc_heads = 4;
  c.text_enc_ff_size = 128;
  return c;
}

}  // namespace lf::model
