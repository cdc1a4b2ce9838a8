// lf/guidance/pace_edit.cpp — the Pace Controller's per-step x0 edit as a tensor function (see
// pace_edit.h); the graphs are shared process-wide like the adapter's optimiser.
#include "lf/guidance/pace_edit.h"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "lf/core/error.h"
#include "lf/guidance/pace_controller.h"
#include "lf/io/yaml_config.h"
#include "lf/kernels/fused_ops.h"
#include "lf/kernels/pace_ops.h"
#include "lf/motion/bone_lengths.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"
#include "lf/motion/temporal.h"

namespace lf::guidance {
namespace {

using lf::motion::kCoords;
using lf::motion::kFeatDim;
constexpr size_t kNumInputs = 7;  // x0, x_t, sqrt_abar, points, mask, mean, std

/// person p's (B, T, 262) slice of a (B, T, 524) tensor (a view).
torch::Tensor person_part(const torch::Tensor& x, int64_t p) { return x.narrow(-1, p * kFeatDim, kFeatDim); }

/// The normalisation statistics as plain tensors: lf::motion::Normalizer's arithmetic without its
/// constructor's checks, which read the device (they ran when the controller's normaliser was made).
struct PlainStats {
  torch::Tensor mean, std;  // (262)
  torch::Tensor denormalize(const torch::Tensor& x) const { return x * std.to(x.options()) + mean.to(x.options()); }
};

/// (4) on x0's device: Σ squared root error (m²), constrained entries, Σ root distance (m), constrained frames.
torch::Tensor error_sums(const torch::Tensor& x0, const torch::Tensor& points, const torch::Tensor& mask,
                         const PlainStats& st, const std::vector<int64_t>& leaders) {
  auto sums = torch::zeros({4}, x0.options().dtype(torch::kFloat32));                  // (4)
  for (int64_t p : leaders) {
    auto root = st.denormalize(person_part(x0, p)).narrow(-1, 0, kCoords);                 // (B, T, 3)
    auto tgt = points.select(1, p);
    auto m = mask.select(1, p).to(torch::kFloat32);
    auto e = torch::where(m > 0, root - tgt, torch::zeros_like(tgt));
    auto fm = m.amax(-1);                                                             // (B, T)
    sums = sums + torch::stack({e.pow(2).sum(), m.sum(), (e.pow(2).sum(-1).sqrt() * fm).sum(), fm.sum()});
  }
  return sums;
}

/// The skeleton term: feat (B, T, 262) denormalised -> (B, T, 262) change toward the sample's
/// median bone lengths by bone_weight. Positions only: the per-frame corrections fed through the
/// velocity channels (std ~1 cm/frame) made the update diverge on the built-in model (bone-length
/// std 24 cm; docs/guidance.md).
torch::Tensor skeleton_delta(const torch::Tensor& feat, double bone_weight) {
  auto pos = lf::motion::positions(feat);                                         // (B, T, 22, 3)
  auto ref = std::get<0>(lf::motion::tree_bone_lengths(pos).median(1, /*keepdim=*/true));  // (B, 1, 21)
  auto d = (lf::motion::fix_bone_lengths(pos, ref) - pos) * bone_weight;          // (B, T, 22, 3)
  auto delta = torch::zeros_like(feat);                                           // (B, T, 262)
  lf::motion::positions(delta).copy_(d);
  return delta;
}

/// The floor term: a vertical offset per frame (smoothed like the path offset) moving the lowest
/// foot joint toward y = 0 by floor_weight: a walking body has a foot on the ground in every frame.
torch::Tensor floor_delta(const torch::Tensor& feat, const PaceControllerConfig& cfg, bool edit_velocity) {
  auto lowest = lf::motion::lowest_foot_height(lf::motion::positions(feat));       // (B, T)
  auto dy = lf::motion::gaussian_filter(-lowest * cfg.floor_weight, cfg.smooth_sigma, 1);  // (B, T)
  auto off = torch::stack({torch::zeros_like(dy), dy, torch::zeros_like(dy)}, -1);  // (B, T, 3)
  auto delta = offset_delta(off, /*rigid=*/true);                                // (B, T, 262)
  if (!edit_velocity) lf::motion::velocities(delta).zero_();
  return delta;
}

/// The optimised root offset of one leader: root, tgt (B, T, 3) metres, mf (B, T, 3) 0/1.
torch::Tensor optimised_offset(const PaceControllerConfig& cfg, const torch::Tensor& root, const torch::Tensor& tgt,
                               const torch::Tensor& mf) {
  if (cfg.optimizer == "sgd") {
    // SGD on the quadratic loss in closed form: each iteration scales the residual (root + off -
    // target) of a constrained coordinate by (1 - 2 lr), so n iterations from off = 0 give
    // off = -(1 - (1 - 2 lr)^n) (root - target) there and 0 elsewhere (the loop's result, no loop).
    const double keep = std::pow(1.0 - 2.0 * cfg.opt_lr, static_cast<double>(cfg.opt_iters));
    return (tgt - root) * mf * (1.0 - keep);                                      // (B, T, 3)
  }
  // The loss is quadratic: its gradient is fed to the optimiser directly, no graph per iteration.
  torch::NoGradGuard no_grad;
  auto off = torch::zeros_like(root).requires_grad_(true);                       // (B, T, 3) metres
  torch::optim::Adam opt(std::vector<torch::Tensor>{off}, torch::optim::AdamOptions(cfg.opt_lr));
  for (int64_t i = 0; i < cfg.opt_iters; ++i) {
    off.mutable_grad() = pace_loss_grad(root, off, tgt, mf);
    opt.step();
  }
  return off.detach();
}

}  // namespace

torch::Tensor turn_delta(const torch::Tensor& feat, const torch::Tensor& tgt, const torch::Tensor& frame_w,
                         const PaceControllerConfig& cfg, bool edit_velocity) {
  auto pos = lf::motion::positions(feat);                                         // (B, T, 22, 3)
  auto root = pos.select(2, lf::motion::kRootJoint);                              // (B, T, 3)
  // Horizontal (x, z) parts without an index tensor: nothing is copied from the host, so the term
  // can be captured in the CUDA graph.
  auto xz = [](const torch::Tensor& v) { return torch::stack({v.select(-1, 0), v.select(-1, 2)}, -1); };
  // Headings as speed-weighted unit vectors, smoothed: a slow or standing frame has a short vector
  // and hardly turns; the sways of a step average out.
  auto smooth = [&](const torch::Tensor& v) { return lf::motion::gaussian_filter(v, cfg.turn_sigma, 1); };
  auto own = smooth(lf::motion::frame_rate(xz(root), 1));                         // (B, T, 2) m/frame
  auto path = smooth(lf::motion::frame_rate(xz(tgt), 1) * frame_w);               // (B, T, 2)
  auto own_a = torch::atan2(own.select(-1, 1), own.select(-1, 0));                // (B, T)
  auto path_a = torch::atan2(path.select(-1, 1), path.select(-1, 0));
  auto d = path_a - own_a;
  d = torch::atan2(torch::sin(d), torch::cos(d));                                 // wrapped to (-pi, pi]
  // Weight: each heading counts in full from kFullRate up, less below (a near-standing walk's heading
  // is noise); constrained frames only; at most turn_max_step per step, so that a walk heading away
  // from the path turns over several steps rather than flipping at one.
  constexpr double kFullRate = 0.01;                                               // m/frame (0.3 m/s)
  const double max_turn = cfg.turn_max_step;
  auto sure = (own.norm(2, -1) / kFullRate).clamp_max(1.0) * (path.norm(2, -1) / kFullRate).clamp_max(1.0);
  auto theta = (d * sure * frame_w.squeeze(-1) * cfg.turn_weight).clamp(-max_turn, max_turn).unsqueeze(-1);  // (B, T, 1)
  auto c = torch::cos(theta), s = torch::sin(theta);
  auto rel = pos - root.unsqueeze(2);                                             // (B, T, 22, 3)
  auto rx = rel.select(-1, 0), rz = rel.select(-1, 2);
  auto turned = torch::stack({rx * c - rz * s, rel.select(-1, 1), rx * s + rz * c}, -1);  // about the vertical axis
  auto dpos = turned - rel;                                                       // (B, T, 22, 3)
  auto delta = torch::zeros_like(feat);                                           // (B, T, 262)
  lf::motion::positions(delta).copy_(dpos);
  if (edit_velocity) {  // v[t] = p[t+1] - p[t]: the velocities change by the change's rate
    auto flat = dpos.flatten(2);                                                  // (B, T, 66)
    lf::motion::velocities(delta).copy_(lf::motion::frame_rate(flat, 1).view_as(dpos));
  }
  return delta;
}

namespace {
std::optional<lf::kernels::PaceEditParams> pace_kernel_params(const PaceControllerConfig& cfg,
                                                              const std::vector<int64_t>& leaders,
                                                              const PaceEditFlags& flags) {
  // What lf's kernels cover: the closed-form SGD offset smoothed over frames, rigid or root, the
  // skeleton term; the turn term, the floor term and Adam run LibTorch's ops.
  const bool floor_runs = flags.body && cfg.floor_weight > 0 && flags.floor;
  if (cfg.kernels != "auto" || !lf::kernels::lf_kernels_built() || cfg.optimizer != "sgd" || cfg.turn_weight > 0 ||
      floor_runs || !(cfg.smooth_sigma > 0))
    return std::nullopt;
  lf::kernels::PaceEditParams p;
  p.leaders = leaders;
  for (size_t j = 0; j < p.parents.size(); ++j) p.parents[j] = j == 0 ? 0 : lf::motion::kParents[j];
  p.rigid = cfg.mode == "rigid";
  p.edit_velocity = p.rigid && flags.edit_velocity;
  p.late = flags.late;
  p.carry_edit = cfg.carry_edit;
  p.keep_complement = 1.0 - std::pow(1.0 - 2.0 * cfg.opt_lr, static_cast<double>(cfg.opt_iters));  // as optimised_offset
  p.late_scale = cfg.late_scale;
  p.bone_weight = flags.body ? cfg.bone_weight : 0.0;
  p.taps = lf::motion::gaussian_taps(cfg.smooth_sigma);
  return p;
}
}  // namespace

std::optional<TensorList> pace_edit_on_lf_kernels(const PaceControllerConfig& cfg, const std::vector<int64_t>& leaders,
                                                  const PaceEditFlags& flags, const TensorList& in) {
  if (in.empty() || !in[0].is_cuda()) return std::nullopt;
  const auto p = pace_kernel_params(cfg, leaders, flags);
  if (!p || !lf::kernels::fused_pace_edit_applies(*p, in)) return std::nullopt;
  return lf::kernels::fused_pace_edit(*p, in);
}

TensorList pace_edit(const PaceControllerConfig& cfg, const std::vector<int64_t>& leaders, const PaceEditFlags& flags,
                     const TensorList& in) {
  LF_CHECK(in.size() == kNumInputs, "pace_edit: got {} inputs, expected {}", in.size(), kNumInputs);
  if (auto fused = pace_edit_on_lf_kernels(cfg, leaders, flags, in)) return std::move(*fused);
  const auto& x0_in = in[0];                                                      // (B, T, 524)
  const auto& x_t = in[1];                                                        // (B, T, 524)
  const auto& sqrt_abar = in[2];                                                  // (1)
  const auto& points = in[3];                                                     // (B, 2, T, 3)
  const auto& mask = in[4];                                                       // (B, 2, T, 3) bool
  const PlainStats st{in[5], in[6]};
  const bool rigid = cfg.mode == "rigid";
  auto std_all = st.std.to(torch::kFloat32);                                      // (262)
  auto sums_before = error_sums(x0_in, points, mask, st, leaders);                // (4)
  auto x0 = x0_in.clone();                                                        // (B, T, 524)
  for (int64_t p : leaders) {
    auto xl = person_part(x0, p);                                                      // (B, T, 262) view
    auto tgt = points.select(1, p);
    auto mf = mask.select(1, p).to(torch::kFloat32);
    if (cfg.turn_weight > 0)  // first, so that the path offset below carries the turned body
      xl.add_(turn_delta(st.denormalize(xl), tgt, mf.amax(-1, true), cfg, rigid && flags.edit_velocity) / std_all);
    auto root = st.denormalize(xl).narrow(-1, 0, kCoords).detach();              // (B, T, 3)
    auto off_final = optimised_offset(cfg, root, tgt, mf);
    // A smooth offset over frames (normalised: a lone constrained frame keeps its correction),
    // scaled down after the window so that the network's own late x0 is kept.
    auto frame_w = mf.amax(-1, true);                                              // (B, T, 1)
    auto off = lf::motion::masked_gaussian_filter(off_final * mf, frame_w, cfg.smooth_sigma, 1);  // (B, T, 3)
    if (flags.late) off = off * cfg.late_scale;
    auto delta = offset_delta(off, rigid);
    if (rigid && !flags.edit_velocity) lf::motion::velocities(delta).zero_();
    xl.add_(delta / std_all);
    if (flags.body) {
      if (cfg.bone_weight > 0) xl.add_(skeleton_delta(st.denormalize(xl), cfg.bone_weight) / std_all);
      if (cfg.floor_weight > 0 && flags.floor)
        xl.add_(floor_delta(st.denormalize(xl), cfg, flags.edit_velocity) / std_all);
    }
  }
  // carry_edit: x_t moves with x0 so that the DDIM update keeps the network's noise estimate.
  auto x_t_out = cfg.carry_edit ? x_t + (x0 - x0_in) * sqrt_abar : x_t;
  return {x0, x_t_out, torch::stack({sums_before, error_sums(x0, points, mask, st, leaders)})};  // sums (2, 4)
}

TensorListFn graphed_pace_edit(const PaceControllerConfig& cfg, const std::vector<int64_t>& leaders,
                               const PaceEditFlags& flags, const torch::Device& device,
                               std::shared_ptr<GraphStatus>& status) {
  // Every field of the config (its YAML form, so a field added later is part of the key), the
  // leaders, the flags and the device.
  PaceControllerConfig fields = cfg;
  std::string key = "pace " + lf::io::to_yaml(fields) + device.str();
  for (int64_t p : leaders) key += " leader" + std::to_string(p);
  key += std::string(flags.late ? " late" : "") + (flags.edit_velocity ? " vel" : "") + (flags.body ? " body" : "") +
         (flags.floor ? " floor" : "");
  return shared_graphed(key, [&] {
    return TensorListFn([cfg, leaders, flags](const TensorList& x) { return pace_edit(cfg, leaders, flags, x); });
  }, status);
}

}  // namespace lf::guidance
