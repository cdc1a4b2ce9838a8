// lf/text/text_clean.h — the text normalisation in front of CLIP's BPE (openai/CLIP
// simple_tokenizer.py): basic_clean = ftfy.fix_text + html.unescape twice + strip, then
// whitespace_clean = collapse \s+ to ' ' + strip, then str.lower(). Also the pre-tokeniser
// (CLIP's regex) that splits the cleaned text into word / number / punctuation pieces.
#pragma once

#include <string>
#include <vector>

namespace lf::text {

/// The string CLIP's regex sees: whitespace_clean(basic_clean(raw)).lower(). `raw` must be
/// UTF-8 (lf::Error otherwise); the result is UTF-8.
std::string clean_text(const std::string& raw);

/// re.findall of CLIP's pattern `<\|startoftext\|>|<\|endoftext\|>|'s|'t|'re|'ve|'m|'ll|'d|
/// [\p{L}]+|[\p{N}]|[^\s\p{L}\p{N}]+` (IGNORECASE) over already-cleaned UTF-8 text.
std::vector<std::string> pretokenize(const std::string& cleaned);

}  // namespace lf::text
