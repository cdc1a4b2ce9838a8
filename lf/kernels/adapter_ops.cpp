#include "lf/kernels/adapter_ops.h"

#include <atomic>
#include <limits>

#include "lf/core/error.h"

#if defined(LF_HAVE_LF_KERNELS) && LF_HAVE_LF_KERNELS
#include <c10/cuda/CUDAStream.h>

#include "lf/kernels/cuda/adapter.h"
#endif

namespace lf::kernels {
namespace {
[[maybe_unused]] constexpr size_t kLoopInputs = 6;  // ja, jb, frames, push, hc, radius_sum
[[maybe_unused]] constexpr int64_t kLoopJoints = 22, kLoopBones = 21, kLoopCoords = 3, kLoopMaxGridY = 65535;
std::atomic<int64_t> loop_runs{0};
}  // namespace

int64_t adapter_loop_runs() { return loop_runs.load(std::memory_order_relaxed); }

#if defined(LF_HAVE_LF_KERNELS) && LF_HAVE_LF_KERNELS

bool adapter_loop_applies(const AdapterLoopParams& p, const std::vector<torch::Tensor>& in) {
  if (in.size() != kLoopInputs || torch::GradMode::is_enabled() || p.iters < 0) return false;
  for (const auto& t : in)
    if (!t.defined() || !t.is_cuda() || !t.is_contiguous() || t.device() != in[0].device() || t.requires_grad() ||
        t.scalar_type() != torch::kFloat)
      return false;
  const auto& ja = in[0];
  if (ja.dim() != 4 || ja.size(2) != kLoopJoints || ja.size(3) != kLoopCoords || in[1].sizes() != ja.sizes()) return false;
  const int64_t B = ja.size(0), T = ja.size(1);
  if (B > kLoopMaxGridY || T > std::numeric_limits<int>::max() / (kLoopJoints * kLoopCoords)) return false;
  if (in[2].sizes() != c10::IntArrayRef{B, T}) return false;
  for (size_t i : {3, 4})
    if (in[i].sizes() != c10::IntArrayRef{B, T, kLoopCoords}) return false;
  if (in[5].sizes() != c10::IntArrayRef{kLoopBones, kLoopBones}) return false;
  const auto taps = static_cast<int64_t>(p.taps.size());
  return (taps == 0 || taps % 2 == 1) && taps <= cuda::kKsaMaxTaps;
}

torch::Tensor adapter_loop(const AdapterLoopParams& p, const std::vector<torch::Tensor>& in) {
  LF_CHECK(adapter_loop_applies(p, in), "adapter_loop: does not apply to these inputs (adapter_loop_applies)");
  const auto& ja = in[0];
  const int64_t B = ja.size(0), T = ja.size(1);
  auto state = torch::zeros({3, B, T, kLoopCoords}, ja.options());  // var, Adam's exp_avg, exp_avg_sq
  auto grad = torch::empty({B, T, kLoopCoords}, ja.options());      // scratch
  cuda::AdapterLoopArgs a;
  a.ja = ja.data_ptr<float>();
  a.jb = in[1].data_ptr<float>();
  a.frames = in[2].data_ptr<float>();
  a.push = in[3].data_ptr<float>();
  a.hc = in[4].data_ptr<float>();
  a.radius_sum = in[5].data_ptr<float>();
  a.var = state[0].data_ptr<float>();
  a.exp_avg = state[1].data_ptr<float>();
  a.exp_avg_sq = state[2].data_ptr<float>();
  a.grad = grad.data_ptr<float>();
  a.batch = static_cast<int>(B);
  a.frames_n = static_cast<int>(T);
  for (size_t i = 0; i < p.parent.size(); ++i) {
    a.parent[i] = p.parent[i];
    a.child[i] = p.child[i];
  }
  a.delta = static_cast<float>(p.delta);
  a.capsule_margin = static_cast<float>(p.capsule_margin);
  a.lambda_velocity = static_cast<float>(p.lambda_velocity);
  a.velocity_margin = static_cast<float>(p.velocity_margin);
  a.velocity_eps = static_cast<float>(p.velocity_eps);
  a.norm_eps = static_cast<float>(p.norm_eps);
  a.degenerate_len2 = static_cast<float>(p.degenerate_len2);
  a.parallel_rel = static_cast<float>(p.parallel_rel);
  a.radius = p.taps.empty() ? -1 : static_cast<int>(p.taps.size() / 2);
  for (size_t k = 0; k < p.taps.size(); ++k) a.taps[k] = static_cast<float>(p.taps[k]);
  const auto stream = c10::cuda::getCurrentCUDAStream(ja.device().index()).stream();
  for (int64_t i = 0; i < p.iters; ++i) {
    const cudaError_t err = cuda::launch_adapter_iteration(a, static_cast<int>(i + 1), p.lr, stream);
    LF_CHECK(err == cudaSuccess, "adapter_loop: CUDA launch failed: {}", cudaGetErrorString(err));
  }
  loop_runs.fetch_add(1, std::memory_order_relaxed);
  return state[0];  // (B, T, 3)
}

#else  // no CUDA kernels in this build

bool adapter_loop_applies(const AdapterLoopParams&, const std::vector<torch::Tensor>&) { return false; }
torch::Tensor adapter_loop(const AdapterLoopParams&, const std::vector<torch::Tensor>&) {
  throw lf::Error("adapter_loop: this build has no CUDA kernels (lf_kernels_built() is false)");
}

#endif

}  // namespace lf::kernels
