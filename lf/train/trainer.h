// lf/train/trainer.h — training and fine-tuning InterGen with its own objective (lf/train/losses.h):
// TrainConfig (data source, model / diffusion / optimiser groups, schedule, checkpointing,
// validation, logging), the Trainer loop (AdamW, warm-up + cosine learning rate, gradient clipping,
// optional EMA, 10 % text dropout, uniform timesteps), checkpoints in lf's tensor-archive format
// and exact resume, normalisation statistics from the training data. Library code: nothing is
// printed; a callback receives a TrainStats per step, and a CSV log is written to out_dir.
//
// Files in out_dir (docs/training.md):
//   ckpt_<step>.pt        model state (lf::io tensor archive; loads with InterGenPipeline / load_state_dict)
//   ckpt_<step>.optim.pt  AdamW state (torch::save of the optimizer), for resume
//   ckpt_<step>.ema.pt    EMA weights (when optim.ema_decay > 0), same format as ckpt_<step>.pt
//   final.pt (+ .optim.pt, .ema.pt)   the same after the last step
//   global_mean.npy, global_std.npy   the normalisation statistics the run used (262,) float32
//   train_log.csv                      one row per logged step
// With `tokenizer: words` every archive's meta also carries the model's own text vocabulary
// (kMetaTextVocab, set by the caller with set_checkpoint_meta) and its normalisation statistics
// (kMetaNormalizer: {"mean": [262], "std": [262]}), so lf generate needs no file besides it.
//
// Determinism: every step draws its batch, timesteps and text dropout from a generator seeded
// with (seed, step), each item's crop and noise from one seeded with (seed, step, item), and seeds
// torch's global generator with the step's value (dropout), so a resumed run takes exactly the
// steps an uninterrupted one would (on the same device), and R data-parallel ranks draw exactly
// the samples one process does (dropout masks aside: each rank draws its own).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lf/core/config.h"
#include "lf/data/interhuman.h"
#include "lf/diffusion/config.h"
#include "lf/io/json.h"
#include "lf/model/config.h"
#include "lf/model/intergen.h"
#include "lf/motion/normalizer.h"
#include "lf/train/clip_data.h"
#include "lf/train/losses.h"

namespace lf::dist {
class Group;
}

namespace lf::train {

/// Archive meta keys of a self-contained model (docs/training.md).
inline constexpr const char* kMetaTextVocab = "text_vocab";
inline constexpr const char* kMetaNormalizer = "normalizer";

/// The statistics embedded in an archive's metadata under kMetaNormalizer (mean, std: (262,)
/// float32); nullopt when the archive has none (not lf's JSON, or no such key). A key that is
/// there but malformed is an lf::Error naming `source`.
std::optional<motion::Normalizer> embedded_normalizer(const io::Json& meta, const std::string& source);
/// The statistics as embedded_normalizer reads them: {"mean": [262], "std": [262]}.
io::Json normalizer_json(const motion::Normalizer& norm);

struct OptimConfig : lf::Config {
  double lr = 1e-4;            ///< AdamW peak learning rate (InterGen: 1e-4)
  double weight_decay = 2e-5;  ///< AdamW weight decay (InterGen: 2e-5)
  int64_t warmup_steps = 10;   ///< linear warm-up length; lr factor min(1, (s+1)/warmup)
  bool cosine = true;          ///< cosine decay 0.5 (1 + cos(pi s / steps)) over the run
  double grad_clip = 0.5;      ///< clip_grad_norm_ max norm (0 = no clipping; InterGen: 0.5)
  double ema_decay = 0.0;      ///< EMA of the weights (0 = off), e.g. 0.999

  void visit_fields(lf::FieldVisitor& v) override;
};

/// The objective's term weights (losses.h LossWeights); the defaults are InterGen's.
struct LossWeightsConfig : lf::Config {
  LossWeights w{};
  void visit_fields(lf::FieldVisitor& v) override;
};

/// data::InterHumanConfig's fields; validated only when TrainConfig::source is interhuman.
struct InterHumanSourceConfig : lf::Config {
  data::InterHumanConfig dataset;
  void visit_fields(lf::FieldVisitor& v) override { dataset.visit_fields(v); }
};

struct TrainConfig : lf::Config {
  std::string source = "bvh";            ///< bvh (mocap clips, group `data`) | interhuman (group `interhuman`)
  ClipDataConfig data;
  InterHumanSourceConfig interhuman;
  std::string val_split = "val";         ///< interhuman: split of the validation batch
  model::ModelConfig model;
  diffusion::DiffusionConfig diffusion;  ///< diffusion_steps and beta_schedule of the training process
  OptimConfig optim;
  LossWeightsConfig loss;                ///< term weights (default: InterGen's)
  int64_t t_bar = kDefaultTBar;          ///< geometric losses only for t <= t_bar
  double cond_drop_prob = kCondDropProb; ///< text dropout for classifier-free guidance
  int64_t batch_size = 32;
  int64_t data_workers = 0;              ///< threads preparing the next steps' batches (0 = in the step)
  int64_t steps = 1000;                  ///< total optimisation steps (a resumed run continues to this)
  double time_limit_s = 0;               ///< stop after this many seconds of training (final checkpoint written); 0 = none
  int64_t seed = 0;
  std::string device = "cpu";            ///< cpu | cuda | cuda:N
  bool amp = false;                      ///< CUDA bf16 autocast of the network (libtorch >= 2 only)
  bool tf32 = false;                     ///< CUDA: float32 matmuls may use TF32 (float32_matmul_precision "high")
  std::string out_dir = "out/train";
  int64_t checkpoint_every = 0;          ///< 0 = only the final checkpoint
  int64_t val_every = 0;                 ///< 0 = no validation
  int64_t val_batch = 0;                 ///< 0 = batch_size
  int64_t log_every = 1;                 ///< CSV row every N steps (and every validated step)
  std::string init_checkpoint;           ///< fine-tune: start from this converted InterGen archive
  std::string resume;                    ///< continue from out_dir-style ckpt_<step>.pt
  std::string stats_dir;                 ///< global_mean.npy / global_std.npy; empty = init_checkpoint's embedded ones, else the data
  int64_t stats_samples = 256;           ///< samples drawn to compute the statistics
  std::string vocab = "../shared/data/clip/bpe_simple_vocab_16e6.txt.gz";  ///< CLIP BPE file (read by the caller)
  std::string tokenizer = "clip";        ///< clip (BPE `vocab`) | words (vocabulary of the captions, embedded with the stats)
  bool overfit_batch = false;            ///< debugging: every step reuses step 1's batch, t and noise
  double grad_bucket_mb = 25;            ///< data parallel: gradients are all-reduced in buckets of this size

  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

struct TrainStats {
  int64_t step = 0;                                     ///< steps finished (1-based)
  double lr = 0;
  std::vector<std::pair<std::string, double>> terms;    ///< LossTerms::named(), float
  double total = 0;
  double grad_norm = 0;                                 ///< before clipping
  double samples_per_s = 0;                             ///< this step
  double elapsed_s = 0;                                 ///< since run() started
  bool validated = false;
  double val_total = 0;                                 ///< when validated
  std::string checkpoint;                               ///< path written at this step, or ""
};

/// Captions -> CLIP token ids (N, L) int64 (clip.tokenize with truncate=True). Injected by the caller
/// (lf::text::ClipTokenizer in the CLI) so that lf/train does not depend on lf/text.
using TokenizeFn = std::function<torch::Tensor(const std::vector<std::string>&)>;

/// Called after every step; return false to stop early (a final checkpoint is still written).
using StepCallback = std::function<bool(const TrainStats&)>;

struct TrainResult {
  int64_t first_step = 0;       ///< step the run started from (0, or the resumed step)
  int64_t last_step = 0;
  std::string final_checkpoint;
  double seconds = 0;
  std::vector<double> losses;   ///< total loss per step of this run
  std::vector<std::pair<int64_t, double>> val_losses;
  bool stopped_by_time_limit = false;  ///< time_limit_s ended the run before `steps`
  bool interrupted = false;     ///< a stop was requested (lf/core/interrupt.h): final_checkpoint is
                                ///< the resumable ckpt_<last_step>.pt (resume: it), not final.pt
};

/// lr of step s (0-based) of `steps`: lr * cosine factor * warm-up factor.
double learning_rate(const OptimConfig& o, int64_t s, int64_t steps);

/// Mean / std (262,) float32 over the valid frames of both persons of the batches' raw motions;
/// std is floored at `std_floor` so constant channels stay finite.
std::pair<torch::Tensor, torch::Tensor> feature_stats(const std::vector<data::InterHumanBatch>& batches,
                                                      double std_floor = 1e-3);

class Trainer {
 public:
  /// Builds data, model (init_checkpoint / resume loaded strictly), optimiser, statistics.
  /// lf::Error for unusable settings or files.
  /// With `group` (lf/dist/group.h) of several ranks, data parallel: each rank takes its shard of
  /// every batch, gradients are summed in buckets, and only rank 0 writes files (docs/distributed.md).
  Trainer(TrainConfig cfg, TokenizeFn tokenize, std::shared_ptr<dist::Group> group = nullptr);
  ~Trainer();

  /// One optimisation step (the next one); does not checkpoint or validate.
  TrainStats train_step();
  /// Mean total loss of the fixed validation batch (eval mode, no dropout, fixed t / noise).
  double validation_loss();
  /// Runs until cfg.steps (checkpoints, validation, CSV log, callback).
  TrainResult run(const StepCallback& cb = {});
  /// Writes <out_dir>/<stem>.pt (+ .optim.pt, .ema.pt); returns the model archive path.
  std::string save_checkpoint(const std::string& stem);
  /// Adds `key: value` to the meta of every archive written from now on (e.g. kMetaTextVocab).
  void set_checkpoint_meta(const std::string& key, io::Json value);

  int64_t step() const;
  model::InterGen& model();
  const motion::Normalizer& normalizer() const;
  const TrainConfig& config() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace lf::train
