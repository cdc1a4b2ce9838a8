// lf/experiment/generate.h — `lf generate`: text + optional leader trajectory -> two-person motion.
// GenerateConfig composes the model, diffusion and guidance configs with the run's inputs;
// generate() returns the result (with the Leader–Follower guidance chain hooked into the sampler
// when a trajectory is given); write_generation() writes the run folder atomically:
//   motion.npy     (T, 2, 262) float32 denormalised (sample k in sample_k/ when num_samples > 1)
//   joints.npy     (2, T, 22, 3) float32 metres, Y up (the 66 position channels per person)
//   trajectory_<p>.csv  the resampled target of leader person p (when guided)
//   report.json    config, seed, timings, versions, metrics (lf/experiment/metrics.h)
//   config.yaml    the resolved config (reading it back reproduces the run)
#pragma once

#include <torch/torch.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lf/core/config.h"
#include "lf/diffusion/config.h"
#include "lf/diffusion/sampler.h"
#include "lf/experiment/metrics.h"
#include "lf/guidance/config.h"
#include "lf/guidance/constraints.h"
#include "lf/io/json.h"
#include "lf/model/inference.h"
#include "lf/model/config.h"
#include "lf/motion/normalizer.h"

namespace lf::experiment {

/// Where lf finds the files a generation needs.
struct AssetsConfig : Config {
  std::string checkpoint;  ///< tensor archive from scripts/convert_intergen.py
  std::string vocab = "../shared/data/clip/bpe_simple_vocab_16e6.txt.gz";
  std::string mean = "../shared/data/stats/interhuman_262/global_mean.npy";
  std::string std = "../shared/data/stats/interhuman_262/global_std.npy";
  void visit_fields(FieldVisitor& v) override;
};

/// Takes longer than the model's window (lf/experiment/long_take.h).
struct LongTakeConfig : Config {
  int64_t window = 300;   ///< frames per window; a longer `length` is generated window by window
  int64_t overlap = 30;   ///< frames each window shares with the previous one (inpainted from it)
  bool inpaint = true;    ///< false: windows generated independently and joined where the last one ends
  double ramp_exponent = 0;  ///< per-step overlap weight 1 - (1 - r)^(1/e) of the linear ramp r; 0 = auto: max(1, steps / 25)
  void visit_fields(FieldVisitor& v) override;
  void validate() const override;
};

struct GenerateConfig : Config {
  model::ModelConfig model;
  diffusion::DiffusionConfig diffusion;
  AssetsConfig assets;
  model::InferenceConfig inference;   ///< precision / TF32 / attention kernel / CUDA graphs
  guidance::GuidanceConfig guidance;  ///< used only when `trajectory` is set
  LongTakeConfig long_take;           ///< used when length > long_take.window
  /// Leader root-path files (docs/trajectories.md): one for guidance.pace.leader 1 or 2, two
  /// (person 1's, person 2's) for "both"; empty = text-only generation (no guidance).
  std::vector<std::string> trajectory;
  /// A joint contact / avoidance plan file (JSON, lf/guidance/constraints.h) and which of its plans.
  std::string plan;
  int64_t plan_index = 0;
  /// Keep-out zones, "circle X Z R" or "polygon X1 Z1 X2 Z2 X3 Z3 ..." (metres, the trajectory's frame).
  std::vector<std::string> zones;
  std::string text = "Two people are dancing together.";
  int64_t length = 210;       ///< frames at 30 fps
  int64_t num_samples = 1;
  int64_t followers = 1;      ///< > 1: one leader and this many followers (lf/experiment/followers.h)
  int64_t seed = 0;
  std::string noise;          ///< optional NPY with x_T (N, T, 524) normalised; overrides seed noise
  std::string device = "cpu";
  int64_t threads = 0;        ///< intra-op threads (0 = LibTorch default)
  void visit_fields(FieldVisitor& v) override;
  void validate() const override;
};

struct StepRecord {
  int64_t iteration, t;
  double seconds;
};

struct GenerateResult {
  torch::Tensor motion_normalised;  ///< (N, T, 524)
  torch::Tensor motion;             ///< (N, T, 2, 262) denormalised
  torch::Tensor joints;             ///< (N, 2, T, 22, 3)
  torch::Tensor group_joints;       ///< followers > 1: (K+1, T, 22, 3), the leader first (else undefined)
  torch::Tensor group_motion;       ///< followers > 1: (T, K+1, 262)
  std::vector<StepRecord> steps;
  std::vector<LeaderTarget> targets;                  ///< resampled leader targets (empty: text only)
  std::vector<guidance::StepStats> guidance_steps;    ///< the guidance terms' per-step records
  std::vector<std::string> notes;                     ///< things the run decided (e.g. a term skipped)
  io::Json metrics;                                   ///< generation_metrics + "guidance"
  std::string device;                                 ///< where it ran ("cpu", "cuda:0")
  std::string inference;                              ///< the mode that ran, e.g. "fast+fused_attention+cuda_graph"
  double seconds_load = 0, seconds_text = 0, seconds_sample = 0;
};

/// Progress callback: (step done, total steps).
using ProgressFn = std::function<void(int64_t, int64_t)>;

/// What a run adds beyond the texts, the noise and the leader targets.
struct RunExtras {
  guidance::Constraints constraints;              ///< contact plan rows and keep-out zones (empty: none)
  std::vector<diffusion::StepHook*> hooks;        ///< after the guidance chain, in order (a long take's inpainting)
};

class InterGenPipeline;

/// The network, tokenizer and statistics of a GenerateConfig, loaded once and reused for many
/// generations (lf eval runs thousands). Uses the config's model / diffusion / guidance / assets.
class GenerationSession {
 public:
  explicit GenerationSession(const GenerateConfig& cfg);
  ~GenerationSession();
  GenerationSession(const GenerationSession&) = delete;
  GenerationSession& operator=(const GenerationSession&) = delete;

  /// The config's trajectory files resampled to `length` (empty: text only). `notes` (optional)
  /// receives what reading them found (a path stretched in time).
  std::vector<LeaderTarget> read_targets(int64_t length, std::vector<std::string>* notes = nullptr) const;
  /// The config's plan and zones, plus the zones `targets`' trajectory files name (read_targets),
  /// checked against `length` (empty: none).
  guidance::Constraints read_constraints(int64_t length, const std::vector<LeaderTarget>& targets) const;
  /// One batch: texts (N), x_T (N, T, 524) normalised initial noise, leader targets shared by all
  /// N (T rows each; empty = text only). `seed` seeds the sampler's noise (DDPM / eta > 0) and,
  /// as seed + 1, the guidance chain. Each target passes guidance::check_target (T rows, finite,
  /// a speed a person can move at).
  GenerateResult run(const std::vector<std::string>& texts, const torch::Tensor& x_T,
                     const std::vector<LeaderTarget>& targets, uint64_t seed, const ProgressFn& progress = nullptr,
                     const RunExtras& extras = {});
  const GenerateConfig& config() const { return cfg_; }
  const motion::Normalizer& normalizer() const { return *norm_; }

 private:
  GenerateConfig cfg_;
  std::unique_ptr<InterGenPipeline> pipe_;
  std::unique_ptr<motion::Normalizer> norm_;
  std::vector<std::string> notes_;  ///< load-time notes (ignored asset paths), copied into every result
  double seconds_load_ = 0;
};

/// GenerationSession(cfg).run(cfg.text x num_samples, noise from cfg.seed or cfg.noise, cfg's
/// trajectory files, cfg.seed).
GenerateResult generate(GenerateConfig& cfg, const ProgressFn& progress = nullptr);

/// Writes the run folder (see the header comment). Files are staged in a temporary folder next
/// to `out_dir` and moved into place only when all are written.
void write_generation(const std::string& out_dir, GenerateConfig& cfg, const GenerateResult& r,
                      const io::Json& extra_report = io::Json::object());

/// Versions block for reports: lf, libtorch, device.
io::Json versions_json();

}  // namespace lf::experiment
