// lf/guidance/steer.h — reconstruction guidance (GMD's "guidance through the denoiser"; peers.md
// §1.3): x_t is moved against the gradient, taken through the network, of a loss on the x0 the
// network predicts from it. Unlike an edit of x0, the change is one the network makes itself: its
// x0 meets the loss with the body, the steps and the contacts it generates for that x_t.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>

#include "lf/diffusion/sampler.h"

namespace lf::guidance {

/// x0 (B, T, F) normalised -> (B,) per-sample loss (differentiable).
using X0Loss = std::function<torch::Tensor(const torch::Tensor& x0)>;

struct SteerResult {
  torch::Tensor x_t;         ///< (B, T, F) the moved x_t (detached)
  double loss_before = 0;    ///< batch sum of the loss at the input x_t (0 when iters = 0)
};

/// `iters` Polyak steps on x_t: per sample b, x_t[b] -= rate · L_b / |g_b|² · g_b with g_b the
/// gradient of L_b through `denoise`, which removes the fraction `rate` of L_b to first order. A
/// step's norm is capped at max_step · sqrt(T · F) (max_step: RMS change per entry, normalised
/// units; 0 = no cap). t: (B,) int64 on x_t's device.
SteerResult steer_through_network(const lf::diffusion::DenoiseFn& denoise, const torch::Tensor& x_t,
                                  const torch::Tensor& t, const X0Loss& loss, double rate, int64_t iters,
                                  double max_step);

}  // namespace lf::guidance
