// fuzz/tokenizer_fuzz.cpp — the CLIP tokenizer (text cleaning, ftfy fixes, Unicode classes, BPE)
// on arbitrary bytes, including invalid UTF-8. Needs LF_FUZZ_VOCAB = bpe_simple_vocab_16e6.txt.gz.
#include <cstdlib>
#include <memory>

#include "fuzz/fuzz_support.h"
#include "lf/text/tokenizer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static std::unique_ptr<lf::text::ClipTokenizer> tok = [] {
    const char* vocab = std::getenv("LF_FUZZ_VOCAB");
    if (!vocab) std::abort();  // scripts/fuzz.sh sets it
    return std::make_unique<lf::text::ClipTokenizer>(lf::text::ClipTokenizer::from_file(vocab));
  }();
  return lf::fuzz::run_one(data, size, [](const std::string& b) { (void)tok->tokenize({b}, 77, true); });
}
