// tests/data/mocap_sources_test.cpp — the pieces that turn other skeletons into SMPL-22 training
// motion: joint-map expressions, cleaning (smoothing, constant bones, floor levelling), the SBU
// Kinect reader and mapping on the real archive, and the Bandai-Namco map on a real clip.
#include <gtest/gtest.h>

#include <cmath>

#include "lf/core/error.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/data/cleanup.h"
#include "lf/data/joint_map.h"
#include "lf/data/sbu.h"
#include "lf/io/bvh.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/skeleton.h"
#include "lf/motion/temporal.h"
#include "tests/support/testing.h"

namespace {

namespace ld = lf::data;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const lf::Error& e) {
    return e.what();
  }
  return "";
}

TEST(JointMap, ExpressionsWeightsAndErrors) {
  auto t = ld::parse_joint_expr("Hips", "e");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].weight, 1.0);
  t = ld::parse_joint_expr(" Spine + Chest ", "e");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].name, "Chest");
  EXPECT_DOUBLE_EQ(t[0].weight, 0.5);
  t = ld::parse_joint_expr("a*0.25+b*0.25+c*0.5", "e");
  EXPECT_DOUBLE_EQ(t[2].weight, 0.5);
  EXPECT_NE(error_of([] { ld::parse_joint_expr("a*0.3+b", "joints[3] (Spine1)"); }).find("joints[3] (Spine1)"),
            std::string::npos);
  EXPECT_NE(error_of([] { ld::parse_joint_expr("a*0.5+b*0.6", "e"); }).find("sum to 1.1"), std::string::npos);
  EXPECT_NE(error_of([] { ld::parse_joint_expr("a+", "e"); }).find("empty term"), std::string::npos);
  EXPECT_NE(error_of([] { ld::parse_joint_expr("a*x", "e"); }).find("positive numbers"), std::string::npos);
  EXPECT_NE(error_of([] { ld::parse_joint_expr("a*-1", "e"); }).find("positive numbers"), std::string::npos);

  std::vector<std::string> entries(22, "p");
  entries[6] = "p*0.25+q*0.75";
  auto W = ld::joint_map_matrix(entries, {"p", "q"}, "src");
  EXPECT_EQ(W.sizes(), (std::vector<int64_t>{22, 2}));
  auto j = torch::tensor({0.0, 0.0, 0.0, 4.0, 8.0, 0.0}, torch::kFloat64).view({2, 3});  // (S=2, 3)
  auto mapped = ld::apply_joint_map(W, j);                                                // (22, 3)
  EXPECT_NEAR(mapped[6][0].item<double>(), 3.0, 1e-12);
  EXPECT_NEAR(mapped[6][1].item<double>(), 6.0, 1e-12);
  EXPECT_EQ(mapped[0][0].item<double>(), 0.0);
  entries[9] = "nope";
  auto msg = error_of([&] { ld::joint_map_matrix(entries, {"p", "q"}, "src.bvh"); });
  EXPECT_NE(msg.find("src.bvh: joint map entry 9 (Spine3) 'nope': no joint named 'nope'; the skeleton has: p, q"),
            std::string::npos) << msg;
}

/// A straight standing skeleton (T, 22, 3) whose bones all point along +y or sideways, with
/// per-frame noise on the bone lengths.
torch::Tensor noisy_skeleton(int64_t T) {
  torch::manual_seed(3);
  auto base = torch::zeros({22, 3}, torch::kFloat64);
  for (int j = 1; j < 22; ++j) {
    const int p = lf::motion::kParents[static_cast<size_t>(j)];
    base[j] = base[p] + torch::tensor({0.05 * (j % 3 - 1), 0.1 + 0.01 * j, 0.02}, torch::kFloat64);
  }
  return base.unsqueeze(0).repeat({T, 1, 1}) + 0.01 * torch::randn({T, 22, 3}, torch::kFloat64);
}

TEST(Cleanup, FixedBoneLengthsKeepDirectionsAndSmoothingKeepsRamps) {
  auto j = noisy_skeleton(50);
  auto before = ld::tree_bone_lengths(j);
  EXPECT_GT(before.std(0).mean().item<double>(), 1e-3);
  auto L = ld::median_bone_lengths(j);
  // Left/right pairs are averaged.
  EXPECT_DOUBLE_EQ(L[lf::motion::kLeftHip - 1].item<double>(), L[lf::motion::kRightHip - 1].item<double>());
  auto fixed = ld::fix_bone_lengths(j, L);
  auto after = ld::tree_bone_lengths(fixed);
  EXPECT_LT((after - L.unsqueeze(0)).abs().max().item<double>(), 1e-12);
  EXPECT_LT((fixed.select(1, 0) - j.select(1, 0)).abs().max().item<double>(), 1e-15);  // the root stays
  for (int c : {4, 15, 21}) {  // bone directions are kept
    const int p = lf::motion::kParents[static_cast<size_t>(c)];
    auto d0 = j.select(1, c) - j.select(1, p), d1 = fixed.select(1, c) - fixed.select(1, p);
    auto cosv = (d0 * d1).sum(-1) / (d0.norm(2, -1) * d1.norm(2, -1));
    EXPECT_GT(cosv.min().item<double>(), 1 - 1e-12);
  }
  auto ramp = torch::arange(40, torch::kFloat64).view({40, 1}).repeat({1, 3}) * 0.1;  // (T, 3)
  auto sm = lf::motion::gaussian_filter(ramp, 1.5, 0);
  EXPECT_LT((sm - ramp).slice(0, 6, 34).abs().max().item<double>(), 1e-12);  // linear inside, exact
  auto flat = torch::full({10, 2}, 3.0, torch::kFloat64);
  EXPECT_LT((lf::motion::gaussian_filter(flat, 2.0, 0) - 3.0).abs().max().item<double>(), 1e-12);
  EXPECT_TRUE(torch::equal(lf::motion::gaussian_filter(ramp, 0, 0), ramp));
  // frame_rate: x[t+1] - x[t], the last frame keeping the rate before it; one frame has none.
  auto sq = (torch::arange(5, torch::kFloat64).pow(2)).view({1, 5, 1});            // 0 1 4 9 16
  auto r = lf::motion::frame_rate(sq, 1);
  EXPECT_TRUE(torch::equal(r.flatten(), torch::tensor({1.0, 3.0, 5.0, 7.0, 7.0}, torch::kFloat64)));
  EXPECT_EQ(r.sizes(), sq.sizes());
  EXPECT_TRUE(torch::equal(lf::motion::frame_rate(sq.squeeze(-1), -1), r.squeeze(-1)));
  EXPECT_TRUE(torch::equal(lf::motion::frame_rate(sq.narrow(1, 2, 1), 1), torch::zeros({1, 1, 1}, torch::kFloat64)));
}

TEST(Cleanup, FloorFitIgnoresLiftedFeetAndLevellingFlattensIt) {
  torch::manual_seed(1);
  const double a = 0.05, b = -0.15, c = -1.1;
  auto xz = torch::rand({300, 2}, torch::kFloat64) * 2 - 1;
  auto y = a * xz.select(1, 0) + b * xz.select(1, 1) + c + 0.005 * torch::randn({300}, torch::kFloat64);
  auto pts = torch::stack({xz.select(1, 0), y, xz.select(1, 1)}, 1);
  pts.slice(0, 0, 30).select(1, 1).add_(0.4);  // 10 % lifted feet
  auto plane = ld::fit_floor_plane(pts);
  EXPECT_NEAR(plane.a, a, 0.01);
  EXPECT_NEAR(plane.b, b, 0.01);
  EXPECT_NEAR(plane.c, c, 0.01);
  EXPECT_LT(plane.points, 300 - 25);
  auto lev = ld::level_floor(pts.slice(0, 30), plane);
  EXPECT_LT(lev.select(1, 1).abs().max().item<double>(), 0.03);
  // Distances are kept (a rotation and a shift).
  EXPECT_NEAR((lev[0] - lev[1]).norm().item<double>(), (pts[30] - pts[31]).norm().item<double>(), 1e-12);
  auto up = ld::facing_xz(noisy_skeleton(2));
  EXPECT_NEAR(up.norm(2, -1).max().item<double>(), 1.0, 1e-12);
  EXPECT_EQ(up.select(-1, 1).abs().max().item<double>(), 0.0);
}

TEST(Sbu, ParsesTheDatasetLayoutWithItsDenormalisation) {
  std::string row = "7";
  for (int i = 0; i < 30; ++i) row += ",0.5,0.5,0.78125";  // x = y = 0 mm, z = 1000 mm
  auto clip = ld::parse_sbu_skeleton(row + "\n" + row + "\r\n", "x/s01s02/05/003/skeleton_pos.txt");
  EXPECT_EQ(clip.id, "s01s02/05/003");
  EXPECT_EQ(clip.session, "s01s02");
  EXPECT_EQ(clip.action, 5);
  EXPECT_EQ(clip.take, 3);
  ASSERT_EQ(clip.joints.sizes(), (std::vector<int64_t>{2, 2, 15, 3}));
  EXPECT_NEAR(clip.joints[1][1][14][0].item<double>(), 0.0, 1e-12);
  EXPECT_NEAR(clip.joints[1][1][14][1].item<double>(), 0.0, 1e-12);
  EXPECT_NEAR(clip.joints[1][1][14][2].item<double>(), 1.0, 1e-12);
  auto msg = error_of([&] { ld::parse_sbu_skeleton(row + "\n7,1,2\n", "s01s02/05/003/skeleton_pos.txt"); });
  EXPECT_NE(msg.find("skeleton_pos.txt:2: got 3 values, expected 91"), std::string::npos) << msg;
  msg = error_of([&] { ld::parse_sbu_skeleton(row + "\n", "s01s02/09/003/skeleton_pos.txt"); });
  EXPECT_NE(msg.find("class folder '09'"), std::string::npos) << msg;
  auto bad = row;
  bad.replace(bad.size() - 7, 7, "0.7x125");
  msg = error_of([&] { ld::parse_sbu_skeleton(row + "\n" + bad + "\n", "s01s02/05/003/skeleton_pos.txt"); });
  EXPECT_NE(msg.find(":2: value 91 '0.7x125' is not a number"), std::string::npos) << msg;
}

TEST(Sbu, RealArchiveMapsToUprightLevelPairsWithConstantBones) {
  const auto clips = ld::read_sbu(lf::test::shared_path("data/two_person/sbu_kinect_interaction/sbu_skeleton_pos.tar.gz"));
  ASSERT_EQ(clips.size(), 282u);
  std::map<int64_t, int> per_class;
  for (const auto& c : clips) ++per_class[c.action];
  EXPECT_EQ(per_class.size(), 8u);
  ld::SbuMapConfig cfg;
  lf::io::load_config(lf::test::source_path("configs/data/sbu_smpl22.yaml"), cfg);
  const auto floors = ld::sbu_session_floors(clips, cfg);
  EXPECT_EQ(floors.size(), 21u);
  for (const auto& [s, f] : floors) {
    EXPECT_LT(std::atan(std::hypot(f.a, f.b)) * 180 / 3.14159265, 15.0) << s;  // a camera looking down a little
    EXPECT_LT(f.residual_std_m, 0.06) << s;
  }
  int handshakes = 0;
  double facing_sum = 0;
  for (const auto& c : clips) {
    if (c.action != 5) continue;  // shaking hands: facing each other, upright, feet on the floor
    ld::SbuCleanStats st;
    auto j = ld::sbu_to_smpl22(c, cfg, &floors.at(c.session), &st);  // (2, T, 22, 3)
    EXPECT_NEAR(static_cast<double>(j.size(1)), 2.0 * static_cast<double>(c.joints.size(1)), 2.0) << c.id;  // 15 -> 30 fps
    EXPECT_LT(st.bone_std_after_m, 1e-9) << c.id;
    auto head_up = j.select(2, 15).select(-1, 1) - j.select(2, 0).select(-1, 1);
    EXPECT_GT(head_up.min().item<double>(), 0.3) << c.id;
    auto fwd = ld::facing_xz(j);                                    // (2, T, 3)
    auto d = j[1].select(1, 0) - j[0].select(1, 0);                  // (T, 3) person 1 -> 2
    d.select(-1, 1).zero_();
    d = d / d.norm(2, -1, true);
    // Kinect hips are noisy, so each clip only has to face the partner on average (a mirrored
    // map, left and right exchanged, would face away: < 0); over all handshakes clearly.
    const double f1 = (fwd[0] * d).sum(-1).mean().item<double>(), f2 = (fwd[1] * -d).sum(-1).mean().item<double>();
    EXPECT_GT(f1, 0.0) << c.id;
    EXPECT_GT(f2, 0.0) << c.id;
    facing_sum += f1 + f2;
    auto feet = j.index_select(2, torch::tensor({7, 8, 10, 11})).select(-1, 1);  // (2, T, 4) heights
    auto lowest = std::get<0>(feet.min(-1));                                        // (2, T)
    EXPECT_LT((lowest - lowest.median()).abs().max().item<double>(), 0.15) << c.id;  // a level floor
    ++handshakes;
  }
  EXPECT_GE(handshakes, 15);
  EXPECT_GT(facing_sum / (2.0 * handshakes), 0.7);  // measured 0.80
}

TEST(BandaiNamco, JointMapGivesAStandingSmplSkeletonAt30Fps) {
  ld::BvhSmplConfig cfg;
  lf::io::load_config(lf::test::source_path("configs/data/bandai_namco_smpl22.yaml"), cfg);
  auto bvh = lf::io::read_bvh(lf::test::shared_path(
      "data/single_person/bandai_namco/dataset-2/dataset-2_walk_normal_001.bvh.gz"));
  auto j = ld::bvh_to_smpl22(bvh, cfg);  // (T, 22, 3)
  EXPECT_EQ(j.size(0), bvh.frames);      // already 30 fps
  auto h = j.select(-1, 1);
  EXPECT_GT((h.select(1, 15) - h.select(1, 0)).min().item<double>(), 0.35);  // head above pelvis
  EXPECT_GT((h.select(1, 0) - h.select(1, 10)).min().item<double>(), 0.6);   // pelvis above toes
  EXPECT_LT(ld::tree_bone_lengths(j).std(0).max().item<double>(), 1e-6);     // a rigid BVH skeleton
  auto travel = (j[-1][0] - j[0][0]);
  EXPECT_GT(std::hypot(travel[0].item<double>(), travel[2].item<double>()), 3.0);  // it walks
  // The character faces where it walks (the map's left/right are right).
  auto f = ld::facing_xz(j).mean(0);
  EXPECT_GT((f[0] * travel[0] + f[2] * travel[2]).item<double>() / travel.norm().item<double>(), 0.8);
}

}  // namespace
