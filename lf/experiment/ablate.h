// lf/experiment/ablate.h — `lf ablate`: a grid of config variations over a base config, each
// cell either a batch of generations (kind generate: one lf generate per seed; replications =
// seeds × samples) or a full evaluation (kind eval: lf eval of the cell's config; replications =
// the protocol's, values of `method`), resumable, with CSV / Markdown tables (mean ± 1.96·σ/√n)
// and PNG plots of every metric against the grid.
//
// Cells are the product of `variants` (labelled override sets) and the `grid` axes:
//   grid:     ["guidance.pace.window = [0.8, 0.2] | [0.7, 0.3] | [0.6, 0.4]",
//              "guidance.pace.mode = root | rigid"]            -> 3 x 2 cells
//   variants: ["text only: trajectory=[]", "pace: guidance.adapter.enabled=false", "pace+ksa:"]
// Layout of `out`: cells/cNN/{cell.json, config.yaml, seed_<s>/<lf generate run folder> | eval/},
// results.csv, results.md, results.json, plots/<metric>.png. A cell whose cell.json exists (with
// the same overrides) is not run again; a cell from a different grid is an error.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lf/core/config.h"
#include "lf/io/json.h"

namespace lf::dist {
class Group;
}

namespace lf::experiment {

struct GenerateConfig;
struct EvalConfig;

struct AblateConfig : Config {
  std::string kind = "generate";    ///< "generate" (base = lf generate config) | "eval" (base = lf eval config)
  std::string method = "guided";    ///< kind eval: the evaluated method whose values fill the table
  std::string base;                 ///< YAML of the base config
  std::vector<std::string> set;     ///< overrides applied to the base for every cell
  std::vector<std::string> grid;    ///< axes "key = v1 | v2 | ..."
  std::vector<std::string> variants;  ///< "label: k=v; k=v" (empty override list allowed)
  std::vector<int64_t> seeds{0, 1, 2};  ///< kind generate only (eval: protocol.seed / replications)
  std::vector<std::string> metrics{"avg_err_m",         "traj_err_20cm",      "loc_err_20cm", "penetration_ratio",
                                   "max_penetration_m", "foot_skating_ratio", "sample_s"};
  std::string plot_axis;            ///< grid key used as the plots' x axis ("" = the first axis)
  void visit_fields(FieldVisitor& v) override;
  void validate() const override;
};

/// One axis of the grid.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};
/// "key = v1 | v2" -> axis; lf::Error naming `entry` when malformed.
GridAxis parse_axis(const std::string& entry);

struct AblateCell {
  int64_t index = 0;
  std::string id;                       ///< "c00", "c01", ...
  std::string label;                    ///< "variant, key=value, ..."
  std::string variant;                  ///< variant label ("" without variants)
  std::vector<std::string> axis_values; ///< one per grid axis
  std::vector<std::string> overrides;   ///< variant's then the axes' "key=value"
};
/// Every cell, variants outer, axes in order (last axis fastest). Throws on malformed entries.
std::vector<AblateCell> expand_cells(const AblateConfig& cfg);

struct AblateProgress {
  int64_t cell = 0, cells = 0;
  std::string label;
  bool reused = false;   ///< finished earlier (resumed)
  double seconds = 0;
};

struct AblateResult {
  std::vector<AblateCell> cells;
  /// metric -> per cell -> replications (seeds x samples); missing metrics have no values.
  std::map<std::string, std::vector<std::vector<double>>> values;
  std::vector<std::string> plots;  ///< PNG files written (empty without OpenCV)
  int64_t reused = 0;
};

/// Every cell with its resolved config, checked as run_ablation checks them before it runs anything:
/// the base and every override apply (unknown keys and bad values are errors), the files a cell
/// reads exist, kind eval's `method` is one of the protocol's. Nothing is run or written; lf::Error
/// names the first bad cell. `generate` / `eval` (optional) get the resolved configs of the kind.
std::vector<AblateCell> resolve_cells(const AblateConfig& cfg, std::vector<GenerateConfig>* generate = nullptr,
                                      std::vector<EvalConfig>* eval = nullptr);

/// Validates every cell's resolved config first (nothing is run or written when one is bad),
/// then runs the missing cells and writes the tables and plots into `out_dir`.
/// With a `group` of several ranks (lf/dist/group.h) rank k runs cells k, k + R, ... (progress
/// reports its own), the values are gathered and rank 0 writes the tables (docs/distributed.md).
AblateResult run_ablation(AblateConfig& cfg, const std::string& out_dir,
                          const std::function<void(const AblateProgress&)>& progress = nullptr,
                          std::shared_ptr<dist::Group> group = nullptr);

/// The replication values of a generation's metrics (report.json "metrics" + timings) by name:
/// per sample (per_sample when num_samples > 1); foot_skating_ratio / bone_length_std_m are the
/// mean of the two persons; "sample_s" is the sampling wall time per sample; the constraint term's
/// measures (metrics.constraints.plan / .zones) come as plan_<name> / zones_<name>, e.g. plan_error_m, and a
/// leader-and-followers group's (metrics.group) as group_<name>, e.g. group_penetration_frames.
std::map<std::string, std::vector<double>> metric_values(const io::Json& metrics, double sample_s, int64_t samples);

}  // namespace lf::experiment
