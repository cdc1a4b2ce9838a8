// lf/guidance/config.h — the configuration of the Leader–Follower guidance terms:
// PaceControllerConfig (trajectory replacement + x0 optimisation for the leader), AdapterConfig (the
// Kinematic Synchronization Adapter for the follower) and GuidanceConfig (both, in chain order), plus
// the shared denoising-window helper and the per-step statistics record every term appends to.
//
// Windows are two numbers {hi, lo} with hi >= lo, inclusive on both ends:
//   window_unit "fraction": hi >= t / diffusion_steps >= lo  (t = original timestep the net sees;
//                           {0.7, 0.3} = original t in [300, 700] for 1000 steps, the paper's mid stage)
//   window_unit "step":     hi >= k >= lo for the respaced step index k (S-1 at the first, noisiest
//                           step, 0 at the last).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "lf/core/config.h"
#include "lf/motion/capsule.h"

namespace lf::guidance {

/// A step bound that every step meets (k counts down from the number of sampling steps - 1 to 0).
constexpr int64_t kAllSteps = 100000;

struct PaceControllerConfig : lf::Config {
  bool enabled = true;
  std::string leader = "1";                ///< "1", "2" or "both"
  std::vector<double> window{0.7, 0.3};    ///< {hi, lo}, see window_unit
  std::string window_unit = "fraction";    ///< "fraction" | "step"
  std::string mode = "rigid";              ///< "root" | "rigid"
  bool noised_target = true;               ///< q_sample the target to the step's level before blending
  int64_t opt_iters = 10;                  ///< optimiser iterations on x0 per step (0 = no optimisation)
  double opt_lr = 0.4;                     ///< learning rate (SGD on the summed squared error: the
                                           ///< residual shrinks by |1 - 2 lr| per iteration)
  std::string optimizer = "sgd";           ///< "sgd" | "adam" (Adam's steps are ~lr metres each)
  std::string opt_steps = "all";           ///< "all" | "window": steps at which x0 is optimised
  std::string noise = "shift";             ///< noised target: "fresh" noise, or "shift" x_t by sqrt(abar) x the x0 change (keeps x_t's noise)
  double smooth_sigma = 5;                 ///< Gaussian smoothing of the x0 offset over frames (0 = per-frame offsets)
  double late_scale = 1;                   ///< scale of the x0 offset at the steps after the window (1 = as inside; 0 = none)
  std::string edit_velocity = "every";     ///< rigid offsets edit the velocity channels at "every" step or only the "final" one
  bool carry_edit = true;                  ///< x_t += sqrt(abar) x the x0 edit: the update keeps the network's noise estimate
  double bone_weight = 0.8;                ///< skeleton term: fraction of the way to the leader's median bone lengths per step
  double floor_weight = 1;                 ///< floor term: fraction of the way to the lowest foot on y = 0 per step
  int64_t body_min_step = 0;               ///< skeleton and floor terms run at optimised steps k >= this (the last stay the network's)
  int64_t floor_max_step = 0;              ///< floor term only at optimised steps k <= this (0 = the last step only)
  double turn_weight = 0;                  ///< turn term: fraction of the way to facing along the path per step (0 = off)
  double turn_sigma = 8;                   ///< turn term: Gaussian smoothing (frames) of the two headings
  double turn_max_step = 0.35;             ///< turn term: at most this many radians per frame and step
  std::vector<double> steer_window{0.5, 0.0};  ///< {hi, lo} (window_unit): steps where x_t is steered through the network
  int64_t steer_num_steps = 0;             ///< steered steps, evenly spread over steer_window (0 = all of its steps)
  int64_t steer_iters = 0;                 ///< gradient steps on x_t through the network per steered step (0 = off)
  double steer_rate = 1.0;                 ///< fraction of the root loss each step removes to first order (Polyak step)
  double steer_max_step = 0.05;            ///< cap of a step's RMS change per x_t entry (normalised units; 0 = none)
  std::string steer_branch = "cfg";        ///< gradient through the "cfg" combination, or the "cond" branch alone (half the work)
  bool cuda_graph = true;                  ///< CUDA: each step's x0 edit replays one captured graph (pace_edit.h)
  std::string kernels = "auto";            ///< CUDA: "auto" = lf's kernels for the x0 edit where they cover the step; "torch" = LibTorch's ops
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

struct AdapterConfig : lf::Config {
  bool enabled = true;
  std::vector<double> window{0.7, 0.0};    ///< {hi, lo} (same units as window_unit)
  std::string window_unit = "fraction";    ///< "fraction" | "step"
  int64_t num_steps = 2;                   ///< steps, evenly spread inside the window, where it runs (2: its first and last)
  double delta = 0.2;                      ///< L_joint hinge distance between same-index joints (m)
  double capsule_margin = 0.02;            ///< extra clearance in the capsule hinge loss (m)
  double lambda_velocity = 0.1;            ///< weight of L_velocity (velocity similarity penalty)
  double velocity_margin = 0.9;            ///< L_velocity counts max(0, cos - margin) per joint and frame (<= -1: plain cosines)
  int64_t iters = 15;                      ///< optimiser iterations on the follower per run
  double lr = 0.04;                        ///< Adam learning rate (m) on the follower's offsets
  double push_m = 0.05;                    ///< reverse-motion margin added to the penetration depth (m)
  std::string frames = "all";              ///< offsets of the "colliding" frames only, or of "all" frames (smoothed)
  double smooth_sigma = 5;                 ///< frames = all: Gaussian smoothing of the follower's offset over frames
  int64_t dilate_frames = 10;              ///< frames = all: the loss also counts frames this close to a collision
  std::string edit_velocity = "every";     ///< the follower's velocity channels follow its offset at "every" run or only the "final" step
  bool carry_edit = true;                  ///< as pace.carry_edit, for the follower's edit
  bool cuda_graph = true;                  ///< CUDA: the optimiser loop replays one captured graph
  bool skip_clear = true;                  ///< read whether anything collides (one host read per run) and skip a clear pass
  std::string kernels = "auto";            ///< CUDA: "auto" = lf's kernels for the optimiser loop (fp32); "torch" = LibTorch's ops
  bool edit = true;                        ///< edit the follower's x0 at num_steps steps of window (false: steering only)
  double steer_weight = 0;                 ///< weight of the follower's hinges in the Pace Controller's steering loss (0 = off)
  bool text_only = false;                  ///< also run without a trajectory: the follower is the person pace.leader does not name
  motion::CapsuleConfig capsules;
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// The constraint term (lf/guidance/constraints.h): joint contact / avoidance plans and keep-out
/// zones. It acts only when the generation has a plan or zones.
struct ConstraintConfig : lf::Config {
  bool enabled = true;
  std::vector<double> window{1.0, 0.0};    ///< {hi, lo} (same units as window_unit); default: every step
  std::string window_unit = "fraction";    ///< "fraction" | "step"
  double weight = 1.0;                     ///< fraction of each violation corrected per step
  double body_share = 0.5;                 ///< share of a contact correction made by moving the whole body (horizontally)
  double smooth_sigma = 1;                 ///< Gaussian smoothing of the corrections over frames (0 = per frame)
  double zone_margin = 0.05;               ///< zones are kept clear by this much more (m)
  double min_root_distance = 0.5;          ///< with a plan, pelvises are kept this far apart horizontally (InterControl's 0.5 m; 0 = off)
  int64_t min_step = 0;                    ///< acts at respaced steps k >= this (the last ones stay the network's)
  bool carry_edit = true;                  ///< as pace.carry_edit
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// The foot-plant term (lf/guidance/feet.h): x_t steered through the network so that planted feet
/// do not slide. Off in its own defaults; guidance.preset walk turns it on for the follower, guided only.
struct FeetConfig : lf::Config {
  bool enabled = false;
  std::string persons = "both";            ///< "both" | "1" | "2" | "follower" (the person pace.leader does not name)
  bool text_only = true;                   ///< also run without a trajectory (false: guided generations only)
  std::vector<double> window{0.0, 0.0};    ///< {hi, lo} (window_unit): the steered steps; {0, 0}: the last
  std::string window_unit = "fraction";    ///< "fraction" | "step"
  int64_t num_steps = 0;                   ///< steered steps, evenly spread over window (0 = all of its steps)
  int64_t iters = 4;                       ///< gradient steps through the network per steered step
  double rate = 1.0;                       ///< fraction of the slide each step removes to first order (Polyak step)
  double max_step = 0.05;                  ///< cap of a step's RMS change per x_t entry (normalised units; 0 = none)
  double contact_height = 0.05;            ///< a foot joint below this (m) in two frames in a row is planted
  double floor_weight = 0;                 ///< the lowest foot's squared height (m²) × this joins the slide: the body stands on
                                           ///< the floor, so that its planted feet are seen and held (0 = off)
  double pace_weight = 100;                ///< where the Pace Controller steers the same step: the slide × this joins
                                           ///< its loss, in its passes (0 = the term's own passes there too)
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// The schedules `guidance.preset` names. A preset sets the keys apply_preset lists; keys given after
/// it (below it in a file, or a later --set) override them.
///   "walk" (the default): the x0 edit of the Pace Controller from t/T = 0.7 down to the step before
///          the last, the last step the network's own, at an x_t steered through it (2 gradient
///          steps) onto the path; no skeleton term (it lifted the body off the floor); the follower's
///          planted feet held by the foot-plant term at 3 steps of t/T <= 0.2 (2 passes each), on
///          guided generations only (text only stays InterGen's sampler).
///   "paper": the paper's Algorithm 1 as lf first implemented it: replacement in t/T 0.7-0.3 and the
///          x0 edit at every step, the skeleton term on, nothing steered, no foot-plant term.

struct GuidanceConfig : lf::Config {
  GuidanceConfig() { apply_preset("walk"); }
  std::string preset = "walk";             ///< "walk" | "paper": the schedule (above)
  PaceControllerConfig pace;
  AdapterConfig adapter;
  ConstraintConfig constraints;
  FeetConfig feet;
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
  /// Sets the preset's keys (pace.window, opt_steps, steer_window, steer_iters, bone_weight; feet.enabled,
  /// persons, text_only, window, num_steps, iters, pace_weight; every other key is kept) and `preset`.
  /// Reading a config calls it when it reads `preset`; C++ callers call it instead of assigning it.
  void apply_preset(const std::string& name);

 private:
  std::string applied_;                    ///< the preset whose values were last applied
};

/// Which respaced steps k (index k of the result) lie inside `window`. timestep_map: the sampling
/// schedule's k -> original t; diffusion_steps: the training T. Throws on a malformed window.
std::vector<bool> window_steps(const std::vector<double>& window, const std::string& window_unit,
                               const std::vector<int64_t>& timestep_map, int64_t diffusion_steps);

/// `count` steps of a window_steps mask, evenly spread over it (its first and last included), as
/// respaced indices k in loop order (descending); count <= 0 or >= the window's size: all of them.
std::vector<int64_t> spread_steps(const std::vector<bool>& in, int64_t count);

/// One record per term and step that did something.
struct StepStats {
  std::string term;               ///< "pace" | "adapter" | "constraints"
  int64_t iteration = 0, k = 0, t = 0;
  bool replaced = false;          ///< pace: x_t replacement ran at this step
  bool optimised = false;         ///< x0 optimisation ran at this step
  bool steered = false;           ///< pace: x_t was steered through the network at this step
  double steer_loss_before = 0;   ///< pace: root loss (m², summed) of the network's x0 at x_t before steering / at the steered x_t
  double steer_loss_after = 0;
  double loss_before = 0;         ///< pace: root MSE (m^2) before; adapter: S = L_joint + lambda L_vel
  double loss_after = 0;
  double traj_err_before_m = 0;   ///< pace: mean root distance to the target over constrained frames
  double traj_err_after_m = 0;
  int64_t collision_frames_before = 0;  ///< adapter: colliding frames summed over the batch; constraints: frames in a zone
  int64_t collision_frames_after = 0;

  /// A record of `term` at a step (the rest zero).
  static StepStats at(std::string term, int64_t iteration, int64_t k, int64_t t) {
    StepStats s;
    s.term = std::move(term);
    s.iteration = iteration;
    s.k = k;
    s.t = t;
    return s;
  }
};

}  // namespace lf::guidance
