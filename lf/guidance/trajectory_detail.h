// lf/guidance/trajectory_detail.h — internal helpers shared by trajectory.cpp, shapes.cpp and
// trajectory_io.cpp (row arrays in double, tensor conversion). Not part of the public API.
#pragma once

#include <torch/torch.h>

#include <array>
#include <string>
#include <vector>

#include "lf/guidance/trajectory.h"

namespace lf::guidance::detail {

using Vec3 = std::array<double, 3>;
using Rows = std::vector<Vec3>;  // (T, 3) x, y, z

/// (N, 2 | 3) finite float tensor -> rows (planar (x, z) gets y = 0). `given` (optional) receives
/// which coordinates were supplied. Errors are prefixed "<ctx>: <field> ...".
Rows to_rows(const torch::Tensor& pts, const std::string& ctx, const std::string& field,
             std::vector<std::array<bool, 3>>* given);

/// Rows + per-coordinate mask -> Trajectory (float32 / bool tensors of shape (T, 3)).
Trajectory make(const Rows& rows, const std::vector<std::array<bool, 3>>& mask);

}  // namespace lf::guidance::detail
