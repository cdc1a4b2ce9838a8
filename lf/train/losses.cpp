// lf/train/losses.cpp — InterLoss / GeometricLoss / training_losses (see losses.h).
#include "lf/train/losses.h"

#include <array>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/motion/capsule.h"
#include "lf/motion/features.h"
#include "lf/motion/rotation.h"
#include "lf/motion/skeleton.h"

namespace lf::train {
namespace {

using torch::indexing::Slice;

constexpr int64_t kXyz = 3;

/// Per sample: sum_t(l m) / (sum_t m + eps). l, m (B, T') -> (B,).
torch::Tensor per_sample(const torch::Tensor& l, const torch::Tensor& m) {
  return (l * m).sum(1) / (m.sum(1) + kMaskEps);
}

/// A batch-level denominator: the whole batch's total when given (>= 0), else this batch's sum.
torch::Tensor denominator(const torch::Tensor& local_sum, double whole) {
  return whole >= 0 ? torch::full({}, whole, local_sum.options()) : local_sum;
}

/// Over the batch: sum_b(l_b tm_b) / (sum_b tm_b + eps). lb, tm (B,) -> 0-dim.
torch::Tensor over_batch(const torch::Tensor& lb, const torch::Tensor& tm, const BatchTotals& g) {
  return (lb * tm).sum(0) / (denominator(tm.sum(0), g.timesteps) + kMaskEps);
}

void check_pair_joints(const torch::Tensor& j, const char* what) {
  LF_CHECK_SHAPE(j, {-1, -1, 2, motion::kNumJoints, kXyz}, what);
}
void check_person_joints(const torch::Tensor& j, const char* what) {
  LF_CHECK_SHAPE(j, {-1, -1, motion::kNumJoints, kXyz}, what);
}
void check_masks(const torch::Tensor& j, const torch::Tensor& mask, const torch::Tensor& tmask) {
  LF_CHECK_SHAPE(mask, {j.size(0), j.size(1)}, "loss frame mask (B, T)");
  LF_CHECK_SHAPE(tmask, {j.size(0)}, "loss timestep mask (B,)");
}

/// cdist between person a's and person b's joints per frame: (B, T, 2, 22, 3) -> (B, T, 22*22).
torch::Tensor pair_distances(const torch::Tensor& joints) {
  const int64_t B = joints.size(0), T = joints.size(1);
  auto a = joints.select(2, 0).reshape({-1, motion::kNumJoints, kXyz}).contiguous();  // (B*T, 22, 3)
  auto b = joints.select(2, 1).reshape({-1, motion::kNumJoints, kXyz});               // (B*T, 22, 3)
  return torch::cdist(a, b).reshape({B, T, -1});                                      // (B, T, 484)
}

/// The facing direction of each person: normalize(y x normalize(J[r_hip] - J[l_hip])). (..., 22, 3) -> (..., 3).
torch::Tensor facing(const torch::Tensor& joints) {
  auto across = joints.select(-2, motion::kRightHip) - joints.select(-2, motion::kLeftHip);
  across = across / across.norm(2, -1, true);
  auto y_axis = torch::zeros_like(across);
  y_axis.select(-1, 1).fill_(1);
  auto fwd = torch::cross(y_axis, across, -1);
  return fwd / fwd.norm(2, -1, true);
}

/// Quaternion components (w, y) of the rotation from person a's facing to person b's: (B, T, 2).
torch::Tensor relative_rotation_wy(const torch::Tensor& joints) {
  auto fwd = facing(joints);                                     // (B, T, 2, 3)
  auto q = motion::qbetween(fwd.select(2, 0), fwd.select(2, 1)); // (B, T, 4)
  return torch::stack({q.select(-1, 0), q.select(-1, 2)}, -1);   // (B, T, 2)
}

/// Foot joints in contact order (L_Ankle, L_Foot, R_Ankle, R_Foot) and their height thresholds.
const std::array<int64_t, 4> kFootJoints = {motion::kFootLeft[0], motion::kFootLeft[1], motion::kFootRight[0],
                                            motion::kFootRight[1]};

}  // namespace

std::vector<std::pair<std::string, torch::Tensor>> LossTerms::named() const {
  return {{"simple", simple}, {"DM", dm},       {"JA", ja},     {"RO", ro},       {"VEL_A", vel_a},
          {"BL_A", bl_a},     {"FC_A", fc_a},   {"A", a},       {"VEL_B", vel_b}, {"BL_B", bl_b},
          {"FC_B", fc_b},     {"B", b},         {"total", total}, {"inter_total", inter_total}, {"PEN", pen}};
}

torch::Tensor simple_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                          const BatchTotals& totals) {
  LF_CHECK_SHAPE(pred, {-1, -1, 2, motion::kFeatDim}, "simple loss prediction (B, T, 2, 262)");
  LF_CHECK(target.sizes() == pred.sizes(), "simple loss: target must have the prediction's shape");
  LF_CHECK_SHAPE(mask, {pred.size(0), pred.size(1)}, "loss frame mask (B, T)");
  auto l = (pred - target).pow(2).mean(-1, true);                              // (B, T, 2, 1)
  auto m = mask.to(pred.options()).unsqueeze(-1).unsqueeze(-1).expand_as(l);  // (B, T, 2, 1)
  return (l * m).sum() / (denominator(m.sum(), totals.frames < 0 ? -1.0 : totals.frames * 2) + kMaskEps);  // 2 persons
}

torch::Tensor distance_map_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                                const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals) {
  check_pair_joints(pred_joints, "DM prediction joints (B, T, 2, 22, 3)");
  check_pair_joints(tgt_joints, "DM target joints (B, T, 2, 22, 3)");
  check_masks(pred_joints, mask, tmask);
  auto dp = pair_distances(pred_joints), dt = pair_distances(tgt_joints);  // (B, T, 484)
  auto m = (dp < kDistanceMapThresh).to(dp.scalar_type());                 // from the PREDICTION
  auto l = ((dp - dt).pow(2) * m).sum(-1) / (m.sum(-1) + kMaskEps);         // (B, T)
  return over_batch(per_sample(l, mask.to(l.options())), tmask.to(l.options()), totals);
}

torch::Tensor joint_affinity_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                                  const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals) {
  check_pair_joints(pred_joints, "JA prediction joints (B, T, 2, 22, 3)");
  check_pair_joints(tgt_joints, "JA target joints (B, T, 2, 22, 3)");
  check_masks(pred_joints, mask, tmask);
  auto dp = pair_distances(pred_joints), dt = pair_distances(tgt_joints);  // (B, T, 484)
  auto m = (dt < kJointAffinityThresh).to(dp.scalar_type());               // from the TARGET
  auto l = (dp.pow(2) * m).sum(-1) / (m.sum(-1) + kMaskEps);                // (B, T)
  return over_batch(per_sample(l, mask.to(l.options())), tmask.to(l.options()), totals);
}

torch::Tensor relative_orientation_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                                        const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals) {
  check_pair_joints(pred_joints, "RO prediction joints (B, T, 2, 22, 3)");
  check_pair_joints(tgt_joints, "RO target joints (B, T, 2, 22, 3)");
  check_masks(pred_joints, mask, tmask);
  // Padding frames hold all-zero targets whose facing is 0/0 (NaN): replace it there, before the
  // difference, so that neither the sum nor the gradient sees it (masked frames contribute 0
  // either way; valid frames are unchanged bit for bit).
  auto valid = mask.unsqueeze(-1) > 0;                                          // (B, T, 1)
  auto rel_t = relative_rotation_wy(tgt_joints);                                // (B, T, 2)
  rel_t = torch::where(valid, rel_t, torch::zeros_like(rel_t));
  // Two people facing exactly opposite ways (a solo clip and its mirrored partner) have no
  // quaternion between their facings by qbetween's formula (0/0): the rotation is half a turn
  // about the vertical, (w, y) = (0, 1). Upstream would turn the whole batch's loss into NaN.
  auto half_turn = torch::zeros_like(rel_t);
  half_turn.select(-1, 1).fill_(1);
  rel_t = torch::where(torch::isfinite(rel_t), rel_t, half_turn);
  auto l = (relative_rotation_wy(pred_joints) - rel_t).pow(2).mean(-1);         // (B, T)
  auto m = mask.to(l.options());
  auto whole_batch = (l * m).sum() / (denominator(m.sum(), totals.frames) + kMaskEps);  // upstream quirk: sums over b too
  auto tm = tmask.to(l.options());
  if (totals.timesteps < 0) return (whole_batch * tm).sum(0) / (tm.sum(0) + kMaskEps);
  // (whole_batch * tm).sum(0) = whole_batch * sum(tm): a shard's share takes the whole batch's sum.
  return whole_batch * totals.timesteps / (totals.timesteps + kMaskEps);
}

torch::Tensor velocity_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                            const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals) {
  check_person_joints(pred_joints, "VEL prediction joints (B, T, 22, 3)");
  check_person_joints(tgt_joints, "VEL target joints (B, T, 22, 3)");
  check_masks(pred_joints, mask, tmask);
  const int64_t B = pred_joints.size(0), T1 = pred_joints.size(1) - 1;
  auto vp = (pred_joints.slice(1, 1) - pred_joints.slice(1, 0, -1)).reshape({B, T1, -1});  // (B, T-1, 66)
  auto vt = (tgt_joints.slice(1, 1) - tgt_joints.slice(1, 0, -1)).reshape({B, T1, -1});
  auto l = (vp - vt).pow(2).mean(-1);                                                       // (B, T-1)
  return over_batch(per_sample(l, mask.slice(1, 0, -1).to(l.options())), tmask.to(l.options()), totals);
}

torch::Tensor bone_length_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                               const torch::Tensor& mask, const torch::Tensor& tmask,
                                const BatchTotals& totals) {
  check_person_joints(pred_joints, "BL prediction joints (B, T, 22, 3)");
  check_person_joints(tgt_joints, "BL target joints (B, T, 22, 3)");
  check_masks(pred_joints, mask, tmask);
  std::vector<torch::Tensor> bp, bt;
  for (const auto& [i, j] : motion::bones()) {
    bp.push_back((pred_joints.select(-2, i) - pred_joints.select(-2, j)).norm(2, -1));  // (B, T)
    bt.push_back((tgt_joints.select(-2, i) - tgt_joints.select(-2, j)).norm(2, -1));
  }
  auto l = (torch::stack(bp, -1) - torch::stack(bt, -1)).pow(2).mean(-1);  // (B, T)
  return over_batch(per_sample(l, mask.to(l.options())), tmask.to(l.options()), totals);
}

torch::Tensor foot_contact_loss(const torch::Tensor& pred_joints, const torch::Tensor& mask,
                                const torch::Tensor& tmask, const BatchTotals& totals,
                                const torch::Tensor& contact_joints) {
  check_person_joints(pred_joints, "FC prediction joints (B, T, 22, 3)");
  check_masks(pred_joints, mask, tmask);
  const bool given = contact_joints.defined();
  if (given) {
    check_person_joints(contact_joints, "FC contact joints (B, T, 22, 3)");
    LF_CHECK(contact_joints.sizes() == pred_joints.sizes(), "FC: the contact joints must have the prediction's shape");
  }
  auto opts = pred_joints.options();
  auto fids = torch::tensor(std::vector<int64_t>(kFootJoints.begin(), kFootJoints.end()),
                            torch::TensorOptions().dtype(torch::kInt64).device(pred_joints.device()));
  auto feet_velocity = [&](const torch::Tensor& joints) {  // (B, T, 22, 3) -> (B, T-1, 4, 3), (B, T-1, 4)
    auto feet = joints.index_select(2, fids);                         // (B, T, 4, 3)
    return std::make_pair(feet.slice(1, 1) - feet.slice(1, 0, -1), feet.slice(1, 0, -1).select(-1, 1));
  };
  auto [vel, height] = feet_velocity(pred_joints);                    // (B, T-1, 4, 3), (B, T-1, 4)
  auto [cvel, cheight] = given ? feet_velocity(contact_joints.to(opts).detach()) : std::make_pair(vel, height);
  const double ha = motion::kFootHeightThresh[0], hf = motion::kFootHeightThresh[1];
  auto h_thresh = torch::tensor({ha, hf, ha, hf}, torch::kFloat64).to(opts);  // same rounding as upstream
  auto v_thresh = torch::full({4}, kFootVelThresh, torch::kFloat64).to(opts);
  auto v2 = cvel.select(-1, 0).pow(2) + cvel.select(-1, 1).pow(2) + cvel.select(-1, 2).pow(2);
  auto contact = ((v2 < v_thresh) & (cheight < h_thresh)).to(opts.dtype());  // (B, T-1, 4), no gradient
  auto lv = vel.pow(2).mean(-1);                                              // (B, T-1, 4)
  auto l = (lv * contact).sum(-1) / (contact.sum(-1) + kMaskEps);             // (B, T-1)
  return over_batch(per_sample(l, mask.slice(1, 0, -1).to(opts)), tmask.to(opts), totals);
}

torch::Tensor penetration_loss(const torch::Tensor& pred_joints, const torch::Tensor& tgt_joints,
                               const torch::Tensor& mask, const torch::Tensor& tmask, const BatchTotals& totals) {
  LF_CHECK_SHAPE(pred_joints, {-1, -1, 2, motion::kNumJoints, kXyz}, "PEN prediction joints (B, T, 2, 22, 3)");
  LF_CHECK(tgt_joints.sizes() == pred_joints.sizes(), "PEN: the target joints must have the prediction's shape");
  check_masks(pred_joints, mask, tmask);
  const motion::CapsuleSet caps(motion::CapsuleConfig{}, pred_joints.device(), pred_joints.scalar_type());
  auto gaps = motion::capsule_gaps(pred_joints.select(2, 0), pred_joints.select(2, 1), caps);  // (B, T, 21, 21)
  auto l = torch::relu(-gaps).pow(2).sum({-2, -1});                                              // (B, T)
  torch::Tensor apart;                                                                            // (B, T)
  {
    torch::NoGradGuard no_grad;
    auto tj = tgt_joints.detach();
    apart = motion::penetration(tj.select(2, 0), tj.select(2, 1), caps).colliding.logical_not();
  }
  // Frames where the target overlaps count as 0 but stay in the per-sample mean over valid frames.
  return over_batch(per_sample(l * apart.to(l.options()), mask.to(l.options())), tmask.to(l.options()), totals);
}

LossTerms compute_losses(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& mask,
                         const torch::Tensor& timestep_mask, const motion::Normalizer& norm, const LossWeights& w,
                         const BatchTotals& totals) {
  LF_CHECK(pred.dim() == 3 || pred.dim() == 4, "compute_losses: prediction must be (B, T, 524) or (B, T, 2, 262)");
  const int64_t B = pred.size(0), T = pred.size(1);
  auto p = pred.reshape({B, T, 2, motion::kFeatDim});    // (B, T, 2, 262)
  LF_CHECK(target.numel() == p.numel(), "compute_losses: target must have the prediction's shape");
  auto g = target.reshape({B, T, 2, motion::kFeatDim});  // (B, T, 2, 262)
  auto m = mask.dim() == 3 ? mask.select(-1, 0) : mask;  // (B, T)
  auto opts = p.options();
  m = m.to(opts);
  auto tm = timestep_mask.to(opts);

  auto joints = [&](const torch::Tensor& x) {  // (B, T, 2, 262) -> (B, T, 2, 22, 3) metres
    return motion::slice(norm.denormalize(x), motion::kPos).reshape({B, T, 2, motion::kNumJoints, kXyz});
  };
  auto pj = joints(p), tj = joints(g);

  LossTerms r;
  r.simple = simple_loss(p, g, m, totals) * w.simple;
  r.dm = distance_map_loss(pj, tj, m, tm, totals) * w.dm;
  r.ja = joint_affinity_loss(pj, tj, m, tm, totals) * w.ja;
  r.ro = relative_orientation_loss(pj, tj, m, tm, totals) * w.ro;
  r.inter_total = r.simple + r.dm + r.ja + r.ro;
  auto person = [&](int64_t i, torch::Tensor& vel, torch::Tensor& bl, torch::Tensor& fc, torch::Tensor& sum) {
    auto pp = pj.select(2, i), tp = tj.select(2, i);  // (B, T, 22, 3)
    vel = velocity_loss(pp, tp, m, tm, totals) * w.vel;
    bl = bone_length_loss(pp, tp, m, tm, totals) * w.bl;
    fc = foot_contact_loss(pp, m, tm, totals, w.fc_target_contacts ? tp : torch::Tensor()) * w.fc;
    sum = vel + bl + fc;
  };
  person(0, r.vel_a, r.bl_a, r.fc_a, r.a);
  person(1, r.vel_b, r.bl_b, r.fc_b, r.b);
  r.pen = w.pen > 0 ? penetration_loss(pj, tj, m, tm, totals) * w.pen : torch::zeros({}, opts);
  r.total = r.a + r.b + r.inter_total + r.pen;
  return r;
}

torch::Tensor timestep_mask(const torch::Tensor& t, int64_t t_bar, torch::Dtype dtype) {
  LF_CHECK(t.dim() == 1, "timestep_mask: t must be (B,)");
  return (t <= t_bar).to(dtype);
}

torch::Tensor length_mask(const torch::Tensor& lengths, int64_t T) {
  LF_CHECK(lengths.dim() == 1, "length_mask: lengths must be (B,)");
  auto frames = torch::arange(T, torch::TensorOptions().dtype(torch::kInt64).device(lengths.device()));
  return (frames.unsqueeze(0) < lengths.to(torch::kInt64).unsqueeze(1)).to(torch::kFloat32);  // (B, T)
}

TrainingLossResult training_losses(const ModelFn& model, const diffusion::Schedule& schedule,
                                   const motion::Normalizer& norm, const torch::Tensor& x_start_raw,
                                   const torch::Tensor& t, const torch::Tensor& noise, const torch::Tensor& mask,
                                   const TrainingLossOptions& opt) {
  LF_CHECK_SHAPE(x_start_raw, {-1, -1, motion::kPairDim}, "training x_start (B, T, 524)");
  const int64_t B = x_start_raw.size(0), T = x_start_raw.size(1);
  LF_CHECK_SHAPE(t, {B}, "training timesteps t (B,)");
  LF_CHECK_SHAPE(noise, {B, T, motion::kPairDim}, "training noise (B, T, 524)");
  LF_CHECK_SHAPE(mask, {B, T}, "training frame mask (B, T)");
  LF_CHECK(t.min().item<int64_t>() >= 0 && t.max().item<int64_t>() < schedule.size(),
           "training timesteps must lie in [0, {}), got [{}, {}]", schedule.size(), t.min().item<int64_t>(),
           t.max().item<int64_t>());
  TrainingLossResult r;
  r.target = norm.normalize(x_start_raw);  // (B, T, 524)
  auto t_cpu = t.to(torch::kCPU).to(torch::kInt64);
  r.x_t = diffusion::q_sample(schedule, r.target, t_cpu.to(r.target.device()), noise.to(r.target.device()));
  auto t_model = torch::tensor(schedule.timestep_map, torch::kInt64).index_select(0, t_cpu);  // original t
  r.pred = model(r.x_t, t_model.to(r.target.device()), mask.to(r.target.options()));
  LF_CHECK_SHAPE(r.pred, {B, T, motion::kPairDim}, "model prediction x0 (B, T, 524)");
  auto tm = timestep_mask(t_model, opt.t_bar, r.pred.scalar_type());
  BatchTotals totals;
  if (opt.totals) totals = opt.totals(mask.sum().item<double>(), tm.sum().item<double>());
  r.terms = compute_losses(r.pred, r.target, mask, tm, norm, opt.weights, totals);
  return r;
}

torch::Tensor sample_timesteps(int64_t batch, int64_t num_steps, torch::Generator& gen) {
  LF_CHECK(batch > 0 && num_steps > 0, "sample_timesteps: batch ({}) and num_steps ({}) must be positive", batch,
           num_steps);
  return torch::randint(0, num_steps, {batch}, gen, torch::kInt64);
}

CondDropout mask_cond(const torch::Tensor& cond, double drop_prob, torch::Generator& gen) {
  LF_CHECK(cond.dim() == 2, "mask_cond: cond must be (B, W)");
  return mask_cond(cond, drop_prob, lf::rand({cond.size(0)}, gen, cond.device()));  // (B,)
}

CondDropout mask_cond(const torch::Tensor& cond, double drop_prob, const torch::Tensor& u) {
  LF_CHECK(cond.dim() == 2, "mask_cond: cond must be (B, W)");
  LF_CHECK_SHAPE(u, {cond.size(0)}, "mask_cond draws (B,)");
  LF_CHECK(drop_prob >= 0 && drop_prob <= 1, "mask_cond: drop probability must lie in [0, 1], got {}", drop_prob);
  CondDropout r;
  r.keep = (u.to(cond.device()) >= drop_prob).to(cond.scalar_type());  // 1 = kept
  r.cond = cond * r.keep.unsqueeze(1);
  return r;
}

}  // namespace lf::train
