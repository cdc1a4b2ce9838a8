// lf/guidance/pace_controller.h — the Pace Controller (paper §3.2, Algorithm 1) as a
// diffusion StepHook: inside its window it replaces the leader's trajectory part of x_t by the
// target (before the model call), and at every step (or only in the window) it optimises the
// leader's predicted x0 against the target (after the model call); in its steering window it also
// moves x_t through the network toward the target (steer.h). Also owns the
// feature-space edits shared with the adapter (a per-frame root offset applied to the root only,
// or rigidly to all 22 joints with consistent velocities).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "lf/core/cuda_graph.h"
#include "lf/diffusion/sampler.h"
#include "lf/guidance/config.h"
#include "lf/guidance/steer.h"
#include "lf/motion/normalizer.h"

namespace lf::guidance {

/// Per-person root targets of a batch. Rows of persons that are not leaders are ignored.
struct PaceTargets {
  torch::Tensor points;  ///< (B, 2, T, 3) float32 metres, root (joint 0) path per person
  torch::Tensor mask;    ///< (B, 2, T, 3) bool: constrained coordinates
};

/// Leader persons (0 = person 1, 1 = person 2) of a leader setting "1" | "2" | "both".
std::vector<int64_t> leader_persons(const std::string& leader);

/// The denormalised-feature change of moving a person by a per-frame offset.
/// offset (..., T, 3) metres -> (..., T, 262): "root" puts the offset on dims 0..2 only; "rigid"
/// adds it to all 22 joint positions and adds offset[t+1] - offset[t] to the 22 velocities of
/// frame t (velocity_t = p[t+1] - p[t]); the last frame, which has no next one, keeps the rate of
/// the one before. Differentiable; every other dim is 0.
torch::Tensor offset_delta(const torch::Tensor& offset, bool rigid);

/// The x0 optimisation's loss, Σ ((root + off − tgt) · mask)² over (B, T, 3), and its gradient
/// in `off`, 2 ((root + off − tgt) · mask) · mask, which the optimiser is fed directly (no autograd
/// graph per iteration). All (B, T, 3); mask float 0/1.
torch::Tensor pace_loss(const torch::Tensor& root, const torch::Tensor& off, const torch::Tensor& tgt,
                        const torch::Tensor& mask);
torch::Tensor pace_loss_grad(const torch::Tensor& root, const torch::Tensor& off, const torch::Tensor& tgt,
                             const torch::Tensor& mask);

class PaceController : public lf::diffusion::StepHook {
 public:
  /// timestep_map: the sampling schedule's respaced k -> original t; diffusion_steps: training T;
  /// seed: the hook's own generator for the noised target. Targets must match x_t's (B, T).
  PaceController(PaceControllerConfig cfg, PaceTargets targets, lf::motion::Normalizer normalizer,
                 const std::vector<int64_t>& timestep_map, int64_t diffusion_steps, uint64_t seed = 0);

  void before_model(lf::diffusion::StepState& s) override;
  void after_model(lf::diffusion::StepState& s) override;

  /// Per-step statistics. The optimised steps' error sums stay on the device until read here: one
  /// host read for all of them, none inside the step loop.
  const std::vector<StepStats>& stats() const;
  void clear_stats() {
    stats_.clear();
    pending_.clear();
  }
  const std::vector<bool>& window() const { return in_window_; }  ///< by respaced k
  /// By respaced k: the steps where x_t is steered (all false with steer_iters 0).
  std::vector<bool> steer_steps() const;
  /// Adds a term to the steering loss (root error, m²): x0 (B, T, 524) normalised -> (B,),
  /// differentiable; taken through the network in the same pass (the adapter's steer_loss).
  void add_steer_loss(X0Loss loss) { extra_steer_losses_.push_back(std::move(loss)); }
  /// The graph statuses of the CUDA-graphed x0 edits this controller used (pace_edit.h: one graph
  /// per flag combination, shared process-wide); empty off CUDA or with cuda_graph off.
  const std::vector<std::shared_ptr<GraphStatus>>& graph_statuses() const { return graph_statuses_; }

 private:
  bool in_window(int64_t k) const;
  /// The window's x_t replacement (before the model call).
  void replace(lf::diffusion::StepState& s);
  /// Reconstruction guidance of the leaders' roots through s.denoise (lf/guidance/steer.h).
  void steer(lf::diffusion::StepState& s);
  /// Σ squared root error (m²) of the leaders per sample: x0 (B, T, 524) normalised -> (B,), on
  /// x0's device (to_device first); differentiable.
  torch::Tensor root_loss(const torch::Tensor& x0) const;
  /// True for the steps that come after the window in sampling order (k below it).
  bool after_window(int64_t k) const;
  StepStats& stats_for(const lf::diffusion::StepState& s);
  /// Copies the normaliser and the targets to device d (once per device).
  void to_device(torch::Device d);
  std::optional<torch::Device> device_;   ///< where norm_d_ / points_d_ / mask_d_ live
  std::optional<lf::motion::Normalizer> norm_d_;
  torch::Tensor points_d_, mask_d_;       ///< targets_ on device_: (B, 2, T, 3) float32 / bool

  PaceControllerConfig cfg_;
  PaceTargets targets_;
  lf::motion::Normalizer norm_;
  std::vector<bool> in_window_;
  std::vector<bool> in_steer_;   ///< by respaced k: steer_window
  std::vector<int64_t> leaders_;
  std::vector<X0Loss> extra_steer_losses_;  ///< add_steer_loss's terms
  bool rigid_ = true;
  torch::Generator gen_;
  torch::Tensor last_x0_;  ///< (B, T, 524) normalised x0 of the previous step (rigid noised reference)
  struct PendingSums {
    size_t index;        ///< into stats_
    torch::Tensor sums;  ///< (2, 4) error_sums before / after the step's edit, on the device
  };
  mutable std::vector<StepStats> stats_;
  mutable std::vector<PendingSums> pending_;
  std::vector<std::shared_ptr<GraphStatus>> graph_statuses_;  ///< of the shared graphed x0 edits (CUDA)
  std::map<int, TensorListFn> graphed_edits_;  ///< by PaceEditFlags bits, on device_ (CUDA)
};

}  // namespace lf::guidance
