#include "lf/guidance/steer.h"

#include <cmath>

#include "lf/core/error.h"

namespace lf::guidance {
namespace {
constexpr double kTinyGrad = 1e-20;  ///< |g|² below this: the loss does not depend on x_t (no step)
}  // namespace

SteerResult steer_through_network(const lf::diffusion::DenoiseFn& denoise, const torch::Tensor& x_t,
                                  const torch::Tensor& t, const X0Loss& loss, double rate, int64_t iters,
                                  double max_step) {
  LF_CHECK(x_t.dim() == 3, "steer: x_t must be (B, T, F), got {}", lf::detail::shape_str(x_t.sizes().vec()));
  LF_CHECK(rate >= 0 && iters >= 0 && max_step >= 0, "steer: rate ({}), iters ({}), max_step ({}) must be >= 0",
           rate, iters, max_step);
  SteerResult r;
  auto x = x_t.detach().clone();                                                   // (B, T, F)
  const int64_t B = x.size(0);
  const double cap = max_step * std::sqrt(static_cast<double>(x.size(1) * x.size(2)));
  for (int64_t i = 0; i < iters; ++i) {
    torch::AutoGradMode grad_on(true);
    auto xi = x.detach().requires_grad_(true);
    auto l = loss(denoise(xi, t));                                                 // (B,)
    LF_CHECK(l.dim() == 1 && l.size(0) == B, "steer: the loss must be (B,) = ({}), got {}", B,
             lf::detail::shape_str(l.sizes().vec()));
    auto g = torch::autograd::grad({l.sum()}, {xi})[0].detach().to(torch::kFloat32);  // (B, T, F)
    torch::NoGradGuard no_grad;
    auto lv = l.detach().to(torch::kFloat32);                                      // (B,)
    auto g2 = g.pow(2).sum({1, 2});                                                // (B,)
    auto scale = torch::where(g2 > kTinyGrad, rate * lv / g2.clamp_min(kTinyGrad), torch::zeros_like(g2));  // (B,)
    auto step = g * scale.view({B, 1, 1});                                         // (B, T, F)
    if (cap > 0) {
      auto n = step.pow(2).sum({1, 2}).sqrt();                                     // (B,)
      step = step * (cap / n.clamp_min(cap)).view({B, 1, 1});
    }
    x = x - step.to(x.scalar_type());
    if (i == 0) r.loss_before = lv.sum().item<double>();  // the call's only host synchronisation
  }
  r.x_t = x.detach();
  return r;
}

}  // namespace lf::guidance
