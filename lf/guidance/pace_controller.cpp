#include "lf/guidance/pace_controller.h"

#include <cmath>
#include <memory>
#include <utility>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"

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
  const int64_t T = offset.size(-2);
  std::vector<int64_t> rep(static_cast<size_t>(offset.dim()), 1);
  rep.back() = kJoints;
  auto pos_d = offset.repeat(rep);                                           // (..., T, 66)
  torch::Tensor vel_off;                                                     // (..., T, 3)
  if (T > 1) {
    auto diff = offset.narrow(-2, 1, T - 1) - offset.narrow(-2, 0, T - 1);   // (..., T-1, 3)
    auto last = offset.narrow(-2, 0, 1) * 0;                                 // (..., 1, 3)
    vel_off = torch::cat({diff, last}, -2);
  } else {
    vel_off = offset * 0;
  }
  auto vel_d = vel_off.repeat(rep);                                          // (..., T, 66)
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
}

bool PaceController::in_window(int64_t k) const {
  return k >= 0 && k < static_cast<int64_t>(in_window_.size()) && in_window_[static_cast<size_t>(k)];
}

StepStats& PaceController::stats_for(const lf::diffusion::StepState& s) {
  if (stats_.empty() || stats_.back().iteration != s.iteration) {
    StepStats st;
    st.term = "pace";
    st.iteration = s.iteration;
    st.k = s.k;
    st.t = s.t;
    stats_.push_back(st);
  }
  return stats_.back();
}

std::pair<double, double> PaceController::errors(const torch::Tensor& x0) const {
  double sq = 0, dist = 0;
  int64_t n_entries = 0, n_frames = 0;
  for (int64_t p : leaders_) {
    auto root = norm_.denormalize(person(x0, p)).narrow(-1, 0, kCoords).to(torch::kCPU);  // (B, T, 3)
    auto tgt = targets_.points.select(1, p);
    auto m = targets_.mask.select(1, p).to(torch::kFloat32);
    auto e = torch::where(m > 0, root - tgt, torch::zeros_like(tgt));
    sq += e.pow(2).sum().item<double>();
    n_entries += m.sum().item<int64_t>();
    auto fm = m.amax(-1);                                          // (B, T)
    dist += (e.pow(2).sum(-1).sqrt() * fm).sum().item<double>();
    n_frames += fm.sum().item<int64_t>();
  }
  return {n_entries ? sq / static_cast<double>(n_entries) : 0.0, n_frames ? dist / static_cast<double>(n_frames) : 0.0};
}

void PaceController::before_model(lf::diffusion::StepState& s) {
  if (!in_window(s.k)) return;
  LF_CHECK(s.x_t.dim() == 3 && s.x_t.size(2) == kPersons * kFeatDim && s.x_t.size(0) == targets_.points.size(0) &&
               s.x_t.size(1) == targets_.points.size(2),
           "pace: x_t {} does not match the targets (B, 2, T, 3) = {}", lf::detail::shape_str(s.x_t.sizes().vec()),
           lf::detail::shape_str(targets_.points.sizes().vec()));
  const auto dev = s.x_t.device();
  auto x = s.x_t.clone();                                                         // (B, T, 524)
  const double sa = std::sqrt(s.alpha_bar), s1 = std::sqrt(1.0 - s.alpha_bar);
  const bool have_ref = rigid_ && last_x0_.defined() && last_x0_.sizes() == s.x_t.sizes();
  for (int64_t p : leaders_) {
    auto xl = person(x, p);                                                       // (B, T, 262) view
    auto tgt = targets_.points.select(1, p).to(dev);                              // (B, T, 3)
    auto mb = targets_.mask.select(1, p).to(dev);                                 // (B, T, 3) bool
    const int64_t B = tgt.size(0), T = tgt.size(1);
    // Clean values F (denormalised) of the constrained dims, and which dims those are.
    torch::Tensor feat, dims;                                                     // (B, T, 262)
    if (have_ref) {
      // rigid: the previous x0's leader moved so that its root lands on the target (all 22 joints,
      // velocities consistent); constrained: every joint's coordinate c where mask[t, c].
      auto ref = norm_.denormalize(person(last_x0_, p));
      auto off = torch::where(mb, tgt - ref.narrow(-1, 0, kCoords), torch::zeros_like(tgt));
      feat = ref + offset_delta(off, true);
      dims = torch::cat({mb.repeat({1, 1, kJoints}), torch::zeros({B, T, kFeatDim - kJoints * kCoords}, mb.options())},
                        -1);
    } else {
      // root mode (or the first rigid step without a previous x0): the root coordinates only.
      feat = torch::cat({tgt, torch::zeros({B, T, kFeatDim - kCoords}, tgt.options())}, -1);
      dims = torch::cat({mb, torch::zeros({B, T, kFeatDim - kCoords}, mb.options())}, -1);
    }
    auto value = norm_.normalize(feat);                                           // (B, T, 262)
    if (cfg_.noised_target) value = value * sa + lf::randn({B, T, kFeatDim}, gen_, dev) * s1;  // q_sample at t
    xl.copy_(torch::where(dims, value, xl));
  }
  s.x_t = x;
  stats_for(s).replaced = true;
}

void PaceController::after_model(lf::diffusion::StepState& s) {
  const bool run = cfg_.opt_iters > 0 && (cfg_.opt_steps == "all" || in_window(s.k));
  if (!run) {
    last_x0_ = s.x0.detach();
    return;
  }
  const auto dev = s.x0.device();
  auto std_all = norm_.std().to(dev, torch::kFloat32);
  auto [mse_before, dist_before] = errors(s.x0);
  auto x0 = s.x0.clone();                                                         // (B, T, 524)
  for (int64_t p : leaders_) {
    auto xl = person(x0, p);                                                      // (B, T, 262) view
    auto root = norm_.denormalize(xl).narrow(-1, 0, kCoords).detach();            // (B, T, 3)
    auto tgt = targets_.points.select(1, p).to(dev);
    auto mf = targets_.mask.select(1, p).to(dev).to(torch::kFloat32);
    torch::Tensor off_final;
    {
      torch::AutoGradMode enable(true);
      auto off = torch::zeros_like(root).requires_grad_(true);                   // (B, T, 3) metres
      std::unique_ptr<torch::optim::Optimizer> opt;
      if (cfg_.optimizer == "sgd") {
        opt = std::make_unique<torch::optim::SGD>(std::vector<torch::Tensor>{off}, torch::optim::SGDOptions(cfg_.opt_lr));
      } else {
        opt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{off}, torch::optim::AdamOptions(cfg_.opt_lr));
      }
      for (int64_t i = 0; i < cfg_.opt_iters; ++i) {
        opt->zero_grad();
        // Per-frame squared root error summed over constrained frames and coordinates.
        auto loss = ((root + off - tgt) * mf).pow(2).sum();
        loss.backward();
        opt->step();
      }
      off_final = off.detach();
    }
    // Velocities follow the offset only on the returned x0 (k = 0): applied at every step, the
    // velocity edits of a jittery x0 feed back through the DDIM update and diverge (golden tiny).
    auto delta = offset_delta(off_final * mf, rigid_);
    if (rigid_ && s.k != 0) delta.narrow(-1, lf::motion::kVel.begin, lf::motion::kVel.size()).zero_();
    xl.add_(delta / std_all);
  }
  s.x0 = x0;
  last_x0_ = x0;
  auto [mse_after, dist_after] = errors(s.x0);
  auto& st = stats_for(s);
  st.optimised = true;
  st.loss_before = mse_before;
  st.loss_after = mse_after;
  st.traj_err_before_m = dist_before;
  st.traj_err_after_m = dist_after;
}

}  // namespace lf::guidance
