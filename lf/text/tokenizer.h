// lf/text/tokenizer.h — CLIP's byte-level BPE tokenizer (openai/CLIP simple_tokenizer.py +
// clip.tokenize): reads bpe_simple_vocab_16e6.txt.gz, cleans text (text_clean.h), splits it with
// CLIP's regex, maps UTF-8 bytes to CLIP's byte-unicode symbols and applies the merges by rank.
#pragma once

#include "lf/text/text_clean.h"

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace lf::text {

class ClipTokenizer {
 public:
  static constexpr int64_t kSot = 49406;          ///< <|startoftext|>
  static constexpr int64_t kEot = 49407;          ///< <|endoftext|>
  static constexpr int64_t kVocabSize = 49408;    ///< 256 bytes x2 + 48894 merges + 2 specials
  static constexpr int64_t kNumMerges = 49152 - 256 - 2;
  static constexpr int64_t kContextLength = 77;

  /// Loads the gzip'd merge list (lf::Error naming the file if missing, unreadable or malformed).
  static ClipTokenizer from_file(const std::string& bpe_gz_path);

  /// BPE ids of clean_text(text), without SOT/EOT (SimpleTokenizer.encode).
  std::vector<int64_t> encode(const std::string& text) const;
  /// clip.tokenize: (N, L) int64, rows [SOT] + ids + [EOT] zero-padded to L. Longer rows: with
  /// `truncate` cut to L with the last id set to EOT, else lf::Error naming the prompt.
  torch::Tensor tokenize(const std::vector<std::string>& texts, int64_t context_length = kContextLength,
                         bool truncate = true) const;  // (N, L) int64

  int64_t vocab_size() const { return static_cast<int64_t>(vocab_.size()); }
  /// Token string of an id (byte-unicode symbols, '</w>' marks a word end).
  const std::string& token(int64_t id) const;
  /// Id of a token string, -1 if absent.
  int64_t id_of(const std::string& token) const;

 private:
  ClipTokenizer() = default;
  std::vector<int64_t> bpe(const std::string& piece) const;

  std::vector<std::string> vocab_;                       // id -> token
  std::unordered_map<std::string, int64_t> encoder_;     // token -> id (last duplicate wins)
  std::unordered_map<uint64_t, std::pair<int64_t, int64_t>> ranks_;  // (a,b) -> (rank, merged id)
  int64_t byte_id_[256] = {};      // byte -> id of its symbol
  int64_t byte_end_id_[256] = {};  // byte -> id of its symbol + "</w>"
  struct Cache {
    std::mutex mu;
    std::unordered_map<std::string, std::vector<int64_t>> map;
  };
  std::shared_ptr<Cache> cache_ = std::make_shared<Cache>();
};

}  // namespace lf::text
