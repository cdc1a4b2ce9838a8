// tests/guidance/preset_test.cpp — guidance.preset: the library's defaults are the walking schedule,
// the paper's schedule is one key away in every entry point (a YAML file in any key order, --set,
// the C++ API), keys given with a preset override it, a written config reads back to itself, and a
// preset assigned in C++ without its values is an error rather than a silent mix.
#include <gtest/gtest.h>

#include <string>

#include "lf/core/error.h"
#include "lf/guidance/chain.h"
#include "lf/guidance/config.h"
#include "lf/io/yaml_config.h"

namespace lf::guidance {
namespace {

bool walk_schedule(const GuidanceConfig& g) {
  return g.preset == "walk" && g.pace.window == std::vector<double>{0.7, 0.01} && g.pace.opt_steps == "window" &&
         g.pace.steer_window == std::vector<double>{0.0, 0.0} && g.pace.steer_iters == 2 && g.pace.bone_weight == 0 &&
         g.feet.enabled && g.feet.persons == "follower" && !g.feet.text_only;
}

bool paper_schedule(const GuidanceConfig& g) {
  return g.preset == "paper" && g.pace.window == std::vector<double>{0.7, 0.3} && g.pace.opt_steps == "all" &&
         g.pace.steer_iters == 0 && g.pace.bone_weight == 0.8 && !g.feet.enabled;
}

TEST(GuidancePreset, TheDefaultsAreTheWalkingScheduleAndTextOnlyStaysInterGens) {
  GuidanceConfig g;
  EXPECT_TRUE(walk_schedule(g));
  EXPECT_NO_THROW(lf::validate_all(g));
  // Text only nothing acts: a text-only generation builds no chain and is InterGen's sample.
  EXPECT_FALSE(chain_acts(g, /*has_trajectories=*/false, /*has_constraints=*/false));
  EXPECT_TRUE(chain_acts(g, true, false));
}

TEST(GuidancePreset, PaperIsOneKeyAwayInAFileInAnyOrderAndInASet) {
  for (const char* text : {"preset: paper\n", "pace:\n  opt_iters: 10\npreset: paper\n"}) {
    GuidanceConfig g;
    io::load_config_string(text, "guidance.yaml", g);
    EXPECT_TRUE(paper_schedule(g)) << text;
  }
  // A key given with the preset overrides it, wherever it stands in the file.
  GuidanceConfig g;
  io::load_config_string("pace:\n  window: [0.6, 0.2]\npreset: paper\n", "guidance.yaml", g);
  EXPECT_EQ(g.pace.window, (std::vector<double>{0.6, 0.2}));
  EXPECT_EQ(g.pace.opt_steps, "all");
  // --set: later overrides win, a later preset resets its own keys and leaves the others.
  GuidanceConfig s;
  s.adapter.iters = 7;
  io::apply_overrides(s, {"preset=paper", "pace.steer_iters=3"});
  EXPECT_EQ(s.pace.steer_iters, 3);
  EXPECT_EQ(s.pace.opt_steps, "all");
  EXPECT_EQ(s.adapter.iters, 7);
  io::apply_overrides(s, {"preset=walk"});
  EXPECT_TRUE(walk_schedule(s));
  EXPECT_EQ(s.adapter.iters, 7);
}

TEST(GuidancePreset, AWrittenConfigReadsBackToItself) {
  GuidanceConfig g;
  g.apply_preset("paper");
  g.pace.window = {0.8, 0.2};  // a key changed after the preset stays changed
  const std::string yaml = io::to_yaml(g);
  GuidanceConfig back;
  io::load_config_string(yaml, "written.yaml", back);
  EXPECT_EQ(io::to_yaml(back), yaml);
  EXPECT_EQ(back.pace.window, (std::vector<double>{0.8, 0.2}));
  EXPECT_EQ(back.preset, "paper");
}

TEST(GuidancePreset, BadNamesAndAPresetAssignedWithoutItsValuesAreErrors) {
  GuidanceConfig g;
  try {
    io::load_config_string("preset: fast\n", "guidance.yaml", g);
    FAIL() << "an unknown preset was accepted";
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("preset"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("walk"), std::string::npos) << e.what();
  }
  EXPECT_THROW(g.apply_preset("fast"), lf::Error);
  g.preset = "paper";  // assigned, not applied: the schedule is still walk's
  try {
    lf::validate_all(g);
    FAIL() << "a preset without its values passed validation";
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("apply_preset"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lf::guidance
