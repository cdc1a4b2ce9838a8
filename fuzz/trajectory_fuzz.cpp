// fuzz/trajectory_fuzz.cpp — lf::guidance::read_trajectory on arbitrary CSV / JSON / NPY files: the
// first byte picks the extension, the rest is the file (written to a per-process temporary file).
#include <unistd.h>

#include <fstream>

#include "fuzz/fuzz_support.h"
#include "lf/guidance/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".csv", ".json", ".npy"};
  const std::string path = "/tmp/lf_fuzz_traj_" + std::to_string(::getpid()) + kExt[data[0] % 3];
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  return lf::fuzz::run_one(data, 0, [&](const std::string&) { (void)lf::guidance::read_trajectory(path, 60); });
}
