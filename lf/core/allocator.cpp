// lf/core/allocator.cpp — see allocator.h.
#include "lf/core/allocator.h"

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace lf {

AllocatorTuning tune_cpu_allocator() {
  AllocatorTuning r;
#if defined(__GLIBC__)
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const char* mode = std::getenv("LF_MALLOC");
  const bool user_set = std::getenv("MALLOC_MMAP_THRESHOLD_") || std::getenv("MALLOC_TRIM_THRESHOLD_") ||
                        (tunables && std::strstr(tunables, "glibc.malloc.") != nullptr) ||
                        (mode && std::strcmp(mode, "default") == 0);
  if (user_set) return r;
  r.applied = mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThresholdBytes)) == 1 &&
              mallopt(M_TRIM_THRESHOLD, static_cast<int>(kTrimThresholdBytes)) == 1;
  if (r.applied) {
    r.mmap_threshold = kMmapThresholdBytes;
    r.trim_threshold = kTrimThresholdBytes;
  }
#endif
  return r;
}

}  // namespace lf
