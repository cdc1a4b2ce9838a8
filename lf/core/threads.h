// lf/core/threads.h — the CPU's two thread pools, given to the one that runs the matrix products.
//
// libtorch runs its element-wise kernels and oneDNN's bf16 products on its intra-op (OpenMP) pool;
// Debian's libtorch runs fp32 products on OpenBLAS's own pthread pool. Each pool busy-waits for its
// next job, so with both at the core count they spin against each other: on a 2-core machine,
// `threads: 2` made a DDIM sample 3x slower and an exact full-size denoiser call 2.4x slower than one
// pool at 2 threads (docs/benchmarks.md "The CPU's two thread pools"). set_cpu_threads gives the
// cores to the pool that runs this mode's products and one thread to the other. Where the process
// has no OpenBLAS (the PyTorch wheel's libtorch uses MKL on the OpenMP pool), only the intra-op
// pool is set, as torch::set_num_threads would.
#pragma once

#include <cstdint>

namespace lf {

/// Which pool runs the heavy matrix products.
enum class ProductPool {
  kBlas,     ///< fp32 products (exact mode, training): OpenBLAS's pool
  kIntraOp,  ///< bf16 products through oneDNN (fast mode): libtorch's OpenMP pool
};

/// A split of the CPU between the pools. blas == 0: no OpenBLAS in this process.
struct CpuThreads {
  int intra_op = 1;
  int blas = 0;
};

/// The split for `cores` threads (>= 1) when `products` runs the products and OpenBLAS is present
/// (has_blas): that pool gets all of them, the other 1. Without OpenBLAS: intra-op = cores.
CpuThreads plan_cpu_threads(int cores, ProductPool products, bool has_blas);

/// Applies plan_cpu_threads for `requested` threads (0: the larger of the pools' own defaults at the
/// first call, i.e. the machine's core count) and returns what was set. Process-wide, like
/// torch::set_num_threads; call it before the first sample.
CpuThreads set_cpu_threads(int64_t requested, ProductPool products);

/// The split in effect now (blas 0 without OpenBLAS).
CpuThreads cpu_threads();

}  // namespace lf
