// tests/experiment/builtin_feet_test.cpp — the foot-plant term (guidance.feet) and the text-only
// adapter on the built-in model (models/lf-mocap.pt, configs/generate/builtin.yaml), by their
// effect against the same seed without them: text only, the feet term halves the slide at the same
// pace with the bones as they were; guided, inside the Pace Controller's own passes (no pass of its
// own), it cuts the leader's and the follower's slide with the path still met; without a path the
// adapter keeps a face-to-face pair that this model puts on one spot apart.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "lf/experiment/generate.h"
#include "tests/experiment/builtin_config.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

double num(const io::Json& m, const char* key) { return m.at(key).as_number(); }
double person(const io::Json& m, const char* key, size_t p) { return m.at(key)[p].as_number(); }
double mean2(const io::Json& m, const char* key) { return 0.5 * (person(m, key, 0) + person(m, key, 1)); }

/// Horizontal root path length / duration (30 fps) of person p: joints (1, 2, T, 22, 3).
double root_speed(const torch::Tensor& joints, int64_t p) {
  auto r = joints[0][p].select(1, 0).index_select(-1, torch::tensor({0, 2}, torch::kLong));  // (T, 2)
  const int64_t T = r.size(0);
  auto len = (r.narrow(0, 1, T - 1) - r.narrow(0, 0, T - 1)).norm(2, -1).sum().item<double>();
  return len / (static_cast<double>(T) / 30.0);
}

TEST(BuiltinFeet, TextOnlyTheFeetTermHalvesTheSlideAtTheSamePaceWithTheBodyWhole) {
  auto off = test::builtin_paper_steered_config({});
  auto on = test::builtin_paper_steered_config({"guidance.feet.enabled=true"});  // the last step, 4 passes
  const auto ro = generate(off), rn = generate(on);
  std::printf("[feet] text only: skating %.3f / %.3f -> %.3f / %.3f, bones %.2f / %.2f -> %.2f / %.2f cm, "
              "speed %.2f / %.2f -> %.2f / %.2f m/s\n",
              person(ro.metrics, "foot_skating_ratio", 0), person(ro.metrics, "foot_skating_ratio", 1),
              person(rn.metrics, "foot_skating_ratio", 0), person(rn.metrics, "foot_skating_ratio", 1),
              100 * person(ro.metrics, "bone_length_std_m", 0), 100 * person(ro.metrics, "bone_length_std_m", 1),
              100 * person(rn.metrics, "bone_length_std_m", 0), 100 * person(rn.metrics, "bone_length_std_m", 1),
              root_speed(ro.joints, 0), root_speed(ro.joints, 1), root_speed(rn.joints, 0), root_speed(rn.joints, 1));
  EXPECT_TRUE(ro.guidance_steps.empty());  // no term on: InterGen's sampler, no chain
  // Measured: 0.396 / 0.523 -> 0.141 / 0.134; bones 0.50 / 0.37 -> 0.51 / 0.36 cm; 1.03 / 0.57 -> 1.05 / 0.50 m/s.
  EXPECT_LE(mean2(rn.metrics, "foot_skating_ratio"), 0.5 * mean2(ro.metrics, "foot_skating_ratio"));
  for (size_t p = 0; p < 2; ++p) {
    EXPECT_LE(person(rn.metrics, "bone_length_std_m", p), 0.01);
    EXPECT_LE(person(rn.metrics, "bone_length_std_m", p), person(ro.metrics, "bone_length_std_m", p) + 0.001);
  }
  EXPECT_GE(root_speed(rn.joints, 0), 0.9 * root_speed(ro.joints, 0));  // the walker still walks
  const auto steered = std::count_if(rn.guidance_steps.begin(), rn.guidance_steps.end(), [](const guidance::StepStats& s) {
    return s.term == "feet" && s.steered && s.steer_loss_after < s.steer_loss_before;
  });
  EXPECT_EQ(steered, 1);  // the last step, leaving less slide than it found
  const auto& feet = rn.metrics.at("guidance").at("feet");  // report.json's totals say the same
  EXPECT_EQ(feet.at("steered_steps").as_int(), 1);
  EXPECT_LT(feet.at("slide_last_m2").as_number(), 0.5 * feet.at("slide_first_m2").as_number());
  EXPECT_FALSE(rn.metrics.at("guidance").contains("adapter"));  // not an adapter run
}

TEST(BuiltinFeet, GuidedInThePaceControllersPassesTheLeaderAndFollowerSlideLess) {
  const std::string tr = "trajectory=[" + test::source_path("configs/trajectories/walk/gentle/corner.csv") + "]";
  auto off = test::builtin_paper_steered_config({tr});
  auto on = test::builtin_paper_steered_config({tr, "guidance.feet.enabled=true"});  // the last step, in the Pace passes
  const auto ro = generate(off), rn = generate(on);
  const auto &mo = ro.metrics, &mn = rn.metrics;
  std::printf("[feet] corner: err %.3f -> %.3f m, leader skating %.3f -> %.3f, follower %.3f -> %.3f, bones %.2f cm\n",
              num(mo, "avg_err_m"), num(mn, "avg_err_m"), num(mo, "leader_foot_skating_ratio"),
              num(mn, "leader_foot_skating_ratio"), num(mo, "follower_foot_skating_ratio"),
              num(mn, "follower_foot_skating_ratio"), 100 * num(mn, "leader_bone_length_std_m"));
  // Measured: err 0.062 -> 0.063 m; leader 0.302 -> 0.181; follower 0.792 -> 0.544; bones 0.52 cm.
  EXPECT_LE(num(mn, "avg_err_m"), 0.10);
  EXPECT_LE(num(mn, "avg_err_m"), num(mo, "avg_err_m") + 0.02);
  EXPECT_LE(num(mn, "leader_foot_skating_ratio"), num(mo, "leader_foot_skating_ratio") - 0.07);
  EXPECT_LE(num(mn, "follower_foot_skating_ratio"), num(mo, "follower_foot_skating_ratio") - 0.15);
  EXPECT_LE(num(mn, "leader_bone_length_std_m"), 0.01);
  // No pass of its own: the only steered step is the Pace Controller's, which carried the slide.
  for (const auto& s : rn.guidance_steps) EXPECT_FALSE(s.term == "feet") << "the feet term steered at k " << s.k;
  const auto paced = std::count_if(rn.guidance_steps.begin(), rn.guidance_steps.end(),
                                   [](const guidance::StepStats& s) { return s.term == "pace" && s.steered; });
  EXPECT_EQ(paced, 1);
}

TEST(BuiltinFeet, WithoutAPathTheAdapterKeepsAFaceToFacePairApart) {
  const std::string text = "text=two people face each other; one person bows energetically and the other bows proudly.";
  auto off = test::builtin_paper_steered_config({text});
  auto on = test::builtin_paper_steered_config({text, "guidance.adapter.text_only=true"});
  // configs/eval/heldout_builtin_planted.yaml's sampler: a smoother offset and the feet planted.
  auto planted = test::builtin_paper_steered_config({text, "guidance.adapter.text_only=true", "guidance.adapter.smooth_sigma=30",
                                       "guidance.adapter.iters=30", "guidance.adapter.num_steps=3",
                                       "guidance.feet.enabled=true"});
  const auto mo = generate(off).metrics, mn = generate(on).metrics, mp = generate(planted).metrics;
  std::printf("[feet] face to face, text only: penetration %.0f -> %.0f (planted %.0f) of %.0f frames, follower "
              "skating %.3f -> %.3f (planted %.3f)\n", num(mo, "penetration_frames"), num(mn, "penetration_frames"),
              num(mp, "penetration_frames"), num(mo, "frames"), person(mo, "foot_skating_ratio", 1),
              person(mn, "foot_skating_ratio", 1), person(mp, "foot_skating_ratio", 1));
  EXPECT_GE(num(mo, "penetration_frames"), 0.5 * num(mo, "frames"));  // the model puts them on one spot
  for (const auto* m : {&mn, &mp}) {
    EXPECT_LE(num(*m, "penetration_frames"), 0.5 * num(mo, "penetration_frames"));
    EXPECT_LE(mean2(*m, "bone_length_std_m"), 0.01);
  }
}

}  // namespace
}  // namespace lf::experiment
