// fuzz/fuzz_support.h — shared by the libFuzzer targets: runs a parser on the fuzzer's bytes and
// accepts exactly one outcome for bad input, lf::Error (the one-line user error). Anything else
// that escapes — c10::Error, std::out_of_range, a bad_alloc from a size read from the input — is
// a finding: it is rethrown, libFuzzer reports it as a crash and saves the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "lf/core/error.h"

namespace lf::fuzz {

template <class F>
int run_one(const uint8_t* data, size_t size, F&& parse) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    parse(bytes);
  } catch (const lf::Error&) {
    // the expected answer to bad input
  }
  return 0;
}

}  // namespace lf::fuzz
