// lf/data/cleanup.h — making mapped mocap usable as SMPL-22 training motion (with the temporal
// Gaussian of lf/motion/temporal.h for Kinect jitter): re-imposing constant bone lengths along the SMPL tree (a Kinect
// skeleton's bones stretch by centimetres from frame to frame), fitting and levelling a tilted
// floor (a Kinect camera looks down at the room), the horizontal facing direction of a skeleton,
// and per-bone length statistics used to measure how far a joint map is from SMPL's proportions.
#pragma once

#include <torch/torch.h>

#include <array>

#include "lf/motion/bone_lengths.h"

namespace lf::data {

using motion::fix_bone_lengths;   // lf/motion/bone_lengths.h
using motion::tree_bone_lengths;

/// Median over frames of every tree bone, left/right pairs averaged (a symmetric skeleton):
/// joints (T, 22, 3) -> (21).
torch::Tensor median_bone_lengths(const torch::Tensor& joints);


/// A floor plane y = a·x + b·z + c (camera frame, y up).
struct FloorPlane {
  double a = 0, b = 0, c = 0;
  double residual_std_m = 0;  ///< of the points kept by the last fit pass
  int64_t points = 0;         ///< points kept by the last fit pass
};

/// Least-squares plane through floor contact points (N, 3), N >= 3, refitted `passes` times
/// without points more than 2 residual stds above the plane (a lifted foot is not the floor).
FloorPlane fit_floor_plane(const torch::Tensor& points, int passes = 2);

/// Rotates points (..., 3) so that `plane`'s normal becomes +y (about the origin), then
/// translates them so the plane is at y = 0.
torch::Tensor level_floor(const torch::Tensor& points, const FloorPlane& plane);

/// Unit horizontal facing (…, 3) of SMPL-22 joints (…, 22, 3): up × (R_hip − L_hip), y dropped.
torch::Tensor facing_xz(const torch::Tensor& joints);

}  // namespace lf::data
