#include "tests/support/testing.h"

#include <cstdlib>
#include <filesystem>
#include <random>

#include "lf/core/allocator.h"
#include "lf/core/error.h"
#include "lf/io/npy.h"

namespace fs = std::filesystem;

namespace lf::test {

// Every test binary allocates as the apps do (lf/core/allocator.h), before main and its first tensor.
const AllocatorTuning kAllocatorTuning = tune_cpu_allocator();

std::string shared_root() {
  const char* env = std::getenv("LF_SHARED_DIR");
  return env && *env ? std::string(env) : std::string(LF_SHARED_DIR);
}

bool have_shared() { return fs::is_directory(shared_root()); }

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && *ci && std::string(ci) != "false" && std::string(ci) != "0";
}

std::string shared_path(const std::string& rel) {
  fs::path root = shared_root();
  fs::path p = root / rel;
  LF_CHECK(fs::exists(p), "test input missing: {} (the shared folder is expected at {}; set "
           "LF_SHARED_DIR to point elsewhere)", p.string(), root.string());
  return fs::absolute(p).lexically_normal().string();
}

torch::Tensor golden(const std::string& name) {
  return lf::io::read_npy(shared_path("golden/intergen-tiny/" + name));
}

std::string source_path(const std::string& rel) { return (fs::path(LF_SOURCE_DIR) / rel).string(); }

TempDir::TempDir() {
  std::random_device rd;
  for (int i = 0; i < 100; ++i) {
    fs::path p = fs::temp_directory_path() / ("lf_test_" + std::to_string(rd()));
    if (fs::create_directory(p)) {
      path_ = p.string();
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

Diff diff(const torch::Tensor& actual, const torch::Tensor& expected) {
  auto a = actual.to(torch::kCPU).to(torch::kFloat64);
  auto b = expected.to(torch::kCPU).to(torch::kFloat64);
  Diff d;
  if (a.numel() == 0) return d;
  d.max_abs = (a - b).abs().max().item<double>();
  double scale = b.abs().max().item<double>();
  d.max_rel = scale > 0 ? d.max_abs / scale : d.max_abs;
  return d;
}

::testing::AssertionResult AllClose(const torch::Tensor& actual, const torch::Tensor& expected,
                                    double tol) {
  if (actual.sizes() != expected.sizes())
    return ::testing::AssertionFailure() << "shape " << actual.sizes() << " != expected "
                                         << expected.sizes();
  Diff d = diff(actual, expected);
  if (!(d.max_abs <= tol))
    return ::testing::AssertionFailure() << "max abs err " << d.max_abs << " (max rel " << d.max_rel
                                         << ") > tol " << tol;
  return ::testing::AssertionSuccess() << "max abs err " << d.max_abs;
}

double gradcheck_error(const std::function<torch::Tensor(const torch::Tensor&)>& f,
                       const torch::Tensor& x0, double eps) {
  auto x = x0.detach().to(torch::kFloat64).clone().requires_grad_(true);
  auto y = f(x);
  auto g = torch::autograd::grad({y}, {x})[0].detach();
  auto flat = x.detach().clone().reshape(-1);
  auto num = torch::zeros_like(flat);
  torch::NoGradGuard ng;
  for (int64_t i = 0; i < flat.numel(); ++i) {
    double orig = flat[i].item<double>();
    flat[i] = orig + eps;
    double fp = f(flat.view(x.sizes())).item<double>();
    flat[i] = orig - eps;
    double fm = f(flat.view(x.sizes())).item<double>();
    flat[i] = orig;
    num[i] = (fp - fm) / (2 * eps);
  }
  double scale = std::max(1.0, g.abs().max().item<double>());
  return (num.view(x.sizes()) - g).abs().max().item<double>() / scale;
}

}  // namespace lf::test
