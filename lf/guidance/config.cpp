#include "lf/guidance/config.h"

#include <cmath>
#include <initializer_list>
#include <string>

#include "lf/core/error.h"

namespace lf::guidance {
namespace {

constexpr double kMaxLr = 100;
constexpr int64_t kMaxIters = 10000;
constexpr int64_t kMaxStepIndex = kAllSteps;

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

/// The choice fields are checked here too, not only when a config comes from YAML: a config built
/// in C++ with an unknown value must fail, not fall back to some branch.
void check_choice(const char* key, const std::string& value, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (value == a) return;
    list += list.empty() ? a : std::string(", ") + a;
  }
  LF_CHECK(false, "{}: got \"{}\", expected one of {}", key, value, list);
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
  v.field("noise", noise,
          {"noised_target: q_sample the target with fresh noise, or shift x_t by sqrt(abar) times the change of x0 "
           "(the sample keeps its own noise; needs the previous step's x0, else fresh)", {}, {"fresh", "shift"}});
  v.field("smooth_sigma", smooth_sigma,
          {"Gaussian smoothing of the x0 offset over frames, in frames (0 = off); normalised so that a lone "
           "constrained frame keeps its full correction", lf::Range{0, 1000}});
  v.field("late_scale", late_scale,
          {"scale of the x0 offset at the steps after the window (opt_steps all): 1 = as inside (an exact "
           "projection with enough iterations), 0 = the network's own x0", lf::Range{0, 1}});
  v.field("edit_velocity", edit_velocity,
          {"rigid mode: the velocity channels follow the offset at every step, or only on the returned x0 (final)",
           {}, {"every", "final"}});
  v.field("carry_edit", carry_edit,
          {"also move x_t by sqrt(abar) times the x0 edit, so that the DDIM update keeps the network's noise "
           "estimate and the edit carries into x_(t-1); false: the update re-derives the noise from the edited x0, "
           "which cancels most of an edit at low noise (only the last step's edit then survives in full)"});
  v.field("bone_weight", bone_weight,
          {"skeleton term: at every optimised step k >= body_min_step, move the leader's joints this fraction of the "
           "way to its own median bone lengths (directions kept, from the pelvis out; 0 = off)", lf::Range{0, 1}});
  v.field("floor_weight", floor_weight,
          {"floor term: at every optimised step k >= body_min_step, move the leader vertically this fraction of the way "
           "to its lowest foot joint on y = 0 (smoothed over frames by smooth_sigma; 0 = off)", lf::Range{0, 1}});
  v.field("body_min_step", body_min_step,
          {"skeleton and floor terms: the steps k below this are left to the network (its bones and feet are then "
           "its own, not stamped)",
           lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("floor_max_step", floor_max_step,
          {"floor term: runs only at the steps k <= this (k counts down to 0, the last step; 0 = the returned x0 only, "
           "so that no step after it re-poses a body that was moved down)",
           lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("turn_weight", turn_weight,
          {"turn term: at every optimised step, turn the leader's body about its root, per frame, this fraction of the "
           "way from the heading of its own walk to the heading of the path, so that the offset that carries it along "
           "the path has only the difference in speed to supply, not in direction (0 = off)", lf::Range{0, 1}});
  v.field("turn_sigma", turn_sigma,
          {"turn term: Gaussian smoothing over frames of both headings (the walk's sways within a step are not turns)",
           lf::Range{0.5, 100}});
  v.field("turn_max_step", turn_max_step,
          {"turn term: the most it turns a frame at one step (radians), so that a walk heading away from the path "
           "turns over several steps instead of flipping at one", lf::Range{0, 3.1416}});
  v.field("steer_window", steer_window,
          {"steps {hi, lo} (window_unit) where x_t is moved against the gradient, through the network, of the leader's "
           "root error in the x0 the network predicts (reconstruction guidance; the network makes the change)",
           lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("steer_num_steps", steer_num_steps,
          {"steered steps, evenly spread over steer_window, its first and last included (0 = every step of it)",
           lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("steer_iters", steer_iters,
          {"gradient steps through the network per steered step, each one extra forward and backward pass (0 = off)",
           lf::Range{0, 100}});
  v.field("steer_rate", steer_rate,
          {"fraction of the root loss a steering step removes to first order (a Polyak step per sample)", lf::Range{0, 1}});
  v.field("steer_max_step", steer_max_step,
          {"cap of a steering step: RMS change per x_t entry in normalised units (0 = no cap)", lf::Range{0, 100}});
  v.field("steer_branch", steer_branch,
          {"the gradient of a steering step: through the classifier-free-guidance \"cfg\" combination the sampler uses, "
           "or through the conditional branch alone, \"cond\" (half the work; its direction, not its scale, is used)",
           {},
           {"cfg", "cond"}});
  v.field("cuda_graph", cuda_graph,
          {"CUDA: replay each step's x0 edit (offset, skeleton and floor terms, error sums) from one captured graph "
           "(same numbers, one launch instead of a few hundred)"});
  v.field("kernels", kernels,
          {"CUDA: auto (the default) = each step's x0 edit as lf's CUDA kernels where the build has them and they "
           "cover the step (sgd, no turn term, floor term off at that step; the same numbers within fp32 rounding), "
           "else LibTorch's ops; torch = LibTorch's ops only", {}, {"auto", "torch"}});
}

void PaceControllerConfig::validate() const {
  check_choice("pace.leader", leader, {"1", "2", "both"});
  check_choice("pace.window_unit", window_unit, {"fraction", "step"});
  check_window("pace", window, window_unit);
  check_window("pace.steer", steer_window, window_unit);
  LF_CHECK(steer_num_steps >= 0 && steer_iters >= 0 && steer_rate >= 0 && steer_rate <= 1 && steer_max_step >= 0,
           "pace: steer_num_steps ({}), steer_iters ({}) and steer_max_step ({}) must be >= 0 and steer_rate ({}) in "
           "[0, 1]", steer_num_steps, steer_iters, steer_max_step, steer_rate);
  check_choice("pace.steer_branch", steer_branch, {"cfg", "cond"});
  check_choice("pace.mode", mode, {"root", "rigid"});
  check_choice("pace.optimizer", optimizer, {"adam", "sgd"});
  check_choice("pace.opt_steps", opt_steps, {"all", "window"});
  check_choice("pace.noise", noise, {"fresh", "shift"});
  check_choice("pace.edit_velocity", edit_velocity, {"every", "final"});
  check_choice("pace.kernels", kernels, {"auto", "torch"});
  LF_CHECK(smooth_sigma >= 0 && late_scale >= 0 && late_scale <= 1 && opt_iters >= 0 && opt_lr >= 0,
           "pace: smooth_sigma ({}), opt_iters ({}) and opt_lr ({}) must be >= 0 and late_scale ({}) in [0, 1]",
           smooth_sigma, opt_iters, opt_lr, late_scale);
}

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
  v.field("velocity_margin", velocity_margin,
          {"the penalty counts max(0, cos - margin) per joint and frame: only near-identical velocities; <= -1 = the "
           "plain sum of cosines, which rewards moving against the leader", lf::Range{-2, 1}});
  v.field("iters", iters, {"Adam iterations on the follower's offsets per run", lf::Range{0, kMaxIters}});
  v.field("lr", lr, {"Adam learning rate (m)", lf::Range{0, kMaxLr}});
  v.field("push_m", push_m, {"reverse-motion margin added to the penetration depth (m)", lf::Range{0, 10}});
  v.field("frames", frames,
          {"which frames move: only the colliding ones (a per-frame jump), or all frames with a smooth offset", {},
           {"colliding", "all"}});
  v.field("smooth_sigma", smooth_sigma, {"frames all: Gaussian smoothing of the offset over frames, in frames",
                                         lf::Range{0, 1000}});
  v.field("dilate_frames", dilate_frames,
          {"frames all: the losses also count frames this many frames from a collision", lf::Range{0, 100000}});
  v.field("edit_velocity", edit_velocity,
          {"the follower's velocity channels follow its offset at every run, or only at the final step", {},
           {"every", "final"}});
  v.field("carry_edit", carry_edit, {"as pace.carry_edit: the follower's x0 edit also moves x_t by sqrt(abar) times it"});
  v.field("cuda_graph", cuda_graph,
          {"CUDA: replay the optimiser loop from one captured graph (same numbers, one launch per pass instead of one per operation)"});
  v.field("skip_clear", skip_clear,
          {"read once per run whether the pair collides (on CUDA one device synchronisation) and skip the optimiser when "
           "nothing does; false: no host read inside the step loop, the optimiser runs regardless (a clear pair is left "
           "as it is, the same numbers)"});
  v.field("kernels", kernels,
          {"CUDA: auto (the default) = the optimiser loop as lf's CUDA kernels where the build has them (fp32, 2 "
           "launches per iteration; LibTorch's numbers within its own float-rounding sensitivity: the velocity hinge "
           "switches on and off, docs/benchmarks.md), else LibTorch's ops; torch = LibTorch's ops only",
           {}, {"auto", "torch"}});
  v.field("edit", edit,
          {"edit the follower's x0 at num_steps steps of window (the paper's adapter); false: the follower is moved only "
           "by steering (steer_weight)"});
  v.field("steer_weight", steer_weight,
          {"weight of the follower's capsule and joint hinges against the leader in the Pace Controller's steering loss: "
           "where x_t is steered (pace.steer_iters > 0) the network also moves the follower out of the leader, with "
           "its own steps and in the same gradient pass (0 = off)",
           lf::Range{0, 1000}});
  v.field("text_only", text_only,
          {"also run when no trajectory is given (text only), with the person pace.leader names as the leader: the "
           "follower is kept out of its partner as in guided generation (false: text only is InterGen's sampler)"});
  v.group("capsules", capsules, "body capsules of the collision test");
}

void AdapterConfig::validate() const {
  LF_CHECK(steer_weight >= 0, "adapter: steer_weight ({}) must be >= 0", steer_weight);
  check_choice("adapter.window_unit", window_unit, {"fraction", "step"});
  check_window("adapter", window, window_unit);
  check_choice("adapter.frames", frames, {"colliding", "all"});
  check_choice("adapter.edit_velocity", edit_velocity, {"every", "final"});
  check_choice("adapter.kernels", kernels, {"auto", "torch"});
  LF_CHECK(num_steps >= 1 && iters >= 0 && lr >= 0 && smooth_sigma >= 0 && dilate_frames >= 0 && delta >= 0 &&
               capsule_margin >= 0 && lambda_velocity >= 0 && push_m >= 0,
           "adapter: num_steps must be >= 1 and iters, lr, smooth_sigma, dilate_frames, delta, capsule_margin, "
           "lambda_velocity, push_m >= 0");
}

void ConstraintConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("enabled", enabled, {"steer toward the plan's joint contacts / distances and out of the keep-out zones (when given)"});
  v.field("window", window, {"steps where it acts {hi, lo}, as pace.window", lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("window_unit", window_unit, {"unit of window", {}, {"fraction", "step"}});
  v.field("weight", weight, {"fraction of each violation corrected per step (1 = projected at once)", lf::Range{0, 1}});
  v.field("body_share", body_share,
          {"share of a contact correction made by moving the whole body horizontally (the rest moves the limb by "
           "inverse kinematics on its chain, bone lengths kept); a guided leader's body share goes to its partner",
           lf::Range{0, 1}});
  v.field("smooth_sigma", smooth_sigma, {"Gaussian smoothing of the corrections over frames (0 = per frame)", lf::Range{0, 1000}});
  v.field("zone_margin", zone_margin, {"clearance kept from a zone's edge (m)", lf::Range{0, 10}});
  v.field("min_root_distance", min_root_distance,
          {"with a plan: keep the pelvises this far apart horizontally, except in the frames of a row that brings a "
           "pelvis or spine joint together (InterControl's collision term; 0 = off)", lf::Range{0, 10}});
  v.field("min_step", min_step, {"acts at respaced steps k >= this (0 = to the end)", lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("carry_edit", carry_edit, {"as pace.carry_edit: the x0 edit also moves x_t by sqrt(abar) times it"});
}

void ConstraintConfig::validate() const {
  check_choice("constraints.window_unit", window_unit, {"fraction", "step"});
  check_window("constraints", window, window_unit);
  LF_CHECK(weight >= 0 && weight <= 1 && body_share >= 0 && body_share <= 1 && smooth_sigma >= 0 && zone_margin >= 0 &&
               min_root_distance >= 0 && min_step >= 0,
           "constraints: weight and body_share must be in [0, 1], smooth_sigma, zone_margin, min_root_distance and "
           "min_step >= 0");
}

void FeetConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("enabled", enabled,
          {"steer x_t through the network so that feet touching the floor in the predicted x0 do not slide (text only "
           "or guided; the network moves the body, nothing is stamped on x0)"});
  v.field("persons", persons, {"whose feet (follower: the person pace.leader does not name; no one when it names both)",
                               {}, {"both", "1", "2", "follower"}});
  v.field("text_only", text_only, {"also run without a trajectory (false: guided generations only)"});
  v.field("window", window, {"steered steps {hi, lo} (window_unit); [0, 0] = the last step",
                             lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("window_unit", window_unit, {"unit of window", {}, {"fraction", "step"}});
  v.field("num_steps", num_steps, {"steered steps, evenly spread over window (0 = every step of it)",
                                   lf::Range{0, static_cast<double>(kMaxStepIndex)}});
  v.field("iters", iters, {"gradient steps through the network per steered step, each one extra forward and backward "
                           "pass", lf::Range{0, 100}});
  v.field("rate", rate, {"fraction of the slide a step removes to first order (a Polyak step per sample)", lf::Range{0, 1}});
  v.field("max_step", max_step, {"cap of a step: RMS change per x_t entry in normalised units (0 = no cap)",
                                 lf::Range{0, 100}});
  v.field("contact_height", contact_height,
          {"a foot joint below this height (m) in two frames in a row is planted (foot skating's test: 0.05)",
           lf::Range{0, 1}});
  v.field("floor_weight", floor_weight,
          {"the lowest foot joint's squared height (m², summed over frames) times this joins the slide: a body that "
           "floats above the floor has feet the contact test does not see (0 = off)", lf::Range{0, 1e6}});
  v.field("pace_weight", pace_weight,
          {"at a step where the Pace Controller also steers x_t (guided), the slide times this weight joins the root "
           "loss (m²) in the Pace Controller's gradient passes, so the step costs no extra pass; 0 = the feet term "
           "steers there with passes of its own, after the Pace Controller's", lf::Range{0, 1e6}});
}

void FeetConfig::validate() const {
  check_choice("feet.persons", persons, {"both", "1", "2", "follower"});
  check_choice("feet.window_unit", window_unit, {"fraction", "step"});
  check_window("feet", window, window_unit);
  LF_CHECK(num_steps >= 0 && iters >= 0 && rate >= 0 && rate <= 1 && max_step >= 0 && contact_height >= 0 &&
               pace_weight >= 0 && floor_weight >= 0,
           "feet: num_steps ({}), iters ({}), max_step ({}), contact_height ({}), pace_weight ({}) and floor_weight ({}) "
           "must be >= 0 and rate ({}) in [0, 1]", num_steps, iters, max_step, contact_height, pace_weight, floor_weight,
           rate);
}

void GuidanceConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("preset", preset,
          {"the schedule: walk (the Pace Controller's x0 edit down to the step before the last, the last step steered "
           "through the network; the leader steps) or paper (the x0 edit at every step, as the paper's Algorithm 1; "
           "the leader meets the path to 1-2 cm and slides). Sets pace.window, opt_steps, steer_window, steer_iters, "
           "bone_weight and feet.enabled, persons, text_only, window, num_steps, iters, pace_weight; keys given with it "
           "override them", {}, {"walk", "paper"}});
  // A reader has just set it: its values go in first, so that the keys read below override them.
  if (v.writes_fields() && preset != applied_) apply_preset(preset);
  v.group("pace", pace, "Pace Controller (leader)");
  v.group("adapter", adapter, "Kinematic Synchronization Adapter (follower)");
  v.group("constraints", constraints, "joint contact plans and keep-out zones (used with a plan or zones)");
  v.group("feet", feet, "foot-plant steering (preset walk: the follower's feet, guided generations only)");
}

void GuidanceConfig::apply_preset(const std::string& name) {
  check_choice("guidance.preset", name, {"walk", "paper"});
  const bool walk = name == "walk";
  pace.window = walk ? std::vector<double>{0.7, 0.01} : std::vector<double>{0.7, 0.3};
  pace.opt_steps = walk ? "window" : "all";
  pace.steer_window = walk ? std::vector<double>{0.0, 0.0} : std::vector<double>{0.5, 0.0};
  pace.steer_iters = walk ? 2 : 0;
  pace.bone_weight = walk ? 0.0 : 0.8;
  feet.enabled = walk;
  feet.persons = walk ? "follower" : "both";
  feet.text_only = !walk;
  feet.window = walk ? std::vector<double>{0.2, 0.0} : std::vector<double>{0.0, 0.0};
  feet.num_steps = walk ? 3 : 0;
  feet.iters = walk ? 2 : 4;
  feet.pace_weight = walk ? 0.0 : 100.0;
  preset = applied_ = name;
}

void GuidanceConfig::validate() const {
  LF_CHECK(preset == applied_, "guidance.preset: set to \"{}\" without its values (the last applied: \"{}\"); call "
           "GuidanceConfig::apply_preset(\"{}\") instead of assigning it", preset, applied_, preset);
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

std::vector<int64_t> spread_steps(const std::vector<bool>& in, int64_t count) {
  std::vector<int64_t> ks;  // in loop order: k descending
  for (int64_t k = static_cast<int64_t>(in.size()) - 1; k >= 0; --k)
    if (in[static_cast<size_t>(k)]) ks.push_back(k);
  const int64_t n = static_cast<int64_t>(ks.size());
  if (count <= 0 || count >= n) return ks;
  std::vector<int64_t> out;
  for (int64_t i = 0; i < count; ++i) {
    int64_t idx = count == 1 ? (n - 1) / 2
                             : static_cast<int64_t>(std::lround(static_cast<double>(i) * (n - 1) / (count - 1)));
    if (out.empty() || out.back() != ks[static_cast<size_t>(idx)]) out.push_back(ks[static_cast<size_t>(idx)]);
  }
  return out;
}

}  // namespace lf::guidance
