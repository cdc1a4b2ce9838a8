#include "lf/experiment/pipeline.h"

#include "lf/core/error.h"
#include "lf/io/checkpoint.h"
#include "lf/motion/features.h"
#include "lf/train/trainer.h"

namespace lf::experiment {
namespace {

constexpr const char* kWordsKind = "words";

torch::Tensor stats_vector(const io::Json& j, const std::string& key, const std::string& source) {
  LF_CHECK(j.is_object() && j.contains(key) && j.at(key).is_array(), "{}: meta '{}' has no '{}' array", source,
           train::kMetaNormalizer, key);
  const auto& a = j.at(key).as_array();
  LF_CHECK(static_cast<int64_t>(a.size()) == motion::kFeatDim, "{}: meta '{}.{}' has {} values, expected {}", source,
           train::kMetaNormalizer, key, a.size(), motion::kFeatDim);
  std::vector<float> v;
  for (const auto& x : a) v.push_back(static_cast<float>(x.as_number()));
  return torch::tensor(v, torch::kFloat32);  // (262,)
}

}  // namespace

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
    std::string meta_text = io::load_tensor_archive_meta(checkpoint);
    io::Json meta;
    if (!meta_text.empty() && meta_text.front() == '{') {
      // lf writes JSON meta; one that starts like JSON and does not parse is damaged, not "no embedded
      // assets" (that would silently read other vocabulary / statistics files instead).
      try {
        meta = io::parse_json(meta_text, checkpoint);
      } catch (const Error& e) {
        throw Error(fmt::format("{}: the archive's metadata is not valid JSON (a damaged or hand-edited archive; "
                                "re-download or re-convert it): {}", checkpoint, e.what()));
      }
    }
    if (meta.is_object() && meta.contains(train::kMetaTextVocab)) {
      words_.emplace(word_vocab_from_json(meta.at(train::kMetaTextVocab), checkpoint));
      LF_CHECK(words_->vocab_size() == cfg.clip_vocab_size,
               "{}: embedded vocabulary has {} ids but model.clip_vocab_size is {}", checkpoint,
               words_->vocab_size(), cfg.clip_vocab_size);
    }
    if (meta.is_object() && meta.contains(train::kMetaNormalizer)) {
      embedded_mean_ = stats_vector(meta.at(train::kMetaNormalizer), "mean", checkpoint);
      embedded_std_ = stats_vector(meta.at(train::kMetaNormalizer), "std", checkpoint);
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

torch::Tensor InterGenPipeline::tokenize(const std::vector<std::string>& texts) const {
  if (words_) return words_->tokenize(texts, context_length_, /*truncate=*/true);
  LF_CHECK(tokenizer_.has_value(), "no CLIP vocabulary loaded: set the vocab path (bpe_simple_vocab_16e6.txt.gz)");
  return tokenizer_->tokenize(texts, context_length_, /*truncate=*/true);
}

torch::Tensor InterGenPipeline::encode_tokens(const torch::Tensor& tokens) {
  torch::NoGradGuard no_grad;
  return net_->encode_text(tokens.to(torch::kInt64).to(device_));  // (N, W)
}

diffusion::DenoiseFn InterGenPipeline::cfg_denoiser(const torch::Tensor& cond, double cfg_weight) {
  auto c = cond.to(device_);
  if (cfg_weight == 1.0) {
    return [this, c](const torch::Tensor& x, const torch::Tensor& t) {
      return net_->denoise(x, t.to(device_), c);
    };
  }
  auto c2 = torch::cat({c, torch::zeros_like(c)}, 0);  // (2B, W): cond rows then uncond rows
  return [this, c2, cfg_weight](const torch::Tensor& x, const torch::Tensor& t) {
    auto out = net_->denoise(torch::cat({x, x}, 0), torch::cat({t, t}, 0).to(device_), c2);  // (2B, T, F)
    return diffusion::cfg_combine(out, cfg_weight);                                         // (B, T, F)
  };
}

diffusion::SampleResult InterGenPipeline::sample(const torch::Tensor& cond, const torch::Tensor& x_T,
                                                 const diffusion::DiffusionConfig& dcfg,
                                                 diffusion::SampleOptions opt, torch::Generator* gen) {
  LF_CHECK_SHAPE(x_T, {cond.size(0), -1, 2 * net_->config().input_dim}, "initial noise x_T");
  auto schedule = diffusion::sampling_schedule(dcfg);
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
  return diffusion::sample(schedule, cfg_denoiser(cond, dcfg.cfg_weight), x_T.to(device_), opt, gen);
}

}  // namespace lf::experiment
