// The allocator settings of lf/core/allocator.h, which every test binary applies before main
// (tests/support/testing.cpp), seen in what they are for: a denoiser call of the built-in model's
// sizes reuses freed memory instead of faulting in fresh pages.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <torch/torch.h>

#include <cstdlib>

#include "lf/core/allocator.h"
#include "lf/model/intergen.h"
#include "tests/support/testing.h"

namespace {

/// Whether this run's environment chose the allocator's settings itself (the tests then skip).
bool environment_sets_allocator() {
  return std::getenv("LF_MALLOC") || std::getenv("GLIBC_TUNABLES") || std::getenv("MALLOC_MMAP_THRESHOLD_") ||
         std::getenv("MALLOC_TRIM_THRESHOLD_");
}

int64_t minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

TEST(CpuAllocator, TheSettingsAreAppliedUnlessTheUserSetsGlibcsOwn) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "not glibc";
#else
  if (environment_sets_allocator()) GTEST_SKIP() << "the environment sets the allocator";
  const auto r = lf::tune_cpu_allocator();
  EXPECT_TRUE(r.applied);
  EXPECT_EQ(r.mmap_threshold, lf::kMmapThresholdBytes);
  EXPECT_EQ(r.trim_threshold, lf::kTrimThresholdBytes);
  setenv("MALLOC_TRIM_THRESHOLD_", "1000000", 1);  // read by glibc at start only: here it only says "mine"
  EXPECT_FALSE(lf::tune_cpu_allocator().applied);
  unsetenv("MALLOC_TRIM_THRESHOLD_");
  setenv("LF_MALLOC", "default", 1);
  EXPECT_FALSE(lf::tune_cpu_allocator().applied);
  unsetenv("LF_MALLOC");
  EXPECT_TRUE(lf::tune_cpu_allocator().applied);
#endif
}

TEST(CpuAllocator, DenoiserCallsReuseFreedMemory) {
  if (environment_sets_allocator()) GTEST_SKIP() << "the environment sets the allocator";
  // configs/model/builtin.yaml's denoiser sizes, 150 frames, the CFG batch of one sample.
  auto c = lf::model::ModelConfig::golden_tiny();
  c.num_layers = 3;
  c.latent_dim = 128;
  c.ff_size = 256;
  c.clip_width = 128;
  c.clip_vocab_size = 100;
  c.clip_context_length = 12;
  lf::model::InterGen m(c);
  torch::NoGradGuard no_grad;
  for (auto& p : m->parameters()) p.normal_(0, 0.02);
  auto x = torch::randn({2, 150, 2 * c.input_dim});                     // (2, 150, 524)
  auto t = torch::full({2}, 500, torch::kInt64);
  auto cond = torch::randn({2, c.clip_width});                           // (2, 128)
  for (int i = 0; i < 3; ++i) m->denoise(x, t, cond);                    // warm-up
  constexpr int kCalls = 10;
  const int64_t before = minor_faults();
  for (int i = 0; i < kCalls; ++i) m->denoise(x, t, cond);
  const double per_call = static_cast<double>(minor_faults() - before) / kCalls;
  // Measured on the 2-core CI machine: 0 pages a call with the settings; with glibc's own (the
  // check skipped by hand, LF_MALLOC=default) 5836: 23 MB of a call's tensors faulted in afresh.
  EXPECT_LT(per_call, 200) << "page faults per denoiser call";
}

}  // namespace
