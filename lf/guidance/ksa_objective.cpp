// lf/guidance/ksa_objective.cpp — closed-form gradient of the adapter objective in the rigid offset.
#include "lf/guidance/ksa_objective.h"

#include <tuple>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/guidance/ksa_losses.h"
#include "lf/motion/vec3_detail.h"

namespace lf::guidance {
namespace {

using motion::vec3::dot3;
using motion::vec3::safe_norm;

/// Σ over the point dims `dims` of 2·w·max(0, r − |v|)·v/|v| for difference vectors v (..., 3): the
/// gradient in o of Σ w·max(0, r − |v|)² when v = const − o (hinge on a distance, r the threshold).
template <class Threshold>  // double or a tensor broadcasting against |v|
torch::Tensor hinge_grad(const torch::Tensor& v, const Threshold& thresh, const torch::Tensor& w, c10::IntArrayRef dims) {
  auto d = safe_norm(v);                                   // (...)
  auto coef = (thresh - d).clamp_min(0) * (2.0 / d) * w;   // (...)
  return (coef.unsqueeze(-1) * v).sum(dims);
}

}  // namespace

RigidOffsetObjective::RigidOffsetObjective(const torch::Tensor& ja, const torch::Tensor& jb,
                                           const torch::Tensor& frames, const motion::CapsuleSet& caps, const KsaWeights& w)
    : w_(w) {
  motion::check_joints(ja, "adapter objective: ja");
  motion::check_joints(jb, "adapter objective: jb");
  LF_CHECK(ja.sizes() == jb.sizes() && ja.dim() >= 3, "adapter objective: got joints {} and {}, expected equal (..., T, 22, 3)",
           shape_of(ja), shape_of(jb));
  tdim_ = ja.dim() - 3;
  LF_CHECK(frames.defined() && frames.sizes() == ja.sizes().slice(0, tdim_ + 1),
           "adapter objective: got frames of shape {}, expected the joints' leading (..., T) dims", shape_of(frames));
  LF_CHECK(w.delta > 0 && w.capsule_margin >= 0, "adapter objective: got delta {} and margin {}, expected > 0 and >= 0",
           w.delta, w.capsule_margin);
  torch::NoGradGuard no_grad;
  auto fw = frames.to(ja.options());                                   // (..., T)
  joint_d_ = ja - jb;                                                  // (..., T, 22, 3)
  w_joint_ = fw.unsqueeze(-1);                                         // (..., T, 1)
  w_pair_ = w_joint_.unsqueeze(-1);                                    // (..., T, 1, 1)
  const int64_t jdim = tdim_ + 1;
  auto a0 = ja.index_select(jdim, caps.parent).unsqueeze(-2);          // (..., T, 21, 1, 3)
  dir_a_ = ja.index_select(jdim, caps.child).unsqueeze(-2) - a0;
  auto b0 = jb.index_select(jdim, caps.parent).unsqueeze(-3);          // (..., T, 1, 21, 3)
  dir_b_ = jb.index_select(jdim, caps.child).unsqueeze(-3) - b0;
  rel0_ = a0 - b0;                                                     // (..., T, 21, 21, 3)
  c0_ = dot3(dir_a_, rel0_);                                           // (..., T, 21, 21)
  f0_ = dot3(dir_b_, rel0_);
  pairs_.emplace(dir_a_, dir_b_);
  pair_thresh_ = caps.radius_sum + w.capsule_margin;                  // (21, 21)
  const int64_t T = ja.size(tdim_);
  if (w.lambda_velocity != 0 && T >= 2) {
    va_ = ja.narrow(tdim_, 1, T - 1) - ja.narrow(tdim_, 0, T - 1);     // (..., T-1, 22, 3)
    vb0_ = jb.narrow(tdim_, 1, T - 1) - jb.narrow(tdim_, 0, T - 1);
    na_ = safe_norm(va_);                                              // (..., T-1, 22)
    w_vel_ = (w.lambda_velocity * fw.narrow(-1, 1, T - 1) * fw.narrow(-1, 0, T - 1)).unsqueeze(-1);  // (..., T-1, 1)
  }
}

torch::Tensor RigidOffsetObjective::grad(const torch::Tensor& offset) const {
  torch::NoGradGuard no_grad;
  LF_CHECK(offset.dim() == tdim_ + 2 && offset.size(-1) == 3 &&
               offset.sizes().slice(0, tdim_ + 1) == joint_d_.sizes().slice(0, tdim_ + 1),
           "adapter objective: got an offset of shape {}, expected (..., T, 3) matching joints {}", shape_of(offset),
           shape_of(joint_d_));
  auto o = offset.unsqueeze(-2);                                       // (..., T, 1, 3)
  // Joint hinge: v = ja − (jb + o).
  auto g = hinge_grad(joint_d_ - o, w_.delta, w_joint_, {-2});  // (..., T, 3)
  // Capsule hinge: v = closest point on a's bone − closest point on b's (moved) bone.
  auto o2 = o.unsqueeze(-2);                                           // (..., T, 1, 1, 3)
  torch::Tensor s, t;
  std::tie(s, t) = pairs_->closest(c0_ - dot3(dir_a_, o2), f0_ - dot3(dir_b_, o2));  // (..., T, 21, 21) each
  auto v = rel0_ - o2 + s.unsqueeze(-1) * dir_a_ - t.unsqueeze(-1) * dir_b_;        // (..., T, 21, 21, 3)
  g = g + hinge_grad(v, pair_thresh_, w_pair_, {-3, -2});
  if (!va_.defined()) return g;
  // Velocity cosine: vb = vb0 + (o[t+1] − o[t]); d cos/d vb = va/den − (va·vb)·na·vb/(nb·den²).
  const int64_t T = offset.size(tdim_);
  auto vb = vb0_ + (o.narrow(tdim_, 1, T - 1) - o.narrow(tdim_, 0, T - 1));         // (..., T-1, 22, 3)
  auto nb = safe_norm(vb);                                                         // (..., T-1, 22)
  auto den = na_ * nb + kVelocityCosEps;
  auto dcos = va_ / den.unsqueeze(-1) - (dot3(va_, vb) * na_ / (nb * den * den)).unsqueeze(-1) * vb;
  if (w_.velocity_margin > -1)  // the hinge's gradient: only terms above the margin
    dcos = dcos * (dot3(va_, vb) / den > w_.velocity_margin).to(dcos.scalar_type()).unsqueeze(-1);
  auto gv = dcos.sum(-2) * w_vel_;                                                 // (..., T-1, 3)
  g.narrow(tdim_, 1, T - 1).add_(gv);
  g.narrow(tdim_, 0, T - 1).sub_(gv);
  return g;
}

}  // namespace lf::guidance
