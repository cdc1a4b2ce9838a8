// lf/kernels/fused_ops.h — lf's own CUDA kernels (lf/kernels/cuda) for the denoiser in inference
// fast mode, on tensors, and where they apply. Built only with a CUDA libtorch and nvcc
// (LF_HAVE_LF_KERNELS; the configure line "-- lf: lf's CUDA kernels"). Elsewhere fused_adaln
// reports "not applicable", and zero_slot_scale / residual_add compute the same values with
// LibTorch's ops.
//
//   fused_adaln      h = x + residual; LayerNorm(h) (no affine); one or two AdaLN modulations of
//                    it stored in bf16 (lf::model's blocks: the self-attention's AdaLN and the
//                    cross-attention's xf_norm, persons swapped, from one read of the block input;
//                    then each later AdaLN fused with the residual add before it)
//   zero_slot_scale  the attention's all-zero key/value slot applied after one flash call
//   residual_add     fp32 state + bf16 branch, one pass
#pragma once

#include <torch/torch.h>

namespace lf::kernels {

/// Whether this build has lf's CUDA kernels.
bool lf_kernels_built();

/// A modulation: scale and shift (AdaLN's x * (1 + scale) + shift), each (B, D) fp32 with unit
/// column stride and the same row stride (e.g. the two halves of the AdaLN linear's (B, 2D)
/// output); out (k*B, T, D) bf16.
struct Modulation {
  torch::Tensor scale, shift, out;
};

/// Whether fused_adaln takes x (k*B, T, D) fp32 here: a build with the kernels, x contiguous on
/// CUDA, no autograd, D one of the compiled widths (128 ... 2048), and (swapped second output) k = 2.
bool fused_adaln_applies(const torch::Tensor& x, bool swapped_second);

/// first.out = AdaLN_1(h) and, if `second` has an output, second.out = AdaLN_2(h) with the persons
/// swapped, where h = x, or x + residual (bf16, (k*B, T, D)) stored to h_out (fp32) when residual is
/// defined. Throws lf::Error where it does not apply (ask fused_adaln_applies first).
void fused_adaln(const torch::Tensor& x, const torch::Tensor& residual, const torch::Tensor& h_out,
                 const Modulation& first, const Modulation& second, double eps);

/// o (B, H, T, hd) bf16/fp16 attention over the real keys, lse (B, H, T) or (B, H, T, 1) fp32 its
/// log-sum-exp -> (B, T, H * hd) = o * sigmoid(lse), heads merged: the softmax with one more key of
/// score 0 and value 0. lf's kernel where it applies, else LibTorch's multiply (same values).
torch::Tensor zero_slot_scale(const torch::Tensor& o, const torch::Tensor& lse);

/// m(x) through ATen's linear where m's weights are bf16 (inference fast mode): a 3-D input then
/// takes cuBLASLt's bias epilogue, where the C++ frontend's Linear runs a matmul and then a separate
/// bias add over the whole output. fp32 layers (exact mode, training) run m(x) unchanged.
torch::Tensor fast_linear(const torch::nn::Linear& m, const torch::Tensor& x);

/// GELU(m(x)) as one product with a bias + GELU epilogue (at::_addmm_activation): on CUDA
/// cuBLASLt's epilogue, GELU's tanh form, within 4.7e-4 of the exact erf form everywhere (mean
/// 1e-4), 25 times under bf16's rounding of the stored activations; where cuBLASLt does not take it
/// ATen applies the exact GELU after the product. x (..., in) contiguous -> (..., out). Fast mode only.
torch::Tensor linear_gelu_tanh(const torch::nn::Linear& m, const torch::Tensor& x);

/// How many times lf's AdaLN kernel was launched in this process (tests: that a path ran).
int64_t fused_adaln_launches();

/// h (fp32) + branch (bf16, same shape) -> fp32, in one pass where lf's kernel applies.
torch::Tensor residual_add(const torch::Tensor& h, const torch::Tensor& branch);

}  // namespace lf::kernels
