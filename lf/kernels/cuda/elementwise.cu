// lf/kernels/cuda/elementwise.cu — see elementwise.h. One thread per 8 elements.
#include "lf/kernels/cuda/elementwise.h"

#include <cuda_bf16.h>

namespace lf::kernels::cuda {
namespace {

constexpr int kThreads = 256;
constexpr int kVec = 8;  // bf16 per 16-byte access

__device__ __forceinline__ void unpack8(const uint4& u, float f[kVec]) {
  const __nv_bfloat162* p = reinterpret_cast<const __nv_bfloat162*>(&u);
#pragma unroll
  for (int i = 0; i < kVec / 2; ++i) {
    const float2 v = __bfloat1622float2(p[i]);
    f[2 * i] = v.x;
    f[2 * i + 1] = v.y;
  }
}

__device__ __forceinline__ uint4 pack8(const float f[kVec]) {
  uint4 u;
  __nv_bfloat162* p = reinterpret_cast<__nv_bfloat162*>(&u);
#pragma unroll
  for (int i = 0; i < kVec / 2; ++i) p[i] = __floats2bfloat162_rn(f[2 * i], f[2 * i + 1]);
  return u;
}

__global__ void __launch_bounds__(kThreads) zero_slot_kernel(const ZeroSlotArgs a, int64_t vectors) {
  const int64_t i = static_cast<int64_t>(blockIdx.x) * kThreads + threadIdx.x;
  if (i >= vectors) return;
  const int per_row = a.head_dim / kVec;
  int64_t r = i / per_row;
  const int v = static_cast<int>(i % per_row);
  const int64_t h = r % a.heads;
  r /= a.heads;
  const int64_t t = r % a.frames, b = r / a.frames;  // i runs over the output's (B, T, H, hd) order
  const auto* src = static_cast<const __nv_bfloat16*>(a.o) + b * a.o_b + h * a.o_h + t * a.o_t + v * kVec;
  const float keep = 1.0f / (1.0f + expf(-a.lse[b * a.l_b + h * a.l_h + t * a.l_t]));
  float f[kVec];
  unpack8(*reinterpret_cast<const uint4*>(src), f);
#pragma unroll
  for (int k = 0; k < kVec; ++k) f[k] *= keep;
  reinterpret_cast<uint4*>(a.out)[i] = pack8(f);
}

__global__ void __launch_bounds__(kThreads) residual_add_kernel(const float* h, const uint4* branch, float* out,
                                                               int64_t vectors) {
  const int64_t i = static_cast<int64_t>(blockIdx.x) * kThreads + threadIdx.x;
  if (i >= vectors) return;
  float f[kVec];
  unpack8(branch[i], f);
  const float4* hv = reinterpret_cast<const float4*>(h) + 2 * i;
  const float4 a = hv[0], b = hv[1];
  float4* o = reinterpret_cast<float4*>(out) + 2 * i;
  o[0] = make_float4(a.x + f[0], a.y + f[1], a.z + f[2], a.w + f[3]);
  o[1] = make_float4(b.x + f[4], b.y + f[5], b.z + f[6], b.w + f[7]);
}

unsigned int blocks_for(int64_t vectors) { return static_cast<unsigned int>((vectors + kThreads - 1) / kThreads); }

}  // namespace

cudaError_t launch_zero_slot_scale(const ZeroSlotArgs& a, cudaStream_t stream) {
  if (a.head_dim % kVec != 0) return cudaErrorInvalidValue;
  const int64_t vectors = static_cast<int64_t>(a.batch) * a.frames * a.heads * (a.head_dim / kVec);
  if (vectors == 0) return cudaSuccess;
  zero_slot_kernel<<<blocks_for(vectors), kThreads, 0, stream>>>(a, vectors);
  return cudaGetLastError();
}

cudaError_t launch_residual_add(const float* h, const void* branch_bf16, float* out, int64_t n, cudaStream_t stream) {
  if (n % kVec != 0) return cudaErrorInvalidValue;
  const int64_t vectors = n / kVec;
  if (vectors == 0) return cudaSuccess;
  residual_add_kernel<<<blocks_for(vectors), kThreads, 0, stream>>>(h, static_cast<const uint4*>(branch_bf16), out,
                                                                    vectors);
  return cudaGetLastError();
}

}  // namespace lf::kernels::cuda
