#include "lf/kernels/fused_ops.h"

#include <atomic>

#include "lf/core/error.h"

#if defined(LF_HAVE_LF_KERNELS) && LF_HAVE_LF_KERNELS
#include <c10/cuda/CUDAStream.h>

#include "lf/kernels/cuda/adaln.h"
#include "lf/kernels/cuda/elementwise.h"
#endif

namespace lf::kernels {

namespace {
constexpr int64_t kAlignBytes = 16;  // the kernels' 16-byte vector accesses
constexpr int64_t kVec = 8;          // bf16 elements per access
[[maybe_unused]] bool aligned(const torch::Tensor& t) {
  return reinterpret_cast<uintptr_t>(t.data_ptr()) % kAlignBytes == 0;
}
[[maybe_unused]] bool kernel_ready(const torch::Tensor& t) {
  return t.is_cuda() && !torch::GradMode::is_enabled() && aligned(t);
}
std::atomic<int64_t> adaln_launches{0};
}  // namespace

int64_t fused_adaln_launches() { return adaln_launches.load(std::memory_order_relaxed); }

#if defined(LF_HAVE_LF_KERNELS) && LF_HAVE_LF_KERNELS

bool lf_kernels_built() { return true; }

namespace {
cudaStream_t stream_of(const torch::Tensor& t) { return c10::cuda::getCurrentCUDAStream(t.device().index()).stream(); }

void check_launch(cudaError_t err, const char* what) {
  LF_CHECK(err == cudaSuccess, "{}: CUDA launch failed: {}", what, cudaGetErrorString(err));
}

void check_modulation(const Modulation& m, const torch::Tensor& x, int64_t B, const char* what) {
  const int64_t D = x.size(2);
  auto rows_ok = [&](const torch::Tensor& t) {
    return t.dim() == 2 && t.size(0) == B && t.size(1) == D && t.stride(1) == 1 && t.stride(0) % 4 == 0 &&
           t.scalar_type() == torch::kFloat && aligned(t) && t.device() == x.device();
  };
  LF_INTERNAL_ASSERT(rows_ok(m.scale) && rows_ok(m.shift) && m.scale.stride(0) == m.shift.stride(0),
                     "fused_adaln: {}'s scale/shift must be ({}, {}) fp32 rows with one row stride", what, B, D);
  LF_INTERNAL_ASSERT(m.out.sizes() == x.sizes() && m.out.scalar_type() == torch::kBFloat16 && m.out.is_contiguous() &&
                         aligned(m.out) && m.out.device() == x.device(),
                     "fused_adaln: {}'s output must be bf16 contiguous, shaped as x", what);
}
}  // namespace

bool fused_adaln_applies(const torch::Tensor& x, bool swapped_second) {
  return x.dim() == 3 && x.scalar_type() == torch::kFloat && x.is_contiguous() && kernel_ready(x) &&
         cuda::adaln_dim_supported(static_cast<int>(x.size(2))) && (!swapped_second || x.size(0) % 2 == 0);
}

void fused_adaln(const torch::Tensor& x, const torch::Tensor& residual, const torch::Tensor& h_out,
                 const Modulation& first, const Modulation& second, double eps) {
  const bool two = second.out.defined();
  LF_INTERNAL_ASSERT(fused_adaln_applies(x, two), "fused_adaln: does not apply to this state");
  const int64_t N = x.size(0), T = x.size(1), D = x.size(2), B = first.scale.size(0);
  LF_INTERNAL_ASSERT(B > 0 && N % B == 0, "fused_adaln: {} rows for {} samples", N, B);
  check_modulation(first, x, B, "the first modulation");
  if (two) {
    check_modulation(second, x, B, "the second modulation");
    LF_INTERNAL_ASSERT(N == 2 * B, "fused_adaln: swapping persons needs 2 person blocks, got {}", N / B);
  }
  cuda::AdaLNArgs a;
  a.x = x.data_ptr<float>();
  if (residual.defined()) {
    LF_INTERNAL_ASSERT(residual.sizes() == x.sizes() && residual.scalar_type() == torch::kBFloat16 &&
                           residual.is_contiguous() && aligned(residual) && h_out.defined() &&
                           h_out.sizes() == x.sizes() && h_out.scalar_type() == torch::kFloat &&
                           h_out.is_contiguous() && aligned(h_out),
                       "fused_adaln: residual must be bf16 and h_out fp32, contiguous, shaped as x");
    a.residual = residual.data_ptr();
    a.h_out = h_out.data_ptr<float>();
  }
  a.rows = N * T;
  a.dim = static_cast<int>(D);
  a.frames = static_cast<int>(T);
  a.batch = static_cast<int>(B);
  a.eps = static_cast<float>(eps);
  a.mod_stride = first.scale.stride(0);
  a.scale1 = first.scale.data_ptr<float>();
  a.shift1 = first.shift.data_ptr<float>();
  a.out1 = first.out.data_ptr();
  if (two) {
    LF_INTERNAL_ASSERT(second.scale.stride(0) == a.mod_stride, "fused_adaln: the two modulations' row strides differ");
    a.scale2 = second.scale.data_ptr<float>();
    a.shift2 = second.shift.data_ptr<float>();
    a.out2 = second.out.data_ptr();
  }
  check_launch(cuda::launch_adaln(a, stream_of(x)), "fused_adaln");
  adaln_launches.fetch_add(1, std::memory_order_relaxed);
}

#else  // no CUDA kernels in this build

bool lf_kernels_built() { return false; }
bool fused_adaln_applies(const torch::Tensor&, bool) { return false; }
void fused_adaln(const torch::Tensor&, const torch::Tensor&, const torch::Tensor&, const Modulation&,
                 const Modulation&, double) {
  throw lf::Error("fused_adaln: this build has no CUDA kernels (lf_kernels_built() is false)");
}

#endif

torch::Tensor zero_slot_scale(const torch::Tensor& o, const torch::Tensor& lse) {
  LF_CHECK_SHAPE(o, {-1, -1, -1, -1}, "zero_slot_scale: attention output (B, H, T, hd)");
  const int64_t B = o.size(0), H = o.size(1), T = o.size(2), hd = o.size(3);
  LF_INTERNAL_ASSERT(lse.numel() == B * H * T && lse.scalar_type() == torch::kFloat,
                     "zero_slot_scale: log-sum-exp must hold ({}, {}, {}) fp32 values", B, H, T);
  auto l = lse.reshape({B, H, T});  // (B, H, T): a view for (B, H, T, 1)
  auto merged = torch::empty({B, T, H, hd}, o.options());
#if defined(LF_HAVE_LF_KERNELS) && LF_HAVE_LF_KERNELS
  if (o.scalar_type() == torch::kBFloat16 && kernel_ready(o) && o.stride(3) == 1 && hd % kVec == 0 &&
      o.stride(0) % kVec == 0 && o.stride(1) % kVec == 0 && o.stride(2) % kVec == 0 && l.is_cuda()) {
    cuda::ZeroSlotArgs a;
    a.o = o.data_ptr();
    a.o_b = o.stride(0), a.o_h = o.stride(1), a.o_t = o.stride(2);
    a.lse = l.data_ptr<float>();
    a.l_b = l.stride(0), a.l_h = l.stride(1), a.l_t = l.stride(2);
    a.out = merged.data_ptr();
    a.batch = static_cast<int>(B), a.heads = static_cast<int>(H), a.frames = static_cast<int>(T);
    a.head_dim = static_cast<int>(hd);
    check_launch(cuda::launch_zero_slot_scale(a, stream_of(o)), "zero_slot_scale");
    return merged.view({B, T, H * hd});
  }
#endif
  auto dst = merged.transpose(1, 2);                              // (B, H, T, hd) view of it
  torch::mul_out(dst, o, torch::sigmoid(l).unsqueeze(-1));        // fp32 product, rounded once
  return merged.view({B, T, H * hd});
}

torch::Tensor fast_linear(const torch::nn::Linear& m, const torch::Tensor& x) {
  if (m->weight.scalar_type() == torch::kBFloat16) return torch::linear(x, m->weight, m->bias);
  return torch::nn::functional::linear(x, m->weight, m->bias);  // what LinearImpl::forward runs
}

torch::Tensor linear_gelu_tanh(const torch::nn::Linear& m, const torch::Tensor& x) {
  LF_INTERNAL_ASSERT(x.is_contiguous() && x.size(-1) == m->weight.size(1), "linear_gelu_tanh: x must be contiguous (..., {})",
                     m->weight.size(1));
  auto sizes = x.sizes().vec();
  auto y = at::_addmm_activation(m->bias, x.view({-1, sizes.back()}), m->weight.t(), 1, 1, /*use_gelu=*/true);
  sizes.back() = m->weight.size(0);
  return y.view(sizes);  // (..., out)
}

torch::Tensor residual_add(const torch::Tensor& h, const torch::Tensor& branch) {
#if defined(LF_HAVE_LF_KERNELS) && LF_HAVE_LF_KERNELS
  if (h.scalar_type() == torch::kFloat && branch.scalar_type() == torch::kBFloat16 && h.sizes() == branch.sizes() &&
      h.is_contiguous() && branch.is_contiguous() && kernel_ready(h) && aligned(branch) && h.numel() % kVec == 0) {
    auto out = torch::empty_like(h);
    check_launch(cuda::launch_residual_add(h.data_ptr<float>(), branch.data_ptr(), out.data_ptr<float>(), h.numel(),
                                           stream_of(h)),
                 "residual_add");
    return out;
  }
#endif
  return h + branch;
}

}  // namespace lf::kernels
