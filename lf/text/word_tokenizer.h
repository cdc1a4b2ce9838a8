// lf/text/word_tokenizer.h — a small word-level vocabulary for models that carry their own text
// vocabulary (the built-in model, models/README.md) instead of CLIP's BPE file: lowercase ASCII,
// split on every byte that is not an ASCII letter or digit (bytes >= 0x80 count as letters, so
// UTF-8 words stay whole), one id per word. Ids are laid out for the CLIP text tower of
// lf::model::InterGen, which reads the text feature at argmax(token):
//   0 = pad, 1 = unknown word, 2 .. 2+n-1 = the words (sorted), vocab_size-2 = SOT, vocab_size-1 = EOT
// so EOT is always the largest id, and vocab_size equals model.clip_vocab_size.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace lf::text {

class WordTokenizer {
 public:
  static constexpr int64_t kPad = 0;
  static constexpr int64_t kUnk = 1;
  static constexpr int64_t kFirstWord = 2;
  static constexpr int64_t kNumSpecial = 4;  ///< pad, unk, SOT, EOT
  static constexpr int64_t kContextLength = 77;

  /// `words` (distinct, non-empty, already lowercase split pieces) get ids 2.. in the given order;
  /// vocab_size is the embedding table size (>= words + 4). lf::Error otherwise.
  WordTokenizer(std::vector<std::string> words, int64_t vocab_size);

  /// The sorted distinct words of `captions` (split_words of each), as a vocabulary of
  /// `vocab_size` ids; lf::Error when they do not fit (the message names both counts).
  static WordTokenizer build(const std::vector<std::string>& captions, int64_t vocab_size);

  /// Lowercased words of `text` in order (empty pieces dropped).
  static std::vector<std::string> split_words(const std::string& text);

  /// Word ids of `text`, unknown words -> kUnk (no SOT / EOT).
  std::vector<int64_t> encode(const std::string& text) const;
  /// Words of `text` that are not in the vocabulary (each once, in order of appearance).
  std::vector<std::string> unknown_words(const std::string& text) const;
  /// (N, L) int64, rows [SOT] + ids + [EOT] padded with kPad. Longer rows: with `truncate` cut
  /// to L with the last id set to EOT (as clip.tokenize), else lf::Error naming the prompt.
  torch::Tensor tokenize(const std::vector<std::string>& texts, int64_t context_length = kContextLength,
                         bool truncate = true) const;  // (N, L) int64

  int64_t vocab_size() const { return vocab_size_; }
  int64_t sot() const { return vocab_size_ - 2; }
  int64_t eot() const { return vocab_size_ - 1; }
  const std::vector<std::string>& words() const { return words_; }
  /// Id of a word (after lowercasing), kUnk if absent.
  int64_t id_of(const std::string& word) const;

 private:
  std::vector<std::string> words_;
  std::unordered_map<std::string, int64_t> ids_;
  int64_t vocab_size_ = 0;
};

}  // namespace lf::text
