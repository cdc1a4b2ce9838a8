// lf/motion/normalizer.h — InterGen's per-person feature normalisation (spec §1.8):
// x_n = (x - mean) / std and x = x_n * std + mean, the same 262-vector broadcast over persons.
#pragma once

#include <torch/torch.h>

#include <string>

namespace lf::motion {

class Normalizer {
 public:
  /// mean, std: (262) float tensors; std must be positive and finite.
  Normalizer(torch::Tensor mean, torch::Tensor std);
  /// Loads global_mean.npy / global_std.npy (float32 (262,)); errors name the file.
  static Normalizer from_files(const std::string& mean_npy, const std::string& std_npy);

  /// x: (..., 262), (..., 2, 262) or (..., 524) (treated as two persons); same shape back,
  /// in x's dtype and device.
  torch::Tensor normalize(const torch::Tensor& x) const;
  torch::Tensor denormalize(const torch::Tensor& x) const;

  /// The same normaliser with mean/std on `device` (normalize/denormalize then copy nothing to
  /// the device: each copy from the host is a synchronisation on CUDA).
  Normalizer to(torch::Device device) const;

  const torch::Tensor& mean() const { return mean_; }  ///< (262)
  const torch::Tensor& std() const { return std_; }    ///< (262)

 private:
  torch::Tensor mean_, std_;
};

}  // namespace lf::motion
