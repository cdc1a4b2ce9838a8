// lf/kernels/pace_ops.h — lf's CUDA kernel for the Pace Controller's per-step x0 edit
// (lf/kernels/cuda/pace.h) on tensors, and where it applies. lf::guidance fills the parameters from
// its config (lf/guidance/pace_edit.cpp) and keeps LibTorch's ops for everything the kernel does
// not cover: the Adam optimiser, the turn and floor terms, sigma 0, one frame, other dtypes.
// Each step is spread over frames and bones in up to four launches (one block per sample made a
// batch-1 sample 3.5 ms slower than the graphed LibTorch ops on an H200, docs/benchmarks.md).
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <vector>

namespace lf::kernels {

/// What one step's edit does (pace_edit.h's config and flags, reduced to numbers).
struct PaceEditParams {
  std::vector<int64_t> leaders;   ///< 1 or 2 persons, 0 or 1
  std::array<int, 22> parents{};  ///< the skeleton's tree (parents[j] < j; parents[0] unused)
  bool rigid = true;              ///< every joint moves with the root offset (else the root channels)
  bool edit_velocity = true;      ///< rigid: the velocity channels follow the offset
  bool late = false;              ///< scale the offset by late_scale
  bool carry_edit = true;         ///< x_t += sqrt_abar (x0 edited - x0)
  double keep_complement = 0;     ///< 1 - (1 - 2 lr)^iters (closed-form SGD)
  double late_scale = 1;
  double bone_weight = 0;         ///< 0: no skeleton term at this step
  std::vector<double> taps;       ///< the normalised Gaussian taps (2r + 1), lf::motion's
};

/// Whether fused_pace_edit takes these inputs (pace_edit.h's: x0, x_t, sqrt_abar, points, mask,
/// mean, std): a build with lf's kernels, CUDA fp32 contiguous tensors of the documented shapes,
/// no autograd, at least 2 frames and few enough for the block's shared memory, 1 or 2 leaders, at
/// most the kernel's taps.
bool fused_pace_edit_applies(const PaceEditParams& p, const std::vector<torch::Tensor>& in);

/// pace_edit's outputs {x0 edited (B, T, 524), x_t (B, T, 524), sums (2, 4)} in four kernel launches
/// (two without the skeleton term) and one sum over the batch. Throws lf::Error where it does not apply.
std::vector<torch::Tensor> fused_pace_edit(const PaceEditParams& p, const std::vector<torch::Tensor>& in);

/// How many edits lf's kernels ran in this process (tests: that the path ran).
int64_t fused_pace_edit_launches();

}  // namespace lf::kernels
