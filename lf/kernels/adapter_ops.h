// lf/kernels/adapter_ops.h — lf's CUDA kernels for the Kinematic Synchronization Adapter's
// optimiser loop (lf/kernels/cuda/adapter.h) on tensors, and where they apply. lf::guidance fills
// the parameters from its config (lf/guidance/adapter.cpp) and keeps LibTorch's ops everywhere
// else: the setup before the loop, the offset and the losses after it, other dtypes, the CPU.
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <vector>

namespace lf::kernels {

/// The loop's numbers (adapter.h's config reduced, with lf::motion's and lf::guidance's constants).
struct AdapterLoopParams {
  int64_t iters = 15;              ///< Adam iterations
  double lr = 0.04;                ///< Adam's learning rate (betas 0.9, 0.999, eps 1e-8: LibTorch's defaults)
  double delta = 0.2, capsule_margin = 0.02, lambda_velocity = 0.1, velocity_margin = 0.9;
  double velocity_eps = 1e-6, norm_eps = 1e-12, degenerate_len2 = 1e-12, parallel_rel = 1e-10;
  std::vector<double> taps;        ///< the normalised Gaussian taps (2r + 1); empty: no smoothing
  std::array<int, 21> parent{}, child{};  ///< each bone's two joints (lf::motion::bones())
};

/// Whether adapter_loop takes these inputs: a build with lf's kernels, no autograd, CUDA fp32
/// contiguous tensors on one device of the documented shapes, at most the kernels' taps.
bool adapter_loop_applies(const AdapterLoopParams& p, const std::vector<torch::Tensor>& in);

/// in: ja, jb (B, T, 22, 3) metres; frames (B, T) fp32 0/1, the frames the loss counts; push, hc
/// (B, T, 3) the reverse-motion push and the free entries; radius_sum (21, 21).
/// Returns var (B, T, 3): `iters` Adam steps from 0 on S(G(push + var·hc)) with the closed-form
/// gradient hc · G(∇S) (lf/guidance/ksa_objective.h), 2 launches per iteration. Throws lf::Error
/// where it does not apply.
torch::Tensor adapter_loop(const AdapterLoopParams& p, const std::vector<torch::Tensor>& in);

/// How many loops lf's kernels ran in this process (tests: that the path ran).
int64_t adapter_loop_runs();

}  // namespace lf::kernels
