#include "lf/guidance/feet.h"

#include "lf/core/error.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"

namespace lf::guidance {
namespace {
constexpr int64_t kUp = 1;  ///< the y axis

/// The two foot joints (L_Foot, R_Foot): joints (B, T, 22, 3) -> (B, T, 2, 3).
torch::Tensor foot_joints(const torch::Tensor& joints) {
  auto idx = torch::tensor({static_cast<int64_t>(lf::motion::kFootLeft[1]), static_cast<int64_t>(lf::motion::kFootRight[1])},
                           torch::TensorOptions().dtype(torch::kLong).device(joints.device()));
  return joints.index_select(2, idx);
}
}  // namespace

torch::Tensor foot_slide_loss(const torch::Tensor& joints, double contact_height) {
  LF_CHECK(joints.dim() == 4 && joints.size(2) == lf::motion::kNumJoints && joints.size(3) == 3 && joints.size(1) >= 2,
           "foot_slide_loss: joints must be (B, T >= 2, 22, 3), got {}", lf::detail::shape_str(joints.sizes().vec()));
  const int64_t T = joints.size(1);
  auto feet = foot_joints(joints);                                                  // (B, T, 2, 3)
  auto y = feet.select(3, kUp).detach();                                            // (B, T, 2)
  auto low = y < contact_height;
  auto planted = low.narrow(1, 0, T - 1).logical_and(low.narrow(1, 1, T - 1)).to(joints.scalar_type());  // (B, T-1, 2)
  auto step = feet.narrow(1, 1, T - 1) - feet.narrow(1, 0, T - 1);                  // (B, T-1, 2, 3)
  auto horizontal = step.select(3, 0).pow(2) + step.select(3, 2).pow(2);            // (B, T-1, 2)
  return (planted * horizontal).sum({1, 2});                                        // (B,)
}

torch::Tensor foot_floor_loss(const torch::Tensor& joints) {
  LF_CHECK(joints.dim() == 4 && joints.size(2) == lf::motion::kNumJoints && joints.size(3) == 3,
           "foot_floor_loss: joints must be (B, T, 22, 3), got {}", lf::detail::shape_str(joints.sizes().vec()));
  auto lowest = std::get<0>(foot_joints(joints).select(3, kUp).min(2));            // (B, T)
  return lowest.pow(2).sum(1);                                                      // (B,)
}

FootPlant::FootPlant(FeetConfig cfg, lf::motion::Normalizer normalizer, const std::vector<int64_t>& timestep_map,
                     int64_t diffusion_steps, int64_t leader)
    : cfg_(std::move(cfg)), norm_(std::move(normalizer)) {
  cfg_.validate();
  in_.assign(timestep_map.size(), false);
  for (int64_t k : spread_steps(window_steps(cfg_.window, cfg_.window_unit, timestep_map, diffusion_steps), cfg_.num_steps))
    in_[static_cast<size_t>(k)] = true;
  LF_CHECK(leader >= -1 && leader <= 1, "feet: leader {} (expected -1, 0 or 1)", leader);
  if (cfg_.persons == "both")
    persons_ = {0, 1};
  else if (cfg_.persons == "follower")
    persons_ = leader < 0 ? std::vector<int64_t>{} : std::vector<int64_t>{1 - leader};
  else
    persons_ = {cfg_.persons == "1" ? int64_t{0} : int64_t{1}};
}

torch::Tensor FootPlant::loss(const torch::Tensor& x0) const {
  auto l = slide(x0);
  for (const auto& extra : extra_) l = l + extra(x0);
  return l;
}

torch::Tensor FootPlant::slide(const torch::Tensor& x0) const {
  LF_CHECK(x0.dim() == 3 && x0.size(2) == lf::motion::kPairDim, "feet: x0 must be (B, T, 524), got {}",
           lf::detail::shape_str(x0.sizes().vec()));
  if (!device_ || *device_ != x0.device()) {
    norm_d_ = norm_.to(x0.device());
    device_ = x0.device();
  }
  torch::Tensor l;
  for (int64_t p : persons_) {
    auto j = lf::motion::positions(norm_d_->denormalize(x0.narrow(-1, p * lf::motion::kFeatDim, lf::motion::kFeatDim)));  // (B, T, 22, 3)
    auto lp = foot_slide_loss(j, cfg_.contact_height);                                                                    // (B,)
    if (cfg_.floor_weight > 0) lp = lp + cfg_.floor_weight * foot_floor_loss(j);
    l = l.defined() ? l + lp : lp;
  }
  return l.defined() ? l : torch::zeros({x0.size(0)}, x0.options());  // (B,): no one's feet
}

void FootPlant::skip_steps(const std::vector<bool>& skip) {
  LF_CHECK(skip.size() == in_.size(), "feet: skip_steps got {} steps, expected {}", skip.size(), in_.size());
  for (size_t k = 0; k < in_.size(); ++k) in_[k] = in_[k] && !skip[k];
}

void FootPlant::before_model(lf::diffusion::StepState& s) {
  if (s.k < 0 || s.k >= static_cast<int64_t>(in_.size()) || !in_[static_cast<size_t>(s.k)] || cfg_.iters == 0 ||
      (persons_.empty() && extra_.empty()))
    return;
  LF_CHECK(s.denoise != nullptr && static_cast<bool>(*s.denoise),
           "feet: the sampler gave the hook no differentiable denoiser (StepState::denoise)");
  auto t = torch::full({s.x_t.size(0)}, s.t, torch::TensorOptions().dtype(torch::kLong).device(s.x_t.device()));
  auto r = steer_through_network(*s.denoise, s.x_t, t, [this](const torch::Tensor& x0) { return loss(x0); }, cfg_.rate,
                                 cfg_.iters, cfg_.max_step);
  s.x_t = r.x_t.to(s.x_t.scalar_type());
  auto st = StepStats::at("feet", s.iteration, s.k, s.t);
  st.steered = true;
  st.steer_loss_before = r.loss_before;
  stats_.push_back(st);
}

void FootPlant::after_model(lf::diffusion::StepState& s) {
  if (stats_.empty() || stats_.back().iteration != s.iteration) return;
  torch::NoGradGuard no_grad;
  stats_.back().steer_loss_after = loss(s.x0).sum().item<double>();
}

}  // namespace lf::guidance
