// tests/apps/cli_support.h — what the CLI test files share: running the built lf program (or any
// command) with its output and exit code, the golden tiny checkpoint converted once per test
// binary, the tiny-model generate command line, and a file's bytes.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/testing.h"

namespace lf::test::cli {

struct RunResult {
  int code;
  std::string out;  // stdout + stderr
};

inline RunResult run_command(const std::string& command) {
  std::string cmd = command + " 2>&1";
  RunResult r{-1, ""};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline RunResult run(const std::string& args) { return run_command(std::string(LF_CLI_PATH) + " " + args); }

inline std::string golden() { return lf::test::shared_path("golden/intergen-tiny"); }

/// Converts the golden checkpoint once per test binary.
inline const std::string& converted_tiny() {
  static std::string path = [] {
    static lf::test::TempDir dir;
    std::string out = dir.file("tiny.pt");
    std::string py = LF_PYTHON;  // found by CMake (tests/model/find_python_torch.cmake)
    std::string cmd = py + " " + lf::test::source_path("scripts/convert_intergen.py") + " " + golden() + "/checkpoint.ckpt " + out +
                      " > /dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return out;
  }();
  return path;
}

/// The tiny-model generate command line (length 60, DDIM-50) plus `extra`, writing to `out`.
// The matmul attention path on every libtorch: a random-weight model amplifies fused attention's last
// bits (libtorch >= 2.1 picks it under `auto`) into another sample, and the thresholds below are
// for this one.
inline std::string tiny_generate(const std::string& extra, const std::string& out) {
  return "generate --config " + lf::test::source_path("configs/generate/tiny.yaml") + " --checkpoint " + converted_tiny() +
         " --set length=60 --seed 3 --set inference.attention=matmul --quiet " + extra + " --out " + out;
}

inline std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace lf::test::cli
