// tests/experiment/ablate_test.cpp — grid expansion, override parsing, metric extraction and the
// result tables of lf ablate (lf/experiment/ablate.h, tables.h). Running cells end to end is in
// tests/apps/cli_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "lf/core/error.h"
#include "lf/experiment/ablate.h"
#include "lf/experiment/evaluate.h"
#include "lf/experiment/generate.h"
#include "lf/experiment/tables.h"
#include "lf/io/json.h"
#include "lf/io/yaml_config.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

TEST(Ablate, AxesAndVariantsExpandToTheirProductInOrder) {
  AblateConfig c;
  c.base = "x.yaml";
  c.grid = {"guidance.pace.window = [0.8, 0.2] | [0.7, 0.3] | [0.6, 0.4]", " guidance.pace.mode=root|rigid "};
  c.variants = {"off: guidance.pace.enabled=false; guidance.adapter.enabled=false", "on:"};
  c.validate();
  auto cells = expand_cells(c);
  ASSERT_EQ(cells.size(), 12u);  // 2 variants x 3 x 2
  EXPECT_EQ(cells[0].id, "c00");
  EXPECT_EQ(cells[11].id, "c11");
  EXPECT_EQ(cells[0].overrides, (std::vector<std::string>{"guidance.pace.enabled=false", "guidance.adapter.enabled=false",
                                                          "guidance.pace.window=[0.8, 0.2]", "guidance.pace.mode=root"}));
  EXPECT_EQ(cells[1].axis_values, (std::vector<std::string>{"[0.8, 0.2]", "rigid"}));  // last axis fastest
  EXPECT_EQ(cells[2].axis_values, (std::vector<std::string>{"[0.7, 0.3]", "root"}));
  EXPECT_EQ(cells[6].variant, "on");
  EXPECT_EQ(cells[6].overrides, (std::vector<std::string>{"guidance.pace.window=[0.8, 0.2]", "guidance.pace.mode=root"}));
  EXPECT_EQ(cells[7].label, "on, guidance.pace.window=[0.8, 0.2], guidance.pace.mode=rigid");
  // No grid and no variants: one base cell.
  AblateConfig one;
  one.base = "x.yaml";
  auto base = expand_cells(one);
  ASSERT_EQ(base.size(), 1u);
  EXPECT_EQ(base[0].label, "base");
  EXPECT_TRUE(base[0].overrides.empty());
}

TEST(Ablate, MalformedEntriesAreClearErrors) {
  EXPECT_THROW(parse_axis("guidance.pace.mode root"), Error);  // no '='
  EXPECT_THROW(parse_axis(" = a | b"), Error);                // no key
  EXPECT_THROW(parse_axis("k = a || b"), Error);              // empty value
  AblateConfig c;
  c.base = "x.yaml";
  c.grid = {"k = 1 | 2", "k = 3"};
  EXPECT_THROW(c.validate(), Error);  // key twice
  c.grid = {"k = 1 | 2"};
  c.plot_axis = "other";
  EXPECT_THROW(c.validate(), Error);  // plot axis not in the grid
  c.plot_axis = "k";
  c.variants = {"no label separator"};
  EXPECT_THROW(c.validate(), Error);
  c.variants = {"a: x=1", "a: x=2"};
  EXPECT_THROW(c.validate(), Error);  // duplicate label
  c.variants = {"a: x=1"};
  c.seeds = {};
  EXPECT_THROW(c.validate(), Error);
  AblateConfig nobase;
  EXPECT_THROW(nobase.validate(), Error);
}

/// Runs in the repository root (the shipped configs name their files relative to it) and goes back.
class InSourceRoot {
 public:
  InSourceRoot() : old_(std::filesystem::current_path()) { std::filesystem::current_path(lf::test::source_path("")); }
  ~InSourceRoot() { std::filesystem::current_path(old_); }

 private:
  std::filesystem::path old_;
};

bool made_by_the_user(const std::string& path) {
  for (const char* dir : {"out/", "weights/", "data/"})
    if (path.rfind(dir, 0) == 0) return true;
  return false;
}

/// What a user converts or downloads first (out/intergen-tiny.pt, weights/intergen.pt,
/// weights/interclip.pt, the processed InterHuman folder data/interhuman_processed: docs/building.md,
/// docs/evaluation.md) is stood in for by the built-in archive and by configs/, appended to the common
/// overrides: resolving checks only that a cell's files exist.
void add_stand_ins(AblateConfig& cfg) {
  const std::string stand_in = "models/lf-mocap.pt";
  if (cfg.kind == "eval") {
    EvalConfig base;
    io::load_config(cfg.base, base);
    if (made_by_the_user(base.generate.assets.checkpoint)) cfg.set.push_back("generate.assets.checkpoint=" + stand_in);
    if (made_by_the_user(base.evaluator_checkpoint)) cfg.set.push_back("evaluator_checkpoint=" + stand_in);
    if (made_by_the_user(base.data.data_root)) cfg.set.push_back("data.data_root=configs");
    return;
  }
  GenerateConfig base;
  io::load_config(cfg.base, base);
  io::apply_overrides(base, cfg.set);
  if (made_by_the_user(base.assets.checkpoint)) cfg.set.push_back("assets.checkpoint=" + stand_in);
}

// Every table of docs/guidance.md and docs/training.md names its configs/ablate file; a key renamed
// since, a trajectory moved or a variant misspelt would only show when that cell came to run. Each
// shipped ablation resolves every cell here exactly as `lf ablate` does before it starts.
/// True when one of the ablation's overrides names a file in the shared folder (../shared/...).
bool reads_the_shared_folder(const AblateConfig& cfg) {
  for (const auto& s : cfg.set)
    if (s.find("../shared/") != std::string::npos) return true;
  return false;
}

TEST(Ablate, EveryShippedAblationResolvesEveryCell) {
  InSourceRoot here;
  int64_t files = 0, cells = 0, need_shared = 0;
  for (const auto& e : std::filesystem::directory_iterator("configs/ablate")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    AblateConfig cfg;
    io::load_config(e.path().string(), cfg);
    if (reads_the_shared_folder(cfg) && !lf::test::have_shared()) {
      // Without the shared folder (a clone of the repository alone) its cells cannot resolve; under
      // CI the folder is there and they are checked.
      ASSERT_FALSE(lf::test::in_ci()) << "CI: the shared folder is missing: " << lf::test::shared_root();
      std::printf("[ SKIPPED  ] %s reads %s, which is missing\n", e.path().string().c_str(),
                  lf::test::shared_root().c_str());
      ++need_shared;
      continue;
    }
    add_stand_ins(cfg);
    std::vector<GenerateConfig> gen;
    std::vector<EvalConfig> eval;
    std::vector<AblateCell> c;
    EXPECT_NO_THROW(c = resolve_cells(cfg, &gen, &eval));
    EXPECT_EQ(c.size(), cfg.kind == "eval" ? eval.size() : gen.size());
    EXPECT_GT(c.size(), 1u);  // an ablation compares at least two cells
    cells += static_cast<int64_t>(c.size());
    ++files;
  }
  EXPECT_GE(files + need_shared, 28);
  EXPECT_GT(cells, 100);
}

TEST(Ablate, ResolvingNamesTheCellWhoseOverrideIsBad) {
  InSourceRoot here;
  AblateConfig cfg;
  io::load_config("configs/ablate/walk_guidance_cfg.yaml", cfg);
  std::vector<GenerateConfig> gen;
  ASSERT_EQ(resolve_cells(cfg, &gen).size(), 24u);  // 6 variants x 4 paths
  EXPECT_DOUBLE_EQ(gen[8].diffusion.cfg_weight, 5.0);   // "no guidance, CFG 5", the S-curve
  EXPECT_FALSE(gen[8].guidance.pace.enabled);
  EXPECT_DOUBLE_EQ(gen[20].diffusion.cfg_weight, 6.0);  // "guided, CFG 6", the S-curve
  EXPECT_TRUE(gen[20].guidance.pace.enabled);
  EXPECT_EQ(gen[21].trajectory, (std::vector<std::string>{"configs/trajectories/walk/figure_eight.csv"}));
  auto expect_error = [&](const AblateConfig& bad, const std::string& part) {
    try {
      resolve_cells(bad);
      ADD_FAILURE() << "no error, expected one naming " << part;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  AblateConfig typo = cfg;
  typo.variants[3] = "guided, CFG 5: diffusion.cfg_wieght=5";
  expect_error(typo, "ablation cell c12 (guided, CFG 5, trajectory=[configs/trajectories/walk/s_curve.csv])");
  expect_error(typo, "cfg_wieght");
  AblateConfig moved = cfg;
  moved.grid = {"trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/nowhere.csv]"};
  expect_error(moved, "configs/trajectories/walk/nowhere.csv: no such file");
  expect_error(moved, "ablation cell c01");
}

TEST(Ablate, MetricValuesPerSampleAndPersonMeans) {
  io::Json m = io::Json::object();
  m.set("avg_err_m", 0.5);
  m.set("foot_skating_ratio", io::Json::array_of(std::vector<double>{0.2, 0.4}));
  m.set("leaders", io::Json::array());
  auto v = metric_values(m, 3.0, 1);
  EXPECT_EQ(v.at("avg_err_m"), (std::vector<double>{0.5}));
  EXPECT_NEAR(v.at("foot_skating_ratio")[0], 0.3, 1e-12);
  EXPECT_EQ(v.at("sample_s"), (std::vector<double>{3.0}));
  EXPECT_EQ(v.count("leaders"), 0u);
  // Several samples: each sample is a replication; time split evenly.
  io::Json two = io::Json::object();
  io::Json a = io::Json::object(), b = io::Json::object();
  a.set("avg_err_m", 0.1);
  b.set("avg_err_m", 0.3);
  two.set("avg_err_m", 0.2);
  two.set("per_sample", io::Json::array({a, b}));
  auto w = metric_values(two, 4.0, 2);
  EXPECT_EQ(w.at("avg_err_m"), (std::vector<double>{0.1, 0.3}));
  EXPECT_EQ(w.at("sample_s"), (std::vector<double>{2.0, 2.0}));
  // The constraint term's measures come as plan_<k> / zones_<k>, sweepable like the rest.
  io::Json plan = io::Json::object(), zones = io::Json::object(), cons = io::Json::object();
  plan.set("error_m", 0.04);
  plan.set("rows", io::Json::array());
  zones.set("frames_inside", io::Json::array_of(std::vector<double>{2, 4}));
  cons.set("plan", plan);
  cons.set("zones", zones);
  m.set("constraints", cons);
  auto c = metric_values(m, 3.0, 1);
  EXPECT_EQ(c.at("plan_error_m"), (std::vector<double>{0.04}));
  EXPECT_EQ(c.at("zones_frames_inside"), (std::vector<double>{3.0}));
  EXPECT_EQ(c.count("plan_rows"), 0u);
  // A leader and followers: per_sample holds the K pairs, the group is one value.
  io::Json grp = io::Json::object();
  grp.set("penetration_frames", 7);
  two.set("group", grp);
  auto g = metric_values(two, 4.0, 1);
  EXPECT_EQ(g.at("group_penetration_frames"), (std::vector<double>{7}));
  EXPECT_EQ(g.at("avg_err_m").size(), 2u);
}

// A diverged sample's metrics are NaN; JSON writes them as null, and the cell results read back
// (resume, and the gather of every run) as NaN instead of stopping the ablation with an error.
TEST(Ablate, ANonFiniteMetricReadsBackAsNaN) {
  io::Json m = io::Json::object();
  m.set("avg_err_m", std::numeric_limits<double>::quiet_NaN());
  auto v = metric_values(m, 1.0, 1);
  ASSERT_EQ(v.at("avg_err_m").size(), 1u);
  EXPECT_TRUE(std::isnan(v.at("avg_err_m")[0]));
  auto back = io::parse_json(io::Json::array_of(v.at("avg_err_m")).dump(), "cell values");
  EXPECT_TRUE(back[0].is_null());  // JSON has no NaN
  EXPECT_TRUE(std::isnan(back[0].as_number_or_nan()));
  EXPECT_THROW(back[0].as_number(), Error);
  EXPECT_EQ(io::Json(0.25).as_number_or_nan(), 0.25);
}

TEST(Tables, IntervalFormat) {
  eval::Interval m;
  m.mean = 2.5;
  m.half_width = 1.0957;
  EXPECT_EQ(format_interval(m, 3), "2.500 ± 1.096");
}

TEST(Tables, CsvQuotingAndMarkdownEscaping) {
  Table t;
  t.columns = {"cell", "label"};
  t.add_row({"c00", "a, \"b\""});
  t.add_row({"c01", "x|y"});
  EXPECT_EQ(t.to_csv(), "cell,label\nc00,\"a, \"\"b\"\"\"\nc01,x|y\n");
  EXPECT_EQ(t.to_markdown(), "| cell | label |\n|---|---|\n| c00 | a, \"b\" |\n| c01 | x\\|y |\n");
  EXPECT_THROW(t.add_row({"too", "many", "cells"}), InternalError);
}

}  // namespace
}  // namespace lf::experiment
