// lf/train/amp.h — mixed precision for training on CUDA: a scope guard that turns on LibTorch's
// C++ autocast (bf16, so no loss scaling is needed) where the libtorch version has it
// (TORCH_VERSION_MAJOR >= 2). libtorch 1.13 (the CPU build here) has no usable C++ autocast API:
// amp_supported() is false there and TrainConfig rejects `amp: true`.
#pragma once

#include <torch/version.h>

#if TORCH_VERSION_MAJOR >= 2
#include <ATen/autocast_mode.h>
#endif

namespace lf::train {

constexpr bool amp_supported() {
#if TORCH_VERSION_MAJOR >= 2
  return true;
#else
  return false;
#endif
}

/// Enables CUDA bf16 autocast for its lifetime when `enabled` (no-op otherwise).
class AmpGuard {
 public:
  explicit AmpGuard(bool enabled) : enabled_(enabled && amp_supported()) {
#if TORCH_VERSION_MAJOR >= 2
    if (!enabled_) return;
#if TORCH_VERSION_MAJOR > 2 || TORCH_VERSION_MINOR >= 4
    at::autocast::set_autocast_dtype(at::kCUDA, at::kBFloat16);
    at::autocast::set_autocast_enabled(at::kCUDA, true);
#else
    at::autocast::set_autocast_gpu_dtype(at::kBFloat16);
    at::autocast::set_enabled(true);
#endif
#endif
  }
  ~AmpGuard() {
#if TORCH_VERSION_MAJOR >= 2
    if (!enabled_) return;
#if TORCH_VERSION_MAJOR > 2 || TORCH_VERSION_MINOR >= 4
    at::autocast::set_autocast_enabled(at::kCUDA, false);
#else
    at::autocast::set_enabled(false);
#endif
    at::autocast::clear_cache();
#endif
  }
  AmpGuard(const AmpGuard&) = delete;
  AmpGuard& operator=(const AmpGuard&) = delete;

 private:
  bool enabled_;
};

}  // namespace lf::train
