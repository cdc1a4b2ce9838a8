// lf/experiment/pipeline.h — InterGen text-to-motion sampling: binds lf::model (the network) to
// lf::diffusion (the sampler) through a DenoiseFn with classifier-free guidance on a doubled
// batch (cond rows, then all-zero cond rows, as the reference does), plus text encoding and
// denormalisation. Guidance hooks (lf::diffusion::StepHook) are passed through unchanged.
// A self-contained archive (lf train with `tokenizer: words`, docs/training.md) carries its own
// word vocabulary and normalisation statistics in its meta; they are used instead of CLIP's BPE
// file and the stats files (converted InterGen archives have neither and are unchanged).
#pragma once

#include <torch/torch.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lf/core/cuda_graph.h"
#include "lf/diffusion/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/io/json.h"
#include "lf/model/config.h"
#include "lf/model/inference.h"
#include "lf/model/intergen.h"
#include "lf/motion/normalizer.h"
#include "lf/text/tokenizer.h"
#include "lf/text/word_tokenizer.h"

namespace lf::experiment {

/// The kMetaTextVocab block of an archive: {"kind": "words", "vocab_size", "context_length", "words": [...]}.
io::Json word_vocab_json(const text::WordTokenizer& tok, int64_t context_length);
/// Inverse of word_vocab_json; lf::Error naming `source` when malformed.
text::WordTokenizer word_vocab_from_json(const io::Json& j, const std::string& source);
/// The word vocabulary an lf archive embeds (meta kMetaTextVocab), e.g. for a fine-tune or a resumed
/// run to keep its token ids; nullopt for an archive without one (a converted InterGen checkpoint,
/// tokenizer clip). Malformed metadata is an lf::Error naming `path`.
std::optional<text::WordTokenizer> archive_word_vocab(const std::string& path);

class InterGenPipeline {
 public:
  /// Builds the network for `cfg` on `device`. `checkpoint` is a tensor archive written by
  /// scripts/convert_intergen.py (or lf's own); it is loaded strictly (every tensor by name; a
  /// missing, unexpected or mis-shaped tensor is an lf::Error listing all of them). An empty
  /// path leaves the weights as initialised (tests only).
  InterGenPipeline(const model::ModelConfig& cfg, const std::string& checkpoint, torch::Device device);

  /// Loads the CLIP BPE vocabulary (needed by encode_texts). With an embedded word vocabulary
  /// the file is not opened and the embedded one stays in use.
  void set_tokenizer(const std::string& bpe_gz_path);
  bool has_tokenizer() const { return tokenizer_.has_value() || words_.has_value(); }
  /// The checkpoint carried its own word vocabulary / normalisation statistics.
  bool has_embedded_vocab() const { return words_.has_value(); }
  bool has_embedded_stats() const { return embedded_mean_.defined(); }
  /// The embedded statistics (lf::Error when has_embedded_stats() is false).
  motion::Normalizer embedded_normalizer() const;
  /// Words of `text` outside the embedded vocabulary (empty with the CLIP tokenizer).
  std::vector<std::string> unknown_words(const std::string& text) const;

  /// Tokens of `text` between [SOT] and [EOT] before truncation (what the context must hold).
  int64_t token_count(const std::string& text) const;
  /// Tokens the context holds between [SOT] and [EOT] (clip_context_length - 2).
  int64_t token_capacity() const { return context_length_ - 2; }
  /// texts -> tokens (N, L) int64 (clip.tokenize, truncate=True).
  torch::Tensor tokenize(const std::vector<std::string>& texts) const;
  /// tokens (N, L) int64 -> cond (N, W) on the pipeline's device.
  torch::Tensor encode_tokens(const torch::Tensor& tokens);
  torch::Tensor encode_texts(const std::vector<std::string>& texts) { return encode_tokens(tokenize(texts)); }

  /// Sets the inference mode (precision, TF32, attention kernel, CUDA graphs; lf/model/inference.h).
  /// The pipeline starts in the default InferenceConfig (exact fp32, no graphs off CUDA). Going
  /// fast keeps a CPU copy of the decoder's fp32 state, so a later exact mode is bit-exact again.
  model::InferencePlan set_inference(const model::InferenceConfig& cfg);
  const model::InferencePlan& inference() const { return plan_; }
  /// Captures, replays and any capture failure of the denoiser's CUDA graphs.
  const GraphStatus& graph_status() const { return *graph_status_; }

  /// The CFG denoiser for a fixed cond (B, W): x (B, T, F) fp32, t (B,) -> x0 (B, T, F) fp32 (its
  /// matrix products may run in bf16: inference precision fast). weight 1 runs only the conditional
  /// branch (no doubled batch). With CUDA graphs on (and graph), each shape is captured once and
  /// replayed; graph = false gives the plain calls, which autograd can differentiate.
  diffusion::DenoiseFn cfg_denoiser(const torch::Tensor& cond, double cfg_weight, bool graph = true);

  /// Full DDIM/DDPM sampling from x_T (B, T, F) normalised; result x0 normalised (B, T, F).
  diffusion::SampleResult sample(const torch::Tensor& cond, const torch::Tensor& x_T,
                                 const diffusion::DiffusionConfig& dcfg, diffusion::SampleOptions opt,
                                 torch::Generator* gen);

  model::InterGen& net() { return net_; }
  torch::Device device() const { return device_; }

 private:
  model::InterGen net_{nullptr};
  torch::Device device_;
  std::optional<text::ClipTokenizer> tokenizer_;
  std::optional<text::WordTokenizer> words_;
  torch::Tensor embedded_mean_, embedded_std_;  // (262,) float32 when embedded
  int64_t context_length_;
  model::InferencePlan plan_;
  std::vector<torch::Tensor> fp32_decoder_;  ///< decoder state kept (on the CPU) while it runs in bf16
  std::map<double, TensorListFn> graphs_;  ///< graphed CFG denoisers by weight (cleared by set_inference)
  std::shared_ptr<GraphStatus> graph_status_ = std::make_shared<GraphStatus>();
};

}  // namespace lf::experiment
