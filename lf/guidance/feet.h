// lf/guidance/feet.h — the foot-plant term (FeetConfig): at the steps of its window x_t is steered
// through the network (steer.h) so that, in the x0 the network predicts from it, a foot that
// touches the floor does not slide. The network makes the change, with the body it generates for
// that x_t; nothing is stamped on x0. It needs no trajectory: it runs text only as well as guided
// (after the Pace Controller, whose steering it then follows at the same steps).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "lf/diffusion/sampler.h"
#include "lf/guidance/config.h"
#include "lf/guidance/steer.h"
#include "lf/motion/normalizer.h"

namespace lf::guidance {

/// Σ over frames and both foot joints (L_Foot, R_Foot) of the squared horizontal (x, z) step
/// |p[t+1] - p[t]|² where the foot is below contact_height (m) in frames t and t + 1 — the frames
/// lf::eval::foot_skating_ratio tests. joints (B, T, 22, 3) metres, Y up -> (B,) m². The contact
/// test is not differentiated: the gradient moves a planted foot along the floor, never up and out of
/// the test.
torch::Tensor foot_slide_loss(const torch::Tensor& joints, double contact_height);

/// Σ over frames of the squared height of the lower of the two foot joints (L_Foot, R_Foot):
/// joints (B, T, 22, 3) metres, Y up -> (B,) m². Zero for a body that stands on the floor in every
/// frame; a body floating above it (or sunk below it) pays for its height. The gradient reaches only
/// the lower foot of each frame, the one that carries the body.
torch::Tensor foot_floor_loss(const torch::Tensor& joints);

class FootPlant : public lf::diffusion::StepHook {
 public:
  /// timestep_map: the sampling schedule's k -> original t; diffusion_steps: the training T.
  /// leader: 0 / 1 (person 1 / 2), or -1 for none or both; it names the person persons "follower" leaves
  /// out (with -1, "follower" steers no one's feet).
  FootPlant(FeetConfig cfg, lf::motion::Normalizer normalizer, const std::vector<int64_t>& timestep_map,
            int64_t diffusion_steps, int64_t leader = -1);

  void before_model(lf::diffusion::StepState& s) override;
  /// Records the slide of the network's x0 at the steered x_t (one host read per steered step).
  void after_model(lf::diffusion::StepState& s) override;

  /// The steered persons' foot_slide_loss (plus floor_weight × foot_floor_loss) summed: x0 (B, T, 524)
  /// normalised -> (B,), differentiable.
  torch::Tensor slide(const torch::Tensor& x0) const;
  /// slide plus the added terms: x0 (B, T, 524) normalised -> (B,),
  /// differentiable.
  torch::Tensor loss(const torch::Tensor& x0) const;
  /// Adds a term to the steering loss (m²), taken through the network in the same pass (the
  /// adapter's steer_loss where no Pace Controller steers).
  void add_steer_loss(X0Loss extra) { extra_.push_back(std::move(extra)); }
  /// By respaced k: steps left to another term's passes (the Pace Controller's, which then carry this
  /// term's loss); the hook does not steer there.
  void skip_steps(const std::vector<bool>& skip);
  const std::vector<StepStats>& stats() const { return stats_; }
  /// By respaced k: the steps where it steers with passes of its own (those skip_steps left).
  const std::vector<bool>& steps() const { return in_; }

 private:
  FeetConfig cfg_;
  lf::motion::Normalizer norm_;
  mutable std::optional<torch::Device> device_;
  mutable std::optional<lf::motion::Normalizer> norm_d_;
  std::vector<bool> in_;             ///< by respaced k
  std::vector<int64_t> persons_;     ///< 0 = person 1, 1 = person 2
  std::vector<StepStats> stats_;
  std::vector<X0Loss> extra_;
};

}  // namespace lf::guidance
