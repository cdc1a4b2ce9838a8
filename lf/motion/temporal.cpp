// lf/motion/temporal.cpp — Gaussian filters along frames (see temporal.h).
#include "lf/motion/temporal.h"

#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

#include "lf/core/error.h"

namespace lf::motion {
namespace {

constexpr size_t kMaxCachedKernels = 64;  // distinct (sigma, dtype, device) in one process: a handful

/// The normalised Gaussian taps (2r+1) for sigma, in opts' dtype on opts' device. Built in float64
/// on the CPU once per (sigma, dtype, device) and cached: a host-to-device copy in every call would
/// wait for the device's queue (the adapter filters twice per optimiser iteration) and cannot be
/// captured in a CUDA graph.
torch::Tensor kernel(double sigma, const torch::TensorOptions& opts, int64_t* radius) {
  *radius = static_cast<int64_t>(std::ceil(kGaussianRadiusSigmas * sigma));
  const auto key = std::make_tuple(sigma, static_cast<int>(opts.dtype().toScalarType()), opts.device().str());
  static std::mutex mu;
  // Never destroyed: freeing CUDA tensors from a static destructor can run after CUDA's teardown.
  static auto* cache = new std::map<std::tuple<double, int, std::string>, torch::Tensor>();
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache->find(key);
  if (it != cache->end()) return it->second;
  c10::InferenceMode normal_tensor(false);  // a cached tensor may later meet autograd
  auto k = torch::arange(-*radius, *radius + 1, torch::TensorOptions().dtype(torch::kFloat64));
  k = torch::exp(-0.5 * (k / sigma).pow(2));
  auto taps = (k / k.sum()).to(opts);  // (2r+1)
  if (cache->size() < kMaxCachedKernels) cache->emplace(key, taps);
  return taps;
}

}  // namespace

std::vector<double> gaussian_taps(double sigma_frames) {
  LF_CHECK(sigma_frames > 0 && std::isfinite(sigma_frames), "gaussian_taps: got sigma {}, expected > 0 frames",
           sigma_frames);
  int64_t radius = 0;
  auto k = kernel(sigma_frames, torch::TensorOptions().dtype(torch::kFloat64), &radius).contiguous();  // (2r+1)
  return std::vector<double>(k.data_ptr<double>(), k.data_ptr<double>() + k.numel());
}

torch::Tensor gaussian_filter(const torch::Tensor& x, double sigma_frames, int64_t dim) {
  LF_CHECK(sigma_frames >= 0 && std::isfinite(sigma_frames), "gaussian_filter: got sigma {}, expected >= 0 frames",
           sigma_frames);
  LF_CHECK(x.dim() >= 1, "gaussian_filter: got a 0-dim tensor");
  const int64_t d = dim < 0 ? dim + x.dim() : dim;
  LF_CHECK(d >= 0 && d < x.dim(), "gaussian_filter: dim {} outside a {}-dim tensor", dim, x.dim());
  const int64_t T = x.size(d);
  if (sigma_frames == 0 || T < 2) return x.clone();
  int64_t radius = 0;
  auto k = kernel(sigma_frames, x.options(), &radius);
  auto moved = x.movedim(d, -1);                                               // (..., T)
  auto shape = moved.sizes().vec();
  auto flat = moved.reshape({-1, 1, T});                                       // (C, 1, T)
  auto padded = torch::cat({flat.narrow(2, 0, 1).expand({-1, -1, radius}), flat,
                            flat.narrow(2, T - 1, 1).expand({-1, -1, radius})}, 2);  // (C, 1, T + 2r)
  auto out = torch::conv1d(padded, k.view({1, 1, -1}));                        // (C, 1, T)
  return out.reshape(shape).movedim(-1, d);
}

torch::Tensor frame_rate(const torch::Tensor& x, int64_t dim) {
  LF_CHECK(x.dim() >= 1, "frame_rate: got a 0-dim tensor");
  const int64_t T = x.size(dim);
  if (T < 2) return torch::zeros_like(x);
  auto d = x.narrow(dim, 1, T - 1) - x.narrow(dim, 0, T - 1);
  return torch::cat({d, d.narrow(dim, T - 2, 1)}, dim);
}

torch::Tensor masked_gaussian_filter(const torch::Tensor& x, const torch::Tensor& weight, double sigma_frames,
                                     int64_t dim) {
  auto w = weight.to(x.scalar_type()).expand_as(x);
  if (sigma_frames == 0) return x * w;
  int64_t radius = 0;
  const double peak = kernel(sigma_frames, torch::TensorOptions().dtype(torch::kFloat64), &radius)[radius].item<double>();
  return gaussian_filter(x * w, sigma_frames, dim) / gaussian_filter(w, sigma_frames, dim).clamp_min(peak);
}

}  // namespace lf::motion
