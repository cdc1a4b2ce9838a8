// lf/guidance/adapter.h — the Kinematic Synchronization Adapter (paper §3.3, eqs. 3–7) as
// a diffusion StepHook acting on the predicted x0 at `num_steps` steps spread evenly inside its
// window: capsule collision test between leader and follower; on collision, "reverse motion" (push
// the follower's colliding frames apart horizontally by the penetration depth + push_m), then Adam
// on the follower's horizontal offsets against L_joint (joint_hinge_loss + capsule_hinge_loss) +
// lambda_velocity * L_velocity — per colliding frame (frames: colliding), or as one smooth offset
// over all frames (frames: all, smooth_sigma, dilate_frames). Only the follower's 262 channels
// are written; the leader's are left bit for bit.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "lf/core/cuda_graph.h"
#include "lf/diffusion/sampler.h"
#include "lf/motion/capsule.h"
#include "lf/guidance/config.h"
#include "lf/motion/normalizer.h"

namespace lf::guidance {

struct AdapterResult {
  int64_t collision_frames_before = 0;  ///< summed over the batch
  int64_t collision_frames_after = 0;
  double loss_before = 0;               ///< S before the optimisation (after the push)
  double loss_after = 0;
};

class Adapter : public lf::diffusion::StepHook {
 public:
  /// leader: 0 (person 1) or 1 (person 2); the other person is the follower. timestep_map /
  /// diffusion_steps as for the PaceController.
  Adapter(AdapterConfig cfg, int64_t leader, lf::motion::Normalizer normalizer,
          const std::vector<int64_t>& timestep_map, int64_t diffusion_steps);

  void after_model(lf::diffusion::StepState& s) override;

  /// One adapter pass on a normalised pair x0 (B, T, 524); returns the edited x0 (B, T, 524).
  /// The batch is optimised at once (Adam is elementwise and the loss a sum over samples, so each
  /// sample moves as if alone); samples without a collision are left bit for bit. edit_velocity:
  /// the follower's velocity channels follow the offset (else only its positions move).
  torch::Tensor adapt(const torch::Tensor& x0, AdapterResult* result = nullptr, bool edit_velocity = true) const;

  /// The follower's collision loss for steering (AdapterConfig::steer_weight): per sample, the capsule
  /// hinge (capsule_margin) and the same-joint hinge (delta) against the leader, summed over frames.
  /// x0 (B, T, 524) normalised -> (B,), differentiable in x0 (both persons).
  torch::Tensor steer_loss(const torch::Tensor& x0) const;

  /// Captures / replays / failure of the CUDA graph its optimisation ran in (null before a CUDA pass).
  const GraphStatus* graph_status() const { return graph_status_.get(); }
  const std::vector<int64_t>& active_steps() const { return steps_; }  ///< respaced k where it runs
  /// Per-run statistics; those of the optimised runs are read from the device here, once.
  const std::vector<StepStats>& stats() const;
  void clear_stats() {
    stats_.clear();
    pending_.clear();
  }

 private:
  torch::Tensor loss(const torch::Tensor& ja, const torch::Tensor& jb, const torch::Tensor& frames,
                     const motion::CapsuleSet& caps) const;
  /// The normaliser and capsules (of dtype) on device d, copied once per device.
  void to_device(torch::Device d, torch::ScalarType dtype) const;
  /// Checks x0 (B, T, 524), moves the normaliser and capsules to its device and returns the
  /// leader's and the follower's joints (B, T, 22, 3) in metres.
  std::pair<torch::Tensor, torch::Tensor> pair_joints(const torch::Tensor& x0) const;
  /// pair_joints without the detach: (B, T, 22, 3) each, differentiable in x0.
  std::pair<torch::Tensor, torch::Tensor> pair_joints_grad(const torch::Tensor& x0) const;
  /// The pass after the collision test: optimisation, edit, do-no-harm check; ja, jb (B, T, 22, 3),
  /// pen of (ja, jb). Reads nothing back: returns {x0 edited (B, T, 524), summary (4) float64 on the
  /// device: colliding frames before, after, loss before, after}. A sample without a collision is
  /// left bit for bit (the optimiser then moves nothing).
  std::pair<torch::Tensor, torch::Tensor> finish(const torch::Tensor& x0, const torch::Tensor& ja, const torch::Tensor& jb,
                                                 const motion::Penetration& pen, bool edit_velocity) const;

  AdapterConfig cfg_;
  int64_t leader_, follower_;
  lf::motion::Normalizer norm_;
  std::vector<int64_t> steps_;
  struct PendingSummary {
    size_t index;           ///< into stats_
    torch::Tensor summary;  ///< (4) finish()'s, on the device
  };
  mutable std::vector<StepStats> stats_;
  mutable std::vector<PendingSummary> pending_;
  mutable std::optional<torch::Device> device_;
  mutable std::optional<lf::motion::Normalizer> norm_d_;
  mutable std::optional<motion::CapsuleSet> caps_d_;
  mutable std::shared_ptr<GraphStatus> graph_status_;  ///< of the shared graphed optimiser (CUDA)
};

}  // namespace lf::guidance
