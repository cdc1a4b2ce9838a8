// lf/model/config.h — ModelConfig: every size of the InterGen network (denoiser, CLIP text tower,
// clipTransEncoder). Defaults are the released checkpoint's sizes (configs/model/intergen.yaml);
// configs/model/tiny.yaml holds the CPU-test sizes of the golden set intergen-tiny.
#pragma once

#include <cstdint>

#include "lf/core/config.h"

namespace lf::model {

constexpr int64_t kInputDim = 262;  ///< per-person feature size (lf/motion/features.h kFeatDim)

struct ModelConfig : lf::Config {
  // denoiser (InterDenoiser)
  int64_t num_layers = 8;
  int64_t num_heads = 8;
  int64_t latent_dim = 1024;
  int64_t ff_size = 2048;
  int64_t input_dim = kInputDim;
  double dropout = 0.1;
  int64_t max_len = 5000;
  // CLIP text tower
  int64_t clip_width = 768;
  int64_t clip_layers = 12;
  int64_t clip_heads = 12;
  int64_t clip_vocab_size = 49408;
  int64_t clip_context_length = 77;
  // clipTransEncoder (post-norm nn.TransformerEncoder on the CLIP output)
  int64_t text_enc_layers = 2;
  int64_t text_enc_heads = 8;
  int64_t text_enc_ff_size = 2048;

  void visit_fields(lf::FieldVisitor& v) override;
  /// latent_dim % num_heads, clip_width % clip_heads, clip_width % text_enc_heads == 0.
  void validate() const override;

  /// The released InterGen sizes (= the defaults).
  static ModelConfig released();
  /// The sizes of the golden set intergen-tiny (../shared/golden/intergen-tiny/config.yaml).
  static ModelConfig golden_tiny();
};

}  // namespace lf::model
