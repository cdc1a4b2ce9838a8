#include "lf/experiment/pipeline.h"

#include <algorithm>

#include "lf/core/error.h"
#include "lf/core/cuda_graph.h"
#include "lf/io/checkpoint.h"
#include "lf/motion/features.h"
#include "lf/train/trainer.h"

namespace lf::experiment {
namespace {

constexpr const char* kWordsKind = "words";

}  // namespace

std::optional<text::WordTokenizer> archive_word_vocab(const std::string& path) {
  const io::Json meta = io::load_tensor_archive_json(path);
  if (!meta.is_object() || !meta.contains(train::kMetaTextVocab)) return std::nullopt;
  return word_vocab_from_json(meta.at(train::kMetaTextVocab), path);
}

io::Json word_vocab_json(const text::WordTokenizer& tok, int64_t context_length) {
  auto j = io::Json::object();
  j.set("kind", io::Json(std::string(kWordsKind)));
  j.set("vocab_size", io::Json(tok.vocab_size()));
  j.set("context_length", io::Json(context_length));
  j.set("words", io::Json::array_of(tok.words()));
  return j;
}

text::WordTokenizer word_vocab_from_json(const io::Json& j, const std::string& source) {
  LF_CHECK(j.is_object() && j.contains("kind") && j.at("kind").as_string() == kWordsKind && j.contains("words") &&
               j.contains("vocab_size"),
           "{}: meta '{}' is not a word vocabulary (expected kind 'words', words, vocab_size)", source,
           train::kMetaTextVocab);
  std::vector<std::string> words;
  for (const auto& w : j.at("words").as_array()) words.push_back(w.as_string());
  try {
    return text::WordTokenizer(std::move(words), j.at("vocab_size").as_int());
  } catch (const Error& e) {
    throw Error(fmt::format("{}: meta '{}': {}", source, train::kMetaTextVocab, e.what()));
  }
}

InterGenPipeline::InterGenPipeline(const model::ModelConfig& cfg, const std::string& checkpoint,
                                   torch::Device device)
    : device_(device), context_length_(cfg.clip_context_length) {
  net_ = model::InterGen(cfg);
  if (!checkpoint.empty()) {
    auto sd = io::load_tensor_archive(checkpoint);
    try {
      io::load_state_dict(*net_, sd, /*strict=*/true);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: checkpoint does not match the model config: {}", checkpoint, e.what()));
    }
    const io::Json meta = io::load_tensor_archive_json(checkpoint);
    if (meta.is_object() && meta.contains(train::kMetaTextVocab)) {
      words_.emplace(word_vocab_from_json(meta.at(train::kMetaTextVocab), checkpoint));
      LF_CHECK(words_->vocab_size() == cfg.clip_vocab_size,
               "{}: embedded vocabulary has {} ids but model.clip_vocab_size is {}", checkpoint,
               words_->vocab_size(), cfg.clip_vocab_size);
    }
    if (auto norm = train::embedded_normalizer(meta, checkpoint)) {
      embedded_mean_ = norm->mean();
      embedded_std_ = norm->std();
    }
  }
  net_->eval();
  net_->to(device_);
}

void InterGenPipeline::set_tokenizer(const std::string& bpe_gz_path) {
  if (words_) return;  // the checkpoint's own vocabulary wins; the BPE file is not needed
  tokenizer_.emplace(text::ClipTokenizer::from_file(bpe_gz_path));
}

motion::Normalizer InterGenPipeline::embedded_normalizer() const {
  LF_CHECK(has_embedded_stats(), "embedded_normalizer: the checkpoint carries no normalisation statistics");
  return motion::Normalizer(embedded_mean_, embedded_std_);
}

std::vector<std::string> InterGenPipeline::unknown_words(const std::string& text) const {
  return words_ ? words_->unknown_words(text) : std::vector<std::string>{};
}

int64_t InterGenPipeline::token_count(const std::string& text) const {
  if (words_) return static_cast<int64_t>(words_->encode(text).size());
  LF_CHECK(tokenizer_.has_value(), "no CLIP vocabulary loaded: set the vocab path (bpe_simple_vocab_16e6.txt.gz)");
  return static_cast<int64_t>(tokenizer_->encode(text).size());
}

torch::Tensor InterGenPipeline::tokenize(const std::vector<std::string>& texts) const {
  if (words_) return words_->tokenize(texts, context_length_, /*truncate=*/true);
  LF_CHECK(tokenizer_.has_value(), "no CLIP vocabulary loaded: set the vocab path (bpe_simple_vocab_16e6.txt.gz)");
  return tokenizer_->tokenize(texts, context_length_, /*truncate=*/true);
}

torch::Tensor InterGenPipeline::encode_tokens(const torch::Tensor& tokens) {
  torch::NoGradGuard no_grad;
  return net_->encode_text(tokens.to(torch::kInt64).to(device_));  // (N, W)
}

model::InferencePlan InterGenPipeline::set_inference(const model::InferenceConfig& cfg) {
  cfg.validate();
  auto state = [this] { return model::low_precision_parameters(net_); };
  const bool to_fast = cfg.precision == "fast" && plan_.compute_dtype == torch::kFloat32;
  if (to_fast) {
    fp32_decoder_.clear();
    for (auto& t : state()) fp32_decoder_.push_back(t.detach().to(torch::kCPU, /*non_blocking=*/false, /*copy=*/true));
  }
  plan_ = model::apply_inference(net_, cfg, device_);
  graphs_.clear();  // captured with the previous weights' addresses and kernels
  if (cfg.precision == "exact" && !fp32_decoder_.empty()) {  // bf16 dropped mantissa bits: restore them
    torch::NoGradGuard no_grad;
    auto now = state();
    LF_INTERNAL_ASSERT(now.size() == fp32_decoder_.size(), "set_inference: decoder state changed size");
    for (size_t i = 0; i < now.size(); ++i) now[i].copy_(fp32_decoder_[i]);
    fp32_decoder_.clear();
  }
  return plan_;
}

diffusion::DenoiseFn InterGenPipeline::cfg_denoiser(const torch::Tensor& cond, double cfg_weight, bool graph) {
  auto c = cond.to(device_);                                            // (B, W)
  if (cfg_weight != 1.0) c = torch::cat({c, torch::zeros_like(c)}, 0);  // (2B, W): cond rows then uncond rows
  // in = {x (B, T, F), t (B,) int64, cond rows (B or 2B, W)} -> {x0 (B, T, F)}, fp32 in both modes
  TensorListFn fn = [this, cfg_weight](const TensorList& in) -> TensorList {
    const auto t = in[1].to(device_);
    if (cfg_weight == 1.0) return {net_->denoise(in[0], t, in[2])};                           // (B, T, F)
    auto out = net_->denoise(torch::cat({in[0], in[0]}, 0), torch::cat({t, t}, 0), in[2]);    // (2B, T, F)
    return {diffusion::cfg_combine(out, cfg_weight)};                                         // (B, T, F)
  };
  if (plan_.cuda_graph && graph) {
    // One graph per weight (and shapes), kept across samples: cond is an input, not a constant.
    auto it = graphs_.find(cfg_weight);
    if (it == graphs_.end()) it = graphs_.emplace(cfg_weight, graphed(std::move(fn), graph_status_)).first;
    fn = it->second;
  }
  return [fn, c](const torch::Tensor& x, const torch::Tensor& t) { return fn({x, t, c})[0]; };
}

diffusion::SampleResult InterGenPipeline::sample(const torch::Tensor& cond, const torch::Tensor& x_T,
                                                 const diffusion::DiffusionConfig& dcfg,
                                                 diffusion::SampleOptions opt, torch::Generator* gen) {
  LF_CHECK_SHAPE(x_T, {cond.size(0), -1, 2 * net_->config().input_dim}, "initial noise x_T");
  auto schedule = diffusion::sampling_schedule(dcfg);
  // The denoiser checks its timesteps only on the CPU (a CUDA check would read the device every
  // call); every timestep this schedule can feed it is checked here, once.
  const int64_t t_max = *std::max_element(schedule.timestep_map.begin(), schedule.timestep_map.end());
  LF_CHECK(t_max < net_->config().max_len,
           "sample: diffusion timestep {} is outside the timestep table (model.max_len = {}); use fewer "
           "diffusion_steps or a larger max_len", t_max, net_->config().max_len);
  // diffusion.strategy decides the method and eta; a caller's different choice in opt is an error,
  // not silently replaced (SampleOptions' own defaults mean "not chosen").
  const auto base = diffusion::sample_options(dcfg);
  const diffusion::SampleOptions unset;
  LF_CHECK(opt.method == unset.method || opt.method == base.method,
           "sample: SampleOptions.method \"{}\" conflicts with diffusion.strategy \"{}\" (method {}); set the strategy",
           opt.method, dcfg.strategy, base.method);
  LF_CHECK(opt.eta == unset.eta || opt.eta == base.eta,
           "sample: SampleOptions.eta {} conflicts with diffusion.strategy \"{}\" (eta {}); set the strategy", opt.eta,
           dcfg.strategy, base.eta);
  opt.method = base.method;
  opt.eta = base.eta;
  if (!opt.grad_fn) opt.grad_fn = cfg_denoiser(cond, dcfg.cfg_weight, /*graph=*/false);  // hooks' autograd path
  if (!opt.grad_fn_cond && dcfg.cfg_weight != 1.0) opt.grad_fn_cond = cfg_denoiser(cond, 1.0, /*graph=*/false);
  return diffusion::sample(schedule, cfg_denoiser(cond, dcfg.cfg_weight), x_T.to(device_), opt, gen);
}

}  // namespace lf::experiment
