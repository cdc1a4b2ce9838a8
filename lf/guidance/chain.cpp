#include "lf/guidance/chain.h"

#include <algorithm>

#include "lf/core/error.h"

namespace lf::guidance {

PaceTargets make_targets(const std::vector<Trajectory>& trajectories, const std::string& leader, int64_t batch) {
  auto leaders = leader_persons(leader);
  const size_t per = leaders.size();
  LF_CHECK(batch > 0 && trajectories.size() == per * static_cast<size_t>(batch),
           "guidance targets: got {} trajectories for batch {} and leader \"{}\", expected {}", trajectories.size(),
           batch, leader, per * static_cast<size_t>(batch));
  const int64_t T = trajectories.front().frames();
  for (const auto& tr : trajectories) {
    LF_CHECK(tr.frames() == T && tr.points.dim() == 2 && tr.points.size(1) == 3 && tr.mask.sizes() == tr.points.sizes(),
             "guidance targets: every trajectory must be (T, 3) with a (T, 3) mask and T = {}, got {}", T,
             lf::detail::shape_str(tr.points.sizes().vec()));
  }
  PaceTargets t;
  t.points = torch::zeros({batch, 2, T, 3});
  t.mask = torch::zeros({batch, 2, T, 3}, torch::kBool);
  for (int64_t b = 0; b < batch; ++b) {
    for (size_t i = 0; i < per; ++i) {
      const auto& tr = trajectories[static_cast<size_t>(b) * per + i];
      t.points[b][leaders[i]].copy_(tr.points.to(torch::kFloat32));
      t.mask[b][leaders[i]].copy_(tr.mask.to(torch::kBool));
    }
  }
  return t;
}

bool chain_acts(const GuidanceConfig& cfg, bool has_trajectories, bool has_constraints) {
  return (has_trajectories && (cfg.pace.enabled || cfg.adapter.enabled)) || (has_constraints && cfg.constraints.enabled) ||
         (cfg.adapter.enabled && cfg.adapter.text_only) ||
         (cfg.feet.enabled && cfg.feet.iters > 0 && (has_trajectories || cfg.feet.text_only));
}

GuidanceChain::GuidanceChain(const GuidanceConfig& cfg, const std::vector<Trajectory>& trajectories, int64_t batch,
                             const lf::motion::Normalizer& normalizer, const std::vector<int64_t>& timestep_map,
                             int64_t diffusion_steps, uint64_t seed, const Constraints& constraints) {
  const bool guided = !trajectories.empty();
  if (cfg.pace.enabled && guided) {
    pace_ = std::make_unique<PaceController>(cfg.pace, make_targets(trajectories, cfg.pace.leader, batch), normalizer,
                                             timestep_map, diffusion_steps, seed);
    terms_.push_back(pace_.get());
  }
  if (cfg.feet.enabled && (guided || cfg.feet.text_only)) {
    const auto leaders = leader_persons(cfg.pace.leader);
    const int64_t leader = leaders.size() == 1 ? leaders.front() : -1;  // whom feet.persons "follower" leaves out
    feet_ = std::make_unique<FootPlant>(cfg.feet, normalizer, timestep_map, diffusion_steps, leader);
    terms_.push_back(feet_.get());
    if (pace_ && cfg.pace.steer_iters > 0 && cfg.feet.pace_weight > 0) {  // its loss in the Pace Controller's passes
      auto shared = pace_->steer_steps();  // by k: both steer here
      for (size_t k = 0; k < shared.size(); ++k) shared[k] = shared[k] && feet_->steps()[k];
      const FootPlant* f = feet_.get();
      const double w = cfg.feet.pace_weight;
      const int64_t* k = &step_;  // the chain's current step: the slide joins only at the shared steps
      pace_->add_steer_loss([f, w, k, shared](const torch::Tensor& x0) {
        const bool in = *k >= 0 && *k < static_cast<int64_t>(shared.size()) && shared[static_cast<size_t>(*k)];
        return in ? w * f->slide(x0) : torch::zeros({x0.size(0)}, x0.options());
      });
      feet_->skip_steps(shared);
    }
  }
  if (cfg.constraints.enabled && !constraints.empty()) {
    const auto leaders = leader_persons(cfg.pace.leader);
    const int64_t leader = pace_ && leaders.size() == 1 ? leaders.front() : -1;
    constraints_ = std::make_unique<ConstraintTerm>(cfg.constraints, constraints, normalizer, timestep_map,
                                                    diffusion_steps, leader);
    terms_.push_back(constraints_.get());
  }
  if (cfg.adapter.enabled && (guided || cfg.adapter.text_only)) {
    auto leaders = leader_persons(cfg.pace.leader);
    LF_CHECK(leaders.size() == 1, "adapter.enabled: the adapter needs one leader and one follower, got pace.leader "
                                  "\"{}\"; set pace.leader to 1 or 2 or disable the adapter",
             cfg.pace.leader);
    adapter_ = std::make_unique<Adapter>(cfg.adapter, leaders.front(), normalizer, timestep_map, diffusion_steps);
    terms_.push_back(adapter_.get());
    if (cfg.adapter.steer_weight > 0) {  // the follower steered in the Pace Controller's passes, else the feet term's
      const Adapter* a = adapter_.get();
      const double w = cfg.adapter.steer_weight;
      auto term = [a, w](const torch::Tensor& x0) { return w * a->steer_loss(x0); };
      if (pace_ && cfg.pace.steer_iters > 0)
        pace_->add_steer_loss(term);
      else if (feet_ && cfg.feet.iters > 0)
        feet_->add_steer_loss(term);
      else
        steer_weight_unused_ = true;
    }
  }
}

void GuidanceChain::before_model(lf::diffusion::StepState& s) {
  step_ = s.k;
  for (auto* h : terms_) h->before_model(s);
}

void GuidanceChain::after_model(lf::diffusion::StepState& s) {
  for (auto* h : terms_) h->after_model(s);
}

std::vector<StepStats> GuidanceChain::stats() const {
  std::vector<StepStats> all;
  if (pace_) all = pace_->stats();
  if (feet_) all.insert(all.end(), feet_->stats().begin(), feet_->stats().end());
  if (constraints_) all.insert(all.end(), constraints_->stats().begin(), constraints_->stats().end());
  if (adapter_) all.insert(all.end(), adapter_->stats().begin(), adapter_->stats().end());
  std::stable_sort(all.begin(), all.end(),
                   [](const StepStats& a, const StepStats& b) { return a.iteration < b.iteration; });
  return all;
}

}  // namespace lf::guidance
