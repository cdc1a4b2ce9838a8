// Tests of lf/core/threads.h: the split of the CPU between libtorch's intra-op pool and OpenBLAS's.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "lf/core/error.h"
#include "lf/core/threads.h"

namespace {

TEST(CpuThreads, ThePoolThatRunsTheProductsGetsTheCoresAndTheOtherOne) {
  const auto exact = lf::plan_cpu_threads(8, lf::ProductPool::kBlas, true);
  EXPECT_EQ(exact.intra_op, 1);
  EXPECT_EQ(exact.blas, 8);
  const auto fast = lf::plan_cpu_threads(8, lf::ProductPool::kIntraOp, true);
  EXPECT_EQ(fast.intra_op, 8);
  EXPECT_EQ(fast.blas, 1);
  const auto wheel = lf::plan_cpu_threads(8, lf::ProductPool::kBlas, false);  // MKL on the OpenMP pool
  EXPECT_EQ(wheel.intra_op, 8);
  EXPECT_EQ(wheel.blas, 0);
  EXPECT_THROW(lf::plan_cpu_threads(0, lf::ProductPool::kBlas, true), lf::Error);
  EXPECT_THROW(lf::set_cpu_threads(-1, lf::ProductPool::kBlas), lf::Error);
}

TEST(CpuThreads, SettingTheSplitReachesBothPools) {
  const auto before = lf::cpu_threads();
#if TORCH_VERSION_MAJOR < 2
  // Debian's libtorch reaches BLAS through libblas.so.3: without libopenblas0-pthread that is the
  // reference BLAS, ~20x slower (scripts/deps.sh installs it).
  EXPECT_GT(before.blas, 0) << "no OpenBLAS in this process";
#endif
  auto t = lf::set_cpu_threads(3, lf::ProductPool::kIntraOp);
  EXPECT_EQ(torch::get_num_threads(), 3);
  EXPECT_EQ(lf::cpu_threads().intra_op, 3);
  EXPECT_EQ(t.blas, before.blas > 0 ? 1 : 0);
  EXPECT_EQ(lf::cpu_threads().blas, t.blas);
  t = lf::set_cpu_threads(3, lf::ProductPool::kBlas);
  EXPECT_EQ(torch::get_num_threads(), before.blas > 0 ? 1 : 3);
  EXPECT_EQ(lf::cpu_threads().blas, before.blas > 0 ? 3 : 0);
  // 0: the pools' own defaults (the machine's cores), at least 1 each.
  t = lf::set_cpu_threads(0, lf::ProductPool::kBlas);
  EXPECT_GE(t.intra_op, 1);
  EXPECT_EQ(t.blas, before.blas > 0 ? std::max(before.intra_op, before.blas) : 0);
}

}  // namespace
