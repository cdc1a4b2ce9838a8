// Parity of lf::model::InterGen with the upstream InterGen (golden set intergen-tiny): text
// condition, CLIP tower output, denoiser with and without padding mask. The golden checkpoint is
// converted by the ctest fixture convert_golden_tiny (scripts/convert_intergen.py).
#include <torch/torch.h>

#include <memory>

#include "lf/core/error.h"
#include "lf/io/checkpoint.h"
#include "lf/io/npy.h"
#include "lf/model/intergen.h"
#include "tests/support/testing.h"

namespace {

using lf::model::InterGen;
using lf::model::ModelConfig;
using lf::test::AllClose;

constexpr double kParityTol = 1e-4;      // <= 1e-4 max abs (expect ~1e-6)
constexpr int64_t kTextCondPrompts = 16;  // config.yaml text.text_cond_prompts
constexpr int64_t kClipOutPrompts = 4;    // text.clip_out_prompts
constexpr int64_t kGoldenTensors = 106;   // state_dict_keys.txt

using lf::test::golden;

/// The golden sizes (../shared/golden/intergen-tiny/config.yaml `model:`).
ModelConfig golden_config() { return ModelConfig::golden_tiny(); }

class GoldenTiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = std::make_unique<InterGen>(golden_config());
    report_ = lf::io::load_state_dict(**model_, lf::io::load_tensor_archive(LF_GOLDEN_TINY_ARCHIVE), true);
    (*model_)->eval();
  }
  static void TearDownTestSuite() { model_.reset(); }
  InterGen& model() { return *model_; }
  torch::NoGradGuard no_grad_;
  static std::unique_ptr<InterGen> model_;
  static lf::io::LoadReport report_;
};
std::unique_ptr<InterGen> GoldenTiny::model_;
lf::io::LoadReport GoldenTiny::report_;

void report_error(const char* what, const torch::Tensor& a, const torch::Tensor& b) {
  auto d = lf::test::diff(a, b);
  ::testing::Test::RecordProperty(std::string(what) + "_max_abs", std::to_string(d.max_abs));
  std::printf("[ parity   ] %s: max abs %.3g, max rel %.3g\n", what, d.max_abs, d.max_rel);
}

TEST_F(GoldenTiny, CheckpointLoadsByNameWithNothingMissingOrUnexpected) {
  EXPECT_TRUE(report_.ok()) << report_.describe();
  EXPECT_EQ(report_.loaded, kGoldenTensors);
  EXPECT_EQ(static_cast<int64_t>(lf::io::module_state(*model()).size()), kGoldenTensors);
  // The shared PE module: one table seen under both checkpoint names.
  auto& net = *model()->decoder->net;
  EXPECT_TRUE(net.sequence_pos_encoder->pe.is_same(net.embed_timestep->sequence_pos_encoder->pe));
}

TEST_F(GoldenTiny, TextConditionMatchesUpstream) {
  auto tokens = golden("tokens.npy").narrow(0, 0, kTextCondPrompts).to(torch::kLong);  // (16, 77)
  auto expected = golden("text_cond.npy");                                             // (16, 64)
  auto cond = model()->encode_text(tokens);
  report_error("text_cond", cond, expected);
  EXPECT_TRUE(AllClose(cond, expected, kParityTol));
}

TEST_F(GoldenTiny, ClipTowerOutputMatchesUpstream) {
  auto tokens = golden("tokens.npy").narrow(0, 0, kClipOutPrompts).to(torch::kLong);  // (4, 77)
  auto expected = golden("clip_out.npy");                                             // (4, 77, 64)
  auto feats = model()->clip_features(tokens);
  report_error("clip_out", feats, expected);
  EXPECT_TRUE(AllClose(feats, expected, kParityTol));
}

TEST_F(GoldenTiny, DenoiserWithoutMaskMatchesUpstream) {
  auto out = model()->denoise(golden("den_x.npy"), golden("den_t.npy"), golden("den_cond.npy"));
  auto expected = golden("den_out_nomask.npy");  // (2, 24, 524)
  report_error("den_out_nomask", out, expected);
  EXPECT_TRUE(AllClose(out, expected, kParityTol));
}

TEST_F(GoldenTiny, DenoiserWithMaskMatchesUpstream) {
  auto mask = golden("den_mask.npy").select(-1, 0);  // (2, 24): person a's column, as upstream
  auto out = model()->denoise(golden("den_x.npy"), golden("den_t.npy"), golden("den_cond.npy"), mask);
  auto expected = golden("den_out_mask.npy");
  report_error("den_out_mask", out, expected);
  EXPECT_TRUE(AllClose(out, expected, kParityTol));
}

TEST_F(GoldenTiny, MaskOnlyChangesThePaddedSample) {
  auto x = golden("den_x.npy"), t = golden("den_t.npy"), cond = golden("den_cond.npy");
  auto mask = golden("den_mask.npy").select(-1, 0);  // lens [24, 17]
  auto masked = model()->denoise(x, t, cond, mask);
  auto plain = model()->denoise(x, t, cond);
  // sample 0 has no padding: identical to the no-mask output (upstream: max diff 0.0)
  EXPECT_EQ(lf::test::diff(masked[0], plain[0]).max_abs, 0.0);
  // sample 1 is padded after frame 17: its valid frames change (upstream: 2.018)
  EXPECT_GT(lf::test::diff(masked[1].narrow(0, 0, 17), plain[1].narrow(0, 0, 17)).max_abs, 0.1);
}

TEST_F(GoldenTiny, CfgStyleDoubledBatchMatchesSingleCalls) {
  // The sampler runs [cond; zeros] in one 2B call; each half must equal its own call.
  auto x = golden("den_x.npy"), t = golden("den_t.npy"), cond = golden("den_cond.npy");
  auto both = model()->denoise(torch::cat({x, x}), torch::cat({t, t}), torch::cat({cond, torch::zeros_like(cond)}));
  auto c = model()->denoise(x, t, cond);
  auto u = model()->denoise(x, t, torch::zeros_like(cond));
  EXPECT_TRUE(AllClose(both.narrow(0, 0, 2), c, 1e-5));
  EXPECT_TRUE(AllClose(both.narrow(0, 2, 2), u, 1e-5));
  EXPECT_GT(lf::test::diff(c, u).max_abs, 1e-3);  // the text condition matters
}

}  // namespace
