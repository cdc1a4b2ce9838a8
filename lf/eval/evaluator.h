// lf/eval/evaluator.h — the InterGen evaluator InterCLIP (datasets/evaluator_models.py) and the
// batching of its wrapper (datasets/evaluator.py:EvaluatorModelWrapper), spec §5.1.
//
// State names equal the evaluator checkpoint's keys minus "model." (eval_model/interclip.ckpt;
// golden: ../shared/golden/intergen-tiny/evaluator_state_dict_keys.txt):
//   positional_embedding, latent_scale, token_embedding.weight,
//   motion_encoder.{query_token, embed_motion, sequence_pos_encoder.pe, transformer.layers.N.*, out_ln, out},
//   textTransEncoder.layers.N.{self_attn.{in_proj_weight, in_proj_bias, out_proj}, linear1, linear2, norm1, norm2},
//   text_ln, out.
// Convert a Lightning checkpoint with scripts/convert_intergen.py and load it with
// lf::io::load_tensor_archive + lf::io::load_state_dict (docs/evaluation.md).
//
// The module is built in eval() mode; wrap calls in torch::NoGradGuard. fp32, device-agnostic.
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "lf/core/config.h"
#include "lf/model/denoiser.h"
#include "lf/model/intergen.h"
#include "lf/text/clip_text.h"

namespace lf::eval {

constexpr int64_t kFootContactDims = 4;    ///< dropped per person before embed_motion (262 -> 258)
constexpr int64_t kEvalPosEncLen = 2000;   ///< MotionEncoder PositionalEncoding max_len
constexpr int64_t kEvalEmbDim = 512;       ///< output size of both encoders
constexpr double kEvalLayerNormEps = 1e-5;  ///< nn.LayerNorm / nn.TransformerEncoderLayer default

struct EvaluatorConfig : lf::Config {
  // motion encoder (models/nets.py:MotionEncoder)
  int64_t num_layers = 8;
  int64_t num_heads = 8;
  int64_t latent_dim = 1024;
  int64_t ff_size = 2048;
  int64_t input_dim = 258;  ///< per person, after dropping the 4 foot contacts; embed_motion takes 2x
  double dropout = 0.1;
  int64_t max_len = kEvalPosEncLen;
  // text side (CLIP token/positional embedding + textTransEncoder)
  int64_t clip_width = 768;
  int64_t clip_vocab_size = 49408;
  int64_t clip_context_length = 77;
  int64_t text_enc_layers = 8;
  int64_t text_enc_heads = 8;
  int64_t text_enc_ff_size = 2048;  ///< upstream passes FF_SIZE
  int64_t emb_dim = kEvalEmbDim;

  void visit_fields(lf::FieldVisitor& v) override;
  /// latent_dim % num_heads, clip_width % text_enc_heads == 0, latent_dim even.
  void validate() const override;

  /// The released InterCLIP sizes (configs/eval_model.yaml; = the defaults).
  static EvaluatorConfig released();
  /// The golden set intergen-tiny's `evaluator:` block.
  static EvaluatorConfig golden_tiny();
};

/// models/nets.py:MotionEncoder: [query_token | embed_motion(x)] + PE -> transformer (padding
/// masked) -> out_ln -> out(row 0). No normalisation here (InterCLIP does it).
class MotionEncoderImpl : public torch::nn::Module {
 public:
  explicit MotionEncoderImpl(const EvaluatorConfig& cfg);
  /// x (B, T, 2 * input_dim) (foot contacts already dropped), valid (B, T) bool -> (B, emb_dim).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid);
  torch::Tensor query_token;  // (1, D)
  torch::nn::Linear embed_motion{nullptr};
  lf::model::PositionalEncoding sequence_pos_encoder{nullptr};
  lf::model::TransformerEncoder transformer{nullptr};  // called with the padding mask
  torch::nn::LayerNorm out_ln{nullptr};
  torch::nn::Linear out{nullptr};
};
TORCH_MODULE(MotionEncoder);

/// Sorted co-embeddings of one batch, as EvaluatorModelWrapper returns them.
struct CoEmbeddings {
  torch::Tensor text_emb;    ///< (B, emb_dim), rows permuted by `order`
  torch::Tensor motion_emb;  ///< (B, emb_dim), rows permuted by `order`
  torch::Tensor order;       ///< (B,) int64: argsort(lens)[::-1] (longest first; ties: later index first)
};

class InterCLIPImpl : public torch::nn::Module {
 public:
  explicit InterCLIPImpl(const EvaluatorConfig& cfg);

  /// InterCLIP.encode_motion: motions (B, T, 2 * (input_dim + 4)) RAW (unnormalised) pair
  /// features [person a | person b], lens (B) integer valid lengths (>= 0; a length >= T means
  /// no padding) -> (B, emb_dim) = MotionEncoder / ||.|| * latent_scale, rows in input order.
  torch::Tensor encode_motion(const torch::Tensor& motions, const torch::Tensor& lens);
  /// InterCLIP.encode_text: tokens (B, L) CLIP ids (L <= clip_context_length, EOT = the largest
  /// id) -> (B, emb_dim) = out(text_ln(textTransEncoder(tok + pos))[EOT]) / ||.|| * latent_scale.
  torch::Tensor encode_text(const torch::Tensor& tokens);

  /// EvaluatorModelWrapper.get_co_embeddings: sorts the batch by length (descending), cuts the
  /// motions to the longest min(T, len), encodes; text rows follow the same permutation.
  CoEmbeddings co_embeddings(const torch::Tensor& motions, const torch::Tensor& lens, const torch::Tensor& tokens);
  /// EvaluatorModelWrapper.get_motion_embeddings: the motion half of co_embeddings (sorted).
  torch::Tensor motion_embeddings(const torch::Tensor& motions, const torch::Tensor& lens);

  const EvaluatorConfig& config() const { return cfg_; }

  // Registration order = the checkpoint's state_dict order.
  torch::Tensor positional_embedding;  // (context, W)
  torch::Tensor latent_scale;          // (1)
  MotionEncoder motion_encoder{nullptr};
  torch::nn::Embedding token_embedding{nullptr};
  lf::model::TransformerEncoder textTransEncoder{nullptr};  // NOLINT(readability-identifier-naming): checkpoint name
  torch::nn::LayerNorm text_ln{nullptr};
  torch::nn::Linear out{nullptr};

 private:
  torch::Tensor checked_lens(const torch::Tensor& motions, const torch::Tensor& lens) const;  // (B,) int64
  EvaluatorConfig cfg_;
};
TORCH_MODULE(InterCLIP);

/// argsort(lens)[::-1] as numpy computes it for the wrapper's batches: a stable ascending sort,
/// reversed (longest first). lens (B,) integer -> (B,) int64.
torch::Tensor length_order(const torch::Tensor& lens);

}  // namespace lf::eval
