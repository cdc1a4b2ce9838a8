// lf/motion/normalizer.cpp — mean/std normalisation of 262-D per-person features.
#include "lf/motion/normalizer.h"

#include "lf/core/error.h"
#include "lf/io/npy.h"
#include "lf/motion/features.h"

namespace lf::motion {
namespace {

/// Views x as (..., 262): 262 and 524 last dims are accepted.
torch::Tensor per_person(const torch::Tensor& x, const char* what) {
  LF_CHECK(x.defined() && x.dim() >= 1 && (x.size(-1) == kFeatDim || x.size(-1) == kPairDim),
           "Normalizer::{}: expected a tensor (..., 262), (..., 2, 262) or (..., 524), got {}", what,
           x.defined() ? detail::shape_str(x.sizes().vec()) : std::string("an undefined tensor"));
  LF_CHECK(x.is_floating_point(), "Normalizer::{}: expected a floating-point tensor, got {}", what,
           c10::toString(x.scalar_type()));
  return x.size(-1) == kPairDim ? split_pair(x) : x;
}

}  // namespace

Normalizer::Normalizer(torch::Tensor mean, torch::Tensor std) {
  LF_CHECK(mean.defined() && mean.dim() == 1 && mean.size(0) == kFeatDim,
           "Normalizer: mean must have shape (262), got {}",
           mean.defined() ? detail::shape_str(mean.sizes().vec()) : std::string("an undefined tensor"));
  LF_CHECK(std.defined() && std.dim() == 1 && std.size(0) == kFeatDim,
           "Normalizer: std must have shape (262), got {}",
           std.defined() ? detail::shape_str(std.sizes().vec()) : std::string("an undefined tensor"));
  LF_CHECK(mean.is_floating_point() && std.is_floating_point(), "Normalizer: mean/std must be floating point");
  LF_CHECK(torch::isfinite(mean).all().item<bool>(), "Normalizer: mean has non-finite entries");
  LF_CHECK((torch::isfinite(std) & (std > 0)).all().item<bool>(),
           "Normalizer: std must be positive and finite everywhere (min {})", std.min().item<double>());
  mean_ = mean.detach().clone();
  std_ = std.detach().clone();
}

Normalizer Normalizer::from_files(const std::string& mean_npy, const std::string& std_npy) {
  return Normalizer(io::read_npy(mean_npy, {kFeatDim}), io::read_npy(std_npy, {kFeatDim}));
}

Normalizer Normalizer::to(torch::Device device) const {
  Normalizer n = *this;
  n.mean_ = mean_.to(device);
  n.std_ = std_.to(device);
  return n;
}

torch::Tensor Normalizer::normalize(const torch::Tensor& x) const {
  auto v = per_person(x, "normalize");
  auto opts = x.options();
  return ((v - mean_.to(opts)) / std_.to(opts)).reshape(x.sizes());
}

torch::Tensor Normalizer::denormalize(const torch::Tensor& x) const {
  auto v = per_person(x, "denormalize");
  auto opts = x.options();
  return (v * std_.to(opts) + mean_.to(opts)).reshape(x.sizes());
}

}  // namespace lf::motion
