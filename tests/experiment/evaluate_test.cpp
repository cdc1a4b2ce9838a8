// tests/experiment/evaluate_test.cpp — lf eval end to end (lf/experiment/evaluate.h) on a tiny
// InterHuman-layout test split that the test writes from the real CMU two-person clip, with the
// golden tiny InterGen and the golden tiny (random-weight) InterCLIP: every metric of every
// method is produced per replication, ground truth has zero trajectory error, guidance pins the
// leader to its ground-truth path, the cache makes a rerun generate nothing and reproduce the
// numbers exactly, and mismatched configs / too-small splits are clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lf/core/error.h"
#include "lf/dist/group.h"
#include "lf/experiment/evaluate.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/preprocess.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

namespace fs = std::filesystem;
using test::shared_path;

const std::string kCmu = "data/two_person/cmu_18_01_19_01_walk_shake_hands/derived_smpl22_approx/";
constexpr int64_t kItems = 6;
constexpr int64_t kFileCols = 492;

/// An InterHuman (T, 492) file from Y-up joints (T, 22, 3): body positions and identity 6D.
torch::Tensor file_492(const torch::Tensor& joints_yup) {
  const int64_t t = joints_yup.size(0);
  auto raw = motion::make_raw(motion::yup_to_raw_zup(joints_yup.to(torch::kFloat32)));  // (T, 192)
  auto out = torch::zeros({t, kFileCols});
  out.slice(1, 0, 66).copy_(raw.slice(1, 0, 66));
  out.slice(1, 186, 312).copy_(raw.slice(1, 66, 192));
  return out;
}

/// Test split of 6 crops of the real pair (both person orders), one caption each.
void build_dataset(const std::string& root) {
  const auto a = io::read_npy(shared_path(kCmu + "person1_18_01.npy"));  // (76, 22, 3)
  const auto b = io::read_npy(shared_path(kCmu + "person2_19_01.npy"));
  const char* captions[kItems] = {"two people walk towards each other", "they shake hands",
                                  "one person approaches the other",   "two people meet and greet",
                                  "a handshake between two people",     "they walk and stop"};
  std::string split;
  for (int64_t i = 0; i < kItems; ++i) {
    const int64_t s = 4 * i, e = 40 + 6 * i;
    const bool swap = i % 2 == 1;
    const std::string id = std::to_string(i + 1);
    for (const char* p : {"person1", "person2"}) fs::create_directories(root + "/motions_processed/" + p);
    fs::create_directories(root + "/annots");
    io::write_npy(root + "/motions_processed/person1/" + id + ".npy", file_492((swap ? b : a).slice(0, s, e)));
    io::write_npy(root + "/motions_processed/person2/" + id + ".npy", file_492((swap ? a : b).slice(0, s, e)));
    std::ofstream(root + "/annots/" + id + ".txt") << captions[i] << "\n";
    split += id + "\n";
  }
  std::ofstream(root + "/test.txt") << split;
}

EvalConfig tiny_config(const std::string& root) {
  EvalConfig c;
  io::load_config(test::source_path("configs/generate/tiny.yaml"), c.generate);
  c.generate.assets.checkpoint = LF_GOLDEN_TINY_ARCHIVE;
  c.generate.assets.vocab = shared_path("data/clip/bpe_simple_vocab_16e6.txt.gz");
  c.generate.assets.mean = shared_path("data/stats/interhuman_262/global_mean.npy");
  c.generate.assets.std = shared_path("data/stats/interhuman_262/global_std.npy");
  c.generate.diffusion.strategy = "ddim5";
  c.data.data_root = root;
  c.data.max_length = 64;
  c.evaluator = eval::EvaluatorConfig::golden_tiny();
  c.evaluator_checkpoint = LF_GOLDEN_EVALUATOR_ARCHIVE;
  c.protocol.replications = 2;
  c.protocol.batch_size = 3;
  c.protocol.mm_samples = 2;
  c.protocol.mm_repeats = 3;
  c.protocol.mm_times = 2;
  c.protocol.diversity_times = 3;
  return c;
}

TEST(Evaluate, ProtocolEndToEndWithCacheAndErrors) {
  test::TempDir dir;
  const std::string root = dir.file("interhuman"), out = dir.file("eval");
  build_dataset(root);
  auto cfg = tiny_config(root);
  auto res = run_evaluation(cfg, out);
  EXPECT_EQ(res.items, kItems);
  EXPECT_EQ(res.cached, 0);
  EXPECT_EQ(res.generated, 2 * 2 * kItems);  // 2 replications x 2 generating methods
  for (const char* m : {"ground_truth", "text_only", "guided"}) {
    const auto& v = res.values.at(m);
    for (const char* k : {"r_precision_top1", "r_precision_top2", "r_precision_top3", "fid", "mm_dist", "diversity",
                          "avg_err_m", "penetration_ratio", "foot_skating_ratio"}) {
      ASSERT_EQ(v.count(k), 1u) << m << " " << k;
      ASSERT_EQ(v.at(k).size(), 2u) << m << " " << k;
      EXPECT_TRUE(std::isfinite(v.at(k)[0])) << m << " " << k;
    }
    for (int r = 0; r < 2; ++r) {
      EXPECT_LE(v.at("r_precision_top1")[r], v.at("r_precision_top2")[r]);
      EXPECT_LE(v.at("r_precision_top2")[r], v.at("r_precision_top3")[r]);
      EXPECT_DOUBLE_EQ(v.at("r_precision_top3")[r], 1.0);  // batches of 3: every row is in its top 3
      EXPECT_GE(v.at("fid")[r], 0.0);
    }
  }
  EXPECT_EQ(res.values.at("ground_truth").count("multimodality"), 0u);
  EXPECT_EQ(res.values.at("guided").at("multimodality").size(), 2u);
  EXPECT_EQ(res.values.at("ground_truth").at("avg_err_m")[0], 0.0);
  const double guided = res.values.at("guided").at("avg_err_m")[0], plain = res.values.at("text_only").at("avg_err_m")[0];
  EXPECT_LE(guided, 0.05);
  EXPECT_LE(guided * 10, plain) << guided << " vs " << plain;
  for (const char* f : {"results.md", "results.csv", "results.json", "eval_config.yaml"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;

  // Resume: nothing is generated again and every number is reproduced exactly.
  auto again = run_evaluation(cfg, out);
  EXPECT_EQ(again.generated, 0);
  EXPECT_EQ(again.cached, res.generated);
  EXPECT_EQ(again.values, res.values);

  // Another config in the same folder, and a batch larger than the split, are refused.
  auto other = cfg;
  other.protocol.seed = 1;
  EXPECT_THROW(run_evaluation(other, out), Error);
  auto big = cfg;
  big.protocol.batch_size = 7;
  try {
    run_evaluation(big, dir.file("never"));
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("protocol.batch_size: got 7"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.file("never")));
}

#ifdef LF_CLI_PATH
// lf eval over two Gloo processes on loopback (scripts/launch.sh) splits the items
// (each rank generates and caches its own) and writes the same tables as one process.
TEST(Evaluate, TwoGlooProcessesWriteTheOneProcessTables) {
  if (!dist::backend_available("gloo")) GTEST_SKIP() << "this libtorch build has no c10d Gloo";
  test::TempDir dir;
  const std::string root = dir.file("interhuman"), one = dir.file("one"), two = dir.file("two");
  build_dataset(root);
  auto cfg = tiny_config(root);
  cfg.protocol.methods = {"ground_truth", "guided"};
  const auto res = run_evaluation(cfg, one);
  io::save_config(dir.file("eval.yaml"), cfg);
  const std::string cmd = "bash " + test::source_path("scripts/launch.sh") + " 2 " + LF_CLI_PATH + " eval --config " +
                          dir.file("eval.yaml") + " --out " + two + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto j = io::read_json(two + "/results.json");
  EXPECT_EQ(j.at("generated").as_int(), res.generated);
  int compared = 0;
  for (const auto& [method, metrics] : res.values)
    for (const auto& [name, values] : metrics) {
      if (name == "sample_s") continue;  // a time, not a result
      const auto& got = j.at("values").at(method).at(name).as_array();
      ASSERT_EQ(got.size(), values.size()) << method << " " << name;
      for (size_t r = 0; r < values.size(); ++r, ++compared)
        EXPECT_NEAR(got[r].as_number(), values[r], 1e-5 * std::max(1.0, std::abs(values[r])))
            << method << " " << name << " replication " << r;
    }
  EXPECT_GE(compared, 2 * 2 * 15);
  // Each rank cached its own half of the items.
  int cached = 0;
  for (const auto& e : fs::directory_iterator(two + "/cache/guided/r0")) cached += e.path().extension() == ".npy";
  EXPECT_EQ(cached, kItems);
}
#endif

}  // namespace
}  // namespace lf::experiment
