// lf/kernels/cuda/adapter.cu — see adapter.h. The gradient kernel runs one block per frame: the
// offsets of the frame and its two neighbours (the velocity term's differences) from the filter,
// then every term's contribution per thread, summed in a fixed order (deterministic). The step
// kernel runs one thread per entry. Formulas as lf::guidance's LibTorch ops (the sums' order and
// the roundings of fused multiply-adds differ).
#include "lf/kernels/cuda/adapter.h"

#include <cmath>

namespace lf::kernels::cuda {
namespace {

constexpr int kGradThreads = 256;
constexpr int kStepThreads = 256;
constexpr int kWarp = 32;
constexpr int kCoords = 3;
constexpr int kFrameDim = kKsaJoints * kCoords;  // 66
constexpr int kPairs = kKsaBones * kKsaBones;     // 441

struct V3 {
  float x, y, z;
};
__device__ __forceinline__ V3 load(const float* p) { return {p[0], p[1], p[2]}; }
__device__ __forceinline__ V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
__device__ __forceinline__ V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
__device__ __forceinline__ V3 operator*(float s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
__device__ __forceinline__ float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
__device__ __forceinline__ float clamp01(float v) { return fminf(fmaxf(v, 0.0f), 1.0f); }

/// The replicate-padded Gaussian of x (B, T, 3) at frame t, coordinate c (the identity without taps).
__device__ float filtered(const AdapterLoopArgs& a, const float* x, int b, int t, int c) {
  const int T = a.frames_n;
  const float* row = x + static_cast<int64_t>(b) * T * kCoords;
  if (a.radius < 0) return row[t * kCoords + c];
  float s = 0;
  for (int k = 0; k <= 2 * a.radius; ++k) s += a.taps[k] * row[min(max(t - a.radius + k, 0), T - 1) * kCoords + c];
  return s;
}

/// 2 w max(0, r - |v|) v / |v| (|v| the safe norm): the hinge's gradient in the offset.
__device__ __forceinline__ V3 hinge(V3 v, float r, float w, float norm_eps) {
  const float d = sqrtf(dot(v, v) + norm_eps);
  return (fmaxf(r - d, 0.0f) * (2.0f / d) * w) * v;
}

/// Grid (T, B): grad (B, T, 3) at o = G(push + var·hc). Shared: the frame and its neighbours.
__global__ void __launch_bounds__(kGradThreads) grad_kernel(const AdapterLoopArgs a) {
  const int t = blockIdx.x, b = blockIdx.y, T = a.frames_n;
  __shared__ float s_u[3][kCoords];        // o at frames t - 1, t, t + 1 (clamped)
  __shared__ float s_ja[3][kFrameDim], s_jb[3][kFrameDim];
  __shared__ float s_part[kCoords][kGradThreads / kWarp];
  const int64_t frame0 = static_cast<int64_t>(b) * T;
  // push + var·hc, filtered: each of the 9 values a sum over the taps.
  if (threadIdx.x < 9) {
    const int n = threadIdx.x / kCoords, c = threadIdx.x % kCoords;
    const int tn = min(max(t - 1 + n, 0), T - 1);
    float s = 0;
    if (a.radius < 0) {
      const int64_t i = (frame0 + tn) * kCoords + c;
      s = a.push[i] + a.var[i] * a.hc[i];
    } else {
      for (int k = 0; k <= 2 * a.radius; ++k) {
        const int64_t i = (frame0 + min(max(tn - a.radius + k, 0), T - 1)) * kCoords + c;
        s += a.taps[k] * (a.push[i] + a.var[i] * a.hc[i]);
      }
    }
    s_u[n][c] = s;
  }
  for (int i = threadIdx.x; i < 3 * kFrameDim; i += blockDim.x) {
    const int n = i / kFrameDim, e = i % kFrameDim;
    const int64_t f = frame0 + min(max(t - 1 + n, 0), T - 1);
    s_ja[n][e] = a.ja[f * kFrameDim + e];
    s_jb[n][e] = a.jb[f * kFrameDim + e];
  }
  __syncthreads();
  const float w = a.frames[frame0 + t];
  const V3 o{s_u[1][0], s_u[1][1], s_u[1][2]};
  V3 g{0, 0, 0};
  if (w != 0.0f) {
    // The joint hinge: v = ja - (jb + o).
    for (int j = threadIdx.x; j < kKsaJoints; j += blockDim.x)
      g = g + hinge(load(&s_ja[1][j * kCoords]) - load(&s_jb[1][j * kCoords]) - o, a.delta, w, a.norm_eps);
    // The capsule hinge: v = the closest point on a's bone - the closest point on b's moved bone.
    for (int pr = threadIdx.x; pr < kPairs; pr += blockDim.x) {
      const int i = pr / kKsaBones, k = pr % kKsaBones;
      const V3 a0 = load(&s_ja[1][a.parent[i] * kCoords]), b0 = load(&s_jb[1][a.parent[k] * kCoords]);
      const V3 da = load(&s_ja[1][a.child[i] * kCoords]) - a0, db = load(&s_jb[1][a.child[k] * kCoords]) - b0;
      const V3 rel0 = a0 - b0;
      const float c = dot(da, rel0) - dot(da, o), f = dot(db, rel0) - dot(db, o);
      const float aa = dot(da, da), ee = dot(db, db), bb = dot(da, db);
      const bool a_deg = aa <= a.degenerate_len2, e_deg = ee <= a.degenerate_len2;
      const float a_safe = fmaxf(aa, a.degenerate_len2), e_safe = fmaxf(ee, a.degenerate_len2);
      const float denom = aa * ee - bb * bb;
      const bool parallel = denom <= a.parallel_rel * aa * ee;
      const float denom_safe = fmaxf(denom, a.degenerate_len2 * a.degenerate_len2);
      // SegmentPairs::closest (lf/motion/capsule.cpp).
      const float s_gen = parallel ? 0.0f : clamp01((bb * f - c * ee) / denom_safe);
      const float t_gen = (bb * s_gen + f) / e_safe;
      const float s_t0 = clamp01(-c / a_safe), s_t1 = clamp01((bb - c) / a_safe);
      float s = t_gen < 0 ? s_t0 : (t_gen > 1 ? s_t1 : s_gen);
      float tt = clamp01(t_gen);
      if (a_deg) {
        s = 0;
        tt = clamp01(f / e_safe);
      }
      if (e_deg) {
        s = a_deg ? 0.0f : s_t0;
        tt = 0;
      }
      const V3 v = rel0 - o + s * da - tt * db;
      g = g + hinge(v, a.radius_sum[pr] + a.capsule_margin, w, a.norm_eps);
    }
  }
  // The velocity-cosine hinge of the frame pairs (t-1, t) (+) and (t, t+1) (-).
  if (a.lambda_velocity != 0.0f && T >= 2)
    for (int i = threadIdx.x; i < 2 * kKsaJoints; i += blockDim.x) {
      const int side = i / kKsaJoints, j = i % kKsaJoints;  // side 0: pair (t-1, t); 1: (t, t+1)
      const int lo = t - 1 + side;
      if (lo < 0 || lo + 1 > T - 1) continue;
      const float wv = a.lambda_velocity * a.frames[frame0 + lo + 1] * a.frames[frame0 + lo];
      if (wv == 0.0f) continue;
      const V3 va = load(&s_ja[side + 1][j * kCoords]) - load(&s_ja[side][j * kCoords]);
      const V3 du{s_u[side + 1][0] - s_u[side][0], s_u[side + 1][1] - s_u[side][1], s_u[side + 1][2] - s_u[side][2]};
      const V3 vb = (load(&s_jb[side + 1][j * kCoords]) - load(&s_jb[side][j * kCoords])) + du;
      const float na = sqrtf(dot(va, va) + a.norm_eps), nb = sqrtf(dot(vb, vb) + a.norm_eps);
      const float den = na * nb + a.velocity_eps;
      const float vv = dot(va, vb);
      V3 dcos = V3{va.x / den, va.y / den, va.z / den} - (vv * na / (nb * den * den)) * vb;
      if (a.velocity_margin > -1.0f && !(vv / den > a.velocity_margin)) dcos = {0, 0, 0};
      const V3 gv = wv * dcos;
      g = side == 0 ? g + gv : g - gv;
    }
  // The block's sum, in a fixed order.
  float v[kCoords] = {g.x, g.y, g.z};
#pragma unroll
  for (int c = 0; c < kCoords; ++c)
#pragma unroll
    for (int off = kWarp / 2; off > 0; off /= 2) v[c] += __shfl_xor_sync(0xffffffffu, v[c], off);
  const int warp = threadIdx.x / kWarp, lane = threadIdx.x % kWarp;
  if (lane == 0)
    for (int c = 0; c < kCoords; ++c) s_part[c][warp] = v[c];
  __syncthreads();
  if (threadIdx.x < kCoords) {
    float s = 0;
    for (int k = 0; k < static_cast<int>(blockDim.x) / kWarp; ++k) s += s_part[threadIdx.x][k];
    a.grad[(frame0 + t) * kCoords + threadIdx.x] = s;
  }
}

/// One thread per entry (b, t, c): the variable's gradient G(grad)·hc and LibTorch's Adam step
/// (torch::optim::Adam, no weight decay, no amsgrad).
__global__ void __launch_bounds__(kStepThreads) step_kernel(const AdapterLoopArgs a, float step_size, float sqrt_bc2) {
  const int64_t n = static_cast<int64_t>(a.batch) * a.frames_n * kCoords;
  const int64_t i = static_cast<int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const int c = static_cast<int>(i % kCoords);
  const int64_t bt = i / kCoords;
  const int t = static_cast<int>(bt % a.frames_n), b = static_cast<int>(bt / a.frames_n);
  const float gr = filtered(a, a.grad, b, t, c) * a.hc[i];
  // LibTorch's scalars: each double cast to float where the op reads it.
  const float m = a.exp_avg[i] * static_cast<float>(a.beta1) + static_cast<float>(1.0 - a.beta1) * gr;
  const float v = a.exp_avg_sq[i] * static_cast<float>(a.beta2) + static_cast<float>(1.0 - a.beta2) * gr * gr;
  a.exp_avg[i] = m;
  a.exp_avg_sq[i] = v;
  const float denom = sqrtf(v) * (1.0f / sqrt_bc2) + static_cast<float>(a.adam_eps);
  a.var[i] = a.var[i] - step_size * (m / denom);
}

}  // namespace

cudaError_t launch_adapter_iteration(const AdapterLoopArgs& a, int step, double lr, cudaStream_t stream) {
  if (a.batch == 0 || a.frames_n == 0) return cudaSuccess;
  if (step < 1 || a.radius > (kKsaMaxTaps - 1) / 2 || a.batch > 65535) return cudaErrorInvalidValue;
  grad_kernel<<<dim3(static_cast<unsigned int>(a.frames_n), static_cast<unsigned int>(a.batch)), kGradThreads, 0, stream>>>(a);
  const double bc1 = 1.0 - std::pow(a.beta1, step);  // Adam's bias corrections
  const double bc2 = 1.0 - std::pow(a.beta2, step);
  const int64_t n = static_cast<int64_t>(a.batch) * a.frames_n * kCoords;
  const auto blocks = static_cast<unsigned int>((n + kStepThreads - 1) / kStepThreads);
  step_kernel<<<blocks, kStepThreads, 0, stream>>>(a, static_cast<float>(lr / bc1), static_cast<float>(std::sqrt(bc2)));
  return cudaGetLastError();
}

}  // namespace lf::kernels::cuda
