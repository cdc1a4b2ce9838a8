// lf/core/threads.cpp — see threads.h. OpenBLAS is found at run time (dlsym): Debian's libtorch
// reaches it through libblas.so.3, and the build links no BLAS of its own.
#include "lf/core/threads.h"

#include <dlfcn.h>
#include <torch/torch.h>

#include <algorithm>

#include "lf/core/error.h"

namespace lf {
namespace {

using GetThreads = int (*)();
using SetThreads = void (*)(int);

struct Blas {
  GetThreads get = nullptr;
  SetThreads set = nullptr;
  int initial = 0;  ///< OpenBLAS's own default, read before lf first changes it
  bool present() const { return get && set; }
};

const Blas& blas() {
  static const Blas b = [] {
    Blas r;
    r.get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    r.set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    if (r.present()) r.initial = r.get();
    return r;
  }();
  return b;
}

int initial_intra_op() {
  static const int n = torch::get_num_threads();
  return n;
}

}  // namespace

CpuThreads plan_cpu_threads(int cores, ProductPool products, bool has_blas) {
  LF_CHECK(cores >= 1, "threads: got {}, expected at least 1", cores);
  CpuThreads t;
  if (!has_blas) {
    t.intra_op = cores;
    return t;
  }
  t.intra_op = products == ProductPool::kIntraOp ? cores : 1;
  t.blas = products == ProductPool::kBlas ? cores : 1;
  return t;
}

CpuThreads set_cpu_threads(int64_t requested, ProductPool products) {
  LF_CHECK(requested >= 0, "threads: got {}, expected 0 (the machine's cores) or a positive count", requested);
  const auto& b = blas();
  const int defaults = std::max(initial_intra_op(), b.initial);
  const int cores = requested > 0 ? static_cast<int>(requested) : std::max(1, defaults);
  const auto t = plan_cpu_threads(cores, products, b.present());
  torch::set_num_threads(t.intra_op);
  if (b.present()) b.set(t.blas);
  return t;
}

CpuThreads cpu_threads() {
  CpuThreads t;
  t.intra_op = torch::get_num_threads();
  if (blas().present()) t.blas = blas().get();
  return t;
}

}  // namespace lf
