// lf/motion/temporal.cpp — Gaussian filters along frames (see temporal.h).
#include "lf/motion/temporal.h"

#include <cmath>

#include "lf/core/error.h"

namespace lf::motion {
namespace {

torch::Tensor kernel(double sigma, const torch::TensorOptions& opts, int64_t* radius) {
  *radius = static_cast<int64_t>(std::ceil(kGaussianRadiusSigmas * sigma));
  auto k = torch::arange(-*radius, *radius + 1, torch::TensorOptions().dtype(torch::kFloat64));
  k = torch::exp(-0.5 * (k / sigma).pow(2));
  return (k / k.sum()).to(opts);  // (2r+1)
}

}  // namespace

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

torch::Tensor masked_gaussian_filter(const torch::Tensor& x, const torch::Tensor& weight, double sigma_frames,
                                     int64_t dim) {
  auto w = weight.to(x.scalar_type()).expand_as(x);
  if (sigma_frames == 0) return x * w;
  int64_t radius = 0;
  const double peak = kernel(sigma_frames, torch::TensorOptions().dtype(torch::kFloat64), &radius)[radius].item<double>();
  return gaussian_filter(x * w, sigma_frames, dim) / gaussian_filter(w, sigma_frames, dim).clamp_min(peak);
}

}  // namespace lf::motion
