#include "lf/guidance/config.h"

#include <cmath>

#include "lf/core/error.h"

namespace lf::guidance {
namespace {

constexpr double kMaxLr = 100;
constexpr int64_t kMaxIters = 10000;
constexpr int64_t kMaxStepIndex = 100000;

void check_window(const char* where, const std::vector<double>& w, const std::string& unit) {
  LF_CHECK(w.size() == 2, "{}.window: got {} values, expected two numbers {{hi, lo}}", where, w.size());
  LF_CHECK(w[0] >= w[1], "{}.window: got [{}, {}], expected hi >= lo", where, w[0], w[1]);
  if (unit == "fraction") {
    LF_CHECK(w[1] >= 0 && w[0] <= 1, "{}.window: got [{}, {}], expected fractions of T in [0, 1]",
             where, w[0], w[1]);
  } else {
    LF_CHECK(w[1] >= 0 && std::floor(w[0]) == w[0] && std::floor(w[1]) == w[1],
             "{}.window: got [{}, {}], expected non-negative integer step indices", where, w[0], w[1]);
  }
}

}  // namespace

void PaceControllerConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("enabled", enabled, {"run the Pace Controller (leader trajectory replacement + x0 optimisation)"});
  v.field("leader", leader, {"which person follows the trajectory", {}, {"1", "2", "both"}});
  v.field("window", window,
          {"replacement window {hi, lo}: hi >= t/T >= lo (fraction) or hi >= k >= lo (respaced step)",
           lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("window_unit", window_unit, {"unit of window", {}, {"fraction", "step"}});
  v.field("mode", mode,
          {"root: replace only the root position dims; rigid: translate all 22 joint positions (velocities "
           "follow on the returned x0) "
           "by the per-frame root offset",
           {},
           {"root", "rigid"}});
  v.field("noised_target", noised_target,
          {"noise the target to the step's level (q_sample) before blending it into x_t; false = clean "
           "replacement like InterGen's own hook"});
  v.field("opt_iters", opt_iters, {"optimiser iterations on the leader's x0 per step", lf::Range{0, kMaxIters}});
  v.field("opt_lr", opt_lr, {"optimiser learning rate (the variable is a root offset in metres)",
                             lf::Range{0, kMaxLr}});
  v.field("optimizer", optimizer, {"optimiser of the x0 trajectory loss", {}, {"adam", "sgd"}});
  v.field("opt_steps", opt_steps,
          {"where x0 is optimised: every step (all) or only inside the window", {}, {"all", "window"}});
}

void PaceControllerConfig::validate() const { check_window("pace", window, window_unit); }

void AdapterConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("enabled", enabled, {"run the Kinematic Synchronization Adapter on the follower"});
  v.field("window", window, {"window {hi, lo} the adapter's steps are spread over (see window_unit)",
                             lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("window_unit", window_unit, {"unit of window", {}, {"fraction", "step"}});
  v.field("num_steps", num_steps, {"denoising steps, evenly spread inside the window, where it runs",
                                   lf::Range{1, static_cast<double>(kMaxStepIndex)}});
  v.field("delta", delta, {"L_joint hinge distance between same-index joints (m)", lf::Range{0, 10}});
  v.field("capsule_margin", capsule_margin, {"extra clearance of the capsule hinge loss (m)", lf::Range{0, 1}});
  v.field("lambda_velocity", lambda_velocity, {"weight of the velocity-similarity penalty", lf::Range{0, 1e6}});
  v.field("iters", iters, {"Adam iterations on the follower's offsets per run", lf::Range{0, kMaxIters}});
  v.field("lr", lr, {"Adam learning rate (m)", lf::Range{0, kMaxLr}});
  v.field("push_m", push_m, {"reverse-motion margin added to the penetration depth (m)", lf::Range{0, 10}});
  v.group("capsules", capsules, "body capsules of the collision test");
}

void AdapterConfig::validate() const { check_window("adapter", window, window_unit); }

void GuidanceConfig::visit_fields(lf::FieldVisitor& v) {
  v.group("pace", pace, "Pace Controller (leader)");
  v.group("adapter", adapter, "Kinematic Synchronization Adapter (follower)");
}

std::vector<bool> window_steps(const std::vector<double>& window, const std::string& window_unit,
                               const std::vector<int64_t>& timestep_map, int64_t diffusion_steps) {
  check_window("guidance", window, window_unit);
  LF_CHECK(diffusion_steps > 0, "guidance: diffusion_steps: got {}, expected > 0", diffusion_steps);
  std::vector<bool> in(timestep_map.size(), false);
  for (size_t k = 0; k < timestep_map.size(); ++k) {
    double pos = window_unit == "fraction"
                     ? static_cast<double>(timestep_map[k]) / static_cast<double>(diffusion_steps)
                     : static_cast<double>(k);
    in[k] = pos <= window[0] && pos >= window[1];
  }
  return in;
}

}  // namespace lf::guidance
