// lf/guidance/trajectory.h — the leader's target root path for trajectory guidance:
// the Trajectory type, its constructors (dense, timed waypoints, untimed polyline + speed, a
// generated sample's ground truth), linear resampling, and trajectory files (.csv/.json/.npy).
//
// Convention: one row per generated frame (30 fps by default) of the leader's ROOT (pelvis, joint 0)
// in metres, y up, in the generation's canonical frame (person 1 starts at xz = (0, 0) at frame 0,
// facing +Z). Ground-plane input (N, 2) means (x, z): y is written as 0 and left unconstrained.
// Formats and examples: docs/trajectories.md. Built-in demo shapes: lf/guidance/shapes.h.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace lf::guidance {

/// Generation frame rate (InterGen / InterHuman).
constexpr double kDefaultFps = 30.0;
/// Pass as `frames` to keep a trajectory's natural length (dense: N rows; waypoints: up to the
/// last waypoint; polyline: until the end of the path is reached).
constexpr int64_t kNaturalLength = -1;
/// Fastest horizontal speed a target may ask of a person between two constrained frames: above the
/// fastest sprint ever timed (about 12.4 m/s). A path beyond it is almost always in the wrong units
/// (centimetres, or frames at another rate), so it is refused rather than dragged along.
constexpr double kMaxTargetSpeedMps = 12.5;
/// A dense path stretched (or squeezed) in time by more than this fraction is noted: its speeds change.
constexpr double kStretchNoteFraction = 0.02;

struct Trajectory {
  torch::Tensor points;  ///< (T, 3) float32 metres, finite (unconstrained entries hold a filler value)
  torch::Tensor mask;    ///< (T, 3) bool: which coordinates of which frames are constrained
  /// Keep-out zones the file names, in the same frame ("circle X Z R" / "polygon X1 Z1 ..."; CSV
  /// comment lines "# zone: ...", JSON "zones"), each already checked by guidance::parse_zone.
  std::vector<std::string> zones;

  int64_t frames() const { return points.defined() ? points.size(0) : 0; }
  /// (T) bool: frames with at least one constrained coordinate.
  torch::Tensor frame_mask() const;
};

/// Linear resampling in time to `frames` rows (first and last rows kept; frames >= 1). A
/// coordinate is constrained at an output frame only if both source frames it blends (the one
/// source frame when it lands exactly on one) are constrained there.
Trajectory resample(const Trajectory& traj, int64_t frames);

/// Dense per-frame points (N, 2 | 3), resampled linearly to `frames` rows (kNaturalLength: N).
/// `mask` (optional): (N) bool per row, or (N, 2 | 3) bool per coordinate (same width as pts).
Trajectory from_dense(const torch::Tensor& pts, int64_t frames = kNaturalLength,
                      const torch::Tensor& mask = {});

/// Sparse timed waypoints: times_s (K) strictly increasing seconds, pts (K, 2 | 3), K >= 2.
/// Centripetal Catmull–Rom (alpha 0.5) through every waypoint exactly at its time; the missing
/// neighbours of the end segments are reflections (2 P0 - P1, 2 P(K-1) - P(K-2)). Frame f is at
/// time f / fps; frames outside [times[0], times[K-1]] are masked out (their points hold the
/// nearest end waypoint). kNaturalLength: frames up to and including the last waypoint's time.
Trajectory from_waypoints(const torch::Tensor& times_s, const torch::Tensor& pts,
                          int64_t frames = kNaturalLength, double fps = kDefaultFps);

/// Untimed polyline pts (K, 2 | 3), K >= 2, walked from its first point at speed_mps (> 0) along
/// its arc length: frame f is at distance speed * f / fps. Frames after the end hold the last
/// point (still constrained). kNaturalLength: frames until the end is first reached.
Trajectory from_polyline(const torch::Tensor& pts, double speed_mps,
                         int64_t frames = kNaturalLength, double fps = kDefaultFps);

/// Ground-truth root path of a (T, 262) denormalised feature sequence (dims 0..2 = joint 0).
/// All three coordinates constrained unless include_height is false (then y is masked out).
Trajectory from_motion(const torch::Tensor& feat, bool include_height = true);

/// Reads a .csv, .json or .npy trajectory file (format chosen by extension; see
/// docs/trajectories.md) and builds it with `frames` rows at `fps` (JSON "fps" overrides).
/// An .npy holding a motion instead of a path — (T, 262) denormalised features, or (T, 2, 262) like
/// lf generate's motion.npy and dataset samples — gives that motion's root path (from_motion) of
/// `person` (0 or 1; used only for (T, 2, 262)), resampled to `frames`.
/// Every malformed file is one lf::Error naming the file, the line / field and what was expected;
/// the result also passes check_target. `notes` (optional) receives what the user should know: a
/// dense path whose rows were stretched to `frames` (its speeds scaled by rows / frames).
Trajectory read_trajectory(const std::string& path, int64_t frames = kNaturalLength,
                           double fps = kDefaultFps, int64_t person = 0,
                           std::vector<std::string>* notes = nullptr);

/// The check every guidance target passes (files through read_trajectory, C++ targets in
/// lf::experiment::GenerationSession::run): `frames` rows (kNaturalLength: any), finite points and
/// a horizontal speed between consecutive constrained frames of at most kMaxTargetSpeedMps at
/// `fps`. One lf::Error starting with `what` otherwise.
void check_target(const Trajectory& traj, int64_t frames, double fps, const std::string& what);

/// Writes the dense CSV form `frame,x,y,z,mask_x,mask_y,mask_z` (read back exactly by
/// read_trajectory with kNaturalLength), atomically.
void write_trajectory_csv(const std::string& path, const Trajectory& traj);

}  // namespace lf::guidance
