// lf/experiment/ablate.cpp — grid expansion, resumable cell runs, tables and plots.
#include "lf/experiment/ablate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "lf/core/error.h"
#include "lf/core/interrupt.h"
#include "lf/core/strings.h"
#include "lf/core/timer.h"
#include "lf/dist/group.h"
#include "lf/experiment/evaluate.h"
#include "lf/experiment/generate.h"
#include "lf/experiment/tables.h"
#include "lf/io/yaml_config.h"
#include "lf/render/plot.h"

namespace fs = std::filesystem;

namespace lf::experiment {
namespace {

bool parse_number(const std::string& s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || !end || *end != '\0') return false;
  *out = v;
  return true;
}

/// Applies the common and the cell's overrides to `c` (loaded from cfg.base) and checks the
/// files the cell will read; lf::Error names the cell when anything is bad.
template <class C>
C resolve(const AblateConfig& cfg, const AblateCell& cell, std::vector<std::string> (*files_of)(const C&)) {
  C c;
  io::load_config(cfg.base, c);
  std::vector<std::string> sets = cfg.set;
  sets.insert(sets.end(), cell.overrides.begin(), cell.overrides.end());
  try {
    io::apply_overrides(c, sets);
    for (const auto& f : files_of(c)) LF_CHECK(f.empty() || fs::exists(f), "{}: no such file", f);
  } catch (const Error& e) {
    throw Error(fmt::format("ablation cell {} ({}): {}", cell.id, cell.label, e.what()));
  }
  return c;
}

std::vector<std::string> generate_files(const GenerateConfig& g) {
  std::vector<std::string> f = g.trajectory;
  f.push_back(g.assets.checkpoint);
  f.push_back(g.plan);
  return f;
}

std::vector<std::string> eval_files(const EvalConfig& e) {
  return {e.generate.assets.checkpoint, e.evaluator_checkpoint, e.data.data_root};
}

io::Json cell_json(const AblateCell& c, const std::vector<int64_t>& seeds,
                   const std::map<std::string, std::vector<double>>& values, double seconds) {
  io::Json j = io::Json::object();
  j.set("id", c.id);
  j.set("label", c.label);
  j.set("overrides", io::Json::array_of(c.overrides));
  j.set("seeds", io::Json::array_of(seeds));
  io::Json v = io::Json::object();
  for (const auto& kv : values) v.set(kv.first, io::Json::array_of(kv.second));
  j.set("values", v);
  j.set("seconds", seconds);
  return j;
}

/// Values of a finished cell, or false when it has not run. lf::Error when cell.json belongs to
/// another grid (different overrides or seeds).
bool load_cell(const fs::path& file, const AblateCell& c, const std::vector<int64_t>& seeds,
               std::map<std::string, std::vector<double>>* values) {
  if (!fs::exists(file)) return false;
  const io::Json j = io::read_json(file.string());
  std::vector<std::string> ov;
  for (const auto& x : j.at("overrides").as_array()) ov.push_back(x.as_string());
  std::vector<int64_t> sd;
  for (const auto& x : j.at("seeds").as_array()) sd.push_back(x.as_int());
  LF_CHECK(ov == c.overrides && sd == seeds,
           "{}: results of a different ablation (other overrides or seeds); use another --out or delete it",
           file.string());
  for (const auto& kv : j.at("values").as_object()) {
    auto& dst = (*values)[kv.first];
    for (const auto& x : kv.second.as_array()) dst.push_back(x.as_number_or_nan());  // a diverged sample: NaN
  }
  return true;
}

std::vector<std::string> write_plots(const AblateConfig& cfg, const std::vector<AblateCell>& cells,
                                     const std::vector<GridAxis>& axes, const AblateResult& r, const fs::path& dir) {
  std::vector<std::string> files;
  if (!render::render_available() || cells.empty()) return files;
  // x axis: the chosen grid axis (numeric values used as they are, otherwise their index).
  int64_t ax = axes.empty() ? -1 : 0;
  for (size_t i = 0; i < axes.size(); ++i)
    if (axes[i].key == cfg.plot_axis) ax = static_cast<int64_t>(i);
  std::string x_label = "cell";
  bool numeric = ax >= 0;
  if (ax >= 0) {
    double tmp;
    for (const auto& v : axes[static_cast<size_t>(ax)].values) numeric = numeric && parse_number(v, &tmp);
    x_label = axes[static_cast<size_t>(ax)].key;
    if (!numeric) {
      x_label += " (index:";
      const auto& vals = axes[static_cast<size_t>(ax)].values;
      for (size_t i = 0; i < vals.size(); ++i) x_label += fmt::format(" {}={}", i, vals[i]);
      x_label += ")";
    }
  }
  fs::create_directories(dir);
  for (const auto& metric : cfg.metrics) {
    auto it = r.values.find(metric);
    if (it == r.values.end()) continue;
    // One series per combination of everything except the x axis.
    std::map<std::string, render::Series> series;
    for (const auto& c : cells) {
      const auto& v = it->second[static_cast<size_t>(c.index)];
      if (v.empty()) continue;
      std::string key = c.variant;
      double x = static_cast<double>(c.index);
      for (size_t i = 0; i < axes.size(); ++i) {
        if (static_cast<int64_t>(i) == ax) {
          const auto& vals = axes[i].values;
          const auto pos = std::find(vals.begin(), vals.end(), c.axis_values[i]) - vals.begin();
          if (!numeric || !parse_number(c.axis_values[i], &x)) x = static_cast<double>(pos);
        } else {
          key += (key.empty() ? "" : ", ") + axes[i].key + "=" + c.axis_values[i];
        }
      }
      auto& s = series[key];
      s.label = key.empty() ? metric : key;
      s.x.push_back(x);
      s.y.push_back(eval::ci95(v).mean);
    }
    if (series.empty()) continue;
    std::vector<render::Series> list;
    for (auto& kv : series) list.push_back(kv.second);
    render::PlotOptions po;
    po.title = metric + " (mean over seeds x samples)";
    po.x_label = x_label;
    po.y_label = metric;
    const std::string file = (dir / (metric + ".png")).string();
    render::line_plot(file, list, po);
    files.push_back(file);
  }
  return files;
}

}  // namespace

void AblateConfig::visit_fields(FieldVisitor& v) {
  v.field("kind", kind, {"generate: each cell = one lf generate per seed; eval: each cell = one lf eval", {},
                        {"generate", "eval"}});
  v.field("method", method, {"kind eval: the method (protocol.methods) whose numbers fill the table"});
  v.field("base", base, {"YAML of the base config every cell starts from (lf generate's or lf eval's)"});
  v.field("set", set, {"overrides \"key=value\" applied to the base for every cell"});
  v.field("grid", grid, {"axes \"key = v1 | v2 | ...\"; cells are their product (last axis fastest)"});
  v.field("variants", variants, {"labelled override sets \"label: k=v; k=v\" (outer loop)"});
  v.field("seeds", seeds, {"one generation per seed per cell", Range{0, 9.0e15}});
  v.field("metrics", metrics, {"table columns / plots: report.json metric names or sample_s"});
  v.field("plot_axis", plot_axis, {"grid key on the plots' x axis (\"\" = the first axis)"});
}

void AblateConfig::validate() const {
  LF_CHECK(!base.empty(), "base: got nothing, expected the path of an lf generate / lf eval config");
  LF_CHECK(!seeds.empty(), "seeds: got an empty list, expected at least one seed");
  LF_CHECK(!metrics.empty(), "metrics: got an empty list, expected at least one metric name");
  std::set<std::string> keys;
  for (const auto& g : grid) {
    auto a = parse_axis(g);
    LF_CHECK(keys.insert(a.key).second, "grid: the key '{}' appears twice", a.key);
  }
  LF_CHECK(plot_axis.empty() || keys.count(plot_axis), "plot_axis: got '{}', expected one of the grid keys",
           plot_axis);
  std::set<std::string> labels;
  for (const auto& v : variants) {
    const auto p = v.find(':');
    LF_CHECK(p != std::string::npos && !trim(v.substr(0, p)).empty(),
             "variants: got '{}', expected \"label: key=value; key=value\"", v);
    LF_CHECK(labels.insert(trim(v.substr(0, p))).second, "variants: the label '{}' appears twice",
             trim(v.substr(0, p)));
  }
}

GridAxis parse_axis(const std::string& entry) {
  const auto eq = entry.find('=');
  LF_CHECK(eq != std::string::npos, "grid: got '{}', expected \"key = value1 | value2 | ...\"", entry);
  GridAxis a;
  a.key = trim(entry.substr(0, eq));
  LF_CHECK(!a.key.empty(), "grid: got '{}', expected a key before '='", entry);
  a.values = split(entry.substr(eq + 1), "|");
  for (const auto& v : a.values)
    LF_CHECK(!v.empty(), "grid: '{}': got an empty value, expected values separated by '|'", entry);
  return a;
}

std::vector<AblateCell> expand_cells(const AblateConfig& cfg) {
  std::vector<GridAxis> axes;
  for (const auto& g : cfg.grid) axes.push_back(parse_axis(g));
  std::vector<std::pair<std::string, std::vector<std::string>>> variants;
  for (const auto& v : cfg.variants) {
    const auto p = v.find(':');
    LF_CHECK(p != std::string::npos, "variants: got '{}', expected \"label: key=value; key=value\"", v);
    std::vector<std::string> ov;
    for (const auto& o : split(v.substr(p + 1), ";"))
      if (!o.empty()) ov.push_back(o);
    variants.push_back({trim(v.substr(0, p)), ov});
  }
  if (variants.empty()) variants.push_back({"", {}});
  int64_t combos = 1;
  for (const auto& a : axes) combos *= static_cast<int64_t>(a.values.size());
  std::vector<AblateCell> cells;
  for (const auto& var : variants) {
    for (int64_t n = 0; n < combos; ++n) {
      AblateCell c;
      c.index = static_cast<int64_t>(cells.size());
      c.id = fmt::format("c{:02d}", c.index);
      c.variant = var.first;
      c.overrides = var.second;
      c.label = var.first;
      int64_t rest = n;
      std::vector<std::string> vals(axes.size());
      for (size_t i = axes.size(); i-- > 0;) {
        const int64_t k = static_cast<int64_t>(axes[i].values.size());
        vals[i] = axes[i].values[static_cast<size_t>(rest % k)];
        rest /= k;
      }
      for (size_t i = 0; i < axes.size(); ++i) {
        c.overrides.push_back(axes[i].key + "=" + vals[i]);
        c.label += (c.label.empty() ? "" : ", ") + axes[i].key + "=" + vals[i];
      }
      c.axis_values = vals;
      if (c.label.empty()) c.label = "base";
      cells.push_back(c);
    }
  }
  return cells;
}

std::map<std::string, std::vector<double>> metric_values(const io::Json& metrics, double sample_s, int64_t samples) {
  std::map<std::string, std::vector<double>> out;
  std::vector<const io::Json*> per;
  if (metrics.is_object() && metrics.contains("per_sample")) {
    for (const auto& s : metrics.at("per_sample").as_array()) per.push_back(&s);
  } else if (metrics.is_object()) {
    per.push_back(&metrics);
  }
  // Numbers and number lists (their mean) at the top level, and the constraints' as plan_<k> / zones_<k>.
  auto take = [&](const io::Json& obj, const std::string& prefix) {
    for (const auto& kv : obj.as_object()) {
      const io::Json& v = kv.second;
      if (v.is_number()) {
        out[prefix + kv.first].push_back(v.as_number());
      } else if (v.is_array() && !v.as_array().empty() && v[0].is_number()) {
        double s = 0;
        for (const auto& x : v.as_array()) s += x.as_number_or_nan();
        out[prefix + kv.first].push_back(s / static_cast<double>(v.as_array().size()));
      }
    }
  };
  // A leader-and-followers group is one result over the K pairs of per_sample: taken once.
  if (metrics.is_object() && metrics.contains("group")) take(metrics.at("group"), "group_");
  for (const io::Json* m : per) {
    take(*m, "");
    if (m->contains("constraints"))
      for (const char* part : {"plan", "zones"})
        if (m->at("constraints").contains(part)) take(m->at("constraints").at(part), std::string(part) + "_");
  }
  for (int64_t i = 0; i < samples; ++i) out["sample_s"].push_back(sample_s / static_cast<double>(samples));
  return out;
}

std::vector<AblateCell> resolve_cells(const AblateConfig& config, std::vector<GenerateConfig>* generate,
                                      std::vector<EvalConfig>* eval) {
  AblateConfig cfg = config;
  validate_all(cfg);
  std::vector<AblateCell> cells = expand_cells(cfg);
  std::vector<GenerateConfig> gen_cfgs;
  std::vector<EvalConfig> eval_cfgs;
  for (const auto& c : cells) {
    if (cfg.kind == "eval") {
      eval_cfgs.push_back(resolve<EvalConfig>(cfg, c, eval_files));
      const auto& methods = eval_cfgs.back().protocol.methods;
      LF_CHECK(std::find(methods.begin(), methods.end(), cfg.method) != methods.end(),
               "ablation cell {} ({}): method: '{}' is not in protocol.methods", c.id, c.label, cfg.method);
    } else {
      gen_cfgs.push_back(resolve<GenerateConfig>(cfg, c, generate_files));
    }
  }
  if (generate) *generate = std::move(gen_cfgs);
  if (eval) *eval = std::move(eval_cfgs);
  return cells;
}

AblateResult run_ablation(AblateConfig& cfg, const std::string& out_dir,
                          const std::function<void(const AblateProgress&)>& progress,
                          std::shared_ptr<dist::Group> group_ptr) {
  auto group = group_ptr ? group_ptr : dist::Group::single();
  AblateResult r;
  // Every cell is resolved and checked before any runs.
  const bool eval_kind = cfg.kind == "eval";
  std::vector<GenerateConfig> gen_cfgs;
  std::vector<EvalConfig> eval_cfgs;
  r.cells = resolve_cells(cfg, &gen_cfgs, &eval_cfgs);
  std::vector<GridAxis> axes;
  for (const auto& g : cfg.grid) axes.push_back(parse_axis(g));
  const std::vector<int64_t> seeds = eval_kind ? std::vector<int64_t>{} : cfg.seeds;

  const fs::path out(out_dir), cells_dir = out / "cells";
  for (const auto& m : cfg.metrics) r.values[m].assign(r.cells.size(), {});
  // With several ranks, rank k runs cells k, k + R, k + 2R, ... and the values are gathered.
  io::Json mine = io::Json::array();  // {"cell", "reused", "values"} of the cells this rank ran
  dist::run_collectively(*group, [&] {
  for (size_t i = static_cast<size_t>(group->rank()); i < r.cells.size(); i += static_cast<size_t>(group->size())) {
    const auto& c = r.cells[i];
    const fs::path dir = cells_dir / c.id;
    std::map<std::string, std::vector<double>> vals;
    Timer timer;
    const bool reused = load_cell(dir / "cell.json", c, seeds, &vals);
    if (!reused && stop_requested())  // every finished cell is on disk (cell.json written last)
      throw Interrupted(fmt::format("lf ablate: interrupted after {} of {} cells; run the same command again to "
                                    "resume (finished cells are reused)", i, r.cells.size()));
    if (!reused && eval_kind) {
      fs::create_directories(dir);
      eval_cfgs[i].generate.device = dist::place_device(eval_cfgs[i].generate.device, group->env());
      io::save_config((dir / "config.yaml").string(), eval_cfgs[i]);
      auto res = run_evaluation(eval_cfgs[i], (dir / "eval").string());
      vals = res.values.at(cfg.method);
      io::write_json((dir / "cell.json").string(), cell_json(c, seeds, vals, timer.seconds()));
    } else if (!reused) {
      fs::create_directories(dir);
      gen_cfgs[i].device = dist::place_device(gen_cfgs[i].device, group->env());
      io::save_config((dir / "config.yaml").string(), gen_cfgs[i]);
      for (int64_t seed : cfg.seeds) {
        GenerateConfig g = gen_cfgs[i];
        g.seed = seed;
        auto res = generate(g);
        write_generation((dir / fmt::format("seed_{}", seed)).string(), g, res);
        for (auto& kv : metric_values(res.metrics, res.seconds_sample, g.num_samples))
          vals[kv.first].insert(vals[kv.first].end(), kv.second.begin(), kv.second.end());
      }
      io::write_json((dir / "cell.json").string(), cell_json(c, seeds, vals, timer.seconds()));
    }
    io::Json done = io::Json::object();
    done.set("cell", io::Json(static_cast<int64_t>(i)));
    done.set("reused", io::Json(reused));
    io::Json v = io::Json::object();
    for (const auto& kv : vals) v.set(kv.first, io::Json::array_of(kv.second));
    done.set("values", v);
    mine.push_back(done);
    if (progress) progress({static_cast<int64_t>(i) + 1, static_cast<int64_t>(r.cells.size()), c.label, reused,
                            timer.seconds()});
  }
  });
  for (const auto& part : group->all_gather(mine.dump())) {
    const auto cells = io::parse_json(part, "ablation cells of a rank");
    for (const auto& done : cells.as_array()) {
      const auto i = static_cast<size_t>(done.at("cell").as_int());
      r.reused += done.at("reused").as_bool();
      for (const auto& kv : done.at("values").as_object()) {
        if (!r.values.count(kv.first)) continue;
        auto& dst = r.values[kv.first][i];
        for (const auto& x : kv.second.as_array()) dst.push_back(x.as_number_or_nan());  // a diverged sample: NaN
      }
    }
  }
  if (!group->is_main()) return r;  // rank 0 writes the tables and plots

  // Tables: Markdown with mean ± CI, CSV with one number per cell.
  Table md, csv;
  md.columns = {"cell", "label"};
  csv.columns = {"cell", "label"};
  for (const auto& a : axes) csv.columns.push_back(a.key);
  for (const auto& m : cfg.metrics) {
    md.columns.push_back(m);
    csv.columns.insert(csv.columns.end(), {m + "_mean", m + "_ci95", m + "_n"});
  }
  io::Json raw = io::Json::array();
  for (const auto& c : r.cells) {
    std::vector<std::string> mrow = {c.id, c.label}, crow = {c.id, c.label};
    crow.insert(crow.end(), c.axis_values.begin(), c.axis_values.end());
    io::Json jc = io::Json::object();
    jc.set("id", c.id);
    jc.set("label", c.label);
    jc.set("overrides", io::Json::array_of(c.overrides));
    io::Json jv = io::Json::object();
    for (const auto& m : cfg.metrics) {
      const auto& v = r.values[m][static_cast<size_t>(c.index)];
      if (v.empty()) {
        mrow.push_back("-");
        crow.insert(crow.end(), {"", "", "0"});
        continue;
      }
      const auto s = eval::ci95(v);
      mrow.push_back(format_interval(s));
      crow.insert(crow.end(), {fmt::format("{:.9g}", s.mean), fmt::format("{:.9g}", s.half_width),
                               std::to_string(v.size())});
      jv.set(m, io::Json::array_of(v));
    }
    jc.set("values", jv);
    raw.push_back(jc);
    md.add_row(mrow);
    csv.add_row(crow);
  }
  write_table(csv, (out / "results.csv").string(), "");
  write_table(md, "", (out / "results.md").string());
  r.plots = write_plots(cfg, r.cells, axes, r, out / "plots");
  io::Json summary = io::Json::object();
  summary.set("base", cfg.base);
  summary.set("kind", cfg.kind);
  summary.set("seeds", io::Json::array_of(seeds));
  summary.set("cells", raw);
  summary.set("plots", io::Json::array_of(r.plots));
  if (!render::render_available()) summary.set("notes", io::Json::array_of(std::vector<std::string>{
                                                            "plots skipped: lf was built without OpenCV"}));
  io::write_json((out / "results.json").string(), summary);
  return r;
}

}  // namespace lf::experiment
