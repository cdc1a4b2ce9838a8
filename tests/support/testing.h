// tests/support/testing.h — shared test helpers: the seeding fixture, paths into ../shared
// (with a clear failure naming the missing file), tensor comparison with max abs / rel error,
// temporary directories, a central finite-difference gradient check, and cuDNN's TF32 switched off
// for a scope.
#pragma once

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <functional>
#include <string>

namespace lf::test {

/// LibTorch's cuDNN convolutions (lf::motion's Gaussian filters) run in TF32 by default on Ampere
/// and later; a test comparing lf's fp32 kernels with them switches it off for its scope.
struct NoTf32CuDnn {
  bool was = at::globalContext().allowTF32CuDNN();
  NoTf32CuDnn() { at::globalContext().setAllowTF32CuDNN(false); }
  ~NoTf32CuDnn() { at::globalContext().setAllowTF32CuDNN(was); }
  NoTf32CuDnn(const NoTf32CuDnn&) = delete;
  NoTf32CuDnn& operator=(const NoTf32CuDnn&) = delete;
};

/// Deterministic global RNG for every test that derives from it.
struct SeedingFixture : public ::testing::Test {
  SeedingFixture() { torch::manual_seed(0); }
};

/// Absolute path of `rel` under the shared folder (LF_SHARED_DIR, default ../shared beside the
/// repo; the environment variable LF_SHARED_DIR overrides). Throws with a message naming the
/// missing file if it does not exist, so the test fails saying exactly what is absent.
std::string shared_path(const std::string& rel);

/// The shared folder's root (LF_SHARED_DIR from the environment, else the configured default).
std::string shared_root();
/// True when the shared folder exists.
bool have_shared();
/// True under CI (environment CI set and not "false" / "0"): a missing shared folder is then a failure.
bool in_ci();

/// First statement of a test (or fixture SetUp) that reads ../shared: without the folder it skips,
/// naming the path to set (scripts/test.sh lists the skips), except under CI, where it fails.
#define LF_REQUIRE_SHARED()                                                                             \
  do {                                                                                                  \
    if (!::lf::test::have_shared()) {                                                                   \
      if (::lf::test::in_ci()) FAIL() << "CI: the shared folder is missing: " << ::lf::test::shared_root(); \
      GTEST_SKIP() << "needs the shared folder " << ::lf::test::shared_root() << " (set LF_SHARED_DIR)"; \
    }                                                                                                   \
  } while (0)

/// The golden array `name` of ../shared/golden/intergen-tiny (read with lf::io::read_npy).
torch::Tensor golden(const std::string& name);

/// Absolute path of `rel` under the repository root.
std::string source_path(const std::string& rel);

/// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

struct Diff {
  double max_abs = 0;
  double max_rel = 0;  ///< max |a-b| / max |b|, the goldens' suggested measure
};
/// Compares two tensors of equal shape in float64.
Diff diff(const torch::Tensor& actual, const torch::Tensor& expected);

/// gtest assertion: shapes equal and max |a-b| <= tol. Prints both error measures on failure.
::testing::AssertionResult AllClose(const torch::Tensor& actual, const torch::Tensor& expected,
                                    double tol);

/// Central finite differences of scalar f at x (float64 copy) vs autograd; returns max abs
/// difference between the two gradients relative to max(1, |grad|max).
double gradcheck_error(const std::function<torch::Tensor(const torch::Tensor&)>& f,
                       const torch::Tensor& x, double eps = 1e-6);

}  // namespace lf::test
