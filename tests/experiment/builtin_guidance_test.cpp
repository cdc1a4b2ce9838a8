// tests/experiment/builtin_guidance_test.cpp — the guidance's effect on the built-in model
// (models/lf-mocap.pt, configs/generate/builtin.yaml), not that records exist: on a walking-speed
// S-curve the leader meets the path while its feet keep planting (skating bounded by the text-only
// value) and its skeleton stays whole, where stamping the path onto x0 (the projection settings)
// makes it slide; on a constructed collision (leader 2 sent along person 1's own path) the adapter
// cuts the penetrating frames by half or more and leaves the leader's error as it was.
#include <gtest/gtest.h>

#include <string>

#include "lf/experiment/generate.h"
#include "lf/io/yaml_config.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

GenerateConfig builtin(const std::vector<std::string>& sets) {
  GenerateConfig cfg;
  io::load_config(test::source_path("configs/generate/builtin.yaml"), cfg);
  cfg.assets.checkpoint = test::source_path("models/lf-mocap.pt");
  io::apply_overrides(cfg, sets);
  return cfg;
}

double num(const io::Json& m, const char* key) { return m.at(key).as_number(); }

/// The projection settings (lf's earlier defaults): x0 stamped onto the path at every step.
const std::vector<std::string> kProjection = {
    "guidance.pace.carry_edit=false", "guidance.pace.smooth_sigma=0", "guidance.pace.edit_velocity=final",
    "guidance.pace.noise=fresh", "guidance.adapter.enabled=false"};

TEST(BuiltinGuidance, TheLeaderWalksThePathInsteadOfSlidingAlongIt) {
  const std::string path = test::source_path("configs/trajectories/walk/s_curve.csv");
  auto text_only = builtin({"trajectory=[" + path + "]", "guidance.pace.enabled=false", "guidance.adapter.enabled=false"});
  auto guided = builtin({"trajectory=[" + path + "]"});
  auto stamped = builtin([&] {
    auto s = kProjection;
    s.push_back("trajectory=[" + path + "]");
    return s;
  }());
  const auto mt = generate(text_only).metrics, mg = generate(guided).metrics, ms = generate(stamped).metrics;
  const double skate_text = num(mt, "leader_foot_skating_ratio");
  std::printf("[guidance] s-curve leader: text only err %.3f m skate %.3f | guided err %.3f skate %.3f bones %.2f cm | "
              "stamped err %.3f skate %.3f\n", num(mt, "avg_err_m"), skate_text, num(mg, "avg_err_m"),
              num(mg, "leader_foot_skating_ratio"), 100 * num(mg, "leader_bone_length_std_m"), num(ms, "avg_err_m"),
              num(ms, "leader_foot_skating_ratio"));
  EXPECT_GT(num(mt, "avg_err_m"), 0.5);   // the model alone does not walk this path
  EXPECT_LE(num(mg, "avg_err_m"), 0.10);  // guided, it does ...
  EXPECT_LE(num(mg, "leader_foot_skating_ratio"), 1.5 * skate_text + 0.05);  // ... with its feet planted
  EXPECT_LE(num(mg, "leader_bone_length_std_m"), 0.01);                      // ... and its skeleton whole
  EXPECT_GT(num(ms, "leader_foot_skating_ratio"), num(mg, "leader_foot_skating_ratio") + 0.1);  // stamping slides
}

TEST(BuiltinGuidance, TheAdapterSeparatesAConstructedCollision) {
  // Leader 2 is sent along person 1's own root path (from the same seed's unguided sample, 10 cm to
  // the side): the two would share one place all the way.
  test::TempDir d;
  auto plain_cfg = builtin({});
  const auto plain = generate(plain_cfg);
  auto root = plain.joints[0][0].select(1, 0);  // (T, 3) person 1's root
  std::string csv = "x,z\n";
  for (int64_t f = 0; f < root.size(0); ++f)
    csv += fmt::format("{:.4f},{:.4f}\n", root[f][0].item<double>() + 0.1, root[f][2].item<double>());
  const auto path = d.file("through.csv");
  std::FILE* fp = std::fopen(path.c_str(), "w");
  ASSERT_NE(fp, nullptr);
  std::fputs(csv.c_str(), fp);
  std::fclose(fp);
  const std::vector<std::string> base = {"trajectory=[" + path + "]", "guidance.pace.leader=2"};
  auto off = base;
  off.push_back("guidance.adapter.enabled=false");
  auto cfg_on = builtin(base), cfg_off = builtin(off);
  const auto on = generate(cfg_on).metrics, without = generate(cfg_off).metrics;
  std::printf("[guidance] collision: penetration frames %g -> %g with the adapter; leader err %.3f -> %.3f m\n",
              num(without, "penetration_frames"), num(on, "penetration_frames"), num(without, "avg_err_m"),
              num(on, "avg_err_m"));
  ASSERT_GT(num(without, "penetration_frames"), 10);  // the constructed collision collides
  EXPECT_LE(num(on, "penetration_frames"), 0.5 * num(without, "penetration_frames"));
  EXPECT_LE(num(on, "avg_err_m"), num(without, "avg_err_m") + 0.02);  // the leader's error unchanged
}

}  // namespace
}  // namespace lf::experiment
