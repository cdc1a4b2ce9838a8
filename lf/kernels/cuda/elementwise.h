// lf/kernels/cuda/elementwise.h — lf's own CUDA kernels for two memory-bound passes of the
// denoiser in inference fast mode, with a plain C++ interface (no LibTorch types; wrapped by
// lf/kernels/fused_ops.h):
//   zero-slot scale   out[b, t, h, :] = bf16(o[b, h, t, :] * sigmoid(lse[b, h, t])): the attention's
//                     all-zero key/value slot applied after a flash-attention call over the real keys
//   residual add      out = h + float(branch)   (h, out fp32; branch bf16)
// 16-byte loads and stores; pointers must be 16-byte aligned and the strides multiples of 8 elements.
#pragma once

#include <cuda_runtime_api.h>

#include <cstdint>

namespace lf::kernels::cuda {

struct ZeroSlotArgs {
  const void* o = nullptr;  ///< bf16 (B, H, T, hd) with element strides o_b, o_h, o_t (hd contiguous)
  int64_t o_b = 0, o_h = 0, o_t = 0;
  const float* lse = nullptr;  ///< (B, H, T) log-sum-exp of each query's scaled scores, strides l_b, l_h, l_t
  int64_t l_b = 0, l_h = 0, l_t = 0;
  void* out = nullptr;  ///< bf16 (B, T, H, hd) contiguous: the heads merged for the output projection
  int batch = 0, heads = 0, frames = 0, head_dim = 0;
};
cudaError_t launch_zero_slot_scale(const ZeroSlotArgs& args, cudaStream_t stream);

/// out = h + branch over n elements (n a multiple of 8); out may be h.
cudaError_t launch_residual_add(const float* h, const void* branch_bf16, float* out, int64_t n, cudaStream_t stream);

}  // namespace lf::kernels::cuda
