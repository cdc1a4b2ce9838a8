// lf/experiment/long_take.h — takes longer than the model's window: the take is made
// of windows of long_take.window frames, each sharing long_take.overlap frames with the one before.
// Each window is generated in its own canonical frame (person 1's root at the origin facing +Z at
// the window's first frame, as the model was trained); its overlap is inpainted from the previous
// window (x_t replaced by the known frames noised to the step's level, x0 by the known frames), and
// the windows are cross-faded over the overlap in the world frame. One trajectory, plan and set of
// zones span the whole take; each window gets its part in its own frame.
//
// report.json "long_take": the windows and, per seam, the largest frame-to-frame joint jump and root
// speed change around it against the same measures inside the windows (the model's own range).
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "lf/diffusion/sampler.h"
#include "lf/experiment/generate.h"
#include "lf/guidance/constraints.h"
#include "lf/io/json.h"
#include "lf/motion/normalizer.h"

namespace lf::experiment {

/// The StepHook that pins frames [0, O) of a window to known values: known (N, O, 524) normalised.
/// Before the model call x_t's overlap becomes sqrt(abar) known + sqrt(1 - abar) noise (fresh noise
/// from `seed`). After it, each person's predicted window is translated (all joint positions, xz) by
/// the mean gap between the known and the predicted root over the overlap, so that what the network
/// continues starts where the overlap ends (a small model keeps its own idea of where a window
/// starts otherwise: seams of 1-3 m), x0's overlap becomes known, and x_t carries the edit
/// (sqrt(abar) times it, as the Pace Controller's carry_edit).
class OverlapInpaint : public diffusion::StepHook {
 public:
  /// ramp_exponent e: the overlap's weight at each step is 1 - (1 - r)^(1/e) of the linear ramp r
  /// (1 at the first overlap frame to 1/O at the last). Applied at every step, the weight compounds
  /// (the network copies x_t at low noise), so with e = 1 the known frames hold nearly the whole
  /// overlap and the take jumps at its end; e = 2 spreads the hand-over (docs/guidance.md).
  OverlapInpaint(torch::Tensor known, motion::Normalizer normalizer, uint64_t seed, double ramp_exponent = 2);
  void before_model(diffusion::StepState& s) override;
  void after_model(diffusion::StepState& s) override;

 private:
  torch::Tensor known_;
  motion::Normalizer norm_;
  torch::Generator gen_;
  double exponent_;
};

/// A yaw-and-origin frame per sample: world -> window maps p to R(-yaw) (p - origin) in xz.
struct WindowFrame {
  torch::Tensor origin_x, origin_z, yaw;  ///< (N) float64
};

/// The canonical frame of features (N, T, 2, 262) at frame f: person 1's root xz and its facing
/// (from its hips and shoulders; yaw 0 = facing +Z).
WindowFrame frame_at(const torch::Tensor& motion, int64_t f);
/// Features (N, T, 2, 262) world -> window frame (positions and velocities; the rest unchanged).
torch::Tensor to_window(const torch::Tensor& motion, const WindowFrame& w);
/// Features (N, T, 2, 262) window -> world frame.
torch::Tensor to_world(const torch::Tensor& motion, const WindowFrame& w);

/// The frame-to-frame jumps of a take, joints (N, 2, T, 22, 3): (N, T) the largest joint
/// displacement over persons and joints between frames t-1 and t (m; frame 0: 0), and (N, T) the
/// largest change of root horizontal speed over persons (m/s at fps).
std::pair<torch::Tensor, torch::Tensor> frame_jumps(const torch::Tensor& joints, double fps);

/// Generates session.config().length frames (> long_take.window) for `text`, num_samples samples,
/// window by window (seed + window index seeds each window's noise and guidance). targets: leader
/// paths of the whole take (T rows); constraints: rows / zones of the whole take.
GenerateResult generate_long_take(GenerationSession& session, const std::string& text,
                                  const std::vector<LeaderTarget>& targets, const guidance::Constraints& constraints,
                                  const ProgressFn& progress = nullptr);

}  // namespace lf::experiment
