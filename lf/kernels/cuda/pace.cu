// lf/kernels/cuda/pace.cu — see pace.h. The edit is spread over the card in up to four launches:
//   offsets   one block per sample: the closed-form SGD offset, the masked Gaussian filter over
//             frames, and the error sums before and after (the skeleton term never moves the root);
//   bones     one block per frame (skeleton term only): the bone lengths of the moved body;
//   medians   one block per bone (skeleton term only): each bone's lower median over frames;
//   apply     one block per frame: the offset, the skeleton term, x0 and the carried x_t written.
// The arithmetic is LibTorch's op by op (separate roundings: __fmul_rn / __fadd_rn where the ops
// are separate kernels there); only the sums' order differs.
#include "lf/kernels/cuda/pace.h"

namespace lf::kernels::cuda {
namespace {

constexpr int kOffsetThreads = 256;         // per sample: threads stride over frames
constexpr int kFrameThreads = 128;          // per frame: threads stride over the pair's 524 channels
constexpr int kMedianThreads = 256;         // per bone: threads stride over frames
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

/// Adds one frame's error terms of a root (3) against its target into v (error_sums of pace_edit.cpp).
__device__ void add_error(const float root[kCoords], const float* pts, const unsigned char* msk, float v[kSums]) {
  float se = 0, fm = 0;
  for (int c = 0; c < kCoords; ++c) {
    const bool m = msk[c] != 0;
    const float e = m ? __fsub_rn(root[c], pts[c]) : 0.0f;
    v[0] += e * e;
    v[1] += m ? 1.0f : 0.0f;
    se += e * e;
    fm = m ? 1.0f : fm;
  }
  v[2] += sqrtf(se) * fm;
  v[3] += fm;
}

/// Grid (B): off (B, L, T, 3) and the sums (B, 2, 4). Shared: w (T), u (T, 3), off (T, 3), scratch.
__global__ void __launch_bounds__(kOffsetThreads) offsets_kernel(const PaceEditArgs a) {
  extern __shared__ float smem[];
  const int T = a.frames, b = blockIdx.x;
  float* s_w = smem;
  float* s_u = s_w + T;
  float* s_off = s_u + kCoords * T;
  float* scratch = s_off + kCoords * T;
  const float* x = a.x0 + static_cast<int64_t>(b) * T * kPair;
  const float* pts = a.points + static_cast<int64_t>(b) * 2 * T * kCoords;
  const unsigned char* msk = a.mask + static_cast<int64_t>(b) * 2 * T * kCoords;
  float before[kSums] = {0, 0, 0, 0}, after[kSums] = {0, 0, 0, 0};
  for (int l = 0; l < a.num_leaders; ++l) {
    const int p = a.leaders[l];
    __syncthreads();  // the previous leader's shared arrays are read
    for (int t = threadIdx.x; t < T; t += blockDim.x) {
      const int i = (p * T + t) * kCoords;
      float mf[kCoords], w = 0, root[kCoords];
      for (int c = 0; c < kCoords; ++c) {
        mf[c] = msk[i + c] != 0 ? 1.0f : 0.0f;
        w = fmaxf(w, mf[c]);
        root[c] = denorm(x[t * kPair + p * kPaceFeat + c], a.std[c], a.mean[c]);
      }
      add_error(root, pts + i, msk + i, before);
      for (int c = 0; c < kCoords; ++c) {
        const float off_final = __fmul_rn(__fmul_rn(__fsub_rn(pts[i + c], root[c]), mf[c]), a.keep_complement);
        s_u[t * kCoords + c] = __fmul_rn(__fmul_rn(off_final, mf[c]), w);
      }
      s_w[t] = w;
    }
    __syncthreads();
    // off = G(u) / max(G(w), peak), G the replicate-padded Gaussian over frames.
    float* off_g = a.off + (static_cast<int64_t>(b) * a.num_leaders + l) * T * kCoords;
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
      off_g[i] = off;
    }
    __syncthreads();
    // After the edit: the root moved by the offset (the skeleton term rebuilds the tree from the root).
    for (int t = threadIdx.x; t < T; t += blockDim.x) {
      const int i = (p * T + t) * kCoords;
      float root[kCoords];
      for (int c = 0; c < kCoords; ++c) {
        const float moved = __fadd_rn(x[t * kPair + p * kPaceFeat + c], __fdiv_rn(s_off[t * kCoords + c], a.std[c]));
        root[c] = denorm(moved, a.std[c], a.mean[c]);
      }
      add_error(root, pts + i, msk + i, after);
    }
  }
  block_sum4(before, scratch);
  block_sum4(after, scratch);
  if (threadIdx.x == 0)
    for (int k = 0; k < kSums; ++k) {
      a.sums[b * 2 * kSums + k] = before[k];
      a.sums[b * 2 * kSums + kSums + k] = after[k];
    }
}

/// Frame t of sample b moved by the offsets: its 524 channels into s_x.
__device__ void moved_frame(const PaceEditArgs& a, int b, int t, float* s_x) {
  const int T = a.frames;
  const float* x = a.x0 + (static_cast<int64_t>(b) * T + t) * kPair;
  const int t1 = t < T - 1 ? t : T - 2;  // frame_rate: the last frame repeats the one before
  for (int ch = threadIdx.x; ch < kPair; ch += blockDim.x) {
    float v = x[ch];
    const int p = ch / kPaceFeat, c = ch % kPaceFeat;
    const int l = a.num_leaders > 0 && a.leaders[0] == p ? 0 : (a.num_leaders > 1 && a.leaders[1] == p ? 1 : -1);
    if (l >= 0) {
      const float* off = a.off + (static_cast<int64_t>(b) * a.num_leaders + l) * T * kCoords;
      if (a.rigid && c < kPosDim) {
        v = __fadd_rn(v, __fdiv_rn(off[t * kCoords + c % kCoords], a.std[c]));
      } else if (a.rigid && a.edit_velocity && c < 2 * kPosDim) {
        const int cc = (c - kPosDim) % kCoords;
        const float rate = __fsub_rn(off[(t1 + 1) * kCoords + cc], off[t1 * kCoords + cc]);
        v = __fadd_rn(v, __fdiv_rn(rate, a.std[c]));
      } else if (!a.rigid && c < kCoords) {
        v = __fadd_rn(v, __fdiv_rn(off[t * kCoords + c], a.std[c]));
      }
    }
    s_x[ch] = v;
  }
}

/// Person p's denormalised joint positions (66) of a moved frame into s_pos.
__device__ void frame_positions(const PaceEditArgs& a, const float* s_x, int p, float* s_pos) {
  for (int ch = threadIdx.x; ch < kPosDim; ch += blockDim.x)
    s_pos[ch] = denorm(s_x[p * kPaceFeat + ch], a.std[ch], a.mean[ch]);
}

/// Grid (T, B), skeleton term only: lens (B, L, 21, T), the bone lengths of the moved body.
__global__ void __launch_bounds__(kFrameThreads) bones_kernel(const PaceEditArgs a) {
  __shared__ float s_x[kPair];
  __shared__ float s_pos[kPosDim];
  const int t = blockIdx.x, b = blockIdx.y, T = a.frames;
  moved_frame(a, b, t, s_x);
  for (int l = 0; l < a.num_leaders; ++l) {
    __syncthreads();
    frame_positions(a, s_x, a.leaders[l], s_pos);
    __syncthreads();
    for (int j = 1 + threadIdx.x; j < kPaceJoints; j += blockDim.x) {
      const int q = a.parents[j];
      float ss = 0;
      for (int c = 0; c < kCoords; ++c) {
        const float d = __fsub_rn(s_pos[j * kCoords + c], s_pos[q * kCoords + c]);
        ss = __fadd_rn(ss, __fmul_rn(d, d));
      }
      a.lens[((static_cast<int64_t>(b) * a.num_leaders + l) * kBones + (j - 1)) * T + t] = sqrtf(ss);
    }
  }
}

/// Grid (L * 21, B), skeleton term only: ref (B, L, 21), each bone's lower median over frames
/// (torch.median: the value with at most m = (T-1)/2 smaller). Shared: the row (T).
__global__ void __launch_bounds__(kMedianThreads) medians_kernel(const PaceEditArgs a) {
  extern __shared__ float row[];
  const int T = a.frames;
  const int64_t r = static_cast<int64_t>(blockIdx.y) * a.num_leaders * kBones + blockIdx.x;  // (b, l, bone)
  for (int t = threadIdx.x; t < T; t += blockDim.x) row[t] = a.lens[r * T + t];
  __syncthreads();
  const int m = (T - 1) / 2;
  for (int t = threadIdx.x; t < T; t += blockDim.x) {
    const float v = row[t];
    int less = 0, leq = 0;
    for (int s = 0; s < T; ++s) {
      less += row[s] < v;
      leq += row[s] <= v;
    }
    if (less <= m && m < leq) a.ref[r] = v;  // ties write the same value
  }
}

/// Grid (T, B): the frame's final x0 (the offset, then the skeleton term) and the carried x_t.
__global__ void __launch_bounds__(kFrameThreads) apply_kernel(const PaceEditArgs a) {
  __shared__ float s_x[kPair];
  __shared__ float s_pos[kPosDim];
  __shared__ float s_bone[kPosDim];  // bone j's new vector at index j * 3 (j >= 1)
  __shared__ float s_out[kPosDim];
  const int t = blockIdx.x, b = blockIdx.y, T = a.frames;
  moved_frame(a, b, t, s_x);
  if (a.skeleton)
    for (int l = 0; l < a.num_leaders; ++l) {
      const int p = a.leaders[l];
      const float* ref = a.ref + (static_cast<int64_t>(b) * a.num_leaders + l) * kBones;
      __syncthreads();
      frame_positions(a, s_x, p, s_pos);
      __syncthreads();
      // fix_bone_lengths: each bone's direction at its median length ...
      for (int j = 1 + threadIdx.x; j < kPaceJoints; j += blockDim.x) {
        const int q = a.parents[j];
        float d[kCoords], ss = 0;
        for (int c = 0; c < kCoords; ++c) {
          d[c] = __fsub_rn(s_pos[j * kCoords + c], s_pos[q * kCoords + c]);
          ss = __fadd_rn(ss, __fmul_rn(d[c], d[c]));
        }
        const float n = sqrtf(ss);
        for (int c = 0; c < kCoords; ++c) {
          const float unit = n > kTinyBone ? __fdiv_rn(d[c], fmaxf(n, kTinyBone)) : 0.0f;
          s_bone[j * kCoords + c] = __fmul_rn(unit, ref[j - 1]);
        }
      }
      __syncthreads();
      // ... joint by joint from the root (parents precede children), one thread per coordinate.
      if (threadIdx.x < kCoords) {
        const int c = threadIdx.x;
        s_out[c] = s_pos[c];
        for (int j = 1; j < kPaceJoints; ++j)
          s_out[j * kCoords + c] = __fadd_rn(s_out[a.parents[j] * kCoords + c], s_bone[j * kCoords + c]);
      }
      __syncthreads();
      // The positions move bone_weight of the way.
      for (int ch = threadIdx.x; ch < kPosDim; ch += blockDim.x) {
        const float delta = __fmul_rn(__fsub_rn(s_out[ch], s_pos[ch]), a.bone_weight);
        s_x[p * kPaceFeat + ch] = __fadd_rn(s_x[p * kPaceFeat + ch], __fdiv_rn(delta, a.std[ch]));
      }
    }
  __syncthreads();
  const int64_t base = (static_cast<int64_t>(b) * T + t) * kPair;
  const float sa = a.x_t_out ? *a.sqrt_abar : 0.0f;
  for (int ch = threadIdx.x; ch < kPair; ch += blockDim.x) {
    const float v = s_x[ch];
    a.x0_out[base + ch] = v;
    if (a.x_t_out) a.x_t_out[base + ch] = __fadd_rn(a.x_t[base + ch], __fmul_rn(__fsub_rn(v, a.x0[base + ch]), sa));
  }
}

int64_t offsets_shared_bytes(int frames) {
  return (static_cast<int64_t>(frames) * (1 + 2 * kCoords) + kSums * (kOffsetThreads / kWarp)) *
         static_cast<int64_t>(sizeof(float));
}

}  // namespace

int64_t pace_edit_shared_bytes(int frames) {
  const int64_t median = static_cast<int64_t>(frames) * static_cast<int64_t>(sizeof(float));
  const int64_t offsets = offsets_shared_bytes(frames);
  return offsets > median ? offsets : median;
}

int pace_edit_launches(const PaceEditArgs& a) { return a.skeleton ? 4 : 2; }

cudaError_t launch_pace_edit(const PaceEditArgs& a, cudaStream_t stream) {
  if (a.batch == 0) return cudaSuccess;
  if (a.frames < 2 || a.num_leaders < 1 || a.num_leaders > kPaceMaxLeaders || a.radius < 0 ||
      2 * a.radius + 1 > kPaceMaxTaps || a.off == nullptr || (a.skeleton && (a.lens == nullptr || a.ref == nullptr)))
    return cudaErrorInvalidValue;
  const auto B = static_cast<unsigned int>(a.batch), T = static_cast<unsigned int>(a.frames);
  offsets_kernel<<<B, kOffsetThreads, static_cast<size_t>(offsets_shared_bytes(a.frames)), stream>>>(a);
  if (a.skeleton) {
    bones_kernel<<<dim3(T, B), kFrameThreads, 0, stream>>>(a);
    const size_t row = static_cast<size_t>(a.frames) * sizeof(float);
    medians_kernel<<<dim3(static_cast<unsigned int>(a.num_leaders * kBones), B), kMedianThreads, row, stream>>>(a);
  }
  apply_kernel<<<dim3(T, B), kFrameThreads, 0, stream>>>(a);
  return cudaGetLastError();
}

}  // namespace lf::kernels::cuda
