// lf/guidance/pace_edit.h — the Pace Controller's x0 edit of one denoising step (after the model
// call: the optimised root offset, smoothed and scaled, the skeleton and floor terms, the edit
// carried into x_t, the error sums before and after) as a function of tensors only, reading nothing
// back on the host. On CUDA it is replayed from one captured graph per flag combination and step
// shape (lf/core/cuda_graph.h), shared by every Pace Controller of the process, instead of
// launching its few hundred small kernels one by one at every step.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "lf/core/cuda_graph.h"
#include "lf/guidance/config.h"

namespace lf::guidance {

/// What changes between the steps of one sample; each combination is its own graph.
struct PaceEditFlags {
  bool late = false;          ///< a step after the window: the offset is scaled by late_scale
  bool edit_velocity = true;  ///< rigid mode: the velocity channels follow the offset
  bool body = true;           ///< k >= body_min_step: the skeleton and floor terms run
  bool floor = true;          ///< ... and k <= floor_max_step: the floor term runs
};

/// One step's x0 edit of the leaders (cfg, leaders as leader_persons()).
/// in:  x0 (B, T, 524) normalised, x_t (B, T, 524), sqrt_abar (1) float32, points (B, 2, T, 3)
///      float32 metres, mask (B, 2, T, 3) bool, mean (262), std (262); all on one device.
/// out: x0 edited (B, T, 524); x_t (B, T, 524), moved by sqrt_abar × the edit when cfg.carry_edit;
///      sums (2, 4) float32, error_sums before / after the edit: Σ squared root error (m²),
///      constrained entries, Σ root distance (m), constrained frames.
TensorList pace_edit(const PaceControllerConfig& cfg, const std::vector<int64_t>& leaders, const PaceEditFlags& flags,
                     const TensorList& in);

/// pace_edit on lf's CUDA kernels (lf/kernels/pace_ops.h) where they cover these inputs (pace.kernels
/// auto, a build with the kernels, CUDA inputs, the closed-form SGD, no turn term, no floor term at
/// this step): then no graph is needed. nullopt elsewhere, having run nothing; pace_edit then runs
/// LibTorch's ops.
std::optional<TensorList> pace_edit_on_lf_kernels(const PaceControllerConfig& cfg, const std::vector<int64_t>& leaders,
                                                  const PaceEditFlags& flags, const TensorList& in);

/// The turn term: feat (B, T, 262) the leader's denormalised x0, tgt (B, T, 3) its target root path
/// (metres), frame_w (B, T, 1) 1 on constrained frames. Per frame, the yaw from the heading of the
/// leader's own root velocity to the heading of the path's (both smoothed by turn_sigma, each weighted
/// by its speed so that standing frames do not turn), times turn_weight, turns every joint about the
/// root (the root stays); the velocity channels follow the positions' change when edit_velocity.
/// Returns the (B, T, 262) change. A planted foot of a body turned to face along the path moves at
/// the difference of the two speeds instead of the difference of the two velocity vectors.
torch::Tensor turn_delta(const torch::Tensor& feat, const torch::Tensor& tgt, const torch::Tensor& frame_w,
                         const PaceControllerConfig& cfg, bool edit_velocity);

/// pace_edit graphed on CUDA (eager elsewhere), one per (config, leaders, flags, device) in the
/// process; `status` is set to its graph status.
TensorListFn graphed_pace_edit(const PaceControllerConfig& cfg, const std::vector<int64_t>& leaders,
                               const PaceEditFlags& flags, const torch::Device& device,
                               std::shared_ptr<GraphStatus>& status);

}  // namespace lf::guidance
