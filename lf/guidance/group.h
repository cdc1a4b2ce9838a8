// lf/guidance/group.h — one leader and several followers through the two-person model:
// a batch of K pairs (leader, follower k) whose leader halves are kept one person. LeaderGroup is the
// StepHook that makes them so (before the model call every pair's leader x_t becomes pair 0's; after
// it every pair's leader x0 becomes their mean) and keeps the followers apart (pelvises at least
// `min_distance` apart horizontally, a smoothed rigid push of x0's positions, carried into x_t).
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "lf/diffusion/sampler.h"
#include "lf/motion/normalizer.h"

namespace lf::guidance {

class LeaderGroup : public lf::diffusion::StepHook {
 public:
  /// leader: 0 or 1, the person index of the leader in every pair; min_distance (m, 0 = off);
  /// smooth_sigma: frames of Gaussian smoothing of the push.
  LeaderGroup(int64_t leader, lf::motion::Normalizer normalizer, double min_distance = 0.5, double smooth_sigma = 3);

  void before_model(lf::diffusion::StepState& s) override;
  void after_model(lf::diffusion::StepState& s) override;

  /// The followers' push on denormalised pelvis paths: roots (K, T, 3) -> (K, T, 3) horizontal
  /// offsets moving every pair of followers closer than min_distance apart, half each.
  torch::Tensor apart(const torch::Tensor& roots) const;

 private:
  int64_t leader_;
  lf::motion::Normalizer norm_;
  double min_distance_, sigma_;
};

}  // namespace lf::guidance
