// lf/eval/control_metrics.h — trajectory-control and motion-quality metrics, ported
// from OmniControl data_loaders/humanml/utils/metrics.py (peers.md §2): trajectory errors of the
// controlled root path, foot skating ratio and bone-length consistency. Pure functions of
// tensors (no dependency on lf::guidance): pass Trajectory::points / Trajectory::mask.
#pragma once

#include <torch/torch.h>

#include <cstdint>

namespace lf::eval {

/// Thresholds of OmniControl's traj_fail / kps_fail metrics (metres).
constexpr double kErrThresh50cm = 0.5;
constexpr double kErrThresh20cm = 0.2;

/// Per-sequence trajectory errors (average these over sequences, as OmniControl does).
struct TrajectoryErrors {
  double avg_err_m = 0;      ///< Σ_t e[t] / #controlled frames ("kps_mean_err(m)", Avg. err.)
  double traj_err_50cm = 0;  ///< 1 if any controlled e[t] > 0.5 (strict) else 0 ("traj_fail_50cm")
  double traj_err_20cm = 0;  ///< same at 0.2 m
  double loc_err_50cm = 0;   ///< fraction of controlled frames with e[t] > 0.5 ("kps_fail_50cm")
  double loc_err_20cm = 0;   ///< same at 0.2 m
  int64_t controlled_frames = 0;  ///< frames with at least one constrained coordinate
};

/// OmniControl calculate_trajectory_error for the root: e[t] = ||(root[t] − target[t]) · mask[t]||₂
/// (only constrained coordinates count; unconstrained target values, even NaN, are ignored); a
/// frame is controlled when any of its 3 mask entries is true. root, target: (T, 3) metres;
/// mask: (T, 3) bool. Throws when no frame is controlled.
TrajectoryErrors trajectory_errors(const torch::Tensor& root, const torch::Tensor& target, const torch::Tensor& mask);

/// Skating thresholds of OmniControl calculate_skating_ratio.
constexpr int64_t kSkateLeftFoot = 10, kSkateRightFoot = 11;
constexpr double kSkateHeightM = 0.05;     ///< foot in contact: height y < 0.05 m in frames t and t+1
constexpr double kSkateSpeedMps = 0.5;     ///< horizontal (x, z) speed threshold (code comment says 20 cm/s; value 0.5)
constexpr int64_t kSkateAvgWindow = 5;     ///< centred uniform moving average, zero padded (uniform_filter1d 'constant')
constexpr double kDefaultFps = 30.0;       ///< InterHuman / lf; OmniControl (HumanML3D) uses 20

/// Fraction of the T−1 frame transitions in which either foot skates: contact (y < 0.05 in both
/// frames) and horizontal speed > 0.5 m/s and its 5-frame moving average > 0.5 m/s. joints (T, 22, 3)
/// are the valid frames only (y up, floor at y = 0). Speeds are per-frame displacement × fps:
/// OmniControl hard-codes fps = 20 (HumanML3D); lf motion is 30 fps, so the default is 30 (same m/s
/// threshold, but the 5-frame window spans 0.167 s instead of 0.25 s). OmniControl divides by the
/// padded length (196 − 1); we divide by the valid length T − 1. Needs T >= 2.
double foot_skating_ratio(const torch::Tensor& joints, double fps = kDefaultFps);

/// Fraction of frames in which either foot joint is in contact by foot_skating_ratio's test
/// (y < 0.05 m): a body that floats above the floor has no contacts and so cannot skate; this is the
/// share of frames the skating ratio can see. joints (T, 22, 3), T >= 1.
double foot_contact_ratio(const torch::Tensor& joints);

/// Mean horizontal (x, z) speed of the pelvis over the T - 1 frame transitions (m/s): whether a person
/// walks, and at what pace. joints (T, 22, 3), T >= 2.
double root_speed(const torch::Tensor& joints, double fps = kDefaultFps);

/// Horizontal (x, z) distance between two people's pelvises over the frames (m).
struct RootDistance {
  double min_m = 0, mean_m = 0, max_m = 0;
};
/// a, b (T, 22, 3), the same T >= 1.
RootDistance root_distance(const torch::Tensor& a, const torch::Tensor& b);

/// Median over frames of the pelvis's height above the lowest of its four foot joints (m): how
/// upright the body stands. A body moved along a path can keep its bone lengths and its feet on the
/// floor while it sinks into a crouch; this is the cost the other measures miss. About 0.85 m for
/// the built-in model's walks, text only. joints (T, 22, 3), T >= 1.
double pelvis_height(const torch::Tensor& joints);

/// Mean over frames of the horizontal distance (m) between the pelvis and its own path smoothed by a
/// centred kJitterWindow-frame moving average (frames with a full window only): how much the root
/// jumps back and forth from frame to frame. A walk's sway gives about 1 cm; a root that a guidance
/// term shakes gives several. joints (T, 22, 3); 0 when T < kJitterWindow.
constexpr int64_t kJitterWindow = 5;
double root_jitter(const torch::Tensor& joints);

/// Mean over the 21 bones of lf::motion::bones() of the population std (ddof 0) over frames of the
/// bone length, metres. joints (T, 22, 3), T >= 1.
double bone_length_std(const torch::Tensor& joints);

}  // namespace lf::eval
