#include "lf/guidance/pace_controller.h"

#include <cmath>
#include <optional>
#include <utility>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/guidance/pace_edit.h"
#include "lf/guidance/steer.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"
#include "lf/motion/temporal.h"

namespace lf::guidance {
namespace {

using lf::motion::kFeatDim;
constexpr int64_t kJoints = lf::motion::kNumJoints;
using lf::motion::kCoords;
using lf::motion::kPersons;

/// person p's (B, T, 262) slice of a (B, T, 524) tensor (a view).
torch::Tensor person(const torch::Tensor& x, int64_t p) { return x.narrow(-1, p * kFeatDim, kFeatDim); }

}  // namespace

std::vector<int64_t> leader_persons(const std::string& leader) {
  if (leader == "1") return {0};
  if (leader == "2") return {1};
  LF_CHECK(leader == "both", "pace.leader: got \"{}\", expected one of 1, 2, both", leader);
  return {0, 1};
}

torch::Tensor offset_delta(const torch::Tensor& offset, bool rigid) {
  LF_CHECK(offset.dim() >= 2 && offset.size(-1) == kCoords, "offset_delta: offset must be (..., T, 3), got {}",
           lf::detail::shape_str(offset.sizes().vec()));
  auto lead = offset.sizes().vec();
  lead.pop_back();                                   // (..., T)
  auto zeros_of = [&](int64_t width) {
    auto shape = lead;
    shape.push_back(width);
    return torch::zeros(shape, offset.options());
  };
  if (!rigid) return torch::cat({offset, zeros_of(kFeatDim - kCoords)}, -1);  // (..., T, 262)
  std::vector<int64_t> rep(static_cast<size_t>(offset.dim()), 1);
  rep.back() = kJoints;
  auto pos_d = offset.repeat(rep);                                           // (..., T, 66)
  auto vel_d = lf::motion::frame_rate(offset, -2).repeat(rep);              // (..., T, 66)
  const int64_t rest = kFeatDim - 2 * kJoints * kCoords;
  return torch::cat({pos_d, vel_d, zeros_of(rest)}, -1);                     // (..., T, 262)
}

PaceController::PaceController(PaceControllerConfig cfg, PaceTargets targets, lf::motion::Normalizer normalizer,
                               const std::vector<int64_t>& timestep_map, int64_t diffusion_steps, uint64_t seed)
    : cfg_(std::move(cfg)), targets_(std::move(targets)), norm_(std::move(normalizer)),
      gen_(lf::make_generator(seed)) {
  cfg_.validate();
  leaders_ = leader_persons(cfg_.leader);
  rigid_ = cfg_.mode == "rigid";
  LF_CHECK(cfg_.mode == "rigid" || cfg_.mode == "root", "pace.mode: got \"{}\", expected root or rigid", cfg_.mode);
  LF_CHECK(targets_.points.defined() && targets_.points.dim() == 4 && targets_.points.size(1) == kPersons &&
               targets_.points.size(3) == kCoords,
           "pace targets: points must be (B, 2, T, 3), got {}",
           lf::detail::shape_str(targets_.points.defined() ? targets_.points.sizes().vec() : std::vector<int64_t>{}));
  LF_CHECK(targets_.mask.defined() && targets_.mask.sizes() == targets_.points.sizes(),
           "pace targets: mask must have the shape of points {}", lf::detail::shape_str(targets_.points.sizes().vec()));
  targets_.points = targets_.points.to(torch::kFloat32);
  targets_.mask = targets_.mask.to(torch::kBool);
  targets_.points = torch::where(targets_.mask, targets_.points, torch::zeros_like(targets_.points));
  in_window_ = window_steps(cfg_.window, cfg_.window_unit, timestep_map, diffusion_steps);
  in_steer_.assign(timestep_map.size(), false);
  for (int64_t k : spread_steps(window_steps(cfg_.steer_window, cfg_.window_unit, timestep_map, diffusion_steps),
                                cfg_.steer_num_steps))
    in_steer_[static_cast<size_t>(k)] = true;
}

bool PaceController::in_window(int64_t k) const {
  return k >= 0 && k < static_cast<int64_t>(in_window_.size()) && in_window_[static_cast<size_t>(k)];
}

bool PaceController::after_window(int64_t k) const {
  for (int64_t j = k; j < static_cast<int64_t>(in_window_.size()); ++j)
    if (in_window_[static_cast<size_t>(j)]) return !in_window(k);  // a window step came before k
  return false;
}

StepStats& PaceController::stats_for(const lf::diffusion::StepState& s) {
  if (stats_.empty() || stats_.back().iteration != s.iteration) {
    stats_.push_back(StepStats::at("pace", s.iteration, s.k, s.t));
  }
  return stats_.back();
}

void PaceController::to_device(torch::Device d) {
  if (device_ && *device_ == d) return;
  graphed_edits_.clear();  // graphs are per device
  norm_d_ = norm_.to(d);
  points_d_ = targets_.points.to(d);
  mask_d_ = targets_.mask.to(d);
  device_ = d;
}

torch::Tensor pace_loss(const torch::Tensor& root, const torch::Tensor& off, const torch::Tensor& tgt,
                        const torch::Tensor& mask) {
  return ((root + off - tgt) * mask).pow(2).sum();
}

torch::Tensor pace_loss_grad(const torch::Tensor& root, const torch::Tensor& off, const torch::Tensor& tgt,
                             const torch::Tensor& mask) {
  return 2 * ((root + off - tgt) * mask) * mask;
}

std::vector<bool> PaceController::steer_steps() const {
  return cfg_.steer_iters > 0 ? in_steer_ : std::vector<bool>(in_steer_.size(), false);
}

void PaceController::before_model(lf::diffusion::StepState& s) {
  const bool steer_here = cfg_.steer_iters > 0 && s.k >= 0 && s.k < static_cast<int64_t>(in_steer_.size()) &&
                          in_steer_[static_cast<size_t>(s.k)];
  if (!in_window(s.k) && !steer_here) return;
  LF_CHECK(s.x_t.dim() == 3 && s.x_t.size(2) == kPersons * kFeatDim && s.x_t.size(0) == targets_.points.size(0) &&
               s.x_t.size(1) == targets_.points.size(2),
           "pace: x_t {} does not match the targets (B, 2, T, 3) = {}", lf::detail::shape_str(s.x_t.sizes().vec()),
           lf::detail::shape_str(targets_.points.sizes().vec()));
  if (in_window(s.k)) replace(s);
  if (steer_here) steer(s);
}

void PaceController::steer(lf::diffusion::StepState& s) {
  const auto* denoise = cfg_.steer_branch == "cond" && s.denoise_cond != nullptr ? s.denoise_cond : s.denoise;
  LF_CHECK(denoise != nullptr && static_cast<bool>(*denoise),
           "pace.steer_iters: the sampler gave the hook no differentiable denoiser (StepState::denoise)");
  to_device(s.x_t.device());
  auto t = torch::full({s.x_t.size(0)}, s.t, torch::TensorOptions().dtype(torch::kLong).device(s.x_t.device()));
  auto loss = [this](const torch::Tensor& x0) {
    auto l = root_loss(x0);                                                          // (B,)
    for (const auto& extra : extra_steer_losses_) l = l + extra(x0);
    return l;
  };
  auto r = steer_through_network(*denoise, s.x_t, t, loss, cfg_.steer_rate, cfg_.steer_iters, cfg_.steer_max_step);
  s.x_t = r.x_t.to(s.x_t.scalar_type());
  auto& st = stats_for(s);
  st.steered = true;
  st.steer_loss_before = r.loss_before;
}

torch::Tensor PaceController::root_loss(const torch::Tensor& x0) const {
  auto l = torch::zeros({x0.size(0)}, x0.options().dtype(torch::kFloat32));          // (B,)
  for (int64_t p : leaders_) {
    auto root = norm_d_->denormalize(person(x0, p).to(torch::kFloat32)).narrow(-1, 0, kCoords);  // (B, T, 3)
    auto m = mask_d_.select(1, p).to(torch::kFloat32);
    l = l + ((root - points_d_.select(1, p)) * m).pow(2).sum({1, 2});
  }
  return l;
}

void PaceController::replace(lf::diffusion::StepState& s) {
  const auto dev = s.x_t.device();
  to_device(dev);
  const auto& norm = *norm_d_;
  auto x = s.x_t.clone();                                                         // (B, T, 524)
  const double sa = std::sqrt(s.alpha_bar), s1 = std::sqrt(1.0 - s.alpha_bar);
  const bool have_prev = last_x0_.defined() && last_x0_.sizes() == s.x_t.sizes();
  const bool have_ref = rigid_ && have_prev;
  const bool shift = cfg_.noise == "shift";
  for (int64_t p : leaders_) {
    auto xl = person(x, p);                                                       // (B, T, 262) view
    auto tgt = points_d_.select(1, p);                                            // (B, T, 3)
    auto mb = mask_d_.select(1, p);                                               // (B, T, 3) bool
    const int64_t B = tgt.size(0), T = tgt.size(1);
    // Clean values F (denormalised) of the constrained dims, and which dims those are.
    torch::Tensor feat, dims;                                                     // (B, T, 262)
    if (have_ref) {
      // rigid: the previous x0's leader moved so that its root lands on the target (all 22 joints,
      // velocities consistent); constrained: every joint's coordinate c where mask[t, c].
      auto ref = norm.denormalize(person(last_x0_, p));
      auto off = torch::where(mb, tgt - ref.narrow(-1, 0, kCoords), torch::zeros_like(tgt));
      feat = ref + offset_delta(off, true);
      dims = torch::cat({mb.repeat({1, 1, kJoints}), torch::zeros({B, T, kFeatDim - kJoints * kCoords}, mb.options())},
                        -1);
    } else {
      // root mode (or the first rigid step without a previous x0): the root coordinates only.
      feat = torch::cat({tgt, torch::zeros({B, T, kFeatDim - kCoords}, tgt.options())}, -1);
      dims = torch::cat({mb, torch::zeros({B, T, kFeatDim - kCoords}, mb.options())}, -1);
    }
    auto value = norm.normalize(feat);                                           // (B, T, 262)
    if (cfg_.noised_target && shift && have_prev) {
      // x_t = sqrt(abar) x0 + sqrt(1 - abar) eps: move x0's part to the target, keep the noise.
      value = xl + (value - person(last_x0_, p)) * sa;
    } else if (cfg_.noised_target) {
      value = value * sa + lf::randn({B, T, kFeatDim}, gen_, dev) * s1;          // q_sample at t, fresh noise
    }
    xl.copy_(torch::where(dims, value, xl));
  }
  s.x_t = x;
  stats_for(s).replaced = true;
}

void PaceController::after_model(lf::diffusion::StepState& s) {
  if (!stats_.empty() && stats_.back().iteration == s.iteration && stats_.back().steered)
    stats_.back().steer_loss_after = root_loss(s.x0).sum().item<double>();  // the model's x0 at the steered x_t
  const bool run = cfg_.opt_iters > 0 && (cfg_.opt_steps == "all" || in_window(s.k));
  if (!run) {
    last_x0_ = s.x0.detach();
    return;
  }
  const auto dev = s.x0.device();
  to_device(dev);
  // edit_velocity final: velocities follow the edits only on the returned x0 (k = 0); on the
  // random-weight golden model per-frame offsets of metres fed back through the velocity
  // channels make the DDIM update diverge. Smooth offsets of a trained model can edit them always.
  PaceEditFlags flags;
  flags.late = after_window(s.k);
  flags.edit_velocity = cfg_.edit_velocity == "every" || s.k == 0;
  flags.body = s.k >= cfg_.body_min_step;
  flags.floor = flags.body && cfg_.floor_weight > 0 && s.k <= cfg_.floor_max_step;  // no graph of its own when off
  // Filled on the device: a host-to-device copy would wait for the stream.
  auto sqrt_abar = torch::full({1}, std::sqrt(s.alpha_bar), torch::TensorOptions().dtype(torch::kFloat32).device(dev));
  const TensorList in{s.x0, s.x_t, sqrt_abar, points_d_, mask_d_, norm_d_->mean(), norm_d_->std()};
  TensorList out;
  std::optional<TensorList> fused;  // on CUDA, lf's kernels where they cover the step (no graph needed)
  if (cfg_.cuda_graph && dev.is_cuda()) fused = pace_edit_on_lf_kernels(cfg_, leaders_, flags, in);
  if (fused) {
    out = std::move(*fused);
  } else if (cfg_.cuda_graph && dev.is_cuda()) {
    // Looked up once per flag combination (the process-wide key is the config's YAML form).
    const int bits = (flags.late ? 1 : 0) | (flags.edit_velocity ? 2 : 0) | (flags.body ? 4 : 0) | (flags.floor ? 8 : 0);
    auto it = graphed_edits_.find(bits);
    if (it == graphed_edits_.end()) {
      std::shared_ptr<GraphStatus> status;
      it = graphed_edits_.emplace(bits, graphed_pace_edit(cfg_, leaders_, flags, dev, status)).first;
      graph_statuses_.push_back(status);
    }
    out = it->second(in);
  } else {
    out = pace_edit(cfg_, leaders_, flags, in);
  }
  s.x0 = out[0];
  s.x_t = out[1];
  last_x0_ = out[0];
  auto& st = stats_for(s);
  st.optimised = true;
  pending_.push_back({stats_.size() - 1, out[2]});  // (2, 4) error sums, read in stats()
}

const std::vector<StepStats>& PaceController::stats() const {
  if (pending_.empty()) return stats_;
  std::vector<torch::Tensor> all;
  for (const auto& p : pending_) all.push_back(p.sums);
  auto sums = torch::stack(all).to(torch::kCPU, torch::kFloat64);                // (N, 2, 4): one host read
  auto a = sums.accessor<double, 3>();
  auto mean = [](double num, double den) { return den > 0 ? num / den : 0.0; };
  for (size_t i = 0; i < pending_.size(); ++i) {
    auto& st = stats_[pending_[i].index];
    const auto n = static_cast<int64_t>(i);
    st.loss_before = mean(a[n][0][0], a[n][0][1]);
    st.loss_after = mean(a[n][1][0], a[n][1][1]);
    st.traj_err_before_m = mean(a[n][0][2], a[n][0][3]);
    st.traj_err_after_m = mean(a[n][1][2], a[n][1][3]);
  }
  pending_.clear();
  return stats_;
}

}  // namespace lf::guidance
