// lf/train/losses.h — InterGen's training objective (spec §4.4; models/losses.py and
// MotionDiffusion.training_losses of tr3e/InterGen): InterLoss (simple MSE, DM distance map,
// JA joint affinity, RO relative orientation) on both persons, GeometricLoss (VEL, BL, FC) per
// person, their weights, frame masks and the t <= T_BAR timestep mask, plus the training-step
// entry (raw x_start -> normalised target, q_sample with given noise, model call, losses) and the
// 10 % text dropout for classifier-free guidance.
//
// Reductions follow upstream mix_masked_mse exactly: per sample sum_t(l * m) / (sum_t m + 1e-7),
// then sum_b(l_b * tm_b) / (sum_b tm_b + 1e-7). RO keeps the upstream quirk: its mask sum runs
// over the batch too (a whole-batch masked mean, scaled by S / (S + 1e-7) with S = sum_b tm_b), so
// RO is not restricted to samples with t <= T_BAR. Every term is a 0-dim tensor in the inputs'
// dtype, differentiable w.r.t. the prediction.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "lf/diffusion/schedule.h"
#include "lf/motion/normalizer.h"

namespace lf::train {

constexpr double kMaskEps = 1e-7;           ///< every masked mean: / (sum + 1e-7)
constexpr double kDistanceMapThresh = 1.0;  ///< DM: joint pairs with PREDICTED distance < 1 m
constexpr double kJointAffinityThresh = 0.1;///< JA: joint pairs with TARGET distance < 0.1 m
constexpr double kFootVelThresh = 0.001;    ///< FC: |v|^2 < 0.001 (m/frame)^2 ...
constexpr int64_t kDefaultTBar = 700;       ///< ... geometric terms only for t <= T_BAR
constexpr double kCondDropProb = 0.1;       ///< InterDiffusion.mask_cond(cond, 0.1)

/// Upstream weights (InterLoss: RO 0.01, JA 3, DM 3; GeometricLoss: VEL 30, BL 10, FC 30; simple 1).
struct LossWeights {
  double simple = 1.0;
  double dm = 3.0;
  double ja = 3.0;
  double ro = 0.01;
  double vel = 30.0;
  double bl = 10.0;
  double fc = 30.0;
  /// Which motion's contacts gate FC: false = the prediction's (InterGen), true = the target's
  /// (the ground truth's own foot contacts, by the same test: a predicted foot is penalised for
  /// moving where the recorded foot stands, and a body that stops moving its feet earns nothing).
  bool fc_target_contacts = false;
  /// PEN (lf's, not InterGen's; 0 = off, the reference's objective): the two predicted bodies'
  /// capsule overlap (lf/motion/capsule.h) in frames where the target's bodies do not overlap.
  double pen = 0.0;
};

/// Every named term (already weighted), 0-dim tensors. Keys as in the golden losses.json.
struct LossTerms {
  torch::Tensor simple, dm, ja, ro, inter_total;  ///< InterLoss; inter_total = simple + DM + JA + RO
  torch::Tensor vel_a, bl_a, fc_a, a;             ///< GeometricLoss person A; a = VEL_A + BL_A + FC_A
  torch::Tensor vel_b, bl_b, fc_b, b;             ///< person B
  torch::Tensor pen;                              ///< PEN (0 unless LossWeights::pen > 0)
  torch::Tensor total;                            ///< a + b + inter_total + pen (what is minimised)

  /// (key, term): simple, DM, JA, RO, VEL_A, BL_A, FC_A, A, VEL_B, BL_B, FC_B, B, total, inter_total, PEN.
  std::vector<std::pair<std::string, torch::Tensor>> named() const;
};

/// Totals over the whole batch for the batch-level denominators of the losses: the valid frames
/// (sum of the (B, T) frame mask) and the samples whose geometric terms count (sum of the timestep
/// mask). A data-parallel rank holds a shard of the batch; given the all-reduced totals, each rank's
/// loss is its share of the whole batch's loss, so the ranks' gradients sum to the one-process
/// gradient (docs/distributed.md). Negative = this batch's own sums (one process).
struct BatchTotals {
  double frames = -1;
  double timesteps = -1;
};

// ---- individual terms (unweighted) ----------------------------------------------------------
// pred / tgt joints are denormalised positions; mask (B, T) float, 1 = valid frame; tmask (B,)
// float timestep mask (1 = t <= T_BAR).

/// seq_masked_mse: pred, target (B, T, 2, 262) normalised -> mean over valid (b, t, p) of mean_d (.)^2.
torch::Tensor simple_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                          const BatchTotals& totals = {});
/// DM. pred_joints, tgt_joints (B, T, 2, 22, 3).
torch::Tensor distance_map_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                                const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals = {});
/// JA. pred_joints, tgt_joints (B, T, 2, 22, 3).
torch::Tensor joint_affinity_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                                  const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals = {});
/// RO (with the whole-batch reduction quirk). pred_joints, tgt_joints (B, T, 2, 22, 3).
torch::Tensor relative_orientation_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                                        const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals = {});
/// VEL: one person's joints (B, T, 22, 3); frame mask mask[:, :-1].
torch::Tensor velocity_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                            const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals = {});
/// BL over the 21 bones of lf::motion::bones(): one person's joints (B, T, 22, 3).
torch::Tensor bone_length_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                               const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals = {});
/// FC: contacts detected on the PREDICTION (|v|^2 < 0.001 and height < (0.12, 0.05, 0.12, 0.05)
/// for joints 7, 10, 8, 11), penalising their squared velocity. pred_joints (B, T, 22, 3).
/// contact_joints (B, T, 22, 3), when defined, is the motion the contacts are detected on instead
/// (the target: LossWeights::fc_target_contacts); the squared velocity is still the prediction's.
torch::Tensor foot_contact_loss(const torch::Tensor& pred_joints, const torch::Tensor& mask,
                                const torch::Tensor& tmask, const BatchTotals& totals = {},
                                const torch::Tensor& contact_joints = {});

/// PEN: per frame Σ over the 21×21 cross pairs of bones of max(0, r_a + r_b − d)² (metres², d the
/// segment distance of the PREDICTED bodies), counted only in valid frames where the TARGET's bodies
/// do not overlap (a prompt that asks for contact keeps its contact); t <= T_BAR as the geometric
/// terms. pred_joints, tgt_joints (B, T, 2, 22, 3).
torch::Tensor penetration_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                               const torch::Tensor& mask, const torch::Tensor& tmask, const BatchTotals& totals = {});

// ---- the full objective ---------------------------------------------------------------------

/// All terms. pred, target: normalised (B, T, 524) or (B, T, 2, 262); mask (B, T) (or (B, T, 2)
/// like generate_src_mask: person 0's column is used) 1 = valid; timestep_mask (B,).
/// Joints are denormalised with `norm`.
LossTerms compute_losses(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                         const torch::Tensor& timestep_mask, const motion::Normalizer& norm,
                         const LossWeights& w = {}, const BatchTotals& totals = {});

/// (t <= t_bar) as float (B,) in `dtype`; t (B,) int64 original timesteps.
torch::Tensor timestep_mask(const torch::Tensor& t, int64_t t_bar, torch::Dtype dtype = torch::kFloat32);

/// generate_src_mask: lengths (B,) int64 -> (B, T) float32, 1 for frames j < length.
torch::Tensor length_mask(const torch::Tensor& lengths, int64_t T);

/// The network as the loss sees it: x_t (B, T, 524) normalised noisy motion, t (B,) int64 original
/// timesteps, mask (B, T) float 1 = valid -> predicted x0 (B, T, 524). The text condition is
/// bound by the caller (already dropped out with mask_cond).
using ModelFn = std::function<torch::Tensor(const torch::Tensor& x_t, const torch::Tensor& t,
                                            const torch::Tensor& mask)>;

struct TrainingLossOptions {
  int64_t t_bar = kDefaultTBar;
  LossWeights weights{};
  /// Data parallel: (this shard's frames, its timestep-mask sum) -> the whole batch's totals
  /// (an all-reduce). Empty = the batch is the whole batch.
  std::function<BatchTotals(double frames, double timesteps)> totals;
};

struct TrainingLossResult {
  LossTerms terms;
  torch::Tensor target;  ///< normalised x_start (B, T, 524)
  torch::Tensor x_t;     ///< q_sample(target, t, noise) (B, T, 524)
  torch::Tensor pred;    ///< the model's x0 (B, T, 524)
};

/// MotionDiffusion.training_losses: x_start_raw (B, T, 524) UNnormalised pair motion (zero padded
/// in raw space), t (B,) int64 indices into `schedule` (the unspaced training process; the model
/// gets schedule.timestep_map[t]), noise (B, T, 524), mask (B, T) 1 = valid.
TrainingLossResult training_losses(const ModelFn& model, const diffusion::Schedule& schedule,
                                   const motion::Normalizer& norm, const torch::Tensor& x_start_raw,
                                   const torch::Tensor& t, const torch::Tensor& noise, const torch::Tensor& mask,
                                   const TrainingLossOptions& opt = {});

/// Uniform timesteps t ~ U{0..num_steps-1} (SAMPLER: uniform), (B,) int64 CPU, drawn from `gen`.
torch::Tensor sample_timesteps(int64_t batch, int64_t num_steps, torch::Generator& gen);

struct CondDropout {
  torch::Tensor cond;  ///< (B, W): dropped rows are all zero
  torch::Tensor keep;  ///< (B,) float 1 = kept, 0 = dropped
};
/// InterDiffusion.mask_cond: each row of cond (B, W) is zeroed with probability `drop_prob`
/// (Bernoulli drawn on the CPU from `gen`).
CondDropout mask_cond(const torch::Tensor& cond, double drop_prob, torch::Generator& gen);
/// The same with the uniform draws given: row b is dropped when u[b] < drop_prob. u (B,) CPU.
CondDropout mask_cond(const torch::Tensor& cond, double drop_prob, const torch::Tensor& u);

}  // namespace lf::train
