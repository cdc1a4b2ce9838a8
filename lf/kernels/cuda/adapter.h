// lf/kernels/cuda/adapter.h — lf's own CUDA kernels for the Kinematic Synchronization Adapter's
// optimiser loop (lf/guidance/adapter.cpp, optimise()): per iteration, the follower's offset
// o = G(push + var·hc) and the closed-form gradient of the adapter objective at it
// (lf/guidance/ksa_objective.h: the joint hinge, the capsule hinge over the 21 × 21 bone pairs, the
// velocity-cosine hinge) in one launch over frames, then G of the gradient, the free entries, and
// LibTorch's Adam step in one launch over entries: 2 launches per iteration where LibTorch's ops
// take ~80. A plain C++ interface (no LibTorch types); lf/kernels/adapter_ops.h wraps it for tensors.
#pragma once

#include <cuda_runtime_api.h>

#include <cstdint>

namespace lf::kernels::cuda {

constexpr int kKsaJoints = 22;
constexpr int kKsaBones = 21;
constexpr int kKsaMaxTaps = 129;  ///< Gaussian taps 2r + 1 the kernels take

struct AdapterLoopArgs {
  // Inputs (contiguous fp32): ja, jb (B, T, 22, 3) the leader's and follower's joints (m); frames
  // (B, T) the loss's frame weights (0 or 1); push, hc (B, T, 3) the reverse-motion push and the free
  // entries; radius_sum (21, 21) the capsules' radii summed.
  const float* ja = nullptr;
  const float* jb = nullptr;
  const float* frames = nullptr;
  const float* push = nullptr;
  const float* hc = nullptr;
  const float* radius_sum = nullptr;
  // State (B, T, 3), zero on entry: var (the result), Adam's two moments; g the gradient (scratch).
  float* var = nullptr;
  float* exp_avg = nullptr;
  float* exp_avg_sq = nullptr;
  float* grad = nullptr;
  int batch = 0, frames_n = 0;
  int parent[kKsaBones] = {}, child[kKsaBones] = {};  ///< each bone's two joints
  float delta = 0.2f, capsule_margin = 0.02f, lambda_velocity = 0.1f, velocity_margin = 0.9f;
  float velocity_eps = 1e-6f, norm_eps = 1e-12f, degenerate_len2 = 1e-12f, parallel_rel = 1e-10f;
  double beta1 = 0.9, beta2 = 0.999, adam_eps = 1e-8;  ///< Adam's (doubles on the host, as LibTorch's options)
  int radius = -1;  ///< taps = 2 radius + 1; -1: no smoothing (G is the identity)
  float taps[kKsaMaxTaps] = {};
};

/// One iteration (Adam's step `step`, from 1; lr its learning rate) on `stream` (capturable).
cudaError_t launch_adapter_iteration(const AdapterLoopArgs& args, int step, double lr, cudaStream_t stream);

}  // namespace lf::kernels::cuda
