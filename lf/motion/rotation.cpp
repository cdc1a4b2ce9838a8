// lf/motion/rotation.cpp — quaternion / matrix / 6D / axis-angle / Euler conversions (torch ops).
#include "lf/motion/rotation.h"

#include <cmath>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/core/shapes.h"

namespace lf::motion {
namespace {

constexpr double kSmallAngle = 1e-6;     ///< below this the Taylor series of sin(x/2)/x is used
constexpr double kMinCandidate = 0.1;   ///< pytorch3d's clamp of the matrix->quat denominators

void check_mat(const torch::Tensor& R, const char* what) {
  LF_CHECK(R.defined() && R.dim() >= 2 && R.size(-1) == 3 && R.size(-2) == 3,
           "{}: expected a tensor (..., 3, 3), got {}", what,
           R.defined() ? detail::shape_str(R.sizes().vec()) : std::string("an undefined tensor"));
}

torch::Tensor comp(const torch::Tensor& x, int64_t i) { return x.select(-1, i); }

/// a x b over the last axis (size 3), with broadcasting of the leading dims.
torch::Tensor cross3(const torch::Tensor& a, const torch::Tensor& b) {
  auto ab = torch::broadcast_tensors({a, b});
  return torch::cross(ab[0], ab[1], -1);
}

/// sqrt(max(x, 0)) with a zero (not infinite) gradient at x <= 0.
torch::Tensor sqrt_positive_part(const torch::Tensor& x) {
  auto pos = x > 0;
  return torch::where(pos, torch::sqrt(torch::where(pos, x, torch::ones_like(x))), torch::zeros_like(x));
}

/// sin(angle/2)/angle, smooth at 0.
torch::Tensor sin_half_over(const torch::Tensor& angle) {
  auto small = angle.abs() < kSmallAngle;
  auto safe = torch::where(small, torch::ones_like(angle), angle);
  return torch::where(small, 0.5 - angle * angle / 48.0, torch::sin(safe * 0.5) / safe);
}

}  // namespace

torch::Tensor qmul(const torch::Tensor& q, const torch::Tensor& r) {
  check_last_dim(q, 4, "qmul (q)");
  check_last_dim(r, 4, "qmul (r)");
  // Same term order as common/quaternion.py (outer product terms[i][j] = r_i q_j).
  auto q0 = comp(q, 0), q1 = comp(q, 1), q2 = comp(q, 2), q3 = comp(q, 3);
  auto r0 = comp(r, 0), r1 = comp(r, 1), r2 = comp(r, 2), r3 = comp(r, 3);
  auto w = r0 * q0 - r1 * q1 - r2 * q2 - r3 * q3;
  auto x = r0 * q1 + r1 * q0 - r2 * q3 + r3 * q2;
  auto y = r0 * q2 + r1 * q3 + r2 * q0 - r3 * q1;
  auto z = r0 * q3 - r1 * q2 + r2 * q1 + r3 * q0;
  return torch::stack({w, x, y, z}, -1);  // (..., 4)
}

torch::Tensor qinv(const torch::Tensor& q) {
  check_last_dim(q, 4, "qinv");
  return torch::cat({q.slice(-1, 0, 1), -q.slice(-1, 1, 4)}, -1);
}

torch::Tensor qnormalize(const torch::Tensor& q) {
  check_last_dim(q, 4, "qnormalize");
  return q / q.norm(2, -1, true);
}

torch::Tensor qrot(const torch::Tensor& q, const torch::Tensor& v) {
  check_last_dim(q, 4, "qrot (q)");
  check_last_dim(v, 3, "qrot (v)");
  auto u = q.slice(-1, 1, 4);
  auto uv = cross3(u, v);
  auto uuv = cross3(u, uv);
  return v + 2 * (q.slice(-1, 0, 1) * uv + uuv);  // (..., 3)
}

torch::Tensor qbetween(const torch::Tensor& v0, const torch::Tensor& v1) {
  check_last_dim(v0, 3, "qbetween (v0)");
  check_last_dim(v1, 3, "qbetween (v1)");
  auto v = cross3(v0, v1);
  auto w = torch::sqrt((v0 * v0).sum(-1, true) * (v1 * v1).sum(-1, true)) + (v0 * v1).sum(-1, true);
  auto wshape = v.sizes().vec();
  wshape.back() = 1;
  return qnormalize(torch::cat({w.expand(wshape), v}, -1));  // (..., 4)
}

torch::Tensor quat_from_yaw(const torch::Tensor& angle) {
  auto half = angle * 0.5;
  auto zero = torch::zeros_like(angle);
  return torch::stack({torch::cos(half), zero, torch::sin(half), zero}, -1);
}

torch::Tensor quat_to_matrix(const torch::Tensor& q) {
  check_last_dim(q, 4, "quat_to_matrix");
  auto r = comp(q, 0), i = comp(q, 1), j = comp(q, 2), k = comp(q, 3);
  auto two_s = 2.0 / (q * q).sum(-1);
  auto o = torch::stack({1 - two_s * (j * j + k * k), two_s * (i * j - k * r), two_s * (i * k + j * r),
                         two_s * (i * j + k * r), 1 - two_s * (i * i + k * k), two_s * (j * k - i * r),
                         two_s * (i * k - j * r), two_s * (j * k + i * r), 1 - two_s * (i * i + j * j)},
                        -1);
  auto shape = q.sizes().vec();
  shape.back() = 3;
  shape.push_back(3);
  return o.reshape(shape);  // (..., 3, 3)
}

torch::Tensor matrix_to_quat(const torch::Tensor& R) {
  check_mat(R, "matrix_to_quat");
  auto m = [&](int64_t a, int64_t b) { return R.select(-2, a).select(-1, b); };
  auto m00 = m(0, 0), m01 = m(0, 1), m02 = m(0, 2), m10 = m(1, 0), m11 = m(1, 1), m12 = m(1, 2);
  auto m20 = m(2, 0), m21 = m(2, 1), m22 = m(2, 2);
  auto q_abs = sqrt_positive_part(torch::stack(
      {1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22}, -1));  // (..., 4)
  auto qa = [&](int64_t n) { return q_abs.select(-1, n) * q_abs.select(-1, n); };
  // Row n = the quaternion recovered from the n-th largest-denominator formula (pytorch3d).
  auto cand = torch::stack({torch::stack({qa(0), m21 - m12, m02 - m20, m10 - m01}, -1),
                            torch::stack({m21 - m12, qa(1), m10 + m01, m02 + m20}, -1),
                            torch::stack({m02 - m20, m10 + m01, qa(2), m12 + m21}, -1),
                            torch::stack({m10 - m01, m20 + m02, m21 + m12, qa(3)}, -1)},
                           -2);  // (..., 4, 4)
  cand = cand / (2.0 * q_abs.unsqueeze(-1).clamp_min(kMinCandidate));
  auto idx = q_abs.argmax(-1, true).unsqueeze(-1);  // (..., 1, 1)
  std::vector<int64_t> ishape = idx.sizes().vec();
  ishape.back() = 4;
  auto out = cand.gather(-2, idx.expand(ishape)).squeeze(-2);  // (..., 4)
  return torch::where(out.slice(-1, 0, 1) < 0, -out, out);
}

torch::Tensor rot6d_to_matrix(const torch::Tensor& d6) {
  check_last_dim(d6, 6, "rot6d_to_matrix");
  auto c0 = torch::stack({comp(d6, 0), comp(d6, 2), comp(d6, 4)}, -1);
  auto c1 = torch::stack({comp(d6, 1), comp(d6, 3), comp(d6, 5)}, -1);
  auto x = c0 / c0.norm(2, -1, true);
  auto z = torch::cross(x, c1, -1);
  z = z / z.norm(2, -1, true);
  auto y = torch::cross(z, x, -1);
  return torch::stack({x, y, z}, -1);  // (..., 3, 3), columns x y z
}

torch::Tensor matrix_to_rot6d(const torch::Tensor& R) {
  check_mat(R, "matrix_to_rot6d");
  return R.slice(-1, 0, 2).flatten(-2);  // (..., 6)
}

torch::Tensor rot6d_identity(torch::TensorOptions opts) {
  return torch::tensor({1.0, 0.0, 0.0, 1.0, 0.0, 0.0}, torch::kFloat64).to(opts);  // (6)
}

torch::Tensor axis_angle_to_quat(const torch::Tensor& aa) {
  check_last_dim(aa, 3, "axis_angle_to_quat");
  auto angle = aa.norm(2, -1, true);  // (..., 1)
  return torch::cat({torch::cos(angle * 0.5), aa * sin_half_over(angle)}, -1);
}

torch::Tensor axis_angle_to_matrix(const torch::Tensor& aa) { return quat_to_matrix(axis_angle_to_quat(aa)); }

torch::Tensor quat_to_axis_angle(const torch::Tensor& q) {
  check_last_dim(q, 4, "quat_to_axis_angle");
  auto qs = torch::where(q.slice(-1, 0, 1) < 0, -q, q);
  auto vec = qs.slice(-1, 1, 4);
  auto half = torch::atan2(vec.norm(2, -1, true), qs.slice(-1, 0, 1));
  return vec / sin_half_over(2 * half);
}

torch::Tensor axis_rotation_matrix(char axis, const torch::Tensor& angle) {
  auto c = torch::cos(angle), s = torch::sin(angle);
  auto one = torch::ones_like(angle), zero = torch::zeros_like(angle);
  std::vector<torch::Tensor> e;
  switch (axis) {
    case 'X': case 'x': e = {one, zero, zero, zero, c, -s, zero, s, c}; break;
    case 'Y': case 'y': e = {c, zero, s, zero, one, zero, -s, zero, c}; break;
    case 'Z': case 'z': e = {c, -s, zero, s, c, zero, zero, zero, one}; break;
    default: LF_CHECK(false, "axis_rotation_matrix: axis '{}' is not one of X, Y, Z", axis);
  }
  auto shape = angle.sizes().vec();
  shape.push_back(3);
  shape.push_back(3);
  return torch::stack(e, -1).reshape(shape);  // (..., 3, 3)
}

torch::Tensor euler_to_matrix(const torch::Tensor& angles, const std::string& order, bool degrees) {
  check_last_dim(angles, 3, "euler_to_matrix");
  LF_CHECK(order.size() == 3 && order.find_first_not_of("XYZxyz") == std::string::npos,
           "euler_to_matrix: rotation order '{}' must be three letters of X, Y, Z (e.g. 'ZXY')", order);
  auto a = degrees ? angles * (kPi / 180.0) : angles;
  auto R = axis_rotation_matrix(order[0], comp(a, 0));
  R = torch::matmul(R, axis_rotation_matrix(order[1], comp(a, 1)));
  return torch::matmul(R, axis_rotation_matrix(order[2], comp(a, 2)));  // (..., 3, 3)
}

}  // namespace lf::motion
