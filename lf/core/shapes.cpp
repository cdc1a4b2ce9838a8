#include "lf/core/shapes.h"

#include <fmt/format.h>
#include <torch/version.h>

#include "lf/core/error.h"
#include "lf_git_version.h"  // generated at build time (lf/core/CMakeLists.txt)

#ifndef LF_VERSION
#define LF_VERSION "0.0.0"
#endif

namespace lf {

torch::Device parse_device(const std::string& name, const std::string& where) {
  LF_CHECK(name == "cpu" || name.rfind("cuda", 0) == 0,
           "{}: unknown device '{}', expected cpu, cuda or cuda:N", where, name);
  if (name != "cpu")
    LF_CHECK(torch::cuda::is_available(), "{}: device '{}' requested but CUDA is not available in "
             "this build/machine", where, name);
  try {
    return torch::Device(name);
  } catch (const std::exception&) {
    throw Error(fmt::format("{}: malformed device '{}', expected cpu, cuda or cuda:N", where, name));
  }
}

std::string version_string() {
  return fmt::format("lf {} (libtorch {}, {})", LF_VERSION, TORCH_VERSION,
                     torch::cuda::is_available() ? "cuda" : "cpu");
}

std::string git_commit() { return LF_GIT_COMMIT; }

std::string shape_of(const torch::Tensor& t) {
  return t.defined() ? detail::shape_str(t.sizes().vec()) : std::string("an undefined tensor");
}

void check_last_dim(const torch::Tensor& x, int64_t n, const char* what) {
  LF_CHECK(x.defined() && x.dim() >= 1 && x.size(-1) == n, "{}: expected a tensor (..., {}), got {}", what, n,
           shape_of(x));
}

}  // namespace lf
