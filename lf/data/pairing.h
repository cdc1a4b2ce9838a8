// lf/data/pairing.h — two-person training pairs from single-person clips (design: docs/training.md
// "Training data"): each clip is brought to a canonical start (frame-0 root at the origin facing +Z,
// floor at y = 0), the partner clip likewise, and the partner is then placed beside, behind or in
// front of (facing) person 1. A placement is kept only if the two bodies' capsules stay apart by a
// clearance in every frame; otherwise the distance grows step by step. Positions only: joints are
// (T, 22, 3) float64 metres, Y up.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <optional>

#include "lf/data/prompts.h"
#include "lf/motion/capsule.h"

namespace lf::data {

/// joints (T, 22, 3) -> the same motion with frame 0's root at x = z = 0, facing +Z (the
/// preprocessing's facing: up × (R_hip − L_hip)) and its lowest joint over all frames at y = 0.
torch::Tensor canonical_start(const torch::Tensor& joints);

/// Rotates joints (..., 3) about +Y by `yaw` radians (x' = x cos + z sin, z' = −x sin + z cos),
/// then shifts them by (x, 0, z).
torch::Tensor yaw_shift(const torch::Tensor& joints, double yaw, double x, double z);

/// Heading angle φ of a direction (sin φ, 0, cos φ): 0 = +Z, π/2 = +X.
/// Travel heading of a clip (T, 22, 3): of the root's net horizontal displacement, or of frame 0's
/// facing when the root moves less than `min_travel_m`.
double travel_heading(const torch::Tensor& joints, double min_travel_m);
/// Facing heading of frame 0.
double facing_heading(const torch::Tensor& joints);

/// Where person 2 starts, in person 1's reference frame (heading φ, frame-0 root): yaw added to
/// person 2's heading and its frame-0 root offset (x lateral, z ahead). Side by side = (jitter,
/// side · d, 0) with side = ±1 (+1 = person 1's left); following = (jitter, 0, −d); facing =
/// (π + jitter, 0, d).
struct Placement {
  double yaw = 0, x = 0, z = 0;
};
Placement formation_placement(Formation f, double distance, double side, double yaw_jitter);

/// Smallest capsule surface gap between the two bodies over all frames (m; negative =
/// penetration): a, b (T, 22, 3).
double min_capsule_gap(const torch::Tensor& a, const torch::Tensor& b, const motion::CapsuleSet& caps);

struct PairingOptions {
  Formation formation = Formation::kSideBySide;
  double distance = 1.0;        ///< first distance tried (m)
  double side = 1;              ///< +1 = person 2 on person 1's left (+X), −1 = right
  double yaw_jitter = 0;        ///< radians added to person 2's heading
  double clearance_m = 0.05;    ///< capsule gap kept in every frame
  double distance_step_m = 0.25;///< added after a failed try
  int64_t tries = 6;
  /// Reference headings: the clips' travel directions (locomotion: "side by side" stays beside
  /// over the whole walk) instead of their frame-0 facings.
  bool align_travel = false;
  double min_travel_m = 0.5;    ///< below this net displacement a clip's facing is its heading
};

struct Pair {
  torch::Tensor person1, person2;  ///< (T, 22, 3) each, T = min of the two clips
  double distance = 0;             ///< the distance that was kept
  double min_gap_m = 0;
  int64_t tries = 0;
};

/// Places clip `b` against clip `a` (both (T_i, 22, 3), cropped to the shorter): b is turned so
/// its heading is a's (+ the formation's yaw) and moved so its frame-0 root sits at the formation's
/// offset from a's; nullopt when no try keeps the clearance.
std::optional<Pair> make_pair(const torch::Tensor& a, const torch::Tensor& b, const PairingOptions& o,
                              const motion::CapsuleSet& caps);

}  // namespace lf::data
