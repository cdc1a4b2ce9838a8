// tests/text/tokenizer_golden_test.cpp — parity of the CLIP tokenizer with the golden set
// (intergen-tiny: clip.tokenize(prompts, truncate=True) of openai/CLIP with ftfy 6.3.1): every
// prompt's ids, the ftfy-fixed and cleaned strings, untruncated id lists and truncation.
#include "lf/text/ftfy_fix.h"
#include "lf/text/tokenizer.h"
#include "lf/text/unicode.h"
#include "tests/support/testing.h"
#include "tests/text/mini_json.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace lf::text {
namespace {

namespace js = lf::test::json;

const ClipTokenizer& tokenizer() {
  static const ClipTokenizer t =
      ClipTokenizer::from_file(lf::test::shared_path("data/clip/bpe_simple_vocab_16e6.txt.gz"));
  return t;
}

std::vector<std::string> prompts() {
  std::vector<std::string> out;
  for (const auto& v : js::parse_file(lf::test::shared_path("golden/intergen-tiny/prompts.json")).arr)
    out.push_back(v.str);
  return out;
}

const js::Value& meta() {
  static const js::Value m = js::parse_file(lf::test::shared_path("golden/intergen-tiny/tokens_meta.json"));
  return m;
}

TEST(ClipTokenizerGolden, AllPromptsGiveTheGoldenIds) {
  const auto texts = prompts();
  const auto expected = js::read_npy_i4_2d(lf::test::shared_path("golden/intergen-tiny/tokens.npy"));
  ASSERT_EQ(texts.size(), 123u);
  ASSERT_EQ(expected.size(), texts.size());
  const torch::Tensor got = tokenizer().tokenize(texts);  // (123, 77) int64
  ASSERT_EQ(got.sizes(), (std::vector<int64_t>{123, 77}));
  ASSERT_EQ(got.scalar_type(), torch::kInt64);
  auto acc = got.accessor<int64_t, 2>();
  int matched = 0;
  for (size_t i = 0; i < texts.size(); ++i) {
    bool same = true;
    for (int64_t k = 0; k < 77; ++k) same = same && acc[i][k] == expected[i][static_cast<size_t>(k)];
    matched += same;
    EXPECT_TRUE(same) << "prompt " << i << ": '" << texts[i] << "'";
  }
  std::printf("[golden] CLIP token parity: %d/%zu prompts exact\n", matched, texts.size());
  EXPECT_EQ(matched, 123);
}

TEST(ClipTokenizerGolden, FtfyStageMatchesFtfy631) {
  int changed = 0;
  for (const auto& e : meta().arr) {
    const std::string fixed = u32_to_utf8(ftfy_fix_text(utf8_to_u32(e.at("text").str)));
    EXPECT_EQ(fixed, e.at("ftfy_fixed").str) << "prompt " << e.at("index").num;
    changed += e.at("ftfy_changed").b;
    EXPECT_EQ(fixed != e.at("text").str, e.at("ftfy_changed").b) << "prompt " << e.at("index").num;
  }
  EXPECT_EQ(changed, 11);
}

TEST(ClipTokenizerGolden, CleanTextMatchesTheStringTheRegexSees) {
  for (const auto& e : meta().arr)
    EXPECT_EQ(clean_text(e.at("text").str), e.at("cleaned").str) << "prompt " << e.at("index").num;
}

TEST(ClipTokenizerGolden, UntruncatedIdsAndTruncationPoints) {
  int truncated = 0;
  for (const auto& e : meta().arr) {
    std::vector<int64_t> ids{ClipTokenizer::kSot};
    for (int64_t id : tokenizer().encode(e.at("text").str)) ids.push_back(id);
    ids.push_back(ClipTokenizer::kEot);
    std::vector<int64_t> want;
    for (const auto& v : e.at("tokens_untruncated").arr) want.push_back(static_cast<int64_t>(v.num));
    EXPECT_EQ(ids, want) << "prompt " << e.at("index").num;
    EXPECT_EQ(static_cast<double>(ids.size()), e.at("n_tokens_untruncated").num);
    const bool is_trunc = ids.size() > 77;
    EXPECT_EQ(is_trunc, e.at("truncated").b);
    truncated += is_trunc;
    // eot_index = tokens.argmax(-1): the EOT position of the (possibly truncated) row.
    const torch::Tensor row = tokenizer().tokenize({e.at("text").str});  // (1, 77)
    EXPECT_EQ(row.argmax(-1).item<int64_t>(), static_cast<int64_t>(e.at("eot_index").num));
    if (is_trunc) {
      EXPECT_EQ(row[0][76].item<int64_t>(), ClipTokenizer::kEot);
      for (int64_t k = 0; k < 76; ++k) EXPECT_EQ(row[0][k].item<int64_t>(), ids[static_cast<size_t>(k)]);
    }
  }
  EXPECT_EQ(truncated, 5);
}

}  // namespace
}  // namespace lf::text
