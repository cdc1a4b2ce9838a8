// lf/guidance/vec3_detail.h — internal helpers of the guidance module on (..., 3) point tensors,
// shared by the capsule geometry, the KSA losses and the adapter objective. Not installed API.
#pragma once

#include <torch/torch.h>

namespace lf::guidance::detail {

/// Added under the square root of a norm so that its gradient stays finite at 0 (m²).
constexpr double kNormEps = 1e-12;

/// Dot product over the last dim: (..., 3), (..., 3) broadcastable -> (...).
inline torch::Tensor dot3(const torch::Tensor& a, const torch::Tensor& b) { return (a * b).sum(-1); }

/// sqrt(|v|² + kNormEps): (..., 3) -> (...).
inline torch::Tensor safe_norm(const torch::Tensor& v) { return ((v * v).sum(-1) + kNormEps).sqrt(); }

}  // namespace lf::guidance::detail
