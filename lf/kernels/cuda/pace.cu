// lf/kernels/cuda/pace.cu — see pace.h. One block per sample; threads stride over frames. The
// working state is the output x0 itself (global memory, made visible by __syncthreads); the
// per-frame offsets, the bone lengths and their medians live in shared memory. The arithmetic is
// LibTorch's op by op (separate roundings: __fmul_rn / __fadd_rn where the ops are separate
// kernels there); only the sums' order differs.
#include "lf/kernels/cuda/pace.h"

namespace lf::kernels::cuda {
namespace {

constexpr int kThreads = 256;
constexpr int kWarp = 32;
constexpr int kCoords = 3;
constexpr int kPair = 2 * kPaceFeat;        // 524: a frame of the pair
constexpr int kBones = kPaceJoints - 1;     // 21
constexpr int kPosDim = kPaceJoints * kCoords;  // 66: the velocities start here
constexpr int kSums = 4;
constexpr float kTinyBone = 1e-12f;         // a bone shorter than this has no direction (lf::motion)

__device__ __forceinline__ float denorm(float x, float s, float m) { return __fadd_rn(__fmul_rn(x, s), m); }

/// Block-wide sum of four values; every thread gets the totals. `scratch` holds 4 * warps floats.
__device__ void block_sum4(float v[kSums], float* scratch) {
#pragma unroll
  for (int k = 0; k < kSums; ++k)
#pragma unroll
    for (int o = kWarp / 2; o > 0; o /= 2) v[k] += __shfl_xor_sync(0xffffffffu, v[k], o);
  const int warp = threadIdx.x / kWarp, lane = threadIdx.x % kWarp, warps = blockDim.x / kWarp;
  __syncthreads();  // scratch may still be read by a previous call
  if (lane == 0)
    for (int k = 0; k < kSums; ++k) scratch[k * warps + warp] = v[k];
  __syncthreads();
  for (int k = 0; k < kSums; ++k) {
    float s = 0;
    for (int w = 0; w < warps; ++w) s += scratch[k * warps + w];
    v[k] = s;
  }
}

/// error_sums of pace_edit.cpp over this sample's frames and the leaders, from x (T, 524).
__device__ void error_sums(const PaceEditArgs& a, const float* x, const float* pts, const unsigned char* msk,
                           float* scratch, float* out) {
  const int T = a.frames;
  float v[kSums] = {0, 0, 0, 0};
  for (int l = 0; l < a.num_leaders; ++l) {
    const int p = a.leaders[l];
    for (int t = threadIdx.x; t < T; t += blockDim.x) {
      float se = 0, fm = 0;
      for (int c = 0; c < kCoords; ++c) {
        const float root = denorm(x[t * kPair + p * kPaceFeat + c], a.std[c], a.mean[c]);
        const int i = (p * T + t) * kCoords + c;
        const bool m = msk[i] != 0;
        const float e = m ? __fsub_rn(root, pts[i]) : 0.0f;
        v[0] += e * e;
        v[1] += m ? 1.0f : 0.0f;
        se += e * e;
        fm = m ? 1.0f : fm;
      }
      v[2] += sqrtf(se) * fm;
      v[3] += fm;
    }
  }
  block_sum4(v, scratch);
  if (threadIdx.x == 0)
    for (int k = 0; k < kSums; ++k) out[k] = v[k];
}

__global__ void __launch_bounds__(kThreads) pace_edit_kernel(const PaceEditArgs a) {
  extern __shared__ float smem[];
  const int T = a.frames, b = blockIdx.x;
  float* s_w = smem;                       // (T) frame weights: 1 on constrained frames
  float* s_u = s_w + T;                    // (T, 3) the masked offset times the weight
  float* s_off = s_u + kCoords * T;        // (T, 3) the smoothed offset
  float* s_len = s_off + kCoords * T;      // (21, T) bone lengths
  float* s_ref = s_len + kBones * T;       // (21) their medians
  float* scratch = s_ref + kBones;         // (4 * warps)

  const int64_t sample = static_cast<int64_t>(b) * T * kPair;
  const float* x_in = a.x0 + sample;
  float* x = a.x0_out + sample;
  const float* pts = a.points + static_cast<int64_t>(b) * 2 * T * kCoords;
  const unsigned char* msk = a.mask + static_cast<int64_t>(b) * 2 * T * kCoords;
  for (int i = threadIdx.x; i < T * kPair; i += blockDim.x) x[i] = x_in[i];
  error_sums(a, x_in, pts, msk, scratch, a.sums + b * 2 * kSums);
  __syncthreads();

  for (int l = 0; l < a.num_leaders; ++l) {
    const int p = a.leaders[l];
    float* xl = x + p * kPaceFeat;  // frame t's features at xl + t * 524
    // The closed-form SGD offset and the masked filter's inputs.
    for (int t = threadIdx.x; t < T; t += blockDim.x) {
      float mf[kCoords], w = 0;
      for (int c = 0; c < kCoords; ++c) {
        mf[c] = msk[(p * T + t) * kCoords + c] != 0 ? 1.0f : 0.0f;
        w = fmaxf(w, mf[c]);
      }
      for (int c = 0; c < kCoords; ++c) {
        const float root = denorm(xl[t * kPair + c], a.std[c], a.mean[c]);
        const float tgt = pts[(p * T + t) * kCoords + c];
        const float off_final = __fmul_rn(__fmul_rn(__fsub_rn(tgt, root), mf[c]), a.keep_complement);
        s_u[t * kCoords + c] = __fmul_rn(__fmul_rn(off_final, mf[c]), w);
      }
      s_w[t] = w;
    }
    __syncthreads();
    // off = G(u) / max(G(w), peak), G the replicate-padded Gaussian over frames.
    for (int i = threadIdx.x; i < T * kCoords; i += blockDim.x) {
      const int t = i / kCoords, c = i % kCoords;
      float num = 0, den = 0;
      for (int k = 0; k <= 2 * a.radius; ++k) {
        const int s = min(max(t - a.radius + k, 0), T - 1);
        num += a.taps[k] * s_u[s * kCoords + c];
        den += a.taps[k] * s_w[s];
      }
      float off = __fdiv_rn(num, fmaxf(den, a.peak));
      if (a.late) off = __fmul_rn(off, a.late_scale);
      s_off[i] = off;
    }
    __syncthreads();
    // The offset's delta (over the std), then the bone lengths of the moved body.
    for (int t = threadIdx.x; t < T; t += blockDim.x) {
      float* f = xl + t * kPair;
      const float* o = s_off + t * kCoords;
      if (a.rigid) {
        const int t1 = t < T - 1 ? t : T - 2;  // frame_rate: the last frame repeats the one before
        for (int j = 0; j < kPaceJoints; ++j)
          for (int c = 0; c < kCoords; ++c) {
            const int ch = j * kCoords + c;
            f[ch] = __fadd_rn(f[ch], __fdiv_rn(o[c], a.std[ch]));
            if (a.edit_velocity) {
              const float rate = __fsub_rn(s_off[(t1 + 1) * kCoords + c], s_off[t1 * kCoords + c]);
              f[kPosDim + ch] = __fadd_rn(f[kPosDim + ch], __fdiv_rn(rate, a.std[kPosDim + ch]));
            }
          }
      } else {
        for (int c = 0; c < kCoords; ++c) f[c] = __fadd_rn(f[c], __fdiv_rn(o[c], a.std[c]));
      }
      if (a.skeleton)
        for (int j = 1; j < kPaceJoints; ++j) {
          const int q = a.parents[j];
          float ss = 0;
          for (int c = 0; c < kCoords; ++c) {
            const float d = __fsub_rn(denorm(f[j * kCoords + c], a.std[j * kCoords + c], a.mean[j * kCoords + c]),
                                      denorm(f[q * kCoords + c], a.std[q * kCoords + c], a.mean[q * kCoords + c]));
            ss = __fadd_rn(ss, __fmul_rn(d, d));
          }
          s_len[(j - 1) * T + t] = sqrtf(ss);
        }
    }
    if (!a.skeleton) {
      __syncthreads();
      continue;
    }
    __syncthreads();
    // Each bone's lower median over frames (torch.median): the value with at most m = (T-1)/2 smaller.
    const int m = (T - 1) / 2;
    for (int i = threadIdx.x; i < kBones * T; i += blockDim.x) {
      const float* row = s_len + (i / T) * T;
      const float v = row[i % T];
      int less = 0, leq = 0;
      for (int s = 0; s < T; ++s) {
        less += row[s] < v;
        leq += row[s] <= v;
      }
      if (less <= m && m < leq) s_ref[i / T] = v;  // ties write the same value
    }
    __syncthreads();
    // fix_bone_lengths: each bone's direction at its median length, joint by joint from the root;
    // the positions move bone_weight of the way.
    for (int t = threadIdx.x; t < T; t += blockDim.x) {
      float* f = xl + t * kPair;
      float pos[kPosDim], out[kPosDim];
      for (int ch = 0; ch < kPosDim; ++ch) pos[ch] = denorm(f[ch], a.std[ch], a.mean[ch]);
      for (int c = 0; c < kCoords; ++c) out[c] = pos[c];
      for (int j = 1; j < kPaceJoints; ++j) {
        const int q = a.parents[j];
        float d[kCoords], ss = 0;
        for (int c = 0; c < kCoords; ++c) {
          d[c] = __fsub_rn(pos[j * kCoords + c], pos[q * kCoords + c]);
          ss = __fadd_rn(ss, __fmul_rn(d[c], d[c]));
        }
        const float n = sqrtf(ss);
        for (int c = 0; c < kCoords; ++c) {
          const float unit = n > kTinyBone ? __fdiv_rn(d[c], fmaxf(n, kTinyBone)) : 0.0f;
          out[j * kCoords + c] = __fadd_rn(out[q * kCoords + c], __fmul_rn(unit, s_ref[j - 1]));
        }
      }
      for (int ch = 0; ch < kPosDim; ++ch) {
        const float delta = __fmul_rn(__fsub_rn(out[ch], pos[ch]), a.bone_weight);
        f[ch] = __fadd_rn(f[ch], __fdiv_rn(delta, a.std[ch]));
      }
    }
    __syncthreads();
  }

  error_sums(a, x, pts, msk, scratch, a.sums + b * 2 * kSums + kSums);
  if (a.x_t_out) {
    const float sa = *a.sqrt_abar;
    const float* xt = a.x_t + sample;
    float* xo = a.x_t_out + sample;
    for (int i = threadIdx.x; i < T * kPair; i += blockDim.x) xo[i] = __fadd_rn(xt[i], __fmul_rn(__fsub_rn(x[i], x_in[i]), sa));
  }
}

}  // namespace

int64_t pace_edit_shared_bytes(int frames) {
  const int64_t floats = static_cast<int64_t>(frames) * (1 + 2 * kCoords + kBones) + kBones + kSums * (kThreads / kWarp);
  return floats * static_cast<int64_t>(sizeof(float));
}

cudaError_t launch_pace_edit(const PaceEditArgs& a, cudaStream_t stream) {
  if (a.batch == 0) return cudaSuccess;
  if (a.frames < 2 || a.num_leaders < 1 || a.num_leaders > kPaceMaxLeaders || a.radius < 0 ||
      2 * a.radius + 1 > kPaceMaxTaps)
    return cudaErrorInvalidValue;
  const int64_t bytes = pace_edit_shared_bytes(a.frames);
  pace_edit_kernel<<<static_cast<unsigned int>(a.batch), kThreads, static_cast<size_t>(bytes), stream>>>(a);
  return cudaGetLastError();
}

}  // namespace lf::kernels::cuda
