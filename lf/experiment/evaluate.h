// lf/experiment/evaluate.h — `lf eval`: the InterGen evaluation protocol (spec §5.2) on an
// InterHuman split, for the ground truth, text-only InterGen and Leader–Follower guided
// generation (the leader follows its ground-truth root path, the paper's protocol), with the
// control / physics metrics of lf/experiment/metrics.h, aggregated over replications as mean ±
// 1.96·σ/√R (lf::eval::ci95).
//
// Per replication r (generator seeded from seed and r): a ground-truth pass over the split
// (random crops / person order of the dataset), then per method every item is generated with its
// caption and ground-truth length (`mm_samples` random items get `mm_repeats` samples for
// MultiModality), embedded with InterCLIP in shuffled batches of `batch_size` (drop_last) and
// scored: R-precision top-1/2/3, MM Dist, FID vs the GT pass, Diversity, MultiModality.
// Generated motions are cached under out/cache/<method>/r<r>/ so an interrupted run resumes.
// Outputs: results.md (Table 1 shape + control metrics), results.csv, results.json (every raw
// number per replication), eval_config.yaml.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lf/core/config.h"
#include "lf/data/interhuman.h"
#include "lf/eval/evaluator.h"
#include "lf/experiment/generate.h"

namespace lf::dist {
class Group;
}

namespace lf::experiment {

struct EvalProtocolConfig : Config {
  std::vector<std::string> methods{"ground_truth", "text_only", "guided"};
  int64_t replications = 20;    ///< replication_times
  int64_t batch_size = 96;      ///< evaluation batch (fixed to 96 by the reference)
  int64_t mm_samples = 100;     ///< MultiModality items (0 = skip MultiModality)
  int64_t mm_repeats = 30;      ///< generations per MultiModality item
  int64_t mm_times = 10;        ///< MultiModality pairs
  int64_t diversity_times = 300;
  int64_t max_items = 0;        ///< use only the first N items of the split (0 = all)
  bool include_height = true;   ///< guided: constrain the root's y too (else x, z only)
  int64_t seed = 0;
  void visit_fields(FieldVisitor& v) override;
  void validate() const override;
};

struct EvalConfig : Config {
  GenerateConfig generate;      ///< model, diffusion, guidance, assets, device (text/length/trajectory unused)
  data::InterHumanConfig data;  ///< the split evaluated (test, no mirroring)
  eval::EvaluatorConfig evaluator;
  std::string evaluator_checkpoint;  ///< converted InterCLIP weights (scripts/convert_intergen.py)
  EvalProtocolConfig protocol;
  EvalConfig();
  void visit_fields(FieldVisitor& v) override;
  void validate() const override;
};

struct EvalProgress {
  std::string phase;   ///< "r3 guided: generate", "r3 guided: embed", ...
  int64_t done = 0, total = 0;
};

struct EvalResult {
  /// method -> metric -> one value per replication.
  std::map<std::string, std::map<std::string, std::vector<double>>> values;
  int64_t items = 0;
  int64_t cached = 0;      ///< generations read back from the cache
  int64_t generated = 0;   ///< generations run now
};

/// Runs the protocol into out_dir (resuming from its cache). Every input is checked before the
/// first generation (dataset, evaluator checkpoint, model checkpoint, sizes of the protocol).
/// With a `group` of several ranks (lf/dist/group.h) each rank generates, caches and embeds its
/// contiguous shard of the items (progress counts its own); the embeddings and sums are gathered
/// and every rank computes the same tables, which rank 0 writes (docs/distributed.md).
EvalResult run_evaluation(EvalConfig& cfg, const std::string& out_dir,
                          const std::function<void(const EvalProgress&)>& progress = nullptr,
                          std::shared_ptr<dist::Group> group = nullptr);

/// Writes results.md / results.csv / results.json of `res` into out_dir (run_evaluation calls it).
void write_eval_report(const EvalConfig& cfg, const EvalResult& res, const std::string& out_dir);

/// Metric columns of the results table, in order (Table 1, then control / physics).
const std::vector<std::string>& eval_metric_names();

}  // namespace lf::experiment
