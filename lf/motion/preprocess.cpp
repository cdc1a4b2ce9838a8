// lf/motion/preprocess.cpp — process_motion_np, relative / rigid transform, mirroring.
#include "lf/motion/preprocess.h"

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/motion/features.h"
#include "lf/motion/rotation.h"
#include "lf/motion/skeleton.h"

namespace lf::motion {
namespace {

/// (T, 22, 3) positions -> (T-1, 2) float32 contacts of the two joints `fid`.
torch::Tensor foot_contacts(const torch::Tensor& p, const std::array<int, 2>& fid, double feet_thre) {
  auto idx = torch::tensor({int64_t{fid[0]}, int64_t{fid[1]}}, torch::kLong);
  auto f = p.index_select(1, idx);                                  // (T, 2, 3)
  auto d = f.slice(0, 1) - f.slice(0, 0, -1);                       // (T-1, 2, 3)
  auto dd = d * d;
  auto speed2 = dd.select(-1, 0) + dd.select(-1, 1) + dd.select(-1, 2);  // float32 sum, as numpy
  auto height = f.slice(0, 0, -1).select(-1, 1);                    // (T-1, 2)
  // numpy compares the float32 values against float64 thresholds: do the same in float64.
  auto h = torch::tensor({kFootHeightThresh[0], kFootHeightThresh[1]}, torch::kFloat64);
  auto moving_slow = speed2.to(torch::kFloat64) < feet_thre;
  auto low = height.to(torch::kFloat64) < h;
  return (moving_slow & low).to(torch::kFloat32);
}

/// Index map new[j] = old[perm[j]] of the mirror swap over `n` joints starting at joint `first`.
torch::Tensor mirror_perm(int first, int n) {
  std::vector<int64_t> perm(n);
  for (int j = 0; j < n; ++j) perm[j] = mirror_joint(j + first) - first;
  return torch::tensor(perm, torch::kLong);
}

}  // namespace

ProcessedPerson process_person(const torch::Tensor& raw_in, double feet_thre) {
  LF_CHECK(raw_in.defined() && raw_in.dim() == 2 && raw_in.size(1) == kRawDim && raw_in.size(0) >= 2,
           "process_person: raw motion must be (T, 192) with T >= 2, got {}", shape_of(raw_in));
  LF_CHECK(raw_in.is_floating_point(), "process_person: raw motion must be floating point, got {}",
           c10::toString(raw_in.scalar_type()));
  LF_CHECK(feet_thre > 0, "process_person: feet_thre must be > 0, got {}", feet_thre);
  auto raw = raw_in.detach().to(torch::kCPU, torch::kFloat32).contiguous();  // load_motion: astype(float32)
  const int64_t T = raw.size(0);
  LF_CHECK(torch::isfinite(raw).all().item<bool>(), "process_person: raw motion has non-finite values");

  auto pos = raw_zup_to_yup(raw.slice(1, 0, kRawPosDim).reshape({T, kNumJoints, 3}));  // (T, 22, 3)
  auto rot = raw.slice(1, kRawPosDim);                                                  // (T, 126)

  // Put on floor: min y over all frames and joints.
  auto floor = pos.select(-1, 1).min();
  pos = torch::stack({pos.select(-1, 0), pos.select(-1, 1) - floor, pos.select(-1, 2)}, -1);

  // XZ at origin. numpy makes root_pose_init_xz float64; the float64 difference of float32 values
  // rounded back to float32 (by qrot_np) equals the float32 difference computed here.
  auto root_pos_init = pos.select(0, 0);  // (22, 3) float32, before the xz shift
  auto root0 = root_pos_init.select(0, 0);
  auto root_xz64 = (root0 * torch::tensor({1.0f, 0.0f, 1.0f})).to(torch::kFloat64);  // (3)
  pos = pos - root_xz64.to(torch::kFloat32);

  // Face +Z: across in float32, forward = cross(y, across) in float64 (numpy int64 x float32).
  auto across = root_pos_init.select(0, kRightHip) - root_pos_init.select(0, kLeftHip);  // (3) f32
  across = across / torch::sqrt((across * across).sum());
  auto a64 = across.to(torch::kFloat64);
  auto forward = torch::stack({a64[2], torch::zeros_like(a64[0]), -a64[0]});  // (3) f64
  forward = forward / torch::sqrt((forward * forward).sum());
  auto target = torch::tensor({0.0f, 0.0f, 1.0f});
  auto root_quat_init = qbetween(forward.to(torch::kFloat32).unsqueeze(0), target.unsqueeze(0)).squeeze(0);  // (4)
  pos = qrot(root_quat_init.expand({T, kNumJoints, 4}), pos);  // (T, 22, 3) f32

  auto c_l = foot_contacts(pos, kFootLeft, feet_thre);   // (T-1, 2)
  auto c_r = foot_contacts(pos, kFootRight, feet_thre);  // (T-1, 2)
  auto vel = pos.slice(0, 1) - pos.slice(0, 0, -1);       // (T-1, 22, 3)

  ProcessedPerson out;
  out.features = torch::cat({pos.slice(0, 0, -1).reshape({T - 1, -1}), vel.reshape({T - 1, -1}),
                             rot.slice(0, 0, -1), c_l, c_r},
                            -1);  // (T-1, 262)
  out.root_quat_init = root_quat_init.contiguous();
  out.root_pos_init_xz = root_xz64;
  return out;
}

torch::Tensor relative_transform(const ProcessedPerson& p1, const ProcessedPerson& p2) {
  for (const auto* p : {&p1, &p2}) {
    LF_CHECK(p->root_quat_init.defined() && p->root_quat_init.numel() == 4 && p->root_pos_init_xz.defined() &&
                 p->root_pos_init_xz.numel() == 3,
             "relative_transform: ProcessedPerson needs root_quat_init (4) and root_pos_init_xz (3), got {} and {}",
             shape_of(p->root_quat_init), shape_of(p->root_pos_init_xz));
  }
  auto q1 = p1.root_quat_init.reshape({4}).to(torch::kFloat32);
  auto q2 = p2.root_quat_init.reshape({4}).to(torch::kFloat32);
  auto r_rel = qmul(q2, qinv(q1));                             // (4)
  auto angle = torch::atan2(r_rel.slice(0, 2, 3), r_rel.slice(0, 0, 1));  // (1)
  auto d = (p2.root_pos_init_xz.reshape({3}).to(torch::kFloat64) - p1.root_pos_init_xz.reshape({3}).to(torch::kFloat64))
               .to(torch::kFloat32);
  auto xz = qrot(q1, d);                                       // (3)
  return torch::cat({angle, xz.slice(0, 0, 1), xz.slice(0, 2, 3)});  // (3) [angle, x, z]
}

torch::Tensor rigid_transform(const torch::Tensor& relative, const torch::Tensor& feat) {
  LF_CHECK(feat.defined() && feat.dim() >= 1 && feat.size(-1) == kFeatDim,
           "rigid_transform: features must be (..., 262), got {}", shape_of(feat));
  LF_CHECK(relative.defined() && relative.dim() >= 1 && relative.size(-1) == 3 && relative.dim() <= feat.dim() &&
               relative.sizes().slice(0, relative.dim() - 1) == feat.sizes().slice(0, relative.dim() - 1),
           "rigid_transform: relative must be (3) or (*R, 3) with *R a prefix of the features' leading dims {}, got {}",
           shape_of(feat), shape_of(relative));
  auto rel = relative.to(feat.options());
  // (*R, 1, ..., 1) so it broadcasts over the remaining leading dims and the joint axis.
  auto shape = rel.sizes().vec();
  shape.pop_back();
  const int64_t extra = feat.dim() - relative.dim() + 1;  // remaining leading dims + joint axis
  for (int64_t i = 0; i < extra; ++i) shape.push_back(1);
  auto a = rel.select(-1, 0).reshape(shape);
  auto dx = rel.select(-1, 1).reshape(shape), dz = rel.select(-1, 2).reshape(shape);
  auto zero = torch::zeros_like(a);
  auto qi = qinv(torch::stack({torch::cos(a), zero, torch::sin(a), zero}, -1));  // (*R, 1.., 4)

  auto p = qrot(qi, positions(feat));   // (..., 22, 3)
  p = torch::stack({p.select(-1, 0) + dx, p.select(-1, 1), p.select(-1, 2) + dz}, -1);
  auto v = qrot(qi, velocities(feat));  // (..., 22, 3)
  return torch::cat({p.flatten(-2), v.flatten(-2), feat.slice(-1, kVel.end)}, -1);  // (..., 262)
}

torch::Tensor swap_left_right(const torch::Tensor& raw) {
  LF_CHECK(raw.defined() && raw.dim() >= 1 && raw.size(-1) == kRawDim,
           "swap_left_right: raw motion must be (..., 192), got {}", shape_of(raw));
  auto lead = raw.sizes().vec();
  lead.pop_back();
  auto pshape = lead, rshape = lead;
  pshape.insert(pshape.end(), {kNumJoints, 3});
  rshape.insert(rshape.end(), {kNumRotJoints, 6});
  auto pos = raw.slice(-1, 0, kRawPosDim).reshape(pshape);  // (..., 22, 3)
  auto rot = raw.slice(-1, kRawPosDim).reshape(rshape);     // (..., 21, 6)
  auto pos_sign = torch::tensor({-1.0, 1.0, 1.0}, raw.options());
  auto rot_sign = torch::tensor({1.0, -1.0, -1.0, 1.0, -1.0, 1.0}, raw.options());  // comps [1,2,4]
  pos = (pos * pos_sign).index_select(-2, mirror_perm(0, kNumJoints).to(raw.device()));
  rot = (rot * rot_sign).index_select(-2, mirror_perm(1, kNumRotJoints).to(raw.device()));
  return torch::cat({pos.flatten(-2), rot.flatten(-2)}, -1);  // (..., 192)
}

namespace {
std::string replace_all(const std::string& s, const std::string& from, const std::string& to) {
  // Python str.replace: left to right, non-overlapping.
  std::string out;
  size_t pos = 0;
  while (true) {
    size_t hit = s.find(from, pos);
    if (hit == std::string::npos) break;
    out.append(s, pos, hit - pos);
    out += to;
    pos = hit + from.size();
  }
  out.append(s, pos, std::string::npos);
  return out;
}
}  // namespace

std::string swap_left_right_text(const std::string& text) {
  std::string s = replace_all(text, "left", "tmp");
  s = replace_all(s, "right", "left");
  s = replace_all(s, "tmp", "right");
  s = replace_all(s, "clockwise", "tmp");
  s = replace_all(s, "counterclockwise", "clockwise");
  return replace_all(s, "tmp", "counterclockwise");
}

torch::Tensor yup_to_raw_zup(const torch::Tensor& joints) {
  LF_CHECK(joints.defined() && joints.dim() >= 1 && joints.size(-1) == 3,
           "yup_to_raw_zup: expected joints (..., 3), got {}", shape_of(joints));
  return torch::stack({joints.select(-1, 0), -joints.select(-1, 2), joints.select(-1, 1)}, -1);
}

torch::Tensor raw_zup_to_yup(const torch::Tensor& joints) {
  LF_CHECK(joints.defined() && joints.dim() >= 1 && joints.size(-1) == 3,
           "raw_zup_to_yup: expected joints (..., 3), got {}", shape_of(joints));
  return torch::stack({joints.select(-1, 0), joints.select(-1, 2), -joints.select(-1, 1)}, -1);
}

torch::Tensor make_raw(const torch::Tensor& joints_zup, const torch::Tensor& rot6d) {
  LF_CHECK(joints_zup.defined() && joints_zup.dim() == 3 && joints_zup.size(1) == kNumJoints &&
               joints_zup.size(2) == 3,
           "make_raw: joints must be (T, 22, 3), got {}", shape_of(joints_zup));
  const int64_t T = joints_zup.size(0);
  torch::Tensor r = rot6d;
  if (!r.defined()) {
    r = rot6d_identity(joints_zup.options()).expand({T, kNumRotJoints, 6});
  }
  LF_CHECK(r.dim() == 3 && r.size(0) == T && r.size(1) == kNumRotJoints && r.size(2) == 6,
           "make_raw: rot6d must be ({}, 21, 6), got {}", T, shape_of(r));
  return torch::cat({joints_zup.reshape({T, -1}), r.to(joints_zup.options()).reshape({T, -1})}, -1);  // (T, 192)
}

}  // namespace lf::motion
