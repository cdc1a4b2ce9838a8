// lf/motion/vec3_detail.h — internal helpers on (..., 3) point tensors, shared by the capsule
// geometry (lf/motion/capsule.h) and the guidance module's KSA losses and adapter objective.
#pragma once

#include <torch/torch.h>

namespace lf::motion::vec3 {

/// Added under the square root of a norm so that its gradient stays finite at 0 (m²).
constexpr double kNormEps = 1e-12;

/// Dot product over the last dim: (..., 3), (..., 3) broadcastable -> (...).
inline torch::Tensor dot3(const torch::Tensor& a, const torch::Tensor& b) { return (a * b).sum(-1); }

/// sqrt(|v|² + kNormEps): (..., 3) -> (...).
inline torch::Tensor safe_norm(const torch::Tensor& v) { return ((v * v).sum(-1) + kNormEps).sqrt(); }

}  // namespace lf::motion::vec3
