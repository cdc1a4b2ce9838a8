// lf/motion/rotation.h — rotation algebra on torch tensors: quaternions (w, x, y, z), 3x3 matrices,
// InterGen's 6D layout d = [R00,R01,R10,R11,R20,R21] (first two columns, row-major; spec §1.6),
// axis-angle and Euler angles in an arbitrary BVH channel order. Every function is batched over
// the leading dims, broadcasts where noted, keeps dtype/device and is differentiable (plain ops).
//
// Conventions: column vectors, v' = R v = qrot(q, v); matrices are (..., 3, 3) with R[..., i, j]
// = row i, column j. The quaternion formulas follow common/quaternion.py of InterGen
// (qmul / qrot / qbetween are operation-for-operation the same, so float32 results match it).
#pragma once

#include <torch/torch.h>

#include <string>

namespace lf::motion {

/// Hamilton product q*r; q, r (..., 4) broadcast -> (..., 4).
torch::Tensor qmul(const torch::Tensor& q, const torch::Tensor& r);
/// Conjugate (w, -x, -y, -z) (the inverse of a unit quaternion). (..., 4).
torch::Tensor qinv(const torch::Tensor& q);
/// q / |q|. (..., 4).
torch::Tensor qnormalize(const torch::Tensor& q);
/// Rotates v (..., 3) by unit q (..., 4) (broadcast): v + 2 (w (u x v) + u x (u x v)), u = q[1:].
torch::Tensor qrot(const torch::Tensor& q, const torch::Tensor& v);
/// Unit quaternion rotating direction v0 onto v1: normalize([|v0||v1| + v0.v1, v0 x v1]).
/// v0, v1 (..., 3) broadcast -> (..., 4). (Undefined for opposite vectors, as upstream.)
torch::Tensor qbetween(const torch::Tensor& v0, const torch::Tensor& v1);
/// Rotation about +Y by `angle` radians: (cos a/2, 0, sin a/2, 0). angle (...) -> (..., 4).
torch::Tensor quat_from_yaw(const torch::Tensor& angle);

/// (..., 4) (any norm; normalised as pytorch3d does) -> (..., 3, 3).
torch::Tensor quat_to_matrix(const torch::Tensor& q);
/// (..., 3, 3) rotation -> unit quaternion (..., 4) with w >= 0 (numerically stable branch
/// selection; differentiable away from the branch switches).
torch::Tensor matrix_to_quat(const torch::Tensor& R);

/// InterGen 6D (..., 6) -> (..., 3, 3): c0 = (d0,d2,d4), c1 = (d1,d3,d5); x = c0/|c0|,
/// z = x × c1 / |x × c1|, y = z × x, R = [x y z] as columns.
torch::Tensor rot6d_to_matrix(const torch::Tensor& d6);
/// (..., 3, 3) -> (..., 6) = R[..., :, :2] flattened row-major.
torch::Tensor matrix_to_rot6d(const torch::Tensor& R);
/// The identity rotation in 6D, [1,0,0,1,0,0].
torch::Tensor rot6d_identity(torch::TensorOptions opts = torch::kFloat32);

/// Axis-angle (..., 3) (direction = axis, norm = angle in radians) -> (..., 4); smooth at 0.
torch::Tensor axis_angle_to_quat(const torch::Tensor& aa);
/// Axis-angle (..., 3) -> (..., 3, 3).
torch::Tensor axis_angle_to_matrix(const torch::Tensor& aa);
/// Unit quaternion (..., 4) -> axis-angle (..., 3), angle in [0, pi].
torch::Tensor quat_to_axis_angle(const torch::Tensor& q);

/// Rotation about one axis ('X', 'Y' or 'Z', either case) by angle (...) radians -> (..., 3, 3).
torch::Tensor axis_rotation_matrix(char axis, const torch::Tensor& angle);
/// Euler angles (..., 3) in channel order `order` (three letters of XYZ, e.g. "ZXY" for BVH
/// channels Zrotation Xrotation Yrotation) -> R = R_order[0](a0) R_order[1](a1) R_order[2](a2),
/// i.e. intrinsic rotations applied in channel order, as BVH does. `degrees`: angles in degrees.
/// Throws lf::Error for an order that is not a 3-letter XYZ string.
torch::Tensor euler_to_matrix(const torch::Tensor& angles, const std::string& order, bool degrees = false);

}  // namespace lf::motion
