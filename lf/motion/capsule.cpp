// lf/guidance/capsule.cpp — capsule radii, segment–segment distance, two-person penetration.
#include "lf/motion/capsule.h"

#include <string>
#include <tuple>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/motion/vec3_detail.h"

namespace lf::motion {
namespace {

constexpr double kMaxRadius = 1.0;
using vec3::dot3;

}  // namespace

void CapsuleConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("radii", radii,
          {"capsule radius per bone of lf::motion::bones() in metres (21 entries; entry 12, Neck->Head, "
           "is replaced by head_radius)",
           lf::Range{0.0, kMaxRadius}});
  v.field("head_radius", head_radius, {"radius of the head capsule on the Neck->Head bone (m)",
                                       lf::Range{0.0, kMaxRadius}});
}

void CapsuleConfig::validate() const {
  LF_CHECK(static_cast<int64_t>(radii.size()) == lf::motion::kNumBones,
           "capsules.radii: got {} entries, expected {} (one per bone of lf::motion::bones())", radii.size(),
           lf::motion::kNumBones);
  for (double r : radii)
    LF_CHECK(r >= 0 && r <= kMaxRadius, "capsules.radii: got {}, expected a radius in [0, {}] m", r, kMaxRadius);
  LF_CHECK(head_radius >= 0 && head_radius <= kMaxRadius,
           "capsules.head_radius: got {}, expected a radius in [0, {}] m", head_radius, kMaxRadius);
}

torch::Tensor CapsuleConfig::bone_radii() const {
  validate();
  std::vector<double> r = radii;
  r[kHeadBone] = head_radius;
  return torch::tensor(r, torch::kFloat64);  // (21)
}

SegmentPairs::SegmentPairs(const torch::Tensor& d1, const torch::Tensor& d2) {
  torch::NoGradGuard no_grad;
  a_ = dot3(d1, d1);  // (...)
  e_ = dot3(d2, d2);
  b_ = dot3(d1, d2);
  a_deg_ = a_ <= kDegenerateLen2;
  e_deg_ = e_ <= kDegenerateLen2;
  a_safe_ = a_.clamp_min(kDegenerateLen2);
  e_safe_ = e_.clamp_min(kDegenerateLen2);
  auto denom = a_ * e_ - b_ * b_;  // >= 0, = |d1×d2|²
  parallel_ = denom <= kParallelRel * a_ * e_;
  denom_safe_ = denom.clamp_min(kDegenerateLen2 * kDegenerateLen2);
}

std::pair<torch::Tensor, torch::Tensor> SegmentPairs::closest(const torch::Tensor& c, const torch::Tensor& f) const {
  torch::NoGradGuard no_grad;
  auto s_gen = torch::where(parallel_, torch::zeros_like(denom_safe_), ((b_ * f - c * e_) / denom_safe_).clamp(0, 1));
  auto t_gen = (b_ * s_gen + f) / e_safe_;
  auto s_t0 = (-c / a_safe_).clamp(0, 1);       // best s when t is clamped to 0
  auto s_t1 = ((b_ - c) / a_safe_).clamp(0, 1);  // best s when t is clamped to 1
  auto s = torch::where(t_gen < 0, s_t0, torch::where(t_gen > 1, s_t1, s_gen));
  auto t = t_gen.clamp(0, 1);
  // First segment a point: s = 0, t = projection of p0 onto q.
  auto t_pt = (f / e_safe_).clamp(0, 1);
  s = torch::where(a_deg_, torch::zeros_like(s), s);
  t = torch::where(a_deg_, t_pt, t);
  // Second segment a point (also covers both): t = 0, s = projection of q0 onto p.
  s = torch::where(e_deg_, torch::where(a_deg_, torch::zeros_like(s), s_t0), s);
  t = torch::where(e_deg_, torch::zeros_like(t), t);
  return {s, t};
}

torch::Tensor segment_distance(const torch::Tensor& p0, const torch::Tensor& p1, const torch::Tensor& q0,
                               const torch::Tensor& q1) {
  for (const auto* t : {&p0, &p1, &q0, &q1})
    LF_CHECK(t->dim() >= 1 && t->size(-1) == 3, "segment_distance: got a point tensor of shape {}, expected (..., 3)",
             shape_of(*t));
  torch::Tensor s, t;
  {
    torch::NoGradGuard no_grad;
    auto P0 = p0.detach(), Q0 = q0.detach();
    auto d1 = p1.detach() - P0;  // (..., 3)
    auto d2 = q1.detach() - Q0;
    auto r = P0 - Q0;
    std::tie(s, t) = SegmentPairs(d1, d2).closest(dot3(d1, r), dot3(d2, r));
  }
  auto cp = p0 + s.unsqueeze(-1) * (p1 - p0);  // (..., 3)
  auto cq = q0 + t.unsqueeze(-1) * (q1 - q0);
  auto diff = cp - cq;
  return vec3::safe_norm(diff);  // (...)
}

void check_joints(const torch::Tensor& joints, const char* what) {
  LF_CHECK(joints.defined() && joints.dim() >= 2 && joints.size(-1) == 3 &&
               joints.size(-2) == lf::motion::kNumJoints,
           "{}: got joints of shape {}, expected (..., {}, 3)", what,
           shape_of(joints), lf::motion::kNumJoints);
  LF_CHECK(joints.is_floating_point(), "{}: got a tensor of dtype {}, expected floating point joints", what,
           std::string(c10::toString(joints.scalar_type())));
}

CapsuleSet::CapsuleSet(const CapsuleConfig& cfg, torch::Device device, torch::ScalarType dtype) {
  std::vector<int64_t> par, chi;
  for (const auto& bone : lf::motion::bones()) {
    par.push_back(bone.first);
    chi.push_back(bone.second);
  }
  parent = torch::tensor(par, torch::kLong).to(device);
  child = torch::tensor(chi, torch::kLong).to(device);
  auto r = cfg.bone_radii().to(device, dtype);    // (21)
  radius_sum = r.unsqueeze(1) + r.unsqueeze(0);  // (21, 21)
}

torch::Tensor capsule_gaps(const torch::Tensor& joints_a, const torch::Tensor& joints_b, const CapsuleConfig& cfg) {
  check_joints(joints_a, "capsule_gaps: joints_a");
  return capsule_gaps(joints_a, joints_b, CapsuleSet(cfg, joints_a.device(), joints_a.scalar_type()));
}

torch::Tensor capsule_gaps(const torch::Tensor& joints_a, const torch::Tensor& joints_b, const CapsuleSet& caps) {
  check_joints(joints_a, "capsule_gaps: joints_a");
  check_joints(joints_b, "capsule_gaps: joints_b");
  const int64_t jdim = joints_a.dim() - 2;
  auto a0 = joints_a.index_select(jdim, caps.parent).unsqueeze(-2);  // (..., 21, 1, 3)
  auto a1 = joints_a.index_select(jdim, caps.child).unsqueeze(-2);
  const int64_t jdim_b = joints_b.dim() - 2;
  auto b0 = joints_b.index_select(jdim_b, caps.parent).unsqueeze(-3);  // (..., 1, 21, 3)
  auto b1 = joints_b.index_select(jdim_b, caps.child).unsqueeze(-3);
  auto d = segment_distance(a0, a1, b0, b1);  // (..., 21, 21)
  return d - caps.radius_sum;
}

Penetration penetration(const torch::Tensor& joints_a, const torch::Tensor& joints_b, const CapsuleConfig& cfg) {
  check_joints(joints_a, "penetration: joints_a");
  return penetration(joints_a, joints_b, CapsuleSet(cfg, joints_a.device(), joints_a.scalar_type()));
}

Penetration penetration(const torch::Tensor& joints_a, const torch::Tensor& joints_b, const CapsuleSet& caps) {
  auto gaps = capsule_gaps(joints_a, joints_b, caps);        // (..., 21, 21)
  auto depth = (-gaps).clamp_min(0).flatten(-2).amax(-1);  // (...)
  return Penetration{depth, depth > 0};
}

PenetrationSummary summarize(const Penetration& p) {
  LF_CHECK(p.depth_per_frame.defined() && p.depth_per_frame.numel() > 0,
           "summarize: got an empty penetration result, expected at least one frame");
  PenetrationSummary s;
  auto depth = p.depth_per_frame.detach().to(torch::kFloat64).reshape(-1);
  s.frames = depth.numel();
  s.penetrating_frames = (depth > 0).sum().item<int64_t>();
  s.penetrating_ratio = static_cast<double>(s.penetrating_frames) / static_cast<double>(s.frames);
  s.max_depth_m = depth.max().item<double>();
  s.mean_depth_m = depth.mean().item<double>();
  return s;
}

}  // namespace lf::motion
