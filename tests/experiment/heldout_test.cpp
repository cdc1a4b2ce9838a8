// tests/experiment/heldout_test.cpp — lf heldout on a small real set (SBU's held-out sessions,
// built here): the ground-truth numbers are the metric code's own on the dataset items, every item
// gets its samples, contact items are summarised apart, and the Markdown table carries the rows.
#include <gtest/gtest.h>

#include "lf/data/interhuman.h"
#include "lf/data/mocap_set.h"
#include "lf/experiment/heldout.h"
#include "lf/motion/features.h"
#include "tests/support/testing.h"

namespace lf::experiment {
namespace {

TEST(Heldout, ComparesSamplesWithTheHeldOutClipsByTheSameMetrics) {
  test::TempDir d;
  data::MocapSetConfig m;
  m.sbu.archive = test::shared_path("data/two_person/sbu_kinect_interaction/sbu_skeleton_pos.tar.gz");
  m.sbu.joint_map = test::source_path("configs/data/sbu_smpl22.yaml");
  const auto root = d.file("set");
  data::build_mocap_set(m, root);
  HeldoutConfig cfg;
  cfg.base = test::source_path("configs/generate/builtin.yaml");
  cfg.set = {"assets.checkpoint=" + test::source_path("models/lf-mocap.pt"), "diffusion.strategy=ddim10"};
  cfg.data_root = root;
  cfg.max_items = 3;
  cfg.samples = 2;
  cfg.max_frames = 40;
  auto r = run_heldout(cfg);
  const auto& items = r.report.at("items").as_array();
  ASSERT_EQ(items.size(), 3u);
  // Ground truth: the metric code on the dataset's own first 40 frames.
  data::InterHumanConfig ih;
  ih.data_root = root;
  ih.split = "test";
  ih.mirror = false;
  ih.swap_before = ih.swap_after = false;
  ih.min_length = 2;
  ih.max_length = 100000;
  data::InterHumanDataset ds(ih);
  auto gen = ds.make_generator();
  const motion::CapsuleConfig caps;
  for (size_t i = 0; i < items.size(); ++i) {
    auto it = ds.get(static_cast<int64_t>(i), gen);
    const int64_t T = std::min<int64_t>(it.length, 40);
    auto j = torch::stack({motion::positions(it.motion1.slice(0, 0, T)), motion::positions(it.motion2.slice(0, 0, T))});
    const auto q = motion_quality(j, caps);
    EXPECT_EQ(items[i].at("id").as_string(), ds.entry(static_cast<int64_t>(i)).id);
    EXPECT_DOUBLE_EQ(items[i].at("gt").at("foot_skating_ratio").as_number(), q.foot_skating_ratio);
    EXPECT_DOUBLE_EQ(items[i].at("gt").at("penetration_ratio").as_number(), q.penetration_ratio);
    EXPECT_EQ(items[i].at("gt").at("frames").as_int(), T);
    ASSERT_EQ(items[i].at("generated").as_array().size(), 2u);
    EXPECT_EQ(items[i].at("generated")[0].at("frames").as_int(), T);
    EXPECT_LT(q.bone_length_std_m, 1e-6);  // the cleaned SBU skeletons have constant bones
  }
  const auto& all = r.report.at("summary").at("all");
  EXPECT_EQ(all.at("gt").at("samples").as_int(), 3);
  EXPECT_EQ(all.at("generated").at("samples").as_int(), 6);
  int64_t split_sum = 0;
  for (const char* g : {"contact", "no_contact"})
    if (r.report.at("summary").contains(g)) split_sum += r.report.at("summary").at(g).at("gt").at("samples").as_int();
  EXPECT_EQ(split_sum, 3);
  EXPECT_NE(r.table_md.find("| all (3) | ground truth |"), std::string::npos) << r.table_md;
  // A person standing 0.3 m above the floor is floating in every frame.
  auto lifted = torch::zeros({2, 5, 22, 3}, torch::kFloat64);
  lifted.select(-1, 1).fill_(0.3);
  lifted[1].select(-1, 0).fill_(3.0);
  const auto ql = motion_quality(lifted, caps);
  EXPECT_DOUBLE_EQ(ql.floating_ratio, 1.0);
  EXPECT_NEAR(ql.floor_height_m, 0.3, 1e-12);
  EXPECT_EQ(ql.penetration_ratio, 0.0);
  EXPECT_EQ(ql.root_speed_mps, 0.0);
  // Root speed: person 1 covers 1.5 m in x over 1 s (31 frames at 30 fps); person 2 only bobs up and
  // down, which is not horizontal travel: the mean of the two is 0.75 m/s.
  auto moving = torch::zeros({2, 31, 22, 3}, torch::kFloat64);
  moving[0].select(-1, 0) += torch::linspace(0, 1.5, 31, torch::kFloat64).unsqueeze(1);
  moving[1].select(-1, 0).fill_(3.0);
  moving[1].select(-1, 1) += 0.05 * torch::sin(torch::arange(31, torch::kFloat64)).unsqueeze(1);
  EXPECT_NEAR(motion_quality(moving, caps).root_speed_mps, 0.75, 1e-9);
  EXPECT_NE(r.table_md.find("root speed (m/s)"), std::string::npos) << r.table_md;
  EXPECT_GE(all.at("gt").at("root_speed_mps").as_number(), 0.0);
}

}  // namespace
}  // namespace lf::experiment
