#include "lf/guidance/group.h"

#include <cmath>

#include "lf/core/error.h"
#include "lf/motion/features.h"
#include "lf/motion/temporal.h"

namespace lf::guidance {
namespace {
using lf::motion::kFeatDim;
using lf::motion::kPersons;
constexpr double kTinyGap = 1e-9;  ///< guards a normalisation of a zero vector
}  // namespace

LeaderGroup::LeaderGroup(int64_t leader, lf::motion::Normalizer normalizer, double min_distance, double smooth_sigma)
    : leader_(leader), norm_(std::move(normalizer)), min_distance_(min_distance), sigma_(smooth_sigma) {
  LF_CHECK(leader == 0 || leader == 1, "followers: leader person: got {}, expected 0 or 1", leader);
  LF_CHECK(min_distance >= 0 && smooth_sigma >= 0, "followers: min_distance and smooth_sigma must be >= 0");
}

void LeaderGroup::before_model(lf::diffusion::StepState& s) {
  const int64_t B = s.x_t.size(0), T = s.x_t.size(1);
  if (B < 2) return;
  auto x = s.x_t.view({B, T, kPersons, kFeatDim}).clone();  // (K, T, 2, 262)
  auto lead = x.select(2, leader_);                          // (K, T, 262)
  lead.copy_(lead.slice(0, 0, 1).expand_as(lead));
  s.x_t = x.view({B, T, kPersons * kFeatDim});
}

torch::Tensor LeaderGroup::apart(const torch::Tensor& roots) const {
  const int64_t K = roots.size(0);
  auto push = torch::zeros_like(roots);  // (K, T, 3)
  if (min_distance_ <= 0) return push;
  for (int64_t i = 0; i < K; ++i)
    for (int64_t j = i + 1; j < K; ++j) {
      auto v = roots[j] - roots[i];  // (T, 3) from follower i to j
      v.select(-1, 1).zero_();
      auto d = v.norm(2, -1, true);
      auto u = v / d.clamp_min(kTinyGap);
      auto gap = (min_distance_ - d).clamp_min(0);  // (T, 1)
      push[i].sub_(0.5 * gap * u);
      push[j].add_(0.5 * gap * u);
    }
  return sigma_ > 0 ? lf::motion::gaussian_filter(push, sigma_, 1) : push;
}

void LeaderGroup::after_model(lf::diffusion::StepState& s) {
  const int64_t B = s.x0.size(0), T = s.x0.size(1);
  if (B < 2) return;
  auto x0 = s.x0.view({B, T, kPersons, kFeatDim}).clone();  // (K, T, 2, 262) normalised
  auto lead = x0.select(2, leader_);
  lead.copy_(lead.mean(0, true).expand_as(lead));
  if (norm_.mean().device() != x0.device()) norm_ = norm_.to(x0.device());  // once per device
  const auto& norm = norm_;
  auto follower = norm.denormalize(x0.select(2, 1 - leader_));                     // (K, T, 262)
  auto push = apart(lf::motion::positions(follower).select(-2, 0));               // (K, T, 3)
  auto delta = torch::zeros_like(follower);
  lf::motion::positions(delta).copy_(push.unsqueeze(-2).expand_as(lf::motion::positions(delta)));
  x0.select(2, 1 - leader_).add_(delta / norm.std());
  auto edited = x0.view({B, T, kPersons * kFeatDim});
  s.x_t = s.x_t + (edited - s.x0) * std::sqrt(s.alpha_bar);  // carried, as the other terms' edits
  s.x_t.view({B, T, kPersons, kFeatDim}).select(2, leader_).copy_(
      s.x_t.view({B, T, kPersons, kFeatDim}).select(2, leader_).slice(0, 0, 1).expand({B, T, kFeatDim}));
  s.x0 = edited;
}

}  // namespace lf::guidance
