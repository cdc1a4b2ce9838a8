// tests/apps/cli_dist_test.cpp — lf train and lf ablate as two Gloo processes on loopback
// (scripts/launch.sh, torchrun's variables) against the same command as one process: the data-
// parallel loss curve equals the one-process curve (same global batch and seed) and only rank 0
// writes; the ablation's cells split over the ranks and its tables equal the one-process tables;
// the single-process commands refuse a distributed launch, and a bad launch variable is one error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "lf/dist/group.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "tests/apps/cli_support.h"

namespace {

namespace fs = std::filesystem;
using lf::test::shared_path;
using lf::test::source_path;
using lf::test::cli::converted_tiny;
using lf::test::cli::run;
using lf::test::cli::run_command;
using lf::test::cli::RunResult;

std::string launch2(const std::string& args) {
  return "bash " + source_path("scripts/launch.sh") + " 2 " + LF_CLI_PATH + " " + args;
}

/// Comma-separated fields, empty ones kept.
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  for (char ch : line) {
    if (ch == ',') out.emplace_back();
    else out.back() += ch;
  }
  return out;
}

/// train_log.csv -> column -> values per logged row.
std::map<std::string, std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  const auto names = fields(line);
  std::map<std::string, std::vector<std::string>> cols;
  while (std::getline(f, line)) {
    const auto row = fields(line);
    for (size_t k = 0; k < names.size(); ++k) cols[names[k]].push_back(k < row.size() ? row[k] : "");
  }
  return cols;
}

/// A micro training run on the real CMU pair (two crops of it as clips), dropout off so that the
/// ranks' samples see exactly the one-process network.
std::string write_train_config(lf::test::TempDir& tmp) {
  const std::string pair = "data/two_person/cmu_18_01_19_01_walk_shake_hands/derived_smpl22_approx/";
  auto p1 = lf::io::read_npy(shared_path(pair + "person1_18_01.npy"));  // (76, 22, 3)
  auto p2 = lf::io::read_npy(shared_path(pair + "person2_19_01.npy"));
  lf::io::write_npy(tmp.file("a1.npy"), p1.slice(0, 0, 40).contiguous());
  lf::io::write_npy(tmp.file("a2.npy"), p2.slice(0, 0, 40).contiguous());
  lf::io::write_npy(tmp.file("b1.npy"), p1.slice(0, 30, 76).contiguous());
  lf::io::write_npy(tmp.file("b2.npy"), p2.slice(0, 30, 76).contiguous());
  const std::string cfg = tmp.file("train.yaml");
  std::ofstream(cfg) << "source: bvh\ndata:\n  clips:\n    - " << tmp.file("a1.npy") << "+" << tmp.file("a2.npy")
                     << "\n    - " << tmp.file("b1.npy") << "+" << tmp.file("b2.npy") << "\n"
                     << "  captions:\n    - \"two people walk towards each other | they meet\"\n"
                     << "    - \"they shake hands and part\"\n  crop_min: 16\n  crop_max: 24\n"
                     << "model:\n  num_layers: 1\n  num_heads: 2\n  latent_dim: 32\n  ff_size: 64\n  dropout: 0\n"
                     << "  clip_width: 32\n  clip_layers: 1\n  clip_heads: 2\n  text_enc_layers: 1\n"
                     << "  text_enc_heads: 2\n  text_enc_ff_size: 64\n"
                     << "optim:\n  lr: 0.002\n  warmup_steps: 0\n  ema_decay: 0.9\n"
                     << "cond_drop_prob: 0.3\nbatch_size: 6\nsteps: 8\nval_every: 4\nval_batch: 5\n"
                     << "stats_samples: 12\ngrad_bucket_mb: 0.05\n"
                     << "vocab: " << shared_path("data/clip/bpe_simple_vocab_16e6.txt.gz") << "\n";
  return cfg;
}

TEST(CliDist, TwoProcessTrainingFollowsTheOneProcessLossCurveAndOnlyRankZeroWrites) {
  if (!lf::dist::backend_available("gloo")) GTEST_SKIP() << "this libtorch build has no c10d Gloo (lf runs a world of one)";
  lf::test::TempDir tmp;
  const std::string cfg = write_train_config(tmp);
  RunResult one = run("train --config " + cfg + " --out " + tmp.file("one") + " --quiet");
  ASSERT_EQ(one.code, 0) << one.out;
  RunResult two = run_command(launch2("train --config " + cfg + " --out " + tmp.file("two")));
  ASSERT_EQ(two.code, 0) << two.out;
  EXPECT_NE(two.out.find("lf train: 2 processes (gloo backend"), std::string::npos) << two.out;
  EXPECT_EQ(two.out.find("[rank 1]"), std::string::npos) << "rank 1 should be quiet:\n" << two.out;
  auto a = read_csv(tmp.file("one/train_log.csv")), b = read_csv(tmp.file("two/train_log.csv"));
  ASSERT_EQ(a["total"].size(), 8u);
  ASSERT_EQ(b["total"].size(), 8u) << "one log, one row per step (rank 1 writes none)";
  for (const char* col : {"total", "simple", "grad_norm", "val_total"})
    for (size_t i = 0; i < a[col].size(); ++i) {
      if (a[col][i].empty()) {
        EXPECT_TRUE(b[col][i].empty()) << col << " row " << i;
        continue;
      }
      const double x = std::stod(a[col][i]), y = std::stod(b[col][i]);
      EXPECT_NEAR(y, x, 2e-5 * std::max(1.0, std::abs(x))) << col << " step " << i + 1;
    }
  EXPECT_FALSE(b["val_total"][3].empty());
  EXPECT_TRUE(fs::exists(tmp.file("two/final.pt")) && fs::exists(tmp.file("two/final.ema.pt")));
}

TEST(CliDist, TwoProcessAblationSplitsTheCellsAndWritesTheOneProcessTables) {
  if (!lf::dist::backend_available("gloo")) GTEST_SKIP() << "this libtorch build has no c10d Gloo (lf runs a world of one)";
  lf::test::TempDir tmp;
  const std::string cfg = tmp.file("a.yaml");
  std::ofstream(cfg) << "base: " << source_path("configs/generate/tiny.yaml") << "\nset:\n"
                     << "  - assets.checkpoint=" << converted_tiny() << "\n"
                     << "  - trajectory=[" << source_path("configs/trajectories/circle_r1.csv") << "]\n"
                     << "  - length=24\n  - diffusion.strategy=ddim5\n"
                     << "grid: [\"guidance.pace.mode = root | rigid\"]\n"
                     << "variants:\n  - \"off: guidance.pace.enabled=false; guidance.adapter.enabled=false\"\n"
                     << "  - \"on:\"\nseeds: [4, 5]\n";
  RunResult one = run("ablate --config " + cfg + " --out " + tmp.file("one") + " --quiet");
  ASSERT_EQ(one.code, 0) << one.out;
  RunResult two = run_command(launch2("ablate --config " + cfg + " --out " + tmp.file("two") + " --quiet"));
  ASSERT_EQ(two.code, 0) << two.out;
  auto a = lf::io::read_json(tmp.file("one/results.json")), b = lf::io::read_json(tmp.file("two/results.json"));
  const auto& ca = a.at("cells").as_array();
  const auto& cb = b.at("cells").as_array();
  ASSERT_EQ(ca.size(), 4u);
  ASSERT_EQ(cb.size(), 4u);
  for (size_t c = 0; c < ca.size(); ++c)
    for (const auto& [m, xs] : ca[c].at("values").as_object()) {
      if (m == "sample_s") continue;  // a time, not a result
      const auto& x = xs.as_array();
      const auto& y = cb[c].at("values").at(m).as_array();
      ASSERT_EQ(x.size(), 2u) << "cell " << c << " " << m;
      ASSERT_EQ(y.size(), 2u) << "cell " << c << " " << m;
      for (size_t k = 0; k < x.size(); ++k) EXPECT_DOUBLE_EQ(y[k].as_number(), x[k].as_number()) << c << " " << m;
    }
  // Rank 0 ran cells c00 and c02, rank 1 c01 and c03, each into the shared folder.
  for (const char* c : {"c00", "c01", "c02", "c03"}) EXPECT_TRUE(fs::exists(tmp.file("two/cells/") + c + "/cell.json"));
  EXPECT_TRUE(fs::exists(tmp.file("two/results.md")) && fs::exists(tmp.file("two/results.csv")));
}

TEST(CliDist, OneProcessCommandsRefuseADistributedLaunchAndBadVariablesAreOneError) {
  lf::test::TempDir tmp;
  RunResult gen = run_command("RANK=0 WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 " + std::string(LF_CLI_PATH) + " " +
                              lf::test::cli::tiny_generate("", tmp.file("g")));
  EXPECT_EQ(gen.code, 2) << gen.out;
  EXPECT_NE(gen.out.find("lf generate: runs as one process, but this is rank 0 of 2"), std::string::npos) << gen.out;
  EXPECT_FALSE(fs::exists(tmp.file("g")));
  RunResult bad = run_command("RANK=0 WORLD_SIZE=two " + std::string(LF_CLI_PATH) + " train --help");
  EXPECT_EQ(bad.code, 0) << "--help needs no job: " << bad.out;
  RunResult badrun = run_command("RANK=0 WORLD_SIZE=two " + std::string(LF_CLI_PATH) + " eval --config x.yaml");
  EXPECT_EQ(badrun.code, 2) << badrun.out;
  EXPECT_NE(badrun.out.find("WORLD_SIZE=two"), std::string::npos) << badrun.out;
}

}  // namespace
