// fuzz/bvh_fuzz.cpp — lf::io::parse_bvh on arbitrary text (hierarchy, channels, motion block).
#include "fuzz/fuzz_support.h"
#include "lf/io/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return lf::fuzz::run_one(data, size, [](const std::string& b) { (void)lf::io::parse_bvh(b, "fuzz.bvh"); });
}
