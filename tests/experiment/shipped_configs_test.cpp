// tests/experiment/shipped_configs_test.cpp — every YAML config shipped under configs/ (those the
// README and docs/ tell users to run) loads into its config struct: no key unknown or renamed since,
// every value within its bounds; and the copies of one setting that must agree do (the built-in
// model's sizes in its generate config and in configs/model/builtin.yaml). The ablations are resolved
// cell by cell in ablate_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "lf/core/error.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/data/mocap_set.h"
#include "lf/data/sbu.h"
#include "lf/experiment/evaluate.h"
#include "lf/experiment/generate.h"
#include "lf/experiment/heldout.h"
#include "lf/io/yaml_config.h"
#include "lf/model/config.h"
#include "lf/train/trainer.h"
#include "tests/support/testing.h"

namespace lf {
namespace {

namespace fs = std::filesystem;
using Make = std::function<std::unique_ptr<Config>()>;
template <class C>
Make make() {
  return [] { return std::make_unique<C>(); };
}

/// The config struct each shipped file is read into, by its path under the repository root.
const std::map<std::string, Make>& config_kinds() {
  static const std::map<std::string, Make> kinds = {
      {"configs/generate/builtin.yaml", make<experiment::GenerateConfig>()},
      {"configs/generate/intergen.yaml", make<experiment::GenerateConfig>()},
      {"configs/generate/tiny.yaml", make<experiment::GenerateConfig>()},
      {"configs/model/builtin.yaml", make<model::ModelConfig>()},
      {"configs/model/intergen.yaml", make<model::ModelConfig>()},
      {"configs/model/tiny.yaml", make<model::ModelConfig>()},
      {"configs/train/builtin.yaml", make<train::TrainConfig>()},
      {"configs/train/tiny_cmu.yaml", make<train::TrainConfig>()},
      {"configs/eval/heldout_builtin.yaml", make<experiment::HeldoutConfig>()},
      {"configs/eval/heldout_builtin_planted.yaml", make<experiment::HeldoutConfig>()},
      {"configs/eval/interhuman.yaml", make<experiment::EvalConfig>()},
      {"configs/data/lf_mocap.yaml", make<data::MocapSetConfig>()},
      {"configs/data/sbu_smpl22.yaml", make<data::SbuMapConfig>()},
      {"configs/data/bandai_namco_smpl22.yaml", make<data::BvhSmplConfig>()},
      {"configs/data/cmu_smpl22.yaml", make<data::BvhSmplConfig>()},
      {"configs/data/smpl_bvh_smpl22.yaml", make<data::BvhSmplConfig>()},
  };
  return kinds;
}

TEST(ShippedConfigs, EveryConfigLoadsIntoItsStruct) {
  const fs::path root = test::source_path("");
  std::set<std::string> seen;
  for (const char* dir : {"configs/generate", "configs/model", "configs/train", "configs/eval", "configs/data"})
    for (const auto& e : fs::directory_iterator(root / dir)) {
      if (e.path().extension() != ".yaml") continue;
      const std::string rel = std::string(dir) + "/" + e.path().filename().string();
      SCOPED_TRACE(rel);
      seen.insert(rel);
      auto it = config_kinds().find(rel);
      ASSERT_NE(it, config_kinds().end()) << "a new config: name its struct in config_kinds()";
      auto cfg = it->second();
      EXPECT_NO_THROW(io::load_config(e.path().string(), *cfg));
    }
  EXPECT_EQ(seen.size(), config_kinds().size());  // no entry for a file that is gone
}

TEST(ShippedConfigs, TheBuiltInModelsSizesAgreeWhereverTheyAreWritten) {
  experiment::GenerateConfig g;
  io::load_config(test::source_path("configs/generate/builtin.yaml"), g);
  model::ModelConfig m;
  io::load_config(test::source_path("configs/model/builtin.yaml"), m);
  EXPECT_EQ(io::to_yaml(g.model), io::to_yaml(m));  // lf_bench --model reads the one, lf generate the other
  EXPECT_EQ(g.assets.checkpoint, "models/lf-mocap.pt");
  EXPECT_TRUE(fs::exists(test::source_path(g.assets.checkpoint)));
  experiment::HeldoutConfig h;
  io::load_config(test::source_path("configs/eval/heldout_builtin.yaml"), h);
  EXPECT_EQ(h.base, "configs/generate/builtin.yaml");  // the held-out numbers are the shipped model's
}

TEST(ShippedConfigs, AMisspeltKeyInAShippedConfigIsAnErrorNamingIt) {
  test::TempDir dir;
  const std::string path = dir.file("builtin.yaml");
  fs::copy_file(test::source_path("configs/model/builtin.yaml"), path);
  { std::ofstream(path, std::ios::app) << "num_layer: 3\n"; }
  model::ModelConfig m;
  try {
    io::load_config(path, m);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("num_layer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lf
