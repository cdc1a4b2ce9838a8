// lf/guidance/chain.h — GuidanceChain: the StepHook that owns the enabled guidance terms in order
// (Pace Controller, the foot-plant term, the constraint term, then the Kinematic Synchronization
// Adapter), built from a
// GuidanceConfig, the leader targets, the constraints and the Normalizer, and gathers their per-step
// statistics. With every term
// disabled it does nothing (the sampler's output is bit-identical to unguided sampling).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "lf/diffusion/sampler.h"
#include "lf/guidance/adapter.h"
#include "lf/guidance/config.h"
#include "lf/guidance/constraints.h"
#include "lf/guidance/feet.h"
#include "lf/guidance/pace_controller.h"
#include "lf/guidance/trajectory.h"
#include "lf/motion/normalizer.h"

namespace lf::guidance {

/// Whether a GuidanceChain of cfg has anything to do for a generation with / without trajectories and
/// constraints (a caller builds none otherwise, and the sample is InterGen's).
bool chain_acts(const GuidanceConfig& cfg, bool has_trajectories, bool has_constraints);

/// PaceTargets (B, 2, T, 3) from per-sample trajectories of T frames each. leader "1" / "2": one
/// Trajectory per sample (B of them); "both": 2B, sample b's person p at index 2b + p.
PaceTargets make_targets(const std::vector<Trajectory>& trajectories, const std::string& leader, int64_t batch);

class GuidanceChain : public lf::diffusion::StepHook {
 public:
  /// timestep_map: the sampling schedule's k -> original t; diffusion_steps: the training T. With no
  /// trajectories the Pace Controller is left out, and the adapter unless adapter.text_only.
  GuidanceChain(const GuidanceConfig& cfg, const std::vector<Trajectory>& trajectories, int64_t batch,
                const lf::motion::Normalizer& normalizer, const std::vector<int64_t>& timestep_map,
                int64_t diffusion_steps, uint64_t seed = 0, const Constraints& constraints = {});

  GuidanceChain(const GuidanceChain&) = delete;             // its terms' closures point into it
  GuidanceChain& operator=(const GuidanceChain&) = delete;

  void before_model(lf::diffusion::StepState& s) override;
  void after_model(lf::diffusion::StepState& s) override;

  bool empty() const { return terms_.empty(); }
  PaceController* pace() { return pace_.get(); }  ///< null when disabled
  Adapter* adapter() { return adapter_.get(); }   ///< null when disabled
  ConstraintTerm* constraints() { return constraints_.get(); }  ///< null without constraints
  FootPlant* feet() { return feet_.get(); }       ///< null when disabled
  /// True when adapter.steer_weight > 0 found no steering to join (no Pace Controller steering x_t,
  /// no foot-plant term with passes): the weight then does nothing.
  bool steer_weight_unused() const { return steer_weight_unused_; }
  /// Every term's records in step order (pace before adapter within a step).
  std::vector<StepStats> stats() const;

 private:
  std::unique_ptr<PaceController> pace_;
  std::unique_ptr<Adapter> adapter_;
  std::unique_ptr<ConstraintTerm> constraints_;
  std::unique_ptr<FootPlant> feet_;
  std::vector<lf::diffusion::StepHook*> terms_;  ///< enabled terms, in order
  int64_t step_ = -1;                            ///< respaced k of the step being run (before_model sets it)
  bool steer_weight_unused_ = false;
};

}  // namespace lf::guidance
