// lf/guidance/ksa_losses.cpp — Kinematic Synchronization Adapter losses (paper eqs. 6–7).
#include "lf/guidance/ksa_losses.h"

#include <string>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/motion/vec3_detail.h"

namespace lf::guidance {
namespace {

using motion::vec3::safe_norm;

void check_pair(const torch::Tensor& a, const torch::Tensor& b, const char* what) {
  motion::check_joints(a, what);
  motion::check_joints(b, what);
  LF_CHECK(a.sizes() == b.sizes(), "{}: joints_a has shape {} but joints_b has shape {}, expected equal shapes", what,
           shape_of(a), shape_of(b));
}

/// Mask of the leading dims (lead) as float, or an empty tensor when absent.
torch::Tensor frame_weights(const torch::Tensor& mask, c10::IntArrayRef lead, const torch::TensorOptions& opt,
                            const char* what) {
  if (!mask.defined()) return {};
  LF_CHECK(mask.sizes() == lead, "{}: got frame_mask of shape {}, expected {} (the leading dims of the joints)", what,
           shape_of(mask), lf::detail::shape_str(lead.vec()));
  return mask.to(opt);
}

}  // namespace

torch::Tensor joint_hinge_terms(const torch::Tensor& joints_a, const torch::Tensor& joints_b, double delta) {
  check_pair(joints_a, joints_b, "joint_hinge_loss");
  LF_CHECK(delta > 0, "joint_hinge_loss: got delta {}, expected a positive distance in metres", delta);
  auto d = safe_norm(joints_a - joints_b);                 // (..., 22)
  return (delta - d).clamp_min(0).pow(2).sum(-1);          // (...)
}

torch::Tensor joint_hinge_loss(const torch::Tensor& joints_a, const torch::Tensor& joints_b, double delta,
                               const torch::Tensor& frame_mask) {
  auto h = joint_hinge_terms(joints_a, joints_b, delta);   // (...)
  auto w = frame_weights(frame_mask, h.sizes(), h.options(), "joint_hinge_loss");
  return (w.defined() ? h * w : h).sum();
}

torch::Tensor capsule_hinge_loss(const torch::Tensor& joints_a, const torch::Tensor& joints_b,
                                 const motion::CapsuleConfig& cfg, double margin, const torch::Tensor& frame_mask) {
  check_pair(joints_a, joints_b, "capsule_hinge_loss");
  return capsule_hinge_loss(joints_a, joints_b, motion::CapsuleSet(cfg, joints_a.device(), joints_a.scalar_type()), margin,
                            frame_mask);
}

torch::Tensor capsule_hinge_terms(const torch::Tensor& joints_a, const torch::Tensor& joints_b,
                                  const motion::CapsuleSet& caps, double margin) {
  check_pair(joints_a, joints_b, "capsule_hinge_loss");
  LF_CHECK(margin >= 0, "capsule_hinge_loss: got margin {}, expected >= 0 metres", margin);
  auto gaps = motion::capsule_gaps(joints_a, joints_b, caps);  // (..., 21, 21) = d - ra - rb
  return (margin - gaps).clamp_min(0).pow(2).sum({-2, -1});   // (...)
}

torch::Tensor capsule_hinge_loss(const torch::Tensor& joints_a, const torch::Tensor& joints_b,
                                 const motion::CapsuleSet& caps, double margin, const torch::Tensor& frame_mask) {
  auto h = capsule_hinge_terms(joints_a, joints_b, caps, margin);  // (...)
  auto w = frame_weights(frame_mask, h.sizes(), h.options(), "capsule_hinge_loss");
  return (w.defined() ? h * w : h).sum();
}

torch::Tensor velocity_similarity_loss(const torch::Tensor& joints_a, const torch::Tensor& joints_b,
                                       const torch::Tensor& frame_mask, double eps, double margin) {
  check_pair(joints_a, joints_b, "velocity_similarity_loss");
  LF_CHECK(joints_a.dim() >= 3 && joints_a.size(-3) >= 2,
           "velocity_similarity_loss: got joints of shape {}, expected (..., T, 22, 3) with T >= 2", shape_of(joints_a));
  LF_CHECK(eps > 0, "velocity_similarity_loss: got eps {}, expected > 0", eps);
  const int64_t tdim = joints_a.dim() - 3;
  const int64_t T = joints_a.size(tdim);
  auto va = joints_a.narrow(tdim, 1, T - 1) - joints_a.narrow(tdim, 0, T - 1);  // (..., T-1, 22, 3)
  auto vb = joints_b.narrow(tdim, 1, T - 1) - joints_b.narrow(tdim, 0, T - 1);
  auto cos = (va * vb).sum(-1) / (safe_norm(va) * safe_norm(vb) + eps);  // (..., T-1, 22)
  if (margin > -1) cos = torch::relu(cos - margin);                        // hinge: only near-copies count
  auto per_frame = cos.sum(-1);                                           // (..., T-1)
  auto lead = joints_a.sizes().slice(0, tdim + 1);
  auto w = frame_weights(frame_mask, lead, per_frame.options(), "velocity_similarity_loss");  // (..., T)
  if (w.defined()) per_frame = per_frame * w.narrow(-1, 1, T - 1) * w.narrow(-1, 0, T - 1);
  return per_frame.sum();
}

}  // namespace lf::guidance
