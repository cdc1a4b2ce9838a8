#include "lf/guidance/adapter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "lf/core/cuda_graph.h"
#include "lf/core/error.h"
#include "lf/io/yaml_config.h"
#include "lf/kernels/adapter_ops.h"
#include "lf/motion/capsule.h"
#include "lf/guidance/ksa_losses.h"
#include "lf/guidance/ksa_objective.h"
#include "lf/guidance/pace_controller.h"
#include "lf/motion/features.h"
#include "lf/motion/temporal.h"
#include "lf/motion/vec3_detail.h"

namespace lf::guidance {
namespace {

using lf::motion::kFeatDim;
using lf::motion::kCoords;
constexpr double kMinHorizontal = 1e-6;  // below this the leader→follower direction is undefined (m)

/// L_joint + L_capsule (+ lambda L_velocity) on `frames` (B, T) bool; ja, jb (B, T, 22, 3) -> ().
torch::Tensor adapter_loss(const AdapterConfig& cfg, const torch::Tensor& ja, const torch::Tensor& jb,
                           const torch::Tensor& frames, const motion::CapsuleSet& caps) {
  auto l_joint = joint_hinge_loss(ja, jb, cfg.delta, frames) + capsule_hinge_loss(ja, jb, caps, cfg.capsule_margin, frames);
  if (cfg.lambda_velocity == 0 || ja.size(-3) < 2) return l_joint;
  return l_joint + cfg.lambda_velocity * velocity_similarity_loss(ja, jb, frames, kVelocityCosEps, cfg.velocity_margin);
}

/// The optimiser loop's numbers for lf's kernels (lf/kernels/adapter_ops.h).
lf::kernels::AdapterLoopParams loop_params(const AdapterConfig& cfg, bool smooth) {
  lf::kernels::AdapterLoopParams p;
  p.iters = cfg.iters;
  p.lr = cfg.lr;
  p.delta = cfg.delta;
  p.capsule_margin = cfg.capsule_margin;
  p.lambda_velocity = cfg.lambda_velocity;
  p.velocity_margin = cfg.velocity_margin;
  p.velocity_eps = kVelocityCosEps;
  p.norm_eps = motion::vec3::kNormEps;
  p.degenerate_len2 = motion::kDegenerateLen2;
  p.parallel_rel = motion::kParallelRel;
  if (smooth && cfg.smooth_sigma > 0) p.taps = lf::motion::gaussian_taps(cfg.smooth_sigma);
  const auto& bones = lf::motion::bones();
  for (size_t i = 0; i < bones.size() && i < p.parent.size(); ++i) {
    p.parent[i] = static_cast<int>(bones[i].first);
    p.child[i] = static_cast<int>(bones[i].second);
  }
  return p;
}

/// One pass's optimisation: in = {ja, jb (B, T, 22, 3) metres, colliding (B, T) bool, depth (B, T)
/// metres} -> {the follower's offset (B, T, 3), S before, S after ()}. No host reads, no randomness.
TensorList optimise(const AdapterConfig& cfg, const motion::CapsuleSet& caps, const TensorList& in) {
  const auto& ja = in[0];
  const auto& jb = in[1];
  const auto& colliding = in[2];
  const auto& depth = in[3];
  auto cf = colliding.to(torch::kFloat32).unsqueeze(-1);                          // (B, T, 1)
  // Reverse motion: along the horizontal leader→follower root direction by depth + push_m.
  auto dir = jb.select(-2, 0) - ja.select(-2, 0);                                 // (B, T, 3)
  dir.select(-1, 1).zero_();
  auto len = dir.norm(2, -1, true);                                               // (B, T, 1)
  auto fallback = torch::zeros_like(dir);
  fallback.select(-1, 0).fill_(1.0);
  dir = torch::where(len > kMinHorizontal, dir / len.clamp_min(kMinHorizontal), fallback);
  auto push = dir * (depth.unsqueeze(-1) + cfg.push_m) * cf;        // (B, T, 3)
  auto horiz = torch::ones({kCoords}, dir.options());
  horiz[1] = 0;
  // frames "colliding": only the colliding frames move (each on its own); "all": a smooth offset
  // off = G(u) over every frame (G the Gaussian over frames), the losses counted on the colliding
  // frames and their neighbours, so the follower's path bends instead of jumping.
  const bool smooth = cfg.frames == "all";
  auto loss_frames = colliding;                                                   // (B, T) bool
  if (smooth && cfg.dilate_frames > 0) {
    const int64_t w = 2 * cfg.dilate_frames + 1;
    loss_frames = torch::max_pool1d(colliding.to(torch::kFloat32).unsqueeze(1), {w}, {1}, {cfg.dilate_frames})
                      .squeeze(1) > 0.5;                                          // (B, T)
  }
  auto hc = smooth ? horiz.expand_as(push).clone() : horiz * cf;                  // (B, T, 3) free entries
  auto G = [&](const torch::Tensor& u) { return smooth ? lf::motion::gaussian_filter(u, cfg.smooth_sigma, 1) : u; };
  torch::Tensor off_final, loss_before, loss_after;                               // () each
  {
    // The gradient is closed-form (RigidOffsetObjective): fed to the optimiser, no graph per iteration.
    torch::NoGradGuard no_grad;
    loss_before = adapter_loss(cfg, ja, jb + G(push).unsqueeze(-2), loss_frames, caps);
    torch::Tensor var;                                                            // (B, T, 3) metres
    if (cfg.kernels == "auto" && ja.is_cuda()) {
      auto params = loop_params(cfg, smooth);
      if (ja.size(-3) < 2) params.taps.clear();  // gaussian_filter leaves one frame as it is
      // The joints are views of x0's channels (positions()): the kernels read them contiguous.
      const std::vector<torch::Tensor> loop_in{ja.contiguous(), jb.contiguous(), loss_frames.to(ja.scalar_type()),
                                               push, hc, caps.radius_sum};
      if (lf::kernels::adapter_loop_applies(params, loop_in))
        var = lf::kernels::adapter_loop(params, loop_in);  // lf's kernels: 2 launches per iteration
    }
    if (!var.defined()) {
      RigidOffsetObjective objective(ja, jb, loss_frames, caps,
                                     {cfg.delta, cfg.capsule_margin, cfg.lambda_velocity, cfg.velocity_margin});
      var = torch::zeros_like(push).requires_grad_(true);
      torch::optim::Adam opt(std::vector<torch::Tensor>{var}, torch::optim::AdamOptions(cfg.lr));
      for (int64_t i = 0; i < cfg.iters; ++i) {
        // d S(G(push + var·hc)) / d var = hc · G^T(∇S), G symmetric (up to the replicated edges).
        var.mutable_grad() = G(objective.grad(G(push + var * hc))) * hc;
        opt.step();
      }
    }
    off_final = G(push + var.detach() * hc);
    loss_after = adapter_loss(cfg, ja, jb + off_final.unsqueeze(-2), loss_frames, caps);
  }
  return {off_final, loss_before, loss_after};
}

/// The graphed optimise() for this configuration and device, shared by every Adapter of the process
/// (a chain is built per sample; one capture then serves them all).
TensorListFn graphed_optimiser(const AdapterConfig& cfg, const motion::CapsuleSet& caps,
                               std::shared_ptr<GraphStatus>& status) {
  // Every field of the config (its YAML form, so a field added later is part of the key) and the device.
  AdapterConfig fields = cfg;
  const std::string key = "adapter " + lf::io::to_yaml(fields) + caps.radius_sum.device().str();
  return shared_graphed(key, [&] { return TensorListFn([cfg, caps](const TensorList& x) { return optimise(cfg, caps, x); }); },
                        status);
}

}  // namespace

Adapter::Adapter(AdapterConfig cfg, int64_t leader, lf::motion::Normalizer normalizer,
                 const std::vector<int64_t>& timestep_map, int64_t diffusion_steps)
    : cfg_(std::move(cfg)), leader_(leader), follower_(1 - leader), norm_(std::move(normalizer)) {
  cfg_.validate();
  LF_CHECK(leader == 0 || leader == 1, "adapter: leader person: got {}, expected 0 or 1 (one leader)", leader);
  steps_ = spread_steps(window_steps(cfg_.window, cfg_.window_unit, timestep_map, diffusion_steps), cfg_.num_steps);
}

void Adapter::to_device(torch::Device d, torch::ScalarType dtype) const {
  if (device_ && *device_ == d && caps_d_->radius_sum.scalar_type() == dtype) return;
  norm_d_ = norm_.to(d);
  caps_d_.emplace(cfg_.capsules, d, dtype);
  device_ = d;
}

torch::Tensor Adapter::loss(const torch::Tensor& ja, const torch::Tensor& jb, const torch::Tensor& frames,
                            const motion::CapsuleSet& caps) const {
  return adapter_loss(cfg_, ja, jb, frames, caps);  // ja, jb (B, T, 22, 3); frames (B, T) bool
}

std::pair<torch::Tensor, torch::Tensor> Adapter::pair_joints_grad(const torch::Tensor& x0) const {
  LF_CHECK(x0.dim() == 3 && x0.size(2) == 2 * kFeatDim, "adapter: x0 must be (B, T, 524), got {}", lf::detail::shape_str(x0.sizes().vec()));
  to_device(x0.device(), x0.scalar_type());
  const auto& norm = *norm_d_;
  auto ja = lf::motion::positions(norm.denormalize(x0.narrow(-1, leader_ * kFeatDim, kFeatDim)));  // (B, T, 22, 3)
  auto jb = lf::motion::positions(norm.denormalize(x0.narrow(-1, follower_ * kFeatDim, kFeatDim)));
  return {ja, jb};
}

std::pair<torch::Tensor, torch::Tensor> Adapter::pair_joints(const torch::Tensor& x0) const {
  auto [ja, jb] = pair_joints_grad(x0);
  return {ja.detach(), jb.detach()};
}

torch::Tensor Adapter::steer_loss(const torch::Tensor& x0) const {
  auto [ja, jb] = pair_joints_grad(x0);                                                  // (B, T, 22, 3)
  return (capsule_hinge_terms(ja, jb, *caps_d_, cfg_.capsule_margin) + joint_hinge_terms(ja, jb, cfg_.delta))
      .sum(1);                                                                           // (B, T) -> (B,)
}

torch::Tensor Adapter::adapt(const torch::Tensor& x0, AdapterResult* result, bool edit_velocity) const {
  auto [ja, jb] = pair_joints(x0);
  auto pen = motion::penetration(ja, jb, *caps_d_);
  AdapterResult r;
  r.collision_frames_before = pen.colliding.sum().item<int64_t>();                // synchronises once
  if (r.collision_frames_before == 0) {
    if (result) *result = r;
    return x0.clone();
  }
  auto [out, summary] = finish(x0, ja, jb, pen, edit_velocity);
  auto h = summary.to(torch::kCPU);                                              // the second and last read
  auto a = h.accessor<double, 1>();
  r.collision_frames_after = static_cast<int64_t>(std::lround(a[1]));
  r.loss_before = a[2];
  r.loss_after = a[3];
  if (result) *result = r;
  return out;
}

std::pair<torch::Tensor, torch::Tensor> Adapter::finish(const torch::Tensor& x0, const torch::Tensor& ja,
                                                        const torch::Tensor& jb, const motion::Penetration& pen,
                                                        bool edit_velocity) const {
  const auto& norm = *norm_d_;
  const auto& caps = *caps_d_;
  auto std_all = norm.std().to(torch::kFloat32);                                  // (262)
  auto out = x0.clone();                                                          // (B, T, 524)
  const auto& colliding = pen.colliding;                                          // (B, T) bool
  // The optimisation itself reads nothing back: on CUDA it is replayed from a captured graph.
  const TensorList in{ja, jb, colliding, pen.depth_per_frame};
  const TensorList res = cfg_.cuda_graph && x0.is_cuda() ? graphed_optimiser(cfg_, caps, graph_status_)(in)
                                                         : optimise(cfg_, caps, in);
  const auto& off_final = res[0];                                                 // (B, T, 3); 0 where nothing collides
  auto fb_new = out.narrow(-1, follower_ * kFeatDim, kFeatDim);                   // (B, T, 262) view
  auto delta = offset_delta(off_final, /*rigid=*/true);                          // (B, T, 262)
  if (!edit_velocity) delta.narrow(-1, lf::motion::kVel.begin, lf::motion::kVel.size()).zero_();
  fb_new.add_(delta / std_all);
  auto jb_new = lf::motion::positions(norm.denormalize(fb_new));
  // Do no harm: a sample whose colliding frames would grow keeps its x0 (per sample, on the device).
  auto per_after = motion::penetration(ja, jb_new, caps).colliding.sum(-1);       // (B)
  auto per_before = colliding.sum(-1);                                            // (B)
  auto worse = per_after > per_before;                                            // (B) bool
  out = torch::where(worse.view({-1, 1, 1}), x0, out);
  auto after = torch::where(worse, per_before, per_after).sum().to(torch::kFloat64);
  auto summary = torch::stack({per_before.sum().to(torch::kFloat64), after, res[1].to(torch::kFloat64),
                               res[2].to(torch::kFloat64)});                      // (4)
  return {out, summary};
}

void Adapter::after_model(lf::diffusion::StepState& s) {
  if (!cfg_.edit) return;
  if (std::find(steps_.begin(), steps_.end(), s.k) == steps_.end()) return;
  const bool edit_velocity = cfg_.edit_velocity == "every" || s.k == 0;
  auto st = StepStats::at("adapter", s.iteration, s.k, s.t);
  auto [ja, jb] = pair_joints(s.x0);
  auto pen = motion::penetration(ja, jb, *caps_d_);
  // skip_clear: one host read per run (on CUDA it waits for the queue); a clear pair is left as it is
  // and its record says so. Otherwise nothing is read inside the step loop: the optimiser runs
  // whether or not the pair collides (leaving a clear pair bit for bit), the statistics are read in
  // stats().
  if (cfg_.skip_clear && !pen.colliding.any().item<bool>()) {
    stats_.push_back(st);
    return;
  }
  auto [edited, summary] = finish(s.x0, ja, jb, pen, edit_velocity);
  if (cfg_.carry_edit) s.x_t = s.x_t + (edited - s.x0) * std::sqrt(s.alpha_bar);
  s.x0 = edited;
  stats_.push_back(st);
  pending_.push_back({stats_.size() - 1, summary});
}

const std::vector<StepStats>& Adapter::stats() const {
  if (pending_.empty()) return stats_;
  std::vector<torch::Tensor> all;
  for (const auto& p : pending_) all.push_back(p.summary);
  auto h = torch::stack(all).to(torch::kCPU);                                    // (N, 4): one host read
  auto a = h.accessor<double, 2>();
  for (size_t i = 0; i < pending_.size(); ++i) {
    auto& st = stats_[pending_[i].index];
    const auto n = static_cast<int64_t>(i);
    st.collision_frames_before = static_cast<int64_t>(std::lround(a[n][0]));
    st.collision_frames_after = static_cast<int64_t>(std::lround(a[n][1]));
    st.optimised = st.collision_frames_before > 0;
    st.loss_before = st.optimised ? a[n][2] : 0.0;
    st.loss_after = st.optimised ? a[n][3] : 0.0;
  }
  pending_.clear();
  return stats_;
}

}  // namespace lf::guidance
