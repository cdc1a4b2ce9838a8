// lf/kernels/cuda/adaln.cu — see adaln.h. One warp per row: each lane holds
// dim / 32 floats in registers (16-byte loads, coalesced across the warp), the mean and the
// variance come from two warp reductions over the registers (two-pass, as accurate as LibTorch's
// Welford), and each output is written once in bf16 (8-byte stores).
#include "lf/kernels/cuda/adaln.h"

#include <cuda_bf16.h>

namespace lf::kernels::cuda {
namespace {

constexpr int kWarp = 32;
constexpr int kRowsPerBlock = 8;                 // 8 warps = 256 threads
constexpr int kFloatsPerVector = 4;              // one float4 per load
constexpr int kDimPerVector = kWarp * kFloatsPerVector;  // 128: one vector per lane covers this much

__device__ __forceinline__ float warp_sum(float v) {
#pragma unroll
  for (int o = kWarp / 2; o > 0; o /= 2) v += __shfl_xor_sync(0xffffffffu, v, o);
  return v;
}

__device__ __forceinline__ uint2 pack_bf16(float a, float b, float c, float d) {
  __nv_bfloat162 lo = __floats2bfloat162_rn(a, b), hi = __floats2bfloat162_rn(c, d);
  uint2 u;
  u.x = *reinterpret_cast<unsigned int*>(&lo);
  u.y = *reinterpret_cast<unsigned int*>(&hi);
  return u;
}

__device__ __forceinline__ float4 unpack_bf16(uint2 u) {
  __nv_bfloat162 lo = *reinterpret_cast<__nv_bfloat162*>(&u.x), hi = *reinterpret_cast<__nv_bfloat162*>(&u.y);
  const float2 a = __bfloat1622float2(lo), b = __bfloat1622float2(hi);
  return make_float4(a.x, a.y, b.x, b.y);
}

template <int V>  // vectors per lane: dim = V * 128
__global__ void __launch_bounds__(kWarp * kRowsPerBlock) adaln_kernel(const AdaLNArgs a) {
  constexpr int D = V * kDimPerVector;
  const int lane = threadIdx.x % kWarp;
  const int64_t row = static_cast<int64_t>(blockIdx.x) * kRowsPerBlock + threadIdx.x / kWarp;
  if (row >= a.rows) return;

  float4 v[V];
  const float4* xr = reinterpret_cast<const float4*>(a.x + row * D);
#pragma unroll
  for (int i = 0; i < V; ++i) v[i] = xr[i * kWarp + lane];
  if (a.residual) {
    const uint2* rr = reinterpret_cast<const uint2*>(static_cast<const __nv_bfloat16*>(a.residual) + row * D);
    float4* hr = reinterpret_cast<float4*>(a.h_out + row * D);
#pragma unroll
    for (int i = 0; i < V; ++i) {
      const float4 r = unpack_bf16(rr[i * kWarp + lane]);
      v[i].x += r.x; v[i].y += r.y; v[i].z += r.z; v[i].w += r.w;
      hr[i * kWarp + lane] = v[i];
    }
  }

  float s = 0;
#pragma unroll
  for (int i = 0; i < V; ++i) s += (v[i].x + v[i].y) + (v[i].z + v[i].w);
  const float mean = warp_sum(s) / D;
  float q = 0;
#pragma unroll
  for (int i = 0; i < V; ++i) {
    const float dx = v[i].x - mean, dy = v[i].y - mean, dz = v[i].z - mean, dw = v[i].w - mean;
    q += (dx * dx + dy * dy) + (dz * dz + dw * dw);
  }
  const float rstd = rsqrtf(warp_sum(q) / D + a.eps);
#pragma unroll
  for (int i = 0; i < V; ++i) {
    v[i].x = (v[i].x - mean) * rstd; v[i].y = (v[i].y - mean) * rstd;
    v[i].z = (v[i].z - mean) * rstd; v[i].w = (v[i].w - mean) * rstd;
  }

  const int64_t per_person = static_cast<int64_t>(a.batch) * a.frames;
  const int64_t sample = (row / a.frames) % a.batch;
  auto modulate = [&](const float* scale, const float* shift, void* out, int64_t out_row) {
    const float4* sc = reinterpret_cast<const float4*>(scale + sample * a.mod_stride);
    const float4* sh = reinterpret_cast<const float4*>(shift + sample * a.mod_stride);
    uint2* o = reinterpret_cast<uint2*>(static_cast<__nv_bfloat16*>(out) + out_row * D);
#pragma unroll
    for (int i = 0; i < V; ++i) {
      float4 c = sc[i * kWarp + lane];
      const float4 b = sh[i * kWarp + lane];
      c.x += 1.0f, c.y += 1.0f, c.z += 1.0f, c.w += 1.0f;  // 1 + scale in fp32, as AdaLN's (1 + scale)
      o[i * kWarp + lane] = pack_bf16(fmaf(v[i].x, c.x, b.x), fmaf(v[i].y, c.y, b.y), fmaf(v[i].z, c.z, b.z),
                                      fmaf(v[i].w, c.w, b.w));
    }
  };
  modulate(a.scale1, a.shift1, a.out1, row);
  if (a.out2) {
    const int64_t person = row / per_person;
    modulate(a.scale2, a.shift2, a.out2, person == 0 ? row + per_person : row - per_person);
  }
}

template <int V>
cudaError_t launch(const AdaLNArgs& a, cudaStream_t stream) {
  const int64_t blocks = (a.rows + kRowsPerBlock - 1) / kRowsPerBlock;
  adaln_kernel<V><<<static_cast<unsigned int>(blocks), kWarp * kRowsPerBlock, 0, stream>>>(a);
  return cudaGetLastError();
}

}  // namespace

bool adaln_dim_supported(int dim) {
  return dim == 128 || dim == 256 || dim == 512 || dim == 1024 || dim == 2048;
}

cudaError_t launch_adaln(const AdaLNArgs& a, cudaStream_t stream) {
  if (a.rows == 0) return cudaSuccess;
  switch (a.dim) {
    case 128: return launch<1>(a, stream);
    case 256: return launch<2>(a, stream);
    case 512: return launch<4>(a, stream);
    case 1024: return launch<8>(a, stream);
    case 2048: return launch<16>(a, stream);
    default: return cudaErrorInvalidValue;
  }
}

}  // namespace lf::kernels::cuda
