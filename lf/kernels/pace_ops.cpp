#include "lf/kernels/pace_ops.h"

#include <atomic>
#include <limits>

#include "lf/core/error.h"

#if defined(LF_HAVE_LF_KERNELS) && LF_HAVE_LF_KERNELS
#include <c10/cuda/CUDAStream.h>

#include "lf/kernels/cuda/pace.h"
#endif

namespace lf::kernels {
namespace {
[[maybe_unused]] constexpr size_t kNumInputs = 7;  // x0, x_t, sqrt_abar, points, mask, mean, std
[[maybe_unused]] constexpr int64_t kPair = 524, kFeat = 262, kCoords = 3, kPersons = 2;
[[maybe_unused]] constexpr int64_t kMaxSharedBytes = 48 * 1024;  // a block's shared memory without the opt-in
[[maybe_unused]] constexpr int64_t kMaxGridY = 65535;             // the per-frame kernels' grid: (T, B)
[[maybe_unused]] constexpr int64_t kBones = 21;
std::atomic<int64_t> launches{0};
}  // namespace

int64_t fused_pace_edit_launches() { return launches.load(std::memory_order_relaxed); }

#if defined(LF_HAVE_LF_KERNELS) && LF_HAVE_LF_KERNELS

bool fused_pace_edit_applies(const PaceEditParams& p, const std::vector<torch::Tensor>& in) {
  if (in.size() != kNumInputs || torch::GradMode::is_enabled()) return false;
  for (const auto& t : in)
    if (!t.defined() || !t.is_cuda() || !t.is_contiguous() || t.device() != in[0].device() || t.requires_grad()) return false;
  const auto f32 = torch::kFloat;
  const auto& x0 = in[0];
  if (x0.dim() != 3 || x0.size(2) != kPair || x0.scalar_type() != f32) return false;
  const int64_t B = x0.size(0), T = x0.size(1);
  if (B > kMaxGridY) return false;
  if (in[1].sizes() != x0.sizes() || in[1].scalar_type() != f32) return false;
  if (in[2].numel() != 1 || in[2].scalar_type() != f32) return false;
  const std::vector<int64_t> pts{B, kPersons, T, kCoords};
  if (in[3].sizes() != pts || in[3].scalar_type() != f32 || in[4].sizes() != pts || in[4].scalar_type() != torch::kBool)
    return false;
  for (size_t i : {5, 6})
    if (in[i].dim() != 1 || in[i].size(0) != kFeat || in[i].scalar_type() != f32) return false;
  if (p.leaders.empty() || p.leaders.size() > static_cast<size_t>(cuda::kPaceMaxLeaders)) return false;
  for (int64_t l : p.leaders)
    if (l != 0 && l != 1) return false;
  if (p.leaders.size() == 2 && p.leaders[0] == p.leaders[1]) return false;
  const auto taps = static_cast<int64_t>(p.taps.size());
  return T >= 2 && T <= std::numeric_limits<int>::max() / kPair && taps % 2 == 1 && taps <= cuda::kPaceMaxTaps &&
         cuda::pace_edit_shared_bytes(static_cast<int>(T)) <= kMaxSharedBytes;
}

std::vector<torch::Tensor> fused_pace_edit(const PaceEditParams& p, const std::vector<torch::Tensor>& in) {
  LF_INTERNAL_ASSERT(fused_pace_edit_applies(p, in), "fused_pace_edit: does not apply to these inputs");
  const auto& x0 = in[0];
  const int64_t B = x0.size(0), T = x0.size(1);
  auto x0_out = torch::empty_like(x0);                                   // (B, T, 524)
  auto x_t_out = p.carry_edit ? torch::empty_like(in[1]) : in[1];        // (B, T, 524)
  auto partial = torch::empty({B, 2, 4}, x0.options());                  // per sample: before, after
  const auto L = static_cast<int64_t>(p.leaders.size());
  const bool skeleton = p.bone_weight > 0;
  auto off = torch::empty({B, L, T, kCoords}, x0.options());             // scratch: the smoothed offsets
  auto lens = skeleton ? torch::empty({B, L, kBones, T}, x0.options()) : torch::Tensor();  // bone lengths
  auto ref = skeleton ? torch::empty({B, L, kBones}, x0.options()) : torch::Tensor();      // their medians
  cuda::PaceEditArgs a;
  a.x0 = x0.data_ptr<float>();
  a.x_t = in[1].data_ptr<float>();
  a.sqrt_abar = in[2].data_ptr<float>();
  a.points = in[3].data_ptr<float>();
  a.mask = reinterpret_cast<const unsigned char*>(in[4].data_ptr<bool>());
  a.mean = in[5].data_ptr<float>();
  a.std = in[6].data_ptr<float>();
  a.x0_out = x0_out.data_ptr<float>();
  a.x_t_out = p.carry_edit ? x_t_out.data_ptr<float>() : nullptr;
  a.sums = partial.data_ptr<float>();
  a.off = off.data_ptr<float>();
  a.lens = skeleton ? lens.data_ptr<float>() : nullptr;
  a.ref = skeleton ? ref.data_ptr<float>() : nullptr;
  a.batch = static_cast<int>(B);
  a.frames = static_cast<int>(T);
  a.num_leaders = static_cast<int>(p.leaders.size());
  for (size_t i = 0; i < p.leaders.size(); ++i) a.leaders[i] = static_cast<int>(p.leaders[i]);
  for (size_t j = 0; j < p.parents.size(); ++j) a.parents[j] = p.parents[j];
  a.rigid = p.rigid;
  a.edit_velocity = p.edit_velocity;
  a.late = p.late;
  a.skeleton = skeleton;
  a.keep_complement = static_cast<float>(p.keep_complement);
  a.late_scale = static_cast<float>(p.late_scale);
  a.bone_weight = static_cast<float>(p.bone_weight);
  a.radius = static_cast<int>(p.taps.size() / 2);
  a.peak = static_cast<float>(p.taps[static_cast<size_t>(a.radius)]);
  for (size_t k = 0; k < p.taps.size(); ++k) a.taps[k] = static_cast<float>(p.taps[k]);
  const auto stream = c10::cuda::getCurrentCUDAStream(x0.device().index()).stream();
  const cudaError_t err = cuda::launch_pace_edit(a, stream);
  LF_CHECK(err == cudaSuccess, "fused_pace_edit: CUDA launch failed: {}", cudaGetErrorString(err));
  launches.fetch_add(1, std::memory_order_relaxed);
  return {x0_out, x_t_out, partial.sum(0)};  // sums (2, 4)
}

#else  // no CUDA kernels in this build

bool fused_pace_edit_applies(const PaceEditParams&, const std::vector<torch::Tensor>&) { return false; }
std::vector<torch::Tensor> fused_pace_edit(const PaceEditParams&, const std::vector<torch::Tensor>&) {
  throw lf::Error("fused_pace_edit: this build has no CUDA kernels (lf_kernels_built() is false)");
}

#endif

}  // namespace lf::kernels
