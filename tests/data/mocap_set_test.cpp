// tests/data/mocap_set_test.cpp — building two-person training pairs and the InterHuman-layout
// training set (lf/data/pairing.h, prompts.h, mocap_set.h) on real clips: formations, the
// clearance check, captions, splits that keep source clips apart, the folder read back by
// InterHumanDataset, and no output left behind by a failed build.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "lf/core/error.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/data/cleanup.h"
#include "lf/data/interhuman.h"
#include "lf/data/mocap_set.h"
#include "lf/data/pairing.h"
#include "lf/data/prompts.h"
#include "lf/io/atomic_file.h"
#include "lf/io/bvh.h"
#include "lf/io/json.h"
#include "lf/io/yaml_config.h"
#include "tests/support/testing.h"

namespace fs = std::filesystem;
namespace ld = lf::data;
using lf::test::shared_path;
using lf::test::source_path;

namespace {

const char* kBn2 = "data/single_person/bandai_namco/dataset-2";

torch::Tensor bn_clip(const std::string& stem) {
  ld::BvhSmplConfig cfg;
  lf::io::load_config(source_path("configs/data/bandai_namco_smpl22.yaml"), cfg);
  return ld::bvh_to_smpl22(lf::io::read_bvh(shared_path(std::string(kBn2) + "/" + stem + ".bvh.gz")), cfg);
}

TEST(Pairing, FormationsPlaceThePartnerWhereTheySay) {
  const auto a = ld::canonical_start(bn_clip("dataset-2_walk_normal_001"));
  const auto b = bn_clip("dataset-2_walk_youthful_001");
  EXPECT_LT(a[0][0].slice(0, 0, 1).abs().item<double>() + a[0][0][2].abs().item<double>(), 1e-9);
  EXPECT_NEAR(a.select(-1, 1).min().item<double>(), 0.0, 1e-12);
  auto f0 = ld::facing_xz(a[0]);
  EXPECT_NEAR(f0[2].item<double>(), 1.0, 1e-9);  // faces +Z
  lf::motion::CapsuleSet caps(lf::motion::CapsuleConfig{}, torch::kCPU, torch::kFloat64);
  ld::PairingOptions o;
  o.distance = 1.1;
  o.align_travel = true;
  o.side = -1;
  auto side = ld::make_pair(a, b, o, caps);
  ASSERT_TRUE(side.has_value());
  const int64_t T = side->person1.size(0);
  EXPECT_EQ(T, std::min(a.size(0), b.size(0)));
  auto r1 = side->person1.select(1, 0), r2 = side->person2.select(1, 0);  // (T, 3) roots
  const double heading = ld::travel_heading(side->person1, 0.5);
  // Frame 0: person 2 is 1.1 m to person 1's right (−left) across its direction of travel.
  auto d0 = r2[0] - r1[0];
  const double lateral = d0[0].item<double>() * std::cos(heading) - d0[2].item<double>() * std::sin(heading);
  EXPECT_NEAR(lateral, -1.1, 1e-9);
  // Side by side all the way: the two walk the same way, 0.5..2.5 m apart.
  EXPECT_NEAR(ld::travel_heading(side->person2, 0.5), heading, 0.05);
  auto dist = (r2 - r1).index_select(1, torch::tensor({0, 2})).norm(2, -1);
  EXPECT_GT(dist.min().item<double>(), 0.5);
  EXPECT_LT(dist.max().item<double>(), 2.5);
  EXPECT_GE(side->min_gap_m, o.clearance_m);
  // Facing: person 2 ahead, turned to person 1.
  o.formation = ld::Formation::kFacing;
  o.align_travel = false;
  o.distance = 2.0;
  auto bow = ld::canonical_start(bn_clip("dataset-2_walk_normal_002").slice(0, 0, 2));
  auto face = ld::make_pair(bow, bow, o, caps);
  ASSERT_TRUE(face.has_value());
  auto fa = ld::facing_xz(face->person1[0]), fb = ld::facing_xz(face->person2[0]);
  EXPECT_NEAR((fa * fb).sum().item<double>(), -1.0, 1e-9);
  EXPECT_NEAR(face->person2[0][0][2].item<double>(), 2.0, 1e-9);
  // Following: behind. An impossible clearance drops the pair; a first collision moves it out.
  o.formation = ld::Formation::kFollowing;
  o.distance = 0.05;
  o.distance_step_m = 0.3;
  auto follow = ld::make_pair(bow, bow, o, caps);
  ASSERT_TRUE(follow.has_value());
  EXPECT_GT(follow->tries, 1);
  EXPECT_NEAR(follow->distance, 0.05 + 0.3 * static_cast<double>(follow->tries - 1), 1e-12);
  EXPECT_LT(follow->person2[0][0][2].item<double>(), -0.3);
  o.clearance_m = 50;
  EXPECT_FALSE(ld::make_pair(bow, bow, o, caps).has_value());
}

TEST(Prompts, CaptionsDescribeContentsStylesAndFormation) {
  auto c = ld::pair_captions("walk-turn-left", "happy", "walk-turn-left", "sad", ld::Formation::kSideBySide);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], "two people walk and turn left side by side.");
  EXPECT_NE(c[1].find("walks and turns left happily while another person walks and turns left sadly"), std::string::npos);
  c = ld::pair_captions("walk", "normal", "walk", "old", ld::Formation::kFollowing);
  EXPECT_EQ(c[1], "two people walk forward together, one leading the other.");
  c = ld::pair_captions("punch", "angry", "respond", "normal", ld::Formation::kFacing);
  EXPECT_NE(c[1].find("punches angrily at the other person, who responds with a gesture"), std::string::npos);
  EXPECT_TRUE(ld::is_locomotion("walk-back"));
  EXPECT_FALSE(ld::is_locomotion("bow"));
  EXPECT_EQ(ld::strip_dataset_prefix("dataset-2_walk-turn-left"), "walk-turn-left");
  EXPECT_THROW(ld::pair_captions("juggle", "normal", "walk", "normal", ld::Formation::kFacing), lf::Error);
  EXPECT_THROW(ld::pair_captions("walk", "sleepy", "walk", "normal", ld::Formation::kFacing), lf::Error);
  EXPECT_EQ(ld::sbu_captions(6)[0], "two people hug each other.");
  EXPECT_TRUE(ld::sbu_has_contact(6));
  EXPECT_FALSE(ld::sbu_has_contact(1));
  EXPECT_THROW(ld::sbu_captions(9), lf::Error);
}

/// A small source folder: a few real Bandai-Namco clips with their label files.
std::string small_bn_folder(const lf::test::TempDir& d) {
  const auto src = fs::path(shared_path(kBn2));
  const auto dst = fs::path(d.path()) / "bn";
  fs::create_directories(dst);
  for (const char* f : {"content_label.txt", "style_label.txt"}) fs::copy_file(src / f, dst / f);
  for (const char* stem : {"walk_normal_001", "walk_normal_002", "walk_active_001", "walk_elderly_001",
                           "walk_youthful_001", "run_normal_001", "run_active_001", "run_elderly_001",
                           "run_youthful_001", "walk-turn-left_normal_001"})
    for (const char* ext : {".bvh.gz", ".json"}) {
      const std::string name = std::string("dataset-2_") + stem + ext;
      fs::copy_file(src / name, dst / name);
    }
  return dst.string();
}

ld::MocapSetConfig small_config(const lf::test::TempDir& d) {
  ld::MocapSetConfig cfg;
  cfg.bandai_namco.folders = {small_bn_folder(d)};
  cfg.bandai_namco.joint_map = source_path("configs/data/bandai_namco_smpl22.yaml");
  cfg.bandai_namco.partners = 2;
  cfg.sbu.archive = shared_path("data/two_person/sbu_kinect_interaction/sbu_skeleton_pos.tar.gz");
  cfg.sbu.joint_map = source_path("configs/data/sbu_smpl22.yaml");
  cfg.split.test_fraction = 0.25;
  cfg.split.val_fraction = 0.0;
  cfg.reference_skeleton = shared_path("data/skeleton/t2m_tgt_offsets_000021.json");
  return cfg;
}

TEST(MocapSet, BuildsAnInterHumanFolderWithDisjointSplits) {
  lf::test::TempDir d;
  auto cfg = small_config(d);
  const auto out = d.file("set");
  auto rep = ld::build_mocap_set(cfg, out);
  EXPECT_EQ(rep.items, rep.train + rep.val + rep.test);
  EXPECT_EQ(rep.items, 10 * 2 - rep.rejected_pairs + 282);
  for (const char* f : {"train.txt", "val.txt", "test.txt", "manifest.json", "README.md"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const auto man = lf::io::parse_json(lf::io::read_file(out + "/manifest.json"), "manifest");
  std::map<std::string, std::set<std::string>> clips_by_split;
  std::set<std::string> sbu_sessions_train, sbu_sessions_test;
  for (const auto& it : man.at("items").as_array()) {
    const auto split = it.at("split").as_string();
    const auto source = it.at("source").as_string();
    EXPECT_EQ(it.at("captions").as_array().size(), 3u);
    if (source == "bandai_namco") {
      EXPECT_EQ(it.at("penetration_frames").as_int(), 0) << it.at("id").as_string();  // built pairs keep apart
      for (const auto& c : it.at("clips").as_array()) clips_by_split[split].insert(c.as_string());
    } else {
      const auto sess = it.at("clips")[0].as_string().substr(0, 6);
      (split == "train" ? sbu_sessions_train : sbu_sessions_test).insert(sess);
    }
  }
  for (const auto& c : clips_by_split["test"]) EXPECT_EQ(clips_by_split["train"].count(c), 0u) << c;  // held out
  for (const auto& s : sbu_sessions_test) EXPECT_EQ(sbu_sessions_train.count(s), 0u) << s;
  EXPECT_FALSE(clips_by_split["test"].empty());
  EXPECT_FALSE(sbu_sessions_test.empty());
  EXPECT_GT(man.at("mapping_error").at("sbu").at("mean_abs_bone_diff_cm").as_number(), 0.1);
  // lf's InterHuman reader takes the folder as it is.
  ld::InterHumanConfig ih;
  ih.data_root = out;
  ih.split = "test";
  ih.mirror = false;
  ih.max_length = 120;
  ld::InterHumanDataset ds(ih);
  EXPECT_EQ(ds.size(), rep.test);
  auto gen = ds.make_generator();
  auto item = ds.get(0, gen);
  EXPECT_GT(item.length, 10);
  EXPECT_TRUE(torch::isfinite(item.motion1).all().item<bool>());
  // The same config builds the same files; an existing folder is refused.
  auto rep2 = ld::build_mocap_set(cfg, d.file("set2"));
  EXPECT_EQ(lf::io::read_file(out + "/train.txt"), lf::io::read_file(d.file("set2") + "/train.txt"));
  const auto id = lf::io::read_file(out + "/test.txt").substr(0, lf::io::read_file(out + "/test.txt").find('\n'));
  EXPECT_EQ(lf::io::read_file(out + "/motions_processed/person2/" + id + ".npy"),
            lf::io::read_file(d.file("set2") + "/motions_processed/person2/" + id + ".npy"));
  EXPECT_THROW(ld::build_mocap_set(cfg, out), lf::Error);
}

TEST(MocapSet, AFailedBuildLeavesNoFolder) {
  lf::test::TempDir d;
  auto cfg = small_config(d);
  cfg.sbu.joint_map = d.file("missing.yaml");
  EXPECT_THROW(ld::build_mocap_set(cfg, d.file("set")), lf::Error);
  for (const auto& e : fs::directory_iterator(d.path())) EXPECT_EQ(e.path().filename().string().find("set"), std::string::npos)
      << e.path();
  ld::MocapSetConfig empty;
  try {
    ld::build_mocap_set(empty, d.file("x"));
    FAIL();
  } catch (const lf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no source given"), std::string::npos) << e.what();
  }
}

}  // namespace
