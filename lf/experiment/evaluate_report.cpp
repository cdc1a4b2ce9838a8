// lf/experiment/evaluate_report.cpp — the tables and raw-number JSON of lf eval.
#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "lf/eval/metrics.h"
#include "lf/experiment/evaluate.h"
#include "lf/experiment/tables.h"
#include "lf/io/atomic_file.h"
#include "lf/io/json.h"

namespace fs = std::filesystem;

namespace lf::experiment {
namespace {

/// Column titles of results.md (the paper's Table 1 names, then the control metrics).
std::string title(const std::string& metric) {
  static const std::map<std::string, std::string> t = {
      {"r_precision_top1", "R-Prec Top-1 ↑"}, {"r_precision_top2", "Top-2 ↑"}, {"r_precision_top3", "Top-3 ↑"},
      {"fid", "FID ↓"}, {"mm_dist", "MM Dist ↓"}, {"diversity", "Diversity →"}, {"multimodality", "MModality ↑"},
      {"avg_err_m", "Avg err (m) ↓"}, {"traj_err_20cm", "Traj err 20cm ↓"}, {"loc_err_20cm", "Loc err 20cm ↓"},
      {"traj_err_50cm", "Traj err 50cm ↓"}, {"loc_err_50cm", "Loc err 50cm ↓"},
      {"penetration_ratio", "Penetration ↓"}, {"max_penetration_m", "Max pen. (m) ↓"},
      {"foot_skating_ratio", "Foot skating ↓"}, {"bone_length_std_m", "Bone std (m) ↓"},
      {"sample_s", "Time / sample (s)"}};
  auto it = t.find(metric);
  return it == t.end() ? metric : it->second;
}

}  // namespace

void write_eval_report(const EvalConfig& cfg, const EvalResult& res, const std::string& out_dir) {
  const fs::path out(out_dir);
  Table md, csv;
  md.columns = {"Method"};
  csv.columns = {"method"};
  for (const auto& m : eval_metric_names()) {
    md.columns.push_back(title(m));
    csv.columns.insert(csv.columns.end(), {m + "_mean", m + "_ci95", m + "_n"});
  }
  io::Json methods = io::Json::object(), summary = io::Json::object();
  for (const auto& method : cfg.protocol.methods) {
    auto it = res.values.find(method);
    if (it == res.values.end()) continue;
    std::vector<std::string> mrow = {method}, crow = {method};
    io::Json raw = io::Json::object(), sum = io::Json::object();
    for (const auto& m : eval_metric_names()) {
      auto v = it->second.find(m);
      if (v == it->second.end() || v->second.empty()) {
        mrow.push_back("-");
        crow.insert(crow.end(), {"", "", "0"});
        continue;
      }
      const auto ci = eval::ci95(v->second);
      mrow.push_back(format_interval(ci, m == "sample_s" ? 2 : 3));
      crow.insert(crow.end(), {fmt::format("{:.9g}", ci.mean), fmt::format("{:.9g}", ci.half_width),
                               std::to_string(v->second.size())});
      raw.set(m, io::Json::array_of(v->second));
      io::Json s = io::Json::object();
      s.set("mean", ci.mean);
      s.set("ci95", ci.half_width);
      sum.set(m, s);
    }
    md.add_row(mrow);
    csv.add_row(crow);
    methods.set(method, raw);
    summary.set(method, sum);
  }
  write_table(csv, (out / "results.csv").string(), "");
  std::string text = fmt::format(
      "# lf eval: {} items of {} ({} split), {} replication(s), batch {}\n\n"
      "Mean ± 1.96·σ/√R over replications (σ: population std). Control metrics are against each item's "
      "ground-truth leader root path (leader {}).\n\n",
      res.items, cfg.data.data_root, cfg.data.split, cfg.protocol.replications, cfg.protocol.batch_size,
      cfg.generate.guidance.pace.leader);
  io::write_file_atomic((out / "results.md").string(), text + md.to_markdown());
  io::Json j = io::Json::object();
  j.set("items", res.items);
  j.set("replications", cfg.protocol.replications);
  j.set("generated", res.generated);
  j.set("cached", res.cached);
  j.set("values", methods);
  j.set("summary", summary);
  j.set("versions", versions_json());
  io::write_json((out / "results.json").string(), j);
}

}  // namespace lf::experiment
