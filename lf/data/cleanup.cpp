// lf/data/cleanup.cpp — smoothing, bone lengths, floor levelling (see cleanup.h).
#include "lf/data/cleanup.h"

#include <cmath>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/motion/skeleton.h"

namespace lf::data {
namespace {

constexpr double kFloorOutlierStds = 2.0;      ///< points this many stds above the plane are dropped
constexpr double kTiny = 1e-12;

void check_joints22(const torch::Tensor& j, const char* what) {
  LF_CHECK(j.defined() && j.dim() >= 2 && j.size(-2) == motion::kNumJoints && j.size(-1) == 3,
           "{}: got joints of shape {}, expected (..., 22, 3)", what, shape_of(j));
}

}  // namespace

torch::Tensor median_bone_lengths(const torch::Tensor& joints) {
  check_joints22(joints, "median_bone_lengths");
  LF_CHECK(joints.dim() == 3 && joints.size(0) >= 1, "median_bone_lengths: expected (T, 22, 3), got {}",
           shape_of(joints));
  auto med = std::get<0>(tree_bone_lengths(joints.to(torch::kFloat64)).median(0));  // (21)
  auto sym = med.clone();
  for (int j = 1; j < motion::kNumJoints; ++j) {
    const int m = motion::mirror_joint(j);
    sym[j - 1] = 0.5 * (med[j - 1] + med[m - 1]);
  }
  return sym;
}

FloorPlane fit_floor_plane(const torch::Tensor& points, int passes) {
  LF_CHECK(points.dim() == 2 && points.size(1) == 3 && points.size(0) >= 3,
           "fit_floor_plane: got points of shape {}, expected (N >= 3, 3)", shape_of(points));
  auto pts = points.to(torch::kFloat64);
  auto keep = torch::ones({pts.size(0)}, torch::kBool);
  FloorPlane plane;
  for (int pass = 0; pass <= passes; ++pass) {
    auto p = pts.index({keep});
    LF_CHECK(p.size(0) >= 3, "fit_floor_plane: fewer than 3 floor points left after outlier removal");
    auto A = torch::stack({p.select(1, 0), p.select(1, 2), torch::ones({p.size(0)}, torch::kFloat64)}, 1);  // (N, 3)
    auto y = p.select(1, 1).unsqueeze(1);                                                                   // (N, 1)
    auto sol = torch::linalg_solve(A.t().mm(A), A.t().mm(y)).squeeze(1);                                    // (3)
    plane.a = sol[0].item<double>();
    plane.b = sol[1].item<double>();
    plane.c = sol[2].item<double>();
    auto res = y.squeeze(1) - A.mv(sol);
    plane.residual_std_m = res.std(/*unbiased=*/false).item<double>();
    plane.points = p.size(0);
    auto all_res = pts.select(1, 1) - (plane.a * pts.select(1, 0) + plane.b * pts.select(1, 2) + plane.c);
    keep = all_res <= kFloorOutlierStds * plane.residual_std_m;
  }
  return plane;
}

torch::Tensor level_floor(const torch::Tensor& points, const FloorPlane& plane) {
  LF_CHECK(points.size(-1) == 3, "level_floor: got points of shape {}, expected (..., 3)", shape_of(points));
  // Normal of y - a x - b z - c = 0 is (-a, 1, -b); rotate it onto +y (Rodrigues).
  double n[3] = {-plane.a, 1.0, -plane.b};
  const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (double& v : n) v /= nn;
  const double axis[3] = {-n[2], 0.0, n[0]};  // n × y
  const double s = std::sqrt(axis[0] * axis[0] + axis[2] * axis[2]), c = n[1];
  auto R = torch::eye(3, torch::kFloat64);
  if (s > kTiny) {
    const double k[3] = {axis[0] / s, axis[1] / s, axis[2] / s};
    auto K = torch::tensor({0.0, -k[2], k[1], k[2], 0.0, -k[0], -k[1], k[0], 0.0}, torch::kFloat64).view({3, 3});
    R = R + s * K + (1 - c) * K.mm(K);
  }
  auto out = torch::matmul(points.to(torch::kFloat64), R.t());                   // (..., 3)
  // The plane's point (0, c, 0) lands at height c·n_y after the rotation: shift it to 0.
  out.select(-1, 1).sub_(plane.c * n[1]);
  return out.to(points.scalar_type());
}

torch::Tensor facing_xz(const torch::Tensor& joints) {
  check_joints22(joints, "facing_xz");
  auto across = joints.select(-2, motion::kRightHip) - joints.select(-2, motion::kLeftHip);  // (..., 3)
  // up × across = (across.z, 0, -across.x)
  auto f = torch::stack({across.select(-1, 2), torch::zeros_like(across.select(-1, 0)), -across.select(-1, 0)}, -1);
  return f / f.norm(2, -1, true).clamp_min(kTiny);
}

}  // namespace lf::data
