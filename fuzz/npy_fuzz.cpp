// fuzz/npy_fuzz.cpp — lf::io::parse_npy on arbitrary bytes (headers, dtypes, shapes, truncation).
#include "fuzz/fuzz_support.h"
#include "lf/io/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return lf::fuzz::run_one(data, size, [](const std::string& b) { (void)lf::io::parse_npy(b, "fuzz.npy"); });
}
