// lf/experiment/metrics.h — the `metrics` block of a generation's report.json: the
// leaders' root-path errors against their targets (OmniControl definitions, lf::eval), two-person
// capsule penetration (lf::guidance), foot skating and bone-length consistency per person, and
// the per-step records of the guidance terms. Pure functions: tensors in, JSON out.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "lf/motion/capsule.h"
#include "lf/guidance/config.h"
#include "lf/guidance/constraints.h"
#include "lf/guidance/trajectory.h"
#include "lf/io/json.h"

namespace lf::experiment {

/// One guided person and its target root path (T rows, the generation's length).
struct LeaderTarget {
  int64_t person = 0;  ///< 0 = person 1, 1 = person 2
  guidance::Trajectory trajectory;
};

/// Metrics of one generated pair. joints (2, T, 22, 3) metres, y up.
///   leaders given: avg_err_m, traj_err_50cm, traj_err_20cm, loc_err_50cm, loc_err_20cm,
///   leader_foot_skating_ratio, leader_bone_length_std_m (mean over the leaders) and "leaders":
///   [{person (1-based), controlled_frames, the same seven}]; one leader: follower_foot_skating_ratio,
///   follower_bone_length_std_m;
///   follower_speed_ratio (its mean root speed / the leader's);
///   always: frames, penetration_frames, penetration_ratio, max_penetration_m, mean_penetration_m,
///   foot_skating_ratio [p1, p2], foot_contact_ratio [p1, p2], bone_length_std_m [p1, p2],
///   pelvis_height_m [p1, p2], root_speed_mps [p1, p2] (T >= 2), pair_distance_min_m / _mean_m / _max_m
///   (horizontal pelvis distance).
io::Json pair_metrics(const torch::Tensor& joints, const std::vector<LeaderTarget>& leaders,
                      const motion::CapsuleConfig& capsules, double fps = guidance::kDefaultFps);

/// Metrics of N generated pairs, joints (N, 2, T, 22, 3): pair_metrics of the single sample when
/// N = 1; otherwise every numeric entry averaged over the samples (lists element-wise, the
/// per-leader entries per leader) plus "per_sample": [pair_metrics of each].
io::Json generation_metrics(const torch::Tensor& joints, const std::vector<LeaderTarget>& leaders,
                            const motion::CapsuleConfig& capsules, double fps = guidance::kDefaultFps);

/// The constraints' measures over N pairs, joints (N, 2, T, 22, 3): "plan" (with contact rows):
/// error_m (mean violation over the rows' frames), satisfied_5cm / satisfied_20cm (share of those
/// row-frames within 5 / 20 cm of the wanted distance; InterControl's interaction threshold is 20 cm),
/// max_error_m, and "rows" [{joint1, joint2, start, end, type, dist_m, error_m, satisfied_5cm}];
/// "zones" (with zones): frames_inside [p1, p2] (frames with any joint inside a zone, mean over
/// samples), max_depth_m, mean_depth_m (over the frames inside).
io::Json constraint_metrics(const torch::Tensor& joints, const guidance::Constraints& constraints);

/// One line for people, the path error never without its cost: "leader 1: avg_err 0.043 m, foot
/// skating 0.12, bone-length std 0.41 cm | person 2: foot skating 0.10 | penetration 3/150 frames"
/// (per person when no leader). `metrics` as generation_metrics returns it (sample means for N > 1).
std::string metrics_summary(const io::Json& metrics);

/// The guidance terms' per-step records as a JSON array (term-specific fields only: pace records
/// carry trajectory errors, adapter records collision counts), plus per-term totals:
/// {"steps": [...], "pace": {replaced_steps, optimised_steps, traj_err_first_m, traj_err_last_m},
///  "adapter": {runs, collision_frames_before, collision_frames_after}, "constraints": {runs,
///  contact_error_first_m, contact_error_last_m}} (a term's entry only if it left records).
io::Json guidance_stats_json(const std::vector<guidance::StepStats>& steps);

}  // namespace lf::experiment
