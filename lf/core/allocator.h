// lf/core/allocator.h — the C library's allocator settings for libtorch's CPU tensors.
//
// libtorch allocates every CPU tensor with malloc. glibc serves blocks above its mmap threshold
// (128 KiB at start, raised only after such a block is freed) with fresh mmap'd pages, which the
// kernel must fault in and zero on first touch, and returns freed heap tops to the kernel above its
// trim threshold. A DDIM sample of the built-in model allocates and frees such blocks at every op,
// and spent most of its time in page faults: 2.0 s per sample, against 0.57 s with the thresholds
// below (docs/benchmarks.md "The CPU's two thread pools and its allocator").
// tune_cpu_allocator() fixes both thresholds so that freed blocks are reused; the apps and the test
// runner call it first thing.
#pragma once

#include <cstdint>

namespace lf {

/// Blocks below this come from the heap (glibc's largest allowed mmap threshold on 64-bit).
constexpr int64_t kMmapThresholdBytes = int64_t{32} << 20;
/// Freed heap tops up to this stay with the process (the working set of a full-size sample).
constexpr int64_t kTrimThresholdBytes = int64_t{256} << 20;

struct AllocatorTuning {
  bool applied = false;  ///< false: not glibc, LF_MALLOC=default, or the user set glibc's thresholds
  int64_t mmap_threshold = 0, trim_threshold = 0;
};

/// Sets both thresholds (mallopt) unless the environment already sets glibc's malloc tunables
/// (MALLOC_MMAP_THRESHOLD_, MALLOC_TRIM_THRESHOLD_, or glibc.malloc.* in GLIBC_TUNABLES), which
/// then stay in charge, or LF_MALLOC=default asks for glibc's own behaviour. Idempotent; call it
/// before the first tensor.
AllocatorTuning tune_cpu_allocator();

}  // namespace lf
