// tests/experiment/builtin_guidance_test.cpp — the guidance's effect on the built-in model
// (models/lf-mocap.pt, configs/generate/builtin.yaml), not that records exist: on a walking-speed
// S-curve the leader meets the path with its skeleton whole, its feet on the floor and its pelvis at
// the height of its own walk (without the floor and skeleton terms it floats, which hides skating from
// the skating ratio; with the skeleton term at 0.5 its bones stretch over 1 cm; with the floor term at
// every step it sinks into a crouch); on the zigzag, where this model's pair
// collides without the adapter, the adapter cuts the penetrating frames by half or more and leaves
// the leader's error as it was; on the figure eight the turn term cuts the leader's slide (those with
// the library's Pace defaults); with builtin.yaml as shipped the steered leader walks a path with a
// quarter turn with its own steps, where the x0 edit slides.
#include <gtest/gtest.h>

#include <string>

#include "lf/experiment/generate.h"
#include "tests/experiment/builtin_config.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

/// The library's Pace defaults (an x0 edit at every step) and the prompt they were measured with.
GenerateConfig builtin(const std::vector<std::string>& sets) { return test::builtin_fast_config(sets); }
/// configs/generate/builtin.yaml as shipped: its caption, the x0 edit down to the step before the last,
/// the last step the network's at a steered x_t.
GenerateConfig builtin_steered(const std::vector<std::string>& sets) { return test::builtin_config(sets); }

double num(const io::Json& m, const char* key) { return m.at(key).as_number(); }

TEST(BuiltinGuidance, TheLeaderMeetsThePathOnTheFloorWithItsSkeletonWholeAndUpright) {
  const std::string tr = "trajectory=[" + test::source_path("configs/trajectories/walk/s_curve.csv") + "]";
  auto text_only = builtin({tr, "guidance.pace.enabled=false", "guidance.adapter.enabled=false"});
  auto guided = builtin({tr});
  auto floating = builtin({tr, "guidance.pace.floor_weight=0", "guidance.pace.bone_weight=0"});
  auto weak_skeleton = builtin({tr, "guidance.pace.bone_weight=0.5"});  // a weaker skeleton term
  // The floor term a quarter of the way down at every step, carried into x_t.
  auto crouched = builtin({tr, "guidance.pace.floor_weight=0.25", "guidance.pace.floor_max_step=100000"});
  const auto mt = generate(text_only).metrics, mg = generate(guided).metrics, mf = generate(floating).metrics,
             mw = generate(weak_skeleton).metrics, mc = generate(crouched).metrics;
  auto line = [&](const char* what, const io::Json& m) {
    std::printf("[guidance] s-curve %-24s err %.3f m skate %.3f feet down %.2f bones %.2f cm pelvis %.2f m\n", what,
                num(m, "avg_err_m"), num(m, "leader_foot_skating_ratio"), num(m, "leader_foot_contact_ratio"),
                100 * num(m, "leader_bone_length_std_m"), num(m, "leader_pelvis_height_m"));
  };
  line("text only", mt);
  line("guided (defaults)", mg);
  line("no floor/skeleton term", mf);
  line("skeleton term 0.5", mw);
  line("floor at every step", mc);
  EXPECT_GT(num(mt, "avg_err_m"), 0.5);                          // the model alone does not walk this path
  EXPECT_LE(num(mg, "avg_err_m"), 0.10);                         // guided, it does ...
  EXPECT_LE(num(mg, "leader_bone_length_std_m"), 0.01);          // ... with its skeleton whole (0.41 cm measured)
  EXPECT_GE(num(mg, "leader_foot_contact_ratio"), 0.95);         // ... its feet on the floor (0.99)
  EXPECT_GE(num(mg, "leader_pelvis_height_m"), 0.85 * num(mt, "leader_pelvis_height_m"));  // ... upright (0.79 vs 0.86)
  // Without the floor and skeleton terms the leader floats (fewer contacts: the skating ratio sees
  // less) and stretches.
  EXPECT_LE(num(mf, "leader_foot_contact_ratio"), num(mg, "leader_foot_contact_ratio") - 0.2);
  EXPECT_GE(num(mf, "leader_bone_length_std_m"), 1.6 * num(mg, "leader_bone_length_std_m"));
  // The floor term at every step sinks the leader into a crouch (pelvis 0.62 m above its feet) with
  // fewer frames on the floor; at the last step only, the posture is the network's (docs/guidance.md
  // "The floor term and the crouch").
  EXPECT_LE(num(mc, "leader_pelvis_height_m"), num(mg, "leader_pelvis_height_m") - 0.1);
  EXPECT_LE(num(mc, "leader_foot_contact_ratio"), num(mg, "leader_foot_contact_ratio") - 0.1);
  // The skeleton term at 0.5 (the earlier default) leaves the leader's bones about 1 cm (1.03); at 0.8
  // they are under half that, on the path as closely (docs/notes/guidance-studies.md "A stronger skeleton term").
  EXPECT_LE(num(mg, "leader_bone_length_std_m"), 0.5 * num(mw, "leader_bone_length_std_m"));
  EXPECT_LE(num(mg, "avg_err_m"), num(mw, "avg_err_m") + 0.02);
}

// The turn term (guidance.pace.turn_weight, off by default): on the figure eight,
// whose turns this model's own walk does not follow, the leader turned to face along the path slides
// a little less than the one only carried there, and its root shakes: the cost that took it out of
// the defaults (docs/notes/guidance-studies.md "The turn term shakes the root").
TEST(BuiltinGuidance, TheTurnTermCutsTheSlideOnTheFigureEightAndShakesTheRoot) {
  const std::string tr = "trajectory=[" + test::source_path("configs/trajectories/walk/figure_eight.csv") + "]";
  auto cfg_turned = builtin({tr, "guidance.pace.turn_weight=1"}), cfg_carried = builtin({tr});
  const auto turned = generate(cfg_turned).metrics;
  const auto carried = generate(cfg_carried).metrics;
  std::printf("[guidance] figure eight: skate %.3f turned vs %.3f carried, err %.3f vs %.3f m, root jitter %.1f vs %.1f cm\n",
              num(turned, "leader_foot_skating_ratio"), num(carried, "leader_foot_skating_ratio"),
              num(turned, "avg_err_m"), num(carried, "avg_err_m"), 100 * num(turned, "leader_root_jitter_m"),
              100 * num(carried, "leader_root_jitter_m"));
  EXPECT_LE(num(turned, "leader_foot_skating_ratio"), num(carried, "leader_foot_skating_ratio") - 0.03);
  EXPECT_LE(num(turned, "avg_err_m"), 0.12);
  EXPECT_LE(num(carried, "avg_err_m"), 0.12);
  EXPECT_LE(num(turned, "leader_bone_length_std_m"), 0.015);
  EXPECT_GE(num(turned, "leader_root_jitter_m"), 1.5 * num(carried, "leader_root_jitter_m"));
}

// configs/generate/builtin.yaml leaves the last step to the network, steered onto the path
// (docs/notes/guidance-studies.md "Steering the leader's walk"):
// on a walking-speed path with a quarter turn its network walks there with its own steps: the path
// within 10 cm, its feet off the floor between steps, its skating within 1.5 x its
// text-only walk + 0.05, its bones whole. The x0 edit at every step (the paper preset, same caption)
// meets the path closer and slides; the last two steps left to the network unsteered keep the feet
// and drift off the path.
TEST(BuiltinGuidance, TheSteeredLeaderWalksThePathWithItsOwnSteps) {
  const std::string tr = "trajectory=[" + test::source_path("configs/trajectories/walk/gentle/corner.csv") + "]";
  const std::string caption = "text=" + builtin_steered({}).text;
  auto text_only = builtin_steered({tr, "guidance.pace.enabled=false", "guidance.adapter.enabled=false"});
  auto steered = builtin_steered({tr});
  auto edited = builtin({tr, caption});
  // The last two steps the network's with nothing steering them: the same feet, off the path.
  auto unsteered = builtin_steered({tr, "guidance.pace.window=[0.7,0.03]", "guidance.pace.steer_iters=0"});
  const auto mt = generate(text_only).metrics, ms = generate(steered).metrics, me = generate(edited).metrics,
             mu = generate(unsteered).metrics;
  auto line = [&](const char* what, const io::Json& m) {
    std::printf("[guidance] corner %-22s err %.3f m skate %.3f feet down %.2f bones %.2f cm\n", what,
                num(m, "avg_err_m"), num(m, "leader_foot_skating_ratio"), num(m, "leader_foot_contact_ratio"),
                100 * num(m, "leader_bone_length_std_m"));
  };
  line("text only", mt);
  line("steered (builtin.yaml)", ms);
  line("x0 edit at every step", me);
  line("last 2 steps unsteered", mu);
  EXPECT_GT(num(mt, "avg_err_m"), 0.5);
  EXPECT_LE(num(ms, "avg_err_m"), 0.10);
  EXPECT_LE(num(ms, "leader_foot_skating_ratio"), 1.5 * num(mt, "leader_foot_skating_ratio") + 0.05);
  EXPECT_LE(num(ms, "leader_bone_length_std_m"), 0.01);
  EXPECT_GE(num(ms, "leader_foot_contact_ratio"), 0.85);              // on the floor, not floating (0.91)
  EXPECT_LE(num(me, "avg_err_m"), num(ms, "avg_err_m"));              // the edit meets the path closer ...
  EXPECT_GE(num(me, "leader_foot_skating_ratio"), num(ms, "leader_foot_skating_ratio") + 0.3);  // ... and slides
  EXPECT_GE(num(mu, "avg_err_m"), num(ms, "avg_err_m") + 0.05);       // the steered last step holds the path
  EXPECT_LE(num(mu, "leader_foot_skating_ratio"), num(ms, "leader_foot_skating_ratio") + 0.1);
}

TEST(BuiltinGuidance, TheAdapterCutsTheCollisionsOfTheZigzag) {
  // Leader 1 on the zigzag: this model's follower crosses the leader's path there (seeds 0 and 2).
  const std::string tr = "trajectory=[" + test::source_path("configs/trajectories/walk/zigzag.csv") + "]";
  double pen_on = 0, pen_off = 0, err_on = 0, err_off = 0;
  for (int seed : {0, 2}) {
    const std::string sd = "seed=" + std::to_string(seed);
    auto cfg_on = builtin({tr, sd}), cfg_off = builtin({tr, sd, "guidance.adapter.enabled=false"});
    const auto on = generate(cfg_on).metrics, off = generate(cfg_off).metrics;
    pen_on += num(on, "penetration_frames");
    pen_off += num(off, "penetration_frames");
    err_on += num(on, "avg_err_m") / 2;
    err_off += num(off, "avg_err_m") / 2;
  }
  std::printf("[guidance] zigzag: penetration frames %g -> %g with the adapter; leader err %.3f -> %.3f m\n", pen_off,
              pen_on, err_off, err_on);
  ASSERT_GT(pen_off, 10);  // the pair collides without the adapter
  EXPECT_LE(pen_on, 0.5 * pen_off);
  EXPECT_LE(err_on, err_off + 0.02);  // the leader's error unchanged
}

}  // namespace
}  // namespace lf::experiment
