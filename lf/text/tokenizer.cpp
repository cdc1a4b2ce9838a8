// lf/text/tokenizer.cpp — vocabulary loading, byte-level BPE and clip.tokenize (see tokenizer.h).
#include "lf/text/tokenizer.h"

#include "lf/core/error.h"
#include "lf/io/atomic_file.h"
#include "lf/io/gzip.h"
#include "lf/text/unicode.h"

#include <fstream>
#include <limits>

namespace lf::text {
namespace {

const char* const kEndOfWord = "</w>";

std::string read_gzip(const std::string& path) {
  LF_CHECK(std::ifstream(path).good(), "CLIP BPE vocabulary '{}': cannot open file (expected "
           "bpe_simple_vocab_16e6.txt.gz)", path);
  const auto bytes = io::read_file(path);
  LF_CHECK(io::is_gzip(bytes), "CLIP BPE vocabulary '{}': not gzip data (expected bpe_simple_vocab_16e6.txt.gz)", path);
  return io::gunzip(bytes, "CLIP BPE vocabulary '" + path + "'");
}

// CLIP's bytes_to_unicode(): printable bytes map to themselves, the rest to U+0100 onwards.
// Returns the code points in vocabulary order (index i = symbol of vocab id i) and byte -> index.
void byte_symbols(std::vector<char32_t>& order, int (&index_of_byte)[256]) {
  std::vector<int> bs;
  for (int b = '!'; b <= '~'; ++b) bs.push_back(b);
  for (int b = 0xA1; b <= 0xAC; ++b) bs.push_back(b);
  for (int b = 0xAE; b <= 0xFF; ++b) bs.push_back(b);
  std::vector<char32_t> cs(bs.begin(), bs.end());
  bool used[256] = {};
  for (int b : bs) used[b] = true;
  int n = 0;
  for (int b = 0; b < 256; ++b) {
    if (!used[b]) {
      bs.push_back(b);
      cs.push_back(static_cast<char32_t>(256 + n++));
    }
  }
  order = cs;
  for (size_t i = 0; i < bs.size(); ++i) index_of_byte[bs[i]] = static_cast<int>(i);
}

uint64_t pair_key(int64_t a, int64_t b) { return (static_cast<uint64_t>(a) << 32) | static_cast<uint64_t>(b); }

}  // namespace

ClipTokenizer ClipTokenizer::from_file(const std::string& path) {
  const std::string data = read_gzip(path);
  utf8_to_u32(data, "CLIP BPE vocabulary '" + path + "'");  // validates UTF-8
  std::vector<std::string> lines;
  for (size_t i = 0; i <= data.size();) {
    size_t e = data.find('\n', i);
    if (e == std::string::npos) e = data.size();
    lines.push_back(data.substr(i, e - i));
    i = e + 1;
  }
  LF_CHECK(static_cast<int64_t>(lines.size()) >= kNumMerges + 1,
           "CLIP BPE vocabulary '{}': {} lines, expected a header line and at least {} merges", path,
           lines.size(), kNumMerges);

  ClipTokenizer t;
  std::vector<char32_t> order;
  int index_of_byte[256];
  byte_symbols(order, index_of_byte);
  for (char32_t c : order) t.vocab_.push_back(u32_to_utf8(U32(1, c)));
  for (char32_t c : order) t.vocab_.push_back(u32_to_utf8(U32(1, c)) + kEndOfWord);
  std::vector<std::pair<std::string, std::string>> merges;
  for (int64_t m = 1; m <= kNumMerges; ++m) {
    const std::string& line = lines[static_cast<size_t>(m)];
    const size_t sp = line.find(' ');
    LF_CHECK(sp != std::string::npos && sp > 0 && sp + 1 < line.size() &&
                 line.find(' ', sp + 1) == std::string::npos,
             "CLIP BPE vocabulary '{}': line {}: got '{}', expected a merge 'left right'", path, m + 1, line);
    merges.emplace_back(line.substr(0, sp), line.substr(sp + 1));
    t.vocab_.push_back(merges.back().first + merges.back().second);
  }
  t.vocab_.push_back("<|startoftext|>");
  t.vocab_.push_back("<|endoftext|>");
  for (size_t i = 0; i < t.vocab_.size(); ++i) t.encoder_[t.vocab_[i]] = static_cast<int64_t>(i);
  for (int b = 0; b < 256; ++b) {
    t.byte_id_[b] = t.encoder_.at(t.vocab_[static_cast<size_t>(index_of_byte[b])]);
    t.byte_end_id_[b] = t.encoder_.at(t.vocab_[static_cast<size_t>(index_of_byte[b] + 256)]);
  }
  for (size_t r = 0; r < merges.size(); ++r) {
    const auto a = t.encoder_.find(merges[r].first);
    const auto b = t.encoder_.find(merges[r].second);
    if (a == t.encoder_.end() || b == t.encoder_.end()) continue;  // can never apply
    t.ranks_[pair_key(a->second, b->second)] = {static_cast<int64_t>(r),
                                                t.encoder_.at(merges[r].first + merges[r].second)};
  }
  LF_CHECK(t.vocab_size() == kVocabSize && t.encoder_.at("<|startoftext|>") == kSot &&
               t.encoder_.at("<|endoftext|>") == kEot,
           "CLIP BPE vocabulary '{}': built {} tokens, expected {} with SOT {} / EOT {}", path,
           t.vocab_size(), kVocabSize, kSot, kEot);
  return t;
}

const std::string& ClipTokenizer::token(int64_t id) const {
  LF_CHECK(id >= 0 && id < vocab_size(), "CLIP token id {} out of range [0, {})", id, vocab_size());
  return vocab_[static_cast<size_t>(id)];
}

int64_t ClipTokenizer::id_of(const std::string& tok) const {
  const auto it = encoder_.find(tok);
  return it == encoder_.end() ? -1 : it->second;
}

std::vector<int64_t> ClipTokenizer::bpe(const std::string& piece) const {
  if (piece == "<|startoftext|>") return {kSot};
  if (piece == "<|endoftext|>") return {kEot};
  {
    std::lock_guard<std::mutex> lock(cache_->mu);
    const auto it = cache_->map.find(piece);
    if (it != cache_->map.end()) return it->second;
  }
  std::vector<int64_t> word;
  for (size_t i = 0; i < piece.size(); ++i) {
    const auto b = static_cast<unsigned char>(piece[i]);
    word.push_back(i + 1 == piece.size() ? byte_end_id_[b] : byte_id_[b]);
  }
  while (word.size() > 1) {
    int64_t best_rank = std::numeric_limits<int64_t>::max();
    std::pair<int64_t, int64_t> best{-1, -1};
    int64_t merged = -1;
    for (size_t i = 0; i + 1 < word.size(); ++i) {
      const auto it = ranks_.find(pair_key(word[i], word[i + 1]));
      if (it != ranks_.end() && it->second.first < best_rank) {
        best_rank = it->second.first;
        best = {word[i], word[i + 1]};
        merged = it->second.second;
      }
    }
    if (merged < 0) break;
    std::vector<int64_t> next;
    next.reserve(word.size());
    for (size_t i = 0; i < word.size();) {  // merge every occurrence, left to right
      if (i + 1 < word.size() && word[i] == best.first && word[i + 1] == best.second) {
        next.push_back(merged);
        i += 2;
      } else {
        next.push_back(word[i++]);
      }
    }
    word.swap(next);
  }
  std::lock_guard<std::mutex> lock(cache_->mu);
  cache_->map.emplace(piece, word);
  return word;
}

std::vector<int64_t> ClipTokenizer::encode(const std::string& text) const {
  std::vector<int64_t> ids;
  for (const std::string& piece : pretokenize(clean_text(text))) {
    const std::vector<int64_t> part = bpe(piece);
    ids.insert(ids.end(), part.begin(), part.end());
  }
  return ids;
}

torch::Tensor ClipTokenizer::tokenize(const std::vector<std::string>& texts, int64_t context_length,
                                      bool truncate) const {
  LF_CHECK(context_length >= 2, "tokenize: context_length {} must be >= 2 (SOT and EOT)", context_length);
  const auto n = static_cast<int64_t>(texts.size());
  torch::Tensor out = torch::zeros({n, context_length}, torch::kInt64);  // (N, L)
  auto acc = out.accessor<int64_t, 2>();
  for (int64_t i = 0; i < n; ++i) {
    std::vector<int64_t> ids{kSot};
    const std::vector<int64_t> body = encode(texts[static_cast<size_t>(i)]);
    ids.insert(ids.end(), body.begin(), body.end());
    ids.push_back(kEot);
    if (static_cast<int64_t>(ids.size()) > context_length) {
      LF_CHECK(truncate, "tokenize: prompt {} ('{}') has {} tokens, more than context length {}", i,
               texts[static_cast<size_t>(i)], ids.size(), context_length);
      ids.resize(static_cast<size_t>(context_length));
      ids.back() = kEot;
    }
    for (size_t k = 0; k < ids.size(); ++k) acc[i][static_cast<int64_t>(k)] = ids[k];
  }
  return out;
}

}  // namespace lf::text
