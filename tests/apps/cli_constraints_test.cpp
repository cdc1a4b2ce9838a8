// End-to-end tests of lf generate beyond the paper on the golden tiny model (docs/guidance.md):
// a stretched path is said, a plan and a zone are met only with the constraint term, and a
// leader's followers share one leader and are written, exported and rendered as one group.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lf/io/bvh.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "tests/apps/cli_support.h"

namespace fs = std::filesystem;
using lf::test::source_path;
using namespace lf::test::cli;

namespace {

TEST(Cli, APathStretchedToTheLengthIsNotedOnScreenAndInTheReport) {
  lf::test::TempDir tmp;
  const std::string out = tmp.file("s");
  RunResult r = run("generate --config " + source_path("configs/generate/tiny.yaml") + " --checkpoint " + converted_tiny() +
                    " --set length=120 --set diffusion.strategy=ddim5 --trajectory " +
                    source_path("configs/trajectories/walk/s_curve.csv") + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string note = "s_curve.csv: 150 rows stretched to 120 frames, so the path's speeds are scaled by 1.25";
  EXPECT_NE(r.out.find("note: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(note), std::string::npos) << r.out;
  EXPECT_NE(lf::io::read_json(out + "/report.json").at("notes")[0].as_string().find(note), std::string::npos);
}

TEST(Cli, APlanAndAZoneAreMetOnTheTinyModelAndNotWithoutTheTerm) {
  lf::test::TempDir tmp;
  const std::string plan = tmp.file("plan.json");
  std::ofstream(plan) << R"({"steps": [[20, 21, 5, 25, 1, 0.05], [15, 15, 30, 50, 0, 1.5]]})";
  const std::string args = "--plan " + plan + " --zones 'circle 0 0 0.6'";
  RunResult on = run(tiny_generate(args, tmp.file("on")));
  ASSERT_EQ(on.code, 0) << on.out;
  RunResult off = run(tiny_generate(args + " --set guidance.constraints.enabled=false", tmp.file("off")));
  ASSERT_EQ(off.code, 0) << off.out;
  const auto m_on = lf::io::read_json(tmp.file("on/report.json")).at("metrics");
  const auto m_off = lf::io::read_json(tmp.file("off/report.json")).at("metrics");
  const double err_on = m_on.at("constraints").at("plan").at("error_m").as_number();
  const double err_off = m_off.at("constraints").at("plan").at("error_m").as_number();
  EXPECT_LT(err_on, 0.5 * err_off) << err_on << " vs " << err_off;
  auto inside = [](const lf::io::Json& m) {
    const auto& f = m.at("constraints").at("zones").at("frames_inside");
    return f[0].as_number() + f[1].as_number();
  };
  EXPECT_GE(inside(m_off), 8);  // person 1 starts at the zone's centre
  EXPECT_LE(inside(m_on), 0.25 * inside(m_off));
  EXPECT_EQ(m_on.at("constraints").at("plan").at("rows").as_array().size(), 2u);
  EXPECT_EQ(m_on.at("guidance").at("constraints").at("runs").as_int(), 50);  // every step of DDIM-50
  EXPECT_FALSE(m_off.contains("guidance"));  // the term off and no path: no guidance chain at all
  // A plan index beyond the file: one line naming the file, exit 2, nothing written.
  RunResult bad = run(tiny_generate("--plan " + plan + " --plan-index 5", tmp.file("bad")));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find(plan + ": plan index 5 is outside the file's 1 plan(s)"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(tmp.file("bad")));
  RunResult zone = run(tiny_generate("--zones 'circle 0 0'", tmp.file("bad")));
  EXPECT_EQ(zone.code, 2);
  EXPECT_NE(zone.out.find("zones[0]: \"circle 0 0\": expected \"circle X Z R\""), std::string::npos) << zone.out;
}

// A zone written into the trajectory file ("# zone: ...") is the same constraint as --zones: the
// same motion bit for bit, and fewer of the follower's frames inside than without the term.
TEST(Cli, AZoneInTheTrajectoryFileActsLikeTheZonesFlag) {
  lf::test::TempDir tmp;
  const std::string zone = "circle -4.5 -3 2", plain = tmp.file("plain.csv"), with_zone = tmp.file("with_zone.csv");
  std::ofstream(plain) << "x,z\n0,0\n0.3,0\n";
  std::ofstream(with_zone) << "# zone: " << zone << "\nx,z\n0,0\n0.3,0\n";
  RunResult file = run(tiny_generate("--trajectory " + with_zone, tmp.file("file")));
  ASSERT_EQ(file.code, 0) << file.out;
  RunResult flag = run(tiny_generate("--trajectory " + plain + " --zones '" + zone + "'", tmp.file("flag")));
  ASSERT_EQ(flag.code, 0) << flag.out;
  RunResult off = run(tiny_generate("--trajectory " + with_zone + " --set guidance.constraints.enabled=false",
                                    tmp.file("off")));
  ASSERT_EQ(off.code, 0) << off.out;
  EXPECT_EQ(file_bytes(tmp.file("file/joints.npy")), file_bytes(tmp.file("flag/joints.npy")));
  auto inside = [&](const std::string& dir) {
    const auto report = lf::io::read_json(dir + "/report.json");
    const auto& f = report.at("metrics").at("constraints").at("zones").at("frames_inside");
    return f[0].as_number() + f[1].as_number();
  };
  EXPECT_GE(inside(tmp.file("off")), 20);  // the tiny model's person 2 wanders through it
  EXPECT_LE(inside(tmp.file("file")), 0.6 * inside(tmp.file("off")));
  // report.json says what the zones were, so that lf render draws them.
  const auto shapes = lf::io::read_json(tmp.file("file/report.json")).at("metrics").at("constraints").at("zones").at("shapes");
  ASSERT_EQ(shapes.size(), 1u);
  EXPECT_EQ(shapes[0].as_string(), zone);
#ifdef LF_HAVE_OPENCV
  RunResult r = run("render " + tmp.file("file") + " --no-video --quiet");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(tmp.file("file/contact_sheet.png")));
#endif
}

TEST(Cli, FollowersShareOneLeaderAndTheGroupIsWrittenExportedAndRendered) {
  lf::test::TempDir tmp;
  const std::string circle = " --set length=30 --trajectory " + source_path("configs/trajectories/circle_r1.csv");
  RunResult g = run(tiny_generate("--set followers=3" + circle, tmp.file("g")));
  ASSERT_EQ(g.code, 0) << g.out;
  EXPECT_NE(g.out.find("followers: 3 pairs"), std::string::npos) << g.out;
  auto joints = lf::io::read_npy(tmp.file("g/joints.npy"));
  EXPECT_EQ(joints.sizes(), (std::vector<int64_t>{4, 30, 22, 3}));  // the leader, then 3 followers
  EXPECT_EQ(lf::io::read_npy(tmp.file("g/motion.npy")).sizes(), (std::vector<int64_t>{30, 4, 262}));
  const auto grp = lf::io::read_json(tmp.file("g/report.json")).at("metrics").at("group");
  EXPECT_EQ(grp.at("people").as_int(), 4);
  EXPECT_EQ(grp.at("pairs").as_array().size(), 6u);  // penetration over every pair of the four
  EXPECT_LT(grp.at("leader_spread_m").as_number(), 1e-5);
  // Without the group (three independent samples) the three leaders are three different people.
  ASSERT_EQ(run(tiny_generate("--set num_samples=3" + circle, tmp.file("s"))).code, 0);
  auto l0 = lf::io::read_npy(tmp.file("s/sample_0/joints.npy"))[0];
  auto l1 = lf::io::read_npy(tmp.file("s/sample_1/joints.npy"))[0];
  EXPECT_GT((l0 - l1).abs().max().item<double>(), 0.01);
  RunResult ex = run("export " + tmp.file("g") + " --format bvh --out " + tmp.file("ex"));
  ASSERT_EQ(ex.code, 0) << ex.out;
  EXPECT_EQ(lf::io::read_bvh(tmp.file("ex/person4.bvh")).frames, 30);
  EXPECT_TRUE(fs::exists(tmp.file("ex/group.bvh")));
  // followers need one sample and one leader: one clear line otherwise.
  RunResult bad = run(tiny_generate("--set followers=3 --set num_samples=2", tmp.file("bad")));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("followers: got 3, which needs num_samples 1"), std::string::npos) << bad.out;
#ifdef LF_HAVE_OPENCV
  RunResult r = run("render " + tmp.file("g") + " --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(fs::file_size(tmp.file("g/contact_sheet.png")), 1000u);
#endif
}

}  // namespace
