// Tests of lf/text/word_tokenizer.h: splitting, id layout (EOT the largest id), unknown words,
// truncation and the vocabulary-size check.
#include <gtest/gtest.h>

#include "lf/core/error.h"
#include "lf/text/word_tokenizer.h"

namespace lf::text {
namespace {

TEST(WordTokenizer, SplitsOnNonAlnumAndLowercases) {
  EXPECT_EQ(WordTokenizer::split_words("Two people, walk-towards each other's  MOVES!2x"),
            (std::vector<std::string>{"two", "people", "walk", "towards", "each", "other", "s", "moves", "2x"}));
  EXPECT_TRUE(WordTokenizer::split_words(" ,;-- ").empty());
}

TEST(WordTokenizer, IdsAreSortedWordsWithSotEotLargest) {
  auto tok = WordTokenizer::build({"walk apart | shake hands", "Walk towards"}, 16);
  EXPECT_EQ(tok.words(), (std::vector<std::string>{"apart", "hands", "shake", "towards", "walk"}));
  EXPECT_EQ(tok.id_of("apart"), 2);
  EXPECT_EQ(tok.id_of("WALK"), 6);
  EXPECT_EQ(tok.sot(), 14);
  EXPECT_EQ(tok.eot(), 15);
  auto t = tok.tokenize({"Shake hands, walk!", "apart"}, 8);  // (2, 8)
  ASSERT_EQ(t.sizes(), (std::vector<int64_t>{2, 8}));
  EXPECT_EQ(t.dtype(), torch::kInt64);
  std::vector<int64_t> row0(t[0].data_ptr<int64_t>(), t[0].data_ptr<int64_t>() + 8);
  EXPECT_EQ(row0, (std::vector<int64_t>{14, 4, 3, 6, 15, 0, 0, 0}));
  // The text tower reads the feature at argmax(token): it must be the EOT position.
  EXPECT_EQ(t.argmax(-1)[0].item<int64_t>(), 4);
  EXPECT_EQ(t.argmax(-1)[1].item<int64_t>(), 2);
  EXPECT_EQ(t.max().item<int64_t>(), tok.vocab_size() - 1);
}

TEST(WordTokenizer, UnknownWordsMapToUnk) {
  auto tok = WordTokenizer::build({"two people dance"}, 8);
  // sorted: dance 2, people 3, two 4
  EXPECT_EQ(tok.encode("two robots dance"), (std::vector<int64_t>{4, WordTokenizer::kUnk, WordTokenizer::kFirstWord}));
  EXPECT_EQ(tok.unknown_words("Two robots, robots and cats"), (std::vector<std::string>{"robots", "and", "cats"}));
  EXPECT_TRUE(tok.unknown_words("people dance").empty());
}

TEST(WordTokenizer, TruncatesLikeClipTokenize) {
  auto tok = WordTokenizer::build({"a b"}, 8);
  std::string longtext;
  for (int i = 0; i < 100; ++i) longtext += (i % 2 ? " b" : " a");
  auto t = tok.tokenize({longtext}, WordTokenizer::kContextLength);  // (1, 77)
  ASSERT_EQ(t.size(1), 77);
  EXPECT_EQ(t[0][0].item<int64_t>(), tok.sot());
  EXPECT_EQ(t[0][76].item<int64_t>(), tok.eot());
  EXPECT_EQ(t[0][75].item<int64_t>(), tok.id_of("a") + ((75 - 1) % 2));  // position 75 holds word 74, an 'a'
  EXPECT_EQ((t == tok.eot()).sum().item<int64_t>(), 1);
  EXPECT_THROW(tok.tokenize({longtext}, 77, /*truncate=*/false), Error);
}

TEST(WordTokenizer, RejectsTooSmallTablesAndBadWords) {
  EXPECT_THROW(WordTokenizer::build({"one two three four five"}, 8), Error);  // 5 + 4 > 8
  EXPECT_NO_THROW(WordTokenizer::build({"one two three four"}, 8));
  EXPECT_THROW(WordTokenizer({"walk", "walk"}, 16), Error);
  EXPECT_THROW(WordTokenizer({"Walk"}, 16), Error);
  EXPECT_THROW(WordTokenizer({"two words"}, 16), Error);
}

}  // namespace
}  // namespace lf::text
