// lf/guidance/ksa_objective.h — the adapter's objective as a function of the follower's per-frame
// rigid offset o, with its closed-form gradient:
//   S(o) = joint_hinge_loss(ja, jb + o) + capsule_hinge_loss(ja, jb + o) + λ·velocity_similarity_loss(ja, jb + o)
// (the losses of ksa_losses.h, same frame mask, same safe norms; the segment closest points held
// fixed in the gradient as in segment_distance). Everything that does not depend on o is computed
// once per adapter pass, so an optimiser iteration runs only o's elementwise ops and builds no
// autograd graph (the adapter's Adam loop is bound by kernel launches on a GPU).
#pragma once

#include <torch/torch.h>

#include <optional>

#include "lf/motion/capsule.h"

namespace lf::guidance {

struct KsaWeights {
  double delta = 0;            ///< joint hinge distance δ (m, > 0)
  double capsule_margin = 0;   ///< capsule hinge margin (m, >= 0)
  double lambda_velocity = 0;  ///< weight of the velocity term (0: term off)
  double velocity_margin = -1; ///< hinge of the velocity term (velocity_similarity_loss; <= −1: plain cosines)
};

class RigidOffsetObjective {
 public:
  /// ja, jb: (..., T, 22, 3) metres (ja fixed, jb moved rigidly per frame); frames: (..., T) bool,
  /// the frames the terms count on; caps on the joints' device, of their dtype.
  RigidOffsetObjective(const torch::Tensor& ja, const torch::Tensor& jb, const torch::Tensor& frames,
                       const motion::CapsuleSet& caps, const KsaWeights& w);

  /// dS/do at offset (..., T, 3) -> (..., T, 3). No autograd.
  torch::Tensor grad(const torch::Tensor& offset) const;

 private:
  KsaWeights w_;
  int64_t tdim_ = 0;                 // index of the T dim in the joints
  torch::Tensor joint_d_;            // (..., T, 22, 3) ja - jb
  torch::Tensor w_joint_;            // (..., T, 1) frame weights
  torch::Tensor w_pair_;             // (..., T, 1, 1)
  torch::Tensor rel0_;               // (..., T, 21, 21, 3) leader bone start - follower bone start
  torch::Tensor dir_a_, dir_b_;      // (..., T, 21, 1, 3), (..., T, 1, 21, 3) bone directions
  torch::Tensor c0_, f0_;            // (..., T, 21, 21) dir_a·rel0, dir_b·rel0
  torch::Tensor pair_thresh_;        // (21, 21) radius sum + margin
  std::optional<motion::SegmentPairs> pairs_;
  torch::Tensor va_, na_, vb0_;      // (..., T-1, 22, 3), (..., T-1, 22), (..., T-1, 22, 3)
  torch::Tensor w_vel_;              // (..., T-1, 1) λ · weight of velocity t
};

}  // namespace lf::guidance
