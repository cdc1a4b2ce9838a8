#include "lf/text/word_tokenizer.h"

#include <algorithm>
#include <set>

#include "lf/core/error.h"

namespace lf::text {
namespace {

bool is_word_byte(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c >= 0x80;
}

char lower_ascii(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

}  // namespace

WordTokenizer::WordTokenizer(std::vector<std::string> words, int64_t vocab_size)
    : words_(std::move(words)), vocab_size_(vocab_size) {
  const int64_t n = static_cast<int64_t>(words_.size());
  LF_CHECK(vocab_size_ >= n + kNumSpecial,
           "word vocabulary: {} words need a vocab_size (model.clip_vocab_size) of at least {}, got {}", n,
           n + kNumSpecial, vocab_size_);
  for (int64_t i = 0; i < n; ++i) {
    const auto& w = words_[static_cast<size_t>(i)];
    LF_CHECK(!w.empty() && split_words(w) == std::vector<std::string>{w},
             "word vocabulary: entry {} '{}' is not a single lowercase word", i, w);
    LF_CHECK(ids_.emplace(w, kFirstWord + i).second, "word vocabulary: '{}' appears twice", w);
  }
}

WordTokenizer WordTokenizer::build(const std::vector<std::string>& captions, int64_t vocab_size) {
  std::set<std::string> all;
  for (const auto& c : captions)
    for (auto& w : split_words(c)) all.insert(std::move(w));
  return WordTokenizer(std::vector<std::string>(all.begin(), all.end()), vocab_size);
}

std::vector<std::string> WordTokenizer::split_words(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : text) {
    if (is_word_byte(static_cast<unsigned char>(ch))) {
      cur += lower_ascii(ch);
    } else if (!cur.empty()) {
      out.push_back(std::move(cur));
      cur.clear();
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

int64_t WordTokenizer::id_of(const std::string& word) const {
  std::string w;
  for (char ch : word) w += lower_ascii(ch);
  auto it = ids_.find(w);
  return it == ids_.end() ? kUnk : it->second;
}

std::vector<int64_t> WordTokenizer::encode(const std::string& text) const {
  std::vector<int64_t> ids;
  for (const auto& w : split_words(text)) {
    auto it = ids_.find(w);
    ids.push_back(it == ids_.end() ? kUnk : it->second);
  }
  return ids;
}

std::vector<std::string> WordTokenizer::unknown_words(const std::string& text) const {
  std::vector<std::string> out;
  for (const auto& w : split_words(text))
    if (ids_.count(w) == 0 && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
  return out;
}

torch::Tensor WordTokenizer::tokenize(const std::vector<std::string>& texts, int64_t context_length,
                                      bool truncate) const {
  LF_CHECK(context_length >= 2, "word tokenizer: context length {} leaves no room for SOT and EOT", context_length);
  auto out = torch::full({static_cast<int64_t>(texts.size()), context_length}, kPad, torch::kInt64);  // (N, L)
  auto acc = out.accessor<int64_t, 2>();
  for (size_t i = 0; i < texts.size(); ++i) {
    std::vector<int64_t> row{sot()};
    for (int64_t id : encode(texts[i])) row.push_back(id);
    row.push_back(eot());
    if (static_cast<int64_t>(row.size()) > context_length) {
      LF_CHECK(truncate, "word tokenizer: prompt '{}' has {} tokens, more than the context length {}", texts[i],
               row.size(), context_length);
      row.resize(static_cast<size_t>(context_length));
      row.back() = eot();
    }
    for (size_t j = 0; j < row.size(); ++j) acc[static_cast<int64_t>(i)][static_cast<int64_t>(j)] = row[j];
  }
  return out;
}

}  // namespace lf::text
