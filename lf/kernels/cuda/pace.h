// lf/kernels/cuda/pace.h — lf's own CUDA kernel for the Pace Controller's per-step x0 edit
// (lf/guidance/pace_edit.h) in its common configuration: the closed-form SGD root offset, smoothed
// over frames by the masked Gaussian filter, applied rigidly (every joint, the velocities following)
// or to the root alone, then the skeleton term toward each sample's median bone lengths, the edit
// carried into x_t, and the error sums before and after. Four launches per step (two without the
// skeleton term), each spread over frames or bones, where LibTorch's ops take ~200 small kernels.
// A plain C++ interface (no LibTorch types);
// lf/kernels/pace_ops.h wraps it for tensors and decides where it applies.
#pragma once

#include <cuda_runtime_api.h>

#include <cstdint>

namespace lf::kernels::cuda {

constexpr int kPaceFeat = 262;       ///< features per person (InterGen's representation)
constexpr int kPaceJoints = 22;      ///< SMPL-22 joints: positions at [0, 66), velocities at [66, 132)
constexpr int kPaceMaxTaps = 129;    ///< Gaussian taps 2r + 1 the kernel takes (sigma <= 21 frames at r = ceil(3 sigma))
constexpr int kPaceMaxLeaders = 2;

struct PaceEditArgs {
  // Inputs (contiguous): x0, x_t (B, T, 524) fp32; sqrt_abar (1) fp32; points (B, 2, T, 3) fp32
  // metres; mask (B, 2, T, 3) bool (one byte); mean, std (262) fp32.
  const float* x0 = nullptr;
  const float* x_t = nullptr;
  const float* sqrt_abar = nullptr;
  const float* points = nullptr;
  const unsigned char* mask = nullptr;
  const float* mean = nullptr;
  const float* std = nullptr;
  // Outputs: x0_out (B, T, 524); x_t_out (B, T, 524) or null (no carry: x_t unchanged); sums (B, 2, 4):
  // per sample, before / after the edit, Σ squared root error (m²), constrained entries, Σ root
  // distance (m), constrained frames, summed over the leaders.
  float* x0_out = nullptr;
  float* x_t_out = nullptr;
  float* sums = nullptr;
  // Scratch (the caller's, uninitialised): off (B, L, T, 3) the smoothed offsets; lens (B, L, 21, T)
  // and ref (B, L, 21) the bone lengths and their medians (skeleton term only; else may be null).
  float* off = nullptr;
  float* lens = nullptr;
  float* ref = nullptr;
  int batch = 0, frames = 0;
  int leaders[kPaceMaxLeaders] = {0, 0};
  int num_leaders = 0;
  int parents[kPaceJoints] = {};  ///< parents[j] < j for j >= 1 (the skeleton's tree)
  bool rigid = true;           ///< every joint moves with the root offset (else the root channels alone)
  bool edit_velocity = true;   ///< rigid: the velocity channels follow the offset's frame rate
  bool late = false;           ///< the offset is scaled by late_scale
  bool skeleton = true;        ///< the skeleton term runs (bone_weight > 0 at this step)
  float keep_complement = 0;   ///< 1 - (1 - 2 lr)^iters: the closed-form SGD's share of the residual
  float late_scale = 1;
  float bone_weight = 0;
  float peak = 0;              ///< the centre tap: the masked filter's floor of the smoothed weight
  int radius = 0;              ///< taps = 2 radius + 1
  float taps[kPaceMaxTaps] = {};
};

/// The most dynamic shared memory one of the edit's blocks needs for `frames` frames, in bytes.
int64_t pace_edit_shared_bytes(int frames);

/// How many kernels launch_pace_edit launches for these arguments.
int pace_edit_launches(const PaceEditArgs& args);

/// Launches on `stream` (capturable in a CUDA graph); returns the launch's error code.
cudaError_t launch_pace_edit(const PaceEditArgs& args, cudaStream_t stream);

}  // namespace lf::kernels::cuda
