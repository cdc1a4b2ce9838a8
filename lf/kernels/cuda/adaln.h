// lf/kernels/cuda/adaln.h — lf's own CUDA kernel for the denoiser's AdaLN in inference fast
// mode: the residual add, the LayerNorm (no affine) and one or two modulations in one pass over the
// state, stored in bf16. A plain C++ interface (no LibTorch types), so nvcc never parses LibTorch's
// headers; lf/kernels/fused_ops.h wraps it for tensors and decides where it applies.
#pragma once

#include <cuda_runtime_api.h>

#include <cstdint>

namespace lf::kernels::cuda {

/// One launch over `rows` = persons * batch * frames rows of `dim` floats (row r: person
/// r / (batch * frames), sample (r / frames) % batch). For each row:
///   h    = x + residual                        (residual bf16, optional; h stored to h_out, fp32)
///   n    = (h - mean(h)) / sqrt(var(h) + eps)  (biased variance, as torch.layer_norm)
///   out1 = bf16(shift1[sample] + n * (1 + scale1[sample]))  at the same row
///   out2 = bf16(shift2[sample] + n * (1 + scale2[sample]))  at the other person's row (2 persons)
/// scale/shift: fp32 rows of `dim` values, sample s's at s * mod_stride (the AdaLN linear's (B, 2D)
/// output read in place: scale = columns [0, D), shift = [D, 2D)); out2 is optional.
/// Pointers to x, residual, h_out, out1, out2 must be 16-byte aligned (contiguous LibTorch tensors are).
struct AdaLNArgs {
  const float* x = nullptr;
  const void* residual = nullptr;  ///< bf16, same layout as x, or null
  float* h_out = nullptr;          ///< fp32, with residual only
  int64_t rows = 0;
  int dim = 0;
  int frames = 0;
  int batch = 0;
  float eps = 0;
  int64_t mod_stride = 0;          ///< elements between two samples' scale (and shift) rows
  const float* scale1 = nullptr;
  const float* shift1 = nullptr;
  void* out1 = nullptr;            ///< bf16
  const float* scale2 = nullptr;
  const float* shift2 = nullptr;
  void* out2 = nullptr;            ///< bf16, persons swapped, or null
};

/// Whether the kernel is compiled for this width (128, 256, 512, 1024 or 2048).
bool adaln_dim_supported(int dim);

/// Launches on `stream` (capturable in a CUDA graph); returns the launch's error code.
cudaError_t launch_adaln(const AdaLNArgs& args, cudaStream_t stream);

}  // namespace lf::kernels::cuda
