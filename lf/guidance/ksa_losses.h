// lf/guidance/ksa_losses.h — the losses of the Kinematic Synchronization Adapter (paper §3.3,
// eqs. 5–7): the same-joint distance hinge (eq. 6), a capsule-pair hinge (the
// mesh-free stand-in for the paper's SMPL interaction domains) and the velocity-similarity
// penalty (eq. 7). All are differentiable scalars summed (not averaged) over frames and joints.
#pragma once

#include <torch/torch.h>

#include "lf/motion/capsule.h"

namespace lf::guidance {

/// Default epsilon of the cosine denominator |v_a||v_b| + eps (m² per frame²). Velocities are
/// per-frame joint displacements (~0.01–0.05 m at 30 fps), so |v_a||v_b| ~ 1e-4..1e-3.
constexpr double kVelocityCosEps = 1e-6;

/// Paper eq. 6: Σ_{frames, j} max(0, δ − ||p_a(j) − p_b(j)||₂)² over the 22 same-index joints.
/// joints_a, joints_b: (..., 22, 3) metres; delta in metres (> 0). frame_mask: optional, shape of
/// the leading dims (...), bool or float: frames with mask 0 / false do not count.
/// Reading: eq. 6 prints ||max(0, δ − d)²||² (a 4th power of a scalar); we use the squared hinge
/// named in the text and by InterControl-style losses. Safe norm: sqrt(d² + 1e-12).
torch::Tensor joint_hinge_loss(const torch::Tensor& joints_a, const torch::Tensor& joints_b, double delta,
                               const torch::Tensor& frame_mask = {});

/// joint_hinge_loss's per-frame terms, before the mask and the sum: (..., 22, 3) pair -> (...).
torch::Tensor joint_hinge_terms(const torch::Tensor& joints_a, const torch::Tensor& joints_b, double delta);

/// Σ_{frames, 21×21 cross pairs} max(0, r_a + r_b + margin − d)², d the segment distance.
/// joints (..., 22, 3); margin >= 0 metres; frame_mask as in joint_hinge_loss.
torch::Tensor capsule_hinge_loss(const torch::Tensor& joints_a, const torch::Tensor& joints_b,
                                 const motion::CapsuleConfig& cfg, double margin, const torch::Tensor& frame_mask = {});
/// The same with a prebuilt CapsuleSet (on the joints' device, of their dtype).
torch::Tensor capsule_hinge_loss(const torch::Tensor& joints_a, const torch::Tensor& joints_b,
                                 const motion::CapsuleSet& caps, double margin, const torch::Tensor& frame_mask = {});
/// capsule_hinge_loss's per-frame terms, before the mask and the sum: (..., 22, 3) pair -> (...).
torch::Tensor capsule_hinge_terms(const torch::Tensor& joints_a, const torch::Tensor& joints_b,
                                  const motion::CapsuleSet& caps, double margin);

/// Paper eq. 7 read as the cosine similarity of per-joint velocities:
///   L = Σ_{t=1}^{n-1} Σ_{j=1}^{22} v_a(t,j)·v_b(t,j) / (|v_a(t,j)| |v_b(t,j)| + eps),
///   v(t,j) = p(t,j) − p(t−1,j) (per-frame displacement).
/// The printed eq. 7 multiplies the dot product by (|v_a||v_b|)/(|v_a||v_b|), which is 1, i.e.
/// the raw dot product; the text calls it a similarity penalty that keeps the follower from copying
/// the leader, so we normalise it to the cosine (scale-free, in [-1, 1] per term); minimising it
/// pushes the two velocities apart. joints (..., T, 22, 3) with T >= 2; frame_mask optional (..., T):
/// velocity t counts where both frames t−1 and t are on.
/// margin > −1 turns each term into the hinge max(0, cos − margin): only velocities more alike than
/// `margin` (the homogenisation the paper guards against) are penalised, and a follower walking the
/// leader's way is not rewarded for turning against it. margin <= −1: the plain cosine sum above.
torch::Tensor velocity_similarity_loss(const torch::Tensor& joints_a, const torch::Tensor& joints_b,
                                       const torch::Tensor& frame_mask = {}, double eps = kVelocityCosEps,
                                       double margin = -1);

}  // namespace lf::guidance
