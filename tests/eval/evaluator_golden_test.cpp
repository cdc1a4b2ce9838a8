// Parity of lf::eval::InterCLIP with the upstream evaluator (golden set intergen-tiny, README
// sections evaluator.ckpt / eval_*.npy): motion and text embeddings and the wrapper's sorted
// co-embeddings. The checkpoint is converted by the ctest fixture convert_golden_evaluator.
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "lf/core/error.h"
#include "lf/eval/evaluator.h"
#include "lf/io/checkpoint.h"
#include "lf/io/npy.h"
#include "tests/support/testing.h"

namespace {

using lf::eval::EvaluatorConfig;
using lf::eval::InterCLIP;

constexpr double kParityRelTol = 1e-4;          // max|a-b| / max|b| <= 1e-4 (expect ~1e-6)
constexpr int64_t kEvaluatorTensors = 63;       // evaluator_state_dict_keys.txt
constexpr double kGoldenLatentScale = 3.162553; // README: latent_scale = 3.162553
constexpr int64_t kCoBatch = 3;                 // eval_motions rows; the first 3 prompts are paired

using lf::test::golden;

class EvaluatorGolden : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = std::make_unique<InterCLIP>(EvaluatorConfig::golden_tiny());
    report_ = lf::io::load_state_dict(**model_, lf::io::load_tensor_archive(LF_GOLDEN_EVALUATOR_ARCHIVE), true);
  }
  static void TearDownTestSuite() { model_.reset(); }
  InterCLIP& model() { return *model_; }
  torch::NoGradGuard no_grad_;
  static std::unique_ptr<InterCLIP> model_;
  static lf::io::LoadReport report_;
};
std::unique_ptr<InterCLIP> EvaluatorGolden::model_;
lf::io::LoadReport EvaluatorGolden::report_;

::testing::AssertionResult RelClose(const char* what, const torch::Tensor& a, const torch::Tensor& b) {
  if (a.sizes() != b.sizes())
    return ::testing::AssertionFailure() << what << ": shape " << a.sizes() << " vs " << b.sizes();
  auto d = lf::test::diff(a, b);
  std::printf("[ parity   ] %s: max abs %.3g, max rel %.3g\n", what, d.max_abs, d.max_rel);
  if (d.max_rel <= kParityRelTol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": max rel " << d.max_rel << " > " << kParityRelTol;
}

TEST_F(EvaluatorGolden, CheckpointLoadsByNameAndIsTaggedInterClip) {
  EXPECT_TRUE(report_.ok()) << report_.describe();
  EXPECT_EQ(report_.loaded, kEvaluatorTensors);
  EXPECT_EQ(static_cast<int64_t>(lf::io::module_state(*model()).size()), kEvaluatorTensors);
  EXPECT_NEAR(model()->latent_scale.item<double>(), kGoldenLatentScale, 1e-6);
  const std::string meta = lf::io::load_tensor_archive_meta(LF_GOLDEN_EVALUATOR_ARCHIVE);
  EXPECT_NE(meta.find("\"model\": \"InterCLIP\""), std::string::npos) << meta;
  // The motion encoder's PE buffer is the upstream sinusoid table (not a random parameter).
  auto pe = model()->motion_encoder->sequence_pos_encoder->pe;
  EXPECT_EQ(pe.size(0), lf::eval::kEvalPosEncLen);
  EXPECT_NEAR(pe[1][0].item<double>(), std::sin(1.0), 1e-6);
}

TEST_F(EvaluatorGolden, MotionEmbeddingsMatchInInputOrder) {
  auto emb = model()->encode_motion(golden("eval_motions.npy"), golden("eval_lens.npy"));  // (3, 512)
  EXPECT_TRUE(RelClose("eval_motion_emb", emb, golden("eval_motion_emb.npy")));
  // Norm = latent_scale for every row.
  EXPECT_TRUE(lf::test::AllClose(emb.norm(2, 1), torch::full({emb.size(0)}, kGoldenLatentScale), 1e-5));
}

TEST_F(EvaluatorGolden, PaddingFramesDoNotChangeTheMotionEmbedding) {
  auto motions = golden("eval_motions.npy"), lens = golden("eval_lens.npy");
  auto base = model()->encode_motion(motions, lens);
  auto noisy = motions.clone();
  for (int64_t b = 0; b < motions.size(0); ++b) {
    const int64_t len = lens[b].item<int64_t>();
    noisy[b].narrow(0, len, motions.size(1) - len).normal_();  // garbage after the valid frames
  }
  EXPECT_TRUE(lf::test::AllClose(model()->encode_motion(noisy, lens), base, 1e-5));
  // ... but valid frames do: changing frame 0 of sample 0 moves its embedding.
  noisy[0][0].add_(1.0);
  EXPECT_GT((model()->encode_motion(noisy, lens)[0] - base[0]).abs().max().item<double>(), 1e-3);
}

TEST_F(EvaluatorGolden, TextEmbeddingsMatch) {
  auto emb = model()->encode_text(golden("eval_tokens.npy"));  // (6, 512)
  EXPECT_TRUE(RelClose("eval_text_emb", emb, golden("eval_text_emb.npy")));
}

TEST_F(EvaluatorGolden, CoEmbeddingsAreSortedByLengthLikeTheWrapper) {
  auto tokens = golden("eval_tokens.npy").narrow(0, 0, kCoBatch);
  auto co = model()->co_embeddings(golden("eval_motions.npy"), golden("eval_lens.npy"), tokens);
  EXPECT_TRUE(torch::equal(co.order, golden("eval_co_order.npy").to(torch::kLong))) << co.order;
  EXPECT_TRUE(RelClose("eval_co_motion_emb", co.motion_emb, golden("eval_co_motion_emb.npy")));
  EXPECT_TRUE(RelClose("eval_co_text_emb", co.text_emb, golden("eval_co_text_emb.npy")));
  auto only = model()->motion_embeddings(golden("eval_motions.npy"), golden("eval_lens.npy"));
  EXPECT_TRUE(RelClose("eval_motion_only_emb", only, golden("eval_motion_only_emb.npy")));
}

TEST_F(EvaluatorGolden, InvalidInputsThrowOneClearError) {
  auto motions = golden("eval_motions.npy"), lens = golden("eval_lens.npy");
  EXPECT_THROW(model()->encode_motion(motions.narrow(2, 0, 520), lens), lf::Error);  // not 524 wide
  EXPECT_THROW(model()->encode_motion(motions, lens.narrow(0, 0, 2)), lf::Error);    // B mismatch
  EXPECT_THROW(model()->encode_motion(motions, lens.to(torch::kFloat)), lf::Error);  // float lens
  EXPECT_THROW(model()->encode_motion(motions, -lens), lf::Error);                  // negative
  EXPECT_THROW(model()->encode_text(torch::full({1, 77}, 49408, torch::kLong)), lf::Error);  // id >= vocab
  EXPECT_THROW(model()->encode_text(torch::zeros({1, 78}, torch::kLong)), lf::Error);        // > context
  EXPECT_THROW(model()->co_embeddings(motions, lens, golden("eval_tokens.npy")), lf::Error);  // 6 texts, 3 motions
}

TEST(EvaluatorConfigTest, FactoriesHoldTheReferenceSizes) {
  auto r = EvaluatorConfig::released();
  EXPECT_EQ(r.latent_dim, 1024);
  EXPECT_EQ(r.num_layers, 8);
  EXPECT_EQ(r.clip_width, 768);
  EXPECT_EQ(r.text_enc_layers, 8);
  EXPECT_EQ(r.input_dim, 258);
  auto t = EvaluatorConfig::golden_tiny();
  EXPECT_EQ(t.clip_width, 8);
  EXPECT_EQ(t.text_enc_heads, 2);
  t.num_heads = 5;  // 64 % 5 != 0
  EXPECT_THROW(t.validate(), lf::Error);
}

TEST(EvaluatorConfigTest, ReleasedKeyNamesOfSpecAppendixA2MapByName) {
  // The 207 released keys (spec Appendix A.2, "model." prefix) against an InterCLIP with the
  // released depth (8 + 8 layers) at small widths: same names, same count.
  std::ifstream in(lf::test::shared_path("reference/intergen-spec.md"));
  std::string line;
  std::set<std::string> released;
  bool in_a2 = false, in_block = false;
  while (std::getline(in, line)) {
    if (line.rfind("## Appendix A.2", 0) == 0) in_a2 = true;
    else if (in_a2 && line.rfind("```", 0) == 0) {
      if (in_block) break;
      in_block = true;
    } else if (in_block && line.rfind("model.", 0) == 0) {
      std::istringstream ss(line);
      std::string key;
      ss >> key;
      released.insert(key.substr(6));
    }
  }
  ASSERT_EQ(released.size(), 207u);
  auto cfg = EvaluatorConfig::golden_tiny();
  cfg.num_layers = 8;
  cfg.text_enc_layers = 8;
  InterCLIP m(cfg);
  std::set<std::string> ours;
  for (const auto& kv : lf::io::module_state(*m)) ours.insert(kv.first);
  EXPECT_EQ(ours, released);
}

TEST(LengthOrderTest, IsNumpyArgsortReversed) {
  // argsort([5, 9, 5, 1]) (stable) = [3, 0, 2, 1]; reversed = [1, 2, 0, 3].
  auto o = lf::eval::length_order(torch::tensor({5, 9, 5, 1}, torch::kLong));
  EXPECT_TRUE(torch::equal(o, torch::tensor({1, 2, 0, 3}, torch::kLong))) << o;
}

}  // namespace
