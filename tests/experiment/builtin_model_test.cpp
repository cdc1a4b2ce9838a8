// A self-contained archive (embedded word vocabulary + normalisation statistics, as lf train
// writes with `tokenizer: words`) generates with assets.vocab / mean / std pointing at files that
// do not exist; an archive without them still needs the CLIP BPE file.
#include <gtest/gtest.h>

#include <string>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/diffusion/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/experiment/generate.h"
#include "lf/experiment/pipeline.h"
#include "lf/guidance/trajectory.h"
#include "lf/io/checkpoint.h"
#include "lf/model/intergen.h"
#include "lf/motion/features.h"
#include "lf/text/unicode.h"
#include "lf/train/trainer.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

constexpr int64_t kVocab = 16;
constexpr int64_t kFrames = 6;

model::ModelConfig small_model() {
  model::ModelConfig m;
  m.num_layers = 1;
  m.num_heads = 2;
  m.latent_dim = 16;
  m.ff_size = 32;
  m.clip_width = 16;
  m.clip_layers = 1;
  m.clip_heads = 2;
  m.clip_vocab_size = kVocab;
  m.text_enc_layers = 1;
  m.text_enc_heads = 2;
  m.text_enc_ff_size = 32;
  return m;
}

/// Writes an archive of a fresh small model; with_assets adds the vocabulary and statistics.
std::string write_archive(const test::TempDir& dir, bool with_assets, const torch::Tensor& mean,
                          const torch::Tensor& std) {
  torch::manual_seed(3);
  model::InterGen net(small_model());
  auto meta = io::Json::object();
  meta.set("format", io::Json(std::string("lf-train-checkpoint")));
  if (with_assets) {
    auto tok = text::WordTokenizer::build({"two people walk | shake hands"}, kVocab);
    meta.set(train::kMetaTextVocab, word_vocab_json(tok, 77));
    auto stats = io::Json::object();
    for (const auto& [name, t] : {std::make_pair("mean", mean), std::make_pair("std", std)}) {
      auto arr = io::Json::array();
      for (int64_t i = 0; i < t.numel(); ++i) arr.push_back(io::Json(t[i].item<double>()));
      stats.set(name, arr);
    }
    meta.set(train::kMetaNormalizer, stats);
  }
  std::string path = dir.file(with_assets ? "self_contained.pt" : "plain.pt");
  io::save_tensor_archive(path, io::module_state(*net), meta.dump());
  return path;
}

GenerateConfig config_for(const std::string& checkpoint) {
  GenerateConfig cfg;
  cfg.model = small_model();
  cfg.diffusion.strategy = "ddim4";
  cfg.assets.checkpoint = checkpoint;
  cfg.assets.vocab = "/nonexistent/bpe_simple_vocab_16e6.txt.gz";
  cfg.assets.mean = "/nonexistent/global_mean.npy";
  cfg.assets.std = "/nonexistent/global_std.npy";
  cfg.text = "Two people walk and wave";
  cfg.length = kFrames;
  return cfg;
}

TEST(BuiltinModel, EmbeddedVocabAndStatsReplaceTheAssetFiles) {
  test::TempDir dir;
  auto mean = torch::linspace(-1, 1, motion::kFeatDim);  // (262,)
  auto std = torch::linspace(0.5, 2, motion::kFeatDim);  // (262,)
  auto path = write_archive(dir, true, mean, std);

  InterGenPipeline pipe(small_model(), path, torch::kCPU);
  ASSERT_TRUE(pipe.has_embedded_vocab());
  ASSERT_TRUE(pipe.has_embedded_stats());
  pipe.set_tokenizer("/nonexistent/bpe.txt.gz");  // not opened: the embedded vocabulary stays
  // words: hands 2, people 3, shake 4, two 5, walk 6; SOT 14, EOT 15
  auto tokens = pipe.tokenize({"Two people walk and wave"});  // (1, 77)
  std::vector<int64_t> head(tokens.data_ptr<int64_t>(), tokens.data_ptr<int64_t>() + 8);
  EXPECT_EQ(head, (std::vector<int64_t>{14, 5, 3, 6, 1, 1, 15, 0}));
  EXPECT_EQ(pipe.unknown_words("Two people walk and wave"), (std::vector<std::string>{"and", "wave"}));
  EXPECT_TRUE(torch::equal(pipe.embedded_normalizer().mean(), mean));

  auto cfg = config_for(path);
  auto r = generate(cfg);
  ASSERT_EQ(r.motion.sizes(), (std::vector<int64_t>{1, kFrames, 2, motion::kFeatDim}));
  EXPECT_TRUE(torch::isfinite(r.motion).all().item<bool>());
  // Denormalised with the embedded statistics: motion = x0 * std + mean.
  auto expect = r.motion_normalised.view({1, kFrames, 2, motion::kFeatDim}) * std + mean;
  EXPECT_LT((r.motion - expect).abs().max().item<double>(), 1e-5);
  // The explicitly set (nonexistent) asset paths are reported as ignored, the unknown words too.
  std::string notes;
  for (const auto& n : r.notes) notes += n + "\n";
  EXPECT_NE(notes.find("assets.vocab '/nonexistent/bpe_simple_vocab_16e6.txt.gz' ignored"), std::string::npos) << notes;
  EXPECT_NE(notes.find("assets.mean"), std::string::npos) << notes;
  EXPECT_NE(notes.find("assets.std"), std::string::npos) << notes;
  EXPECT_NE(notes.find("unknown: and, wave"), std::string::npos) << notes;

  // With the default asset paths nothing is noted about them.
  auto cfg2 = config_for(path);
  cfg2.assets = AssetsConfig{};
  cfg2.assets.checkpoint = path;
  cfg2.text = "two people shake hands";
  auto r2 = generate(cfg2);
  EXPECT_TRUE(r2.notes.empty());
}

TEST(BuiltinModel, ArchiveWithoutEmbeddedAssetsStillNeedsTheBpeFile) {
  test::TempDir dir;
  auto path = write_archive(dir, false, {}, {});
  InterGenPipeline pipe(small_model(), path, torch::kCPU);
  EXPECT_FALSE(pipe.has_embedded_vocab());
  EXPECT_FALSE(pipe.has_embedded_stats());
  auto cfg = config_for(path);
  try {
    GenerationSession s(cfg);
    FAIL() << "expected an error for the missing BPE file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/bpe_simple_vocab_16e6.txt.gz"), std::string::npos) << e.what();
  }
}

// What lf train inherits when it fine-tunes or resumes: the archive's own vocabulary, ids and all.
TEST(BuiltinModel, AnArchivesWordVocabularyIsReadBackForAFineTune) {
  test::TempDir dir;
  auto with = archive_word_vocab(write_archive(dir, true, torch::zeros({262}), torch::ones({262})));
  ASSERT_TRUE(with.has_value());
  const auto built = text::WordTokenizer::build({"two people walk | shake hands"}, kVocab);
  EXPECT_EQ(with->vocab_size(), kVocab);
  EXPECT_EQ(with->encode("two people shake hands"), built.encode("two people shake hands"));
  EXPECT_EQ(with->unknown_words("two people bow"), std::vector<std::string>{"bow"});
  EXPECT_FALSE(archive_word_vocab(write_archive(dir, false, {}, {})).has_value());
}

TEST(BuiltinModel, DamagedJsonMetadataIsAnErrorNotAnArchiveWithoutAssets) {
  test::TempDir dir;
  torch::manual_seed(3);
  model::InterGen net(small_model());
  const std::string path = dir.file("damaged_meta.pt");
  io::save_tensor_archive(path, io::module_state(*net), "{\"format\": \"lf-train-checkpoint\", \"text_vocab\": {");
  try {
    InterGenPipeline pipe(small_model(), path, torch::kCPU);
    FAIL() << "expected an error for the damaged metadata";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("metadata is not valid JSON"), std::string::npos) << msg;
  }
  // Metadata that is not JSON at all (another tool's archive) still means "no embedded assets".
  const std::string other = dir.file("other_meta.pt");
  io::save_tensor_archive(other, io::module_state(*net), "converted by some script");
  InterGenPipeline pipe(small_model(), other, torch::kCPU);
  EXPECT_FALSE(pipe.has_embedded_vocab());
}

TEST(BuiltinModel, ANonAsciiPromptWithoutUnicodeTablesIsANote) {
  // Only a build without utf8proc classifies non-ASCII characters differently from the reference;
  // it says so for such a prompt (and only then).
  test::TempDir dir;
  auto path = write_archive(dir, true, torch::zeros({motion::kFeatDim}), torch::ones({motion::kFeatDim}));
  auto cfg = config_for(path);
  cfg.text = "two people walk caf\xc3\xa9";
  auto r = generate(cfg);
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("no Unicode tables") != std::string::npos;
  EXPECT_EQ(noted, !text::have_unicode_tables());
  cfg.text = "two people walk";
  for (const auto& n : generate(cfg).notes) EXPECT_EQ(n.find("no Unicode tables"), std::string::npos) << n;
}

TEST(BuiltinModel, SampleOptionsThatContradictTheStrategyAreAnError) {
  InterGenPipeline pipe(small_model(), "", torch::kCPU);
  diffusion::DiffusionConfig dc;
  dc.strategy = "ddim4";
  auto cond = torch::zeros({1, small_model().clip_width});
  auto x_T = torch::zeros({1, 8, 2 * motion::kFeatDim});
  auto gen = make_generator(1);
  diffusion::SampleOptions opt;
  EXPECT_EQ(pipe.sample(cond, x_T, dc, opt, &gen).steps_run, 4);  // defaults: the strategy decides
  opt.method = "ddpm";
  try {
    pipe.sample(cond, x_T, dc, opt, &gen);
    FAIL() << "expected an error for method ddpm under ddim4";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SampleOptions.method \"ddpm\" conflicts with diffusion.strategy \"ddim4\""),
              std::string::npos) << e.what();
  }
  opt.method = "ddim";
  opt.eta = 0.5;
  EXPECT_THROW(pipe.sample(cond, x_T, dc, opt, &gen), Error);
}

TEST(BuiltinModel, TheCppApiChecksTargetsLikeTheFileReader) {
  test::TempDir dir;
  auto cfg = config_for(write_archive(dir, true, torch::zeros({motion::kFeatDim}), torch::ones({motion::kFeatDim})));
  GenerationSession session(cfg);
  auto x_T = torch::zeros({1, kFrames, 2 * motion::kFeatDim});
  auto target = [](double metres, int64_t rows) {  // a straight path of `metres` over `rows` frames
    return LeaderTarget{0, guidance::from_polyline(torch::tensor({0.0, 0.0, metres, 0.0}).view({2, 2}),
                                                   metres * guidance::kDefaultFps / (rows - 1), rows)};
  };
  EXPECT_NO_THROW(session.run({"walk"}, x_T, {target(1.0, kFrames)}, 1));
  auto expect = [&](const LeaderTarget& t, const std::string& what) {
    try {
      session.run({"walk"}, x_T, {t}, 1);
      ADD_FAILURE() << "expected an error with '" << what << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect(target(100.0, kFrames), "generate: the target of person 1: the path moves");  // 100 m: centimetres?
  expect(target(1.0, kFrames + 1), "expected one per generated frame");
}

TEST(BuiltinModel, VocabularyOfAnotherTableSizeIsRejected) {
  test::TempDir dir;
  auto path = write_archive(dir, true, torch::zeros({motion::kFeatDim}), torch::ones({motion::kFeatDim}));
  auto m = small_model();
  auto j = word_vocab_json(text::WordTokenizer::build({"a b"}, 32), 77);
  EXPECT_EQ(word_vocab_from_json(j, "x").vocab_size(), 32);
  EXPECT_THROW(word_vocab_from_json(io::Json::object(), "x"), Error);
  m.clip_vocab_size = 32;  // the archive's token table (16 rows) no longer matches either
  EXPECT_THROW(InterGenPipeline(m, path, torch::kCPU), Error);
}

}  // namespace
}  // namespace lf::experiment
