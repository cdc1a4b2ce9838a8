// lf/experiment/followers.h — one leader and K followers (`followers: K`): K pairs
// (leader, follower k) of the two-person model in one batch, the leader kept one person across them
// by lf::guidance::LeaderGroup (every guidance term then acts pairwise: the Pace Controller on the
// leader, the adapter and the constraint term on each pair), the followers kept apart. Writes the
// K + 1 people as one group: motion (T, K+1, 262), joints (K+1, T, 22, 3), leader first.
#pragma once

#include <vector>

#include "lf/experiment/generate.h"
#include "lf/io/json.h"
#include "lf/motion/capsule.h"

namespace lf::experiment {

/// Generates session.config().followers followers around one leader (num_samples must be 1).
GenerateResult generate_followers(GenerationSession& session, const std::vector<LeaderTarget>& targets,
                                  RunExtras extras, const ProgressFn& progress = nullptr);

/// Penetration over every pair of a group, joints (P, T, 22, 3): {people, penetration_frames
/// (frames where any pair penetrates), max_penetration_m, pairs: [{a, b (1-based), penetration_frames,
/// max_penetration_m}]}.
io::Json group_penetration(const torch::Tensor& joints, const motion::CapsuleConfig& capsules);

}  // namespace lf::experiment
