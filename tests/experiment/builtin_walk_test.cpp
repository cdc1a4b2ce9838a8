// tests/experiment/builtin_walk_test.cpp — the library's default guidance (guidance.preset: walk) on
// the built-in model (models/lf-mocap.pt, configs/generate/builtin.yaml), by its effect against the
// same seed: on a gentle walking path the leader meets the path with its feet on the floor and
// slides far less than on the paper's schedule; the follower's foot-plant term cuts the follower's
// slide while it keeps up with the leader at a walking distance; and the paper's schedule
// (guidance.preset: paper) is exactly the library's earlier defaults and gives their numbers.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "lf/experiment/generate.h"
#include "lf/guidance/config.h"
#include "lf/io/yaml_config.h"
#include "tests/experiment/builtin_config.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

double num(const io::Json& m, const char* key) { return m.at(key).as_number(); }

std::string wide_s() { return "trajectory=[" + test::source_path("configs/trajectories/walk/gentle/wide_s.csv") + "]"; }

void print(const char* what, const io::Json& m) {
  std::printf("[walk] wide_s %-26s err %.3f m | leader skate %.3f down %.2f bones %.2f cm | follower skate %.3f "
              "down %.2f pace %.2f x, %.2f-%.2f m away\n",
              what, num(m, "avg_err_m"), num(m, "leader_foot_skating_ratio"), num(m, "leader_foot_contact_ratio"),
              100 * num(m, "leader_bone_length_std_m"), num(m, "follower_foot_skating_ratio"),
              num(m, "follower_foot_contact_ratio"), num(m, "follower_speed_ratio"), num(m, "pair_distance_min_m"),
              num(m, "pair_distance_max_m"));
}

TEST(BuiltinWalk, TheDefaultsWalkTheLeaderOnTheFloorAndPlantTheFollowersFeet) {
  auto walk_cfg = test::builtin_config({wide_s()});
  auto no_feet_cfg = test::builtin_config({wide_s(), "guidance.feet.enabled=false"});
  auto paper_cfg = test::builtin_config({wide_s(), "guidance.preset=paper"});
  const auto walk = generate(walk_cfg).metrics, no_feet = generate(no_feet_cfg).metrics,
             paper = generate(paper_cfg).metrics;
  print("defaults (walk)", walk);
  print("walk, follower term off", no_feet);
  print("paper", paper);
  // The leader: on the path, on the floor (the skeleton term's lift is gone), a slide well below the
  // paper schedule's drag, its skeleton whole. Measured 0.041 m, 0.91, 0.51 against 0.89, 0.51 cm.
  EXPECT_LE(num(walk, "avg_err_m"), 0.08);
  EXPECT_GE(num(walk, "leader_foot_contact_ratio"), 0.85);
  EXPECT_LE(num(walk, "leader_foot_skating_ratio"), num(paper, "leader_foot_skating_ratio") - 0.3);
  EXPECT_LE(num(walk, "leader_bone_length_std_m"), 0.01);
  // The follower: its term cuts its slide (0.644 against 0.819 measured) with its feet still down
  // and its skeleton whole, and it goes along (0.79 x the leader's pace, 0.43-1.41 m away).
  EXPECT_LE(num(walk, "follower_foot_skating_ratio"), num(no_feet, "follower_foot_skating_ratio") - 0.08);
  EXPECT_GE(num(walk, "follower_foot_contact_ratio"), 0.9);
  EXPECT_LE(num(walk, "follower_bone_length_std_m"), 0.01);
  EXPECT_GE(num(walk, "follower_speed_ratio"), 0.6);
  EXPECT_GE(num(walk, "pair_distance_min_m"), 0.3);
  EXPECT_LE(num(walk, "pair_distance_max_m"), 3.0);
  EXPECT_EQ(num(walk, "penetration_frames"), 0);
  // Its term touches only the follower's channels: the leader's error is as without it.
  EXPECT_NEAR(num(walk, "avg_err_m"), num(no_feet, "avg_err_m"), 0.01);
}

TEST(BuiltinWalk, ThePaperPresetIsTheLibrarysEarlierDefaultsAndGivesTheirNumbers) {
  // The earlier defaults are the terms' own struct defaults, which the paper preset restores.
  guidance::GuidanceConfig paper;
  paper.apply_preset("paper");
  guidance::PaceControllerConfig pace;
  guidance::FeetConfig feet;
  EXPECT_EQ(io::to_yaml(paper.pace), io::to_yaml(pace));
  EXPECT_EQ(io::to_yaml(paper.feet), io::to_yaml(feet));
  // Their numbers on the built-in model (wide_s, seed 0, builtin.yaml's caption), measured with
  // the earlier defaults: met to 1-2 cm, both feet down in every frame, sliding.
  auto cfg = test::builtin_config({wide_s(), "guidance.preset=paper"});
  const auto m = generate(cfg).metrics;
  EXPECT_NEAR(num(m, "avg_err_m"), 0.0144, 0.002);
  EXPECT_NEAR(num(m, "leader_foot_skating_ratio"), 0.893, 0.02);
  EXPECT_NEAR(num(m, "leader_foot_contact_ratio"), 1.0, 0.01);
  EXPECT_NEAR(num(m, "leader_bone_length_std_m"), 0.00097, 0.0003);
  EXPECT_NEAR(num(m, "follower_foot_skating_ratio"), 0.846, 0.03);
}

}  // namespace
}  // namespace lf::experiment
