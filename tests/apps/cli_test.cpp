// End-to-end tests of the lf program: verify-reference on the golden set (and on a corrupted
// copy, which must fail), generate with the golden tiny weights, and the error contract
// (one clear line, exit code 2, no partial output).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>

#include <fmt/format.h>

#include "lf/io/bvh.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "tests/apps/cli_support.h"
#include "tests/support/testing.h"

namespace fs = std::filesystem;
using lf::test::shared_path;
using lf::test::source_path;
using namespace lf::test::cli;

namespace {

TEST(Cli, VerifyReferencePassesEveryGoldenCase) {
  RunResult r = run("verify-reference " + golden());
  std::smatch m;
#ifdef LF_HAVE_UTF8PROC
  EXPECT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("(\\d+) passed, 0 failed"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\\ntokens +max_abs .* PASS  123/123 prompts exact"))) << r.out;
#else
  // Built without utf8proc: only the Unicode prompts of the token case can differ.
  EXPECT_EQ(r.code, 1) << r.out;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("(\\d+) passed, 1 failed"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\\ntokens +max_abs .* FAIL"))) << r.out;
#endif
  EXPECT_GE(std::stoi(m[1]), 18) << r.out;
  for (const char* c : {"text_cond", "denoiser_mask", "denoiser_nomask", "ddim_out", "proc_out_p2"})
    EXPECT_TRUE(std::regex_search(r.out, std::regex(std::string("\\n") + c + " +max_abs .* PASS"))) << c << "\n" << r.out;
}

TEST(Cli, VerifyReferenceFailsOnACorruptedGoldenAndOnAnEmptyDir) {
  lf::test::TempDir tmp;
  fs::path d = fs::path(tmp.path()) / "g";
  fs::create_directories(d);
  for (const char* f : {"config.yaml", "SHA256SUMS", "checkpoint.ckpt", "den_x.npy", "den_t.npy", "den_cond.npy",
                        "den_out_nomask.npy", "schedule_betas.npy"})
    fs::copy_file(fs::path(golden()) / f, d / f);
  auto out = lf::io::read_npy((d / "den_out_nomask.npy").string());
  out[0][3][7] += 0.01;  // one element off by 1e-2 > tolerance 1e-4
  lf::io::write_npy((d / "den_out_nomask.npy").string(), out);
  RunResult r = run("verify-reference " + d.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("denoiser_nomask +max_abs (1\\.0\\d*e-02|9\\.99\\d*e-03) .* FAIL"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\\nschedule_betas +max_abs .* PASS"))) << r.out;
  // The edited file fails its checksum; every listed file that was not copied is a failed case.
  EXPECT_TRUE(std::regex_search(r.out, std::regex("file den_out_nomask.npy .* FAIL  its SHA-256 differs"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("file clip_out.npy .* FAIL  listed in SHA256SUMS but missing"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("file ddim_out.npy .* FAIL  listed in SHA256SUMS but missing"))) << r.out;
  EXPECT_FALSE(std::regex_search(r.out, std::regex("file den_x.npy "))) << r.out;  // intact: no line of its own
  EXPECT_TRUE(std::regex_search(r.out, std::regex("golden_files .* FAIL  6/\\d+ listed files present"))) << r.out;

  fs::path empty = fs::path(tmp.path()) / "empty";
  fs::create_directories(empty);
  fs::copy_file(fs::path(golden()) / "config.yaml", empty / "config.yaml");
  RunResult e = run("verify-reference " + empty.string());
  EXPECT_EQ(e.code, 1) << e.out;
  EXPECT_NE(e.out.find("0 passed, 1 failed"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("no SHA256SUMS"), std::string::npos) << e.out;
}

TEST(Cli, GenerateWritesMotionJointsReportAndResolvedConfig) {
  lf::test::TempDir tmp;
  std::string out = tmp.file("run");
  RunResult r = run("generate --config " + source_path("configs/generate/tiny.yaml") + " --checkpoint " + converted_tiny() +
              " --set length=24 --set diffusion.strategy=ddim5 --seed 7 --quiet --text 'Two people: hug # tightly'" +
              " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  auto motion = lf::io::read_npy(out + "/motion.npy");
  auto joints = lf::io::read_npy(out + "/joints.npy");
  EXPECT_EQ(motion.sizes(), (std::vector<int64_t>{24, 2, 262}));
  EXPECT_EQ(joints.sizes(), (std::vector<int64_t>{2, 24, 22, 3}));
  // joints are the 66 position channels of each person.
  EXPECT_TRUE(torch::equal(joints[1][5].reshape(-1), motion[5][1].slice(0, 0, 66)));
  EXPECT_TRUE(torch::isfinite(motion).all().item<bool>());
  auto rep = lf::io::read_json(out + "/report.json");
  EXPECT_EQ(rep.at("text").as_string(), "Two people: hug # tightly");
  EXPECT_EQ(rep.at("seed").as_int(), 7);
  EXPECT_EQ(rep.at("timings").at("steps").as_int(), 5);
  EXPECT_EQ(rep.at("config").at("diffusion").at("strategy").as_string(), "ddim5");
  EXPECT_TRUE(rep.at("versions").contains("libtorch"));
  // Provenance: the commit the binary was built from (a 40-hex sha, "+dirty" allowed), the device,
  // the threads and the inference mode that ran.
  EXPECT_TRUE(std::regex_match(rep.at("versions").at("git_commit").as_string(),
                               std::regex("[0-9a-f]{40}(\\+dirty)?|unknown")))
      << rep.at("versions").at("git_commit").as_string();
  EXPECT_EQ(rep.at("device").as_string(), "cpu");
  EXPECT_GE(rep.at("threads").as_int(), 1);
  EXPECT_EQ(rep.at("inference").as_string().rfind("exact", 0), 0u) << rep.at("inference").as_string();
  // The resolved config reproduces the run bit for bit.
  std::string out2 = tmp.file("run2");
  RunResult r2 = run("generate --config " + out + "/config.yaml --quiet --out " + out2);
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_TRUE(torch::equal(motion, lf::io::read_npy(out2 + "/motion.npy")));
  // Another seed gives another motion.
  std::string out3 = tmp.file("run3");
  ASSERT_EQ(run("generate --config " + out + "/config.yaml --seed 8 --quiet --out " + out3).code, 0);
  EXPECT_FALSE(torch::equal(motion, lf::io::read_npy(out3 + "/motion.npy")));
}

TEST(Cli, GenerateWithATrajectoryGuidesTheLeaderAndReportsMetrics) {
  lf::test::TempDir tmp;
  const std::string circle = source_path("configs/trajectories/circle_r1.csv");
  ASSERT_EQ(run(tiny_generate("", tmp.file("plain"))).code, 0);
  // Every term off: the sampler's output is bit-identical to text-only, and the metrics measure
  // how far the unguided leader is from the path.
  RunResult off = run(tiny_generate("--trajectory " + circle +
                                    " --set guidance.pace.enabled=false --set guidance.adapter.enabled=false",
                                    tmp.file("off")));
  ASSERT_EQ(off.code, 0) << off.out;
  EXPECT_TRUE(torch::equal(lf::io::read_npy(tmp.file("plain/motion.npy")), lf::io::read_npy(tmp.file("off/motion.npy"))));
  RunResult on = run(tiny_generate("--trajectory " + circle + " --leader 2", tmp.file("on")));
  ASSERT_EQ(on.code, 0) << on.out;
  auto rep_off = lf::io::read_json(tmp.file("off/report.json"));
  auto rep = lf::io::read_json(tmp.file("on/report.json"));
  EXPECT_TRUE(rep.at("guided").as_bool());
  const auto& m = rep.at("metrics");
  const double err_on = m.at("avg_err_m").as_number(), err_off = rep_off.at("metrics").at("avg_err_m").as_number();
  EXPECT_LE(err_on, 0.05);
  EXPECT_LE(err_on * 10, err_off) << err_on << " vs " << err_off;
  EXPECT_EQ(m.at("leaders")[0].at("person").as_int(), 2);
  for (const char* k : {"traj_err_50cm", "traj_err_20cm", "loc_err_50cm", "loc_err_20cm", "penetration_frames",
                        "max_penetration_m", "foot_skating_ratio", "bone_length_std_m"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m.at("bone_length_std_m").as_array().size(), 2u);
  // Per-step records: the controller optimised every step (opt_steps all) and replaced in the window.
  const auto& g = m.at("guidance");
  EXPECT_EQ(g.at("pace").at("optimised_steps").as_int(), 50);
  EXPECT_EQ(g.at("pace").at("replaced_steps").as_int(), 21);
  EXPECT_EQ(g.at("adapter").at("runs").as_int(), 2);  // adapter.num_steps: the window's first and last step
  // The resampled target is written next to the motion, 60 rows + header.
  std::ifstream csv(tmp.file("on/trajectory_2.csv"));
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 61);
  // Both persons lead (two files); the adapter has no follower and says so.
  RunResult both = run(tiny_generate("--trajectory " + circle + "," + source_path("configs/trajectories/l_path.json") +
                                     " --leader both", tmp.file("both")));
  ASSERT_EQ(both.code, 0) << both.out;
  auto rb = lf::io::read_json(tmp.file("both/report.json"));
  EXPECT_EQ(rb.at("metrics").at("leaders").as_array().size(), 2u);
  EXPECT_LE(rb.at("metrics").at("avg_err_m").as_number(), 0.05);
  bool said = false;  // beside the notes that the 15-row circle and the L path were stretched to 60 frames
  for (const auto& n : rb.at("notes").as_array()) said = said || n.as_string().find("adapter skipped") != std::string::npos;
  EXPECT_TRUE(said) << rb.at("notes").dump(-1);
  EXPECT_TRUE(fs::exists(tmp.file("both/trajectory_1.csv")) && fs::exists(tmp.file("both/trajectory_2.csv")));
}

TEST(Cli, ADivergedSampleIsSaidNotSilent) {
  // The trained-model defaults on the random-weight tiny model diverge (docs/guidance.md "Stability on
  // random weights"): the run completes, and says so on stderr and in report.json's notes.
  lf::test::TempDir tmp;
  RunResult r = run(tiny_generate("--trajectory " + source_path("configs/trajectories/circle_r1.csv") +
                                      " --leader 2 --set guidance.pace.carry_edit=true --set guidance.pace.smooth_sigma=5"
                                      " --set guidance.pace.edit_velocity=every --set guidance.pace.noise=shift",
                                  tmp.file("div")));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("note: the sample diverged"), std::string::npos) << r.out;
  auto rep = lf::io::read_json(tmp.file("div/report.json"));
  EXPECT_NE(rep.at("notes").dump().find("diverged"), std::string::npos);
  // The same run with tiny.yaml's projection settings has no such note.
  RunResult ok = run(tiny_generate("--trajectory " + source_path("configs/trajectories/circle_r1.csv") + " --leader 2",
                                   tmp.file("ok")));
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(ok.out.find("diverged"), std::string::npos) << ok.out;
}

TEST(Cli, BadTrajectoryInputsAreOneClearError) {
  lf::test::TempDir tmp;
  const std::string out = tmp.file("never"), circle = source_path("configs/trajectories/circle_r1.csv");
  std::ofstream(tmp.file("bad.csv")) << "frame,x,y,z\n0,0,0,nope\n";
  std::ofstream(tmp.file("cm.csv")) << "x,z\n0,0\n100,0\n200,0\n";  // 2 m written in centimetres
  struct Case {
    std::string extra, expect;
  };
  std::vector<Case> cases = {
      {"--trajectory " + circle + "," + circle + " --leader 1", "trajectory: got 2 file(s) for guidance.pace.leader \"1\", expected 1"},
      {"--trajectory " + circle + " --leader both", "expected 2"},
      {"--trajectory " + circle + " --leader 3", "guidance.pace.leader"},
      {"--trajectory /no/such/path.csv", "/no/such/path.csv"},
      {"--trajectory " + tmp.file("bad.csv"), tmp.file("bad.csv")},
      {"--trajectory " + circle + ",", "empty file name"},
      {"--trajectory " + circle + " --set guidance.pace.window=[0.2,0.6]", "window"},
      {"--trajectory " + tmp.file("cm.csv"), tmp.file("cm.csv") + ": the path moves 101.7 m/s between frames 0 and 1"},
  };
  // NaN / Inf in NPY inputs: named with their position, not run into a diverged sample.
  auto noise = torch::zeros({1, 60, 524});
  noise[0][5][7] = std::numeric_limits<float>::quiet_NaN();
  lf::io::write_npy(tmp.file("noise.npy"), noise);
  auto path = torch::zeros({60, 3});
  path[59][2] = std::numeric_limits<float>::infinity();
  lf::io::write_npy(tmp.file("path.npy"), path);
  cases.push_back({"--set noise=" + tmp.file("noise.npy"), tmp.file("noise.npy") + ": value nan at [0, 5, 7]; expected finite"});
  cases.push_back({"--trajectory " + tmp.file("path.npy"), "points row 59 column 2 is inf (expected a finite number)"});
  for (const auto& c : cases) {
    RunResult r = run(tiny_generate(c.extra, out));
    EXPECT_EQ(r.code, 2) << c.extra << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.extra << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.extra;
  }
}

TEST(Cli, AblateRunsEveryCellResumesAndRejectsAnotherGrid) {
  lf::test::TempDir tmp;
  const std::string cfg = tmp.file("a.yaml"), out = tmp.file("abl");
  auto write_cfg = [&](const std::string& seeds) {
    std::ofstream(cfg) << "base: " << source_path("configs/generate/tiny.yaml") << "\nset:\n"
                       << "  - assets.checkpoint=" << converted_tiny() << "\n"
                       << "  - trajectory=[" << source_path("configs/trajectories/circle_r1.csv") << "]\n"
                       << "  - length=24\n  - diffusion.strategy=ddim10\n"
                       << "variants:\n  - \"off: guidance.pace.enabled=false; guidance.adapter.enabled=false\"\n"
                       << "  - \"on:\"\nseeds: " << seeds << "\n";
  };
  write_cfg("[4]");
  RunResult r = run("ablate --config " + cfg + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("2 cells (0 resumed)"), std::string::npos) << r.out;
  auto res = lf::io::read_json(out + "/results.json");
  ASSERT_EQ(res.at("cells").as_array().size(), 2u);
  const double off = res.at("cells")[0].at("values").at("avg_err_m")[0].as_number();
  const double on = res.at("cells")[1].at("values").at("avg_err_m")[0].as_number();
  EXPECT_LE(on * 10, off) << on << " vs " << off;
  // The cell's run folder is a normal lf generate folder with the seed and overrides applied.
  auto rep = lf::io::read_json(out + "/cells/c01/seed_4/report.json");
  EXPECT_EQ(rep.at("seed").as_int(), 4);
  EXPECT_NEAR(rep.at("metrics").at("avg_err_m").as_number(), on, 1e-12);
  EXPECT_TRUE(fs::exists(out + "/results.md") && fs::exists(out + "/results.csv"));
  // Resuming reuses both cells; a different seed list in the same folder is refused.
  RunResult again = run("ablate --config " + cfg + " --out " + out);
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("2 cells (2 resumed)"), std::string::npos) << again.out;
  write_cfg("[4, 5]");
  RunResult other = run("ablate --config " + cfg + " --out " + out);
  EXPECT_EQ(other.code, 2) << other.out;
  EXPECT_NE(other.out.find("results of a different ablation"), std::string::npos) << other.out;
  // A bad override in any cell stops the run before anything is written.
  std::ofstream(tmp.file("bad.yaml")) << "base: " << source_path("configs/generate/tiny.yaml")
                                      << "\ngrid: [\"guidance.pace.mode = root | sideways\"]\n";
  RunResult bad = run("ablate --config " + tmp.file("bad.yaml") + " --out " + tmp.file("never"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("ablation cell c01 (guidance.pace.mode=sideways)"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(tmp.file("never")));
  // --check resolves and lists the cells the same way and runs none: no folder, no cell, exit 0.
  write_cfg("[4, 5]");
  RunResult check = run("ablate --config " + cfg + " --out " + tmp.file("checked") + " --check");
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_NE(check.out.find("c00  off\nc01  on\n"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("2 cells x 2 seeds resolve"), std::string::npos) << check.out;
  EXPECT_FALSE(fs::exists(tmp.file("checked")));
  RunResult bad_check = run("ablate --config " + tmp.file("bad.yaml") + " --check");
  EXPECT_EQ(bad_check.code, 2) << bad_check.out;
  EXPECT_NE(bad_check.out.find("ablation cell c01 (guidance.pace.mode=sideways)"), std::string::npos) << bad_check.out;
}

TEST(Cli, AblateStopsCleanlyOnSigtermAndTheRerunResumes) {
  lf::test::TempDir tmp;
  const std::string cfg = tmp.file("a.yaml"), out = tmp.file("abl");
  std::ofstream(cfg) << "base: " << source_path("configs/generate/tiny.yaml") << "\nset:\n"
                     << "  - assets.checkpoint=" << converted_tiny() << "\n  - length=24\n  - diffusion.strategy=ddim10\n"
                     << "grid: [\"guidance.pace.opt_lr = 0.1 | 0.2 | 0.3 | 0.4 | 0.5 | 0.6\"]\nseeds: [0]\n";
  // Start it, wait until the first cell is on disk, send SIGTERM, report the exit status.
  const std::string cmd = "sh -c '" + std::string(LF_CLI_PATH) + " ablate --config " + cfg + " --out " + out +
                          " > " + tmp.file("log") + " 2>&1 & p=$!; i=0; while [ ! -f " + out +
                          "/cells/c00/cell.json ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done; kill -TERM $p; "
                          "wait $p; echo $?'";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[64] = {0};
  ASSERT_NE(fgets(buf, sizeof buf, p), nullptr);
  pclose(p);
  std::ifstream log_in(tmp.file("log"));
  const std::string log((std::istreambuf_iterator<char>(log_in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(std::stoi(buf), 130) << log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("interrupted after (\\d) of 6 cells; run the same command again"))) << log;
  const int done = std::stoi(m[1]);
  EXPECT_GE(done, 1);
  EXPECT_LT(done, 6);
  EXPECT_FALSE(fs::exists(out + "/results.json"));  // tables only from a complete run
  for (int c = 0; c < done; ++c) EXPECT_TRUE(fs::exists(out + fmt::format("/cells/c{:02d}/cell.json", c)));
  RunResult again = run("ablate --config " + cfg + " --out " + out);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find(fmt::format("6 cells ({} resumed)", done)), std::string::npos) << again.out;
  EXPECT_TRUE(fs::exists(out + "/results.json"));
}

TEST(Cli, OddPromptsAreNotedOrRefusedAndTheReportStaysValidJson) {
  lf::test::TempDir tmp;
  auto gen = [&](const std::string& text_arg, const std::string& out) {
    return run("generate --config " + source_path("configs/generate/tiny.yaml") + " --checkpoint " + converted_tiny() +
               " --set length=16 --set diffusion.strategy=ddim5 --quiet --text " + text_arg + " --out " + out);
  };
  // Empty: generated, and said.
  RunResult e = gen("''", tmp.file("empty"));
  ASSERT_EQ(e.code, 0) << e.out;
  EXPECT_NE(e.out.find("note: text: the prompt is empty"), std::string::npos) << e.out;
  EXPECT_EQ(lf::io::read_json(tmp.file("empty/report.json")).at("text").as_string(), "");
  // Longer than the context: CLIP reads the first 75 tokens, as the reference; the rest is said.
  std::string words;
  for (int i = 0; i < 120; ++i) words += "dance ";
  RunResult l = gen("'" + words + "'", tmp.file("long"));
  ASSERT_EQ(l.code, 0) << l.out;
  EXPECT_NE(l.out.find("the prompt has 120 tokens; the text encoder reads the first 75 and ignores the last 45"),
            std::string::npos) << l.out;
  // Quotes, tabs, newlines and non-ASCII round-trip through report.json (valid UTF-8 JSON).
  const std::string odd = "a \"hug\"\tthen\nwave, caf\xc3\xa9 \xe2\x80\x94 end";
  RunResult o = gen("\"$(printf 'a \"hug\"\\tthen\\nwave, caf\\303\\251 \\342\\200\\224 end')\"", tmp.file("odd"));
  ASSERT_EQ(o.code, 0) << o.out;
  EXPECT_EQ(lf::io::read_json(tmp.file("odd/report.json")).at("text").as_string(), odd);
  // Invalid UTF-8: one error line naming the prompt, exit 2, nothing written.
  RunResult bad = gen("\"$(printf 'caf\\377 x')\"", tmp.file("bad"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("lf: error: prompt text: invalid UTF-8 at byte 3 (0xFF)"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(tmp.file("bad")));
}

TEST(Cli, RenderAndExportAGuidedGeneration) {
  lf::test::TempDir tmp;
  const std::string gen = tmp.file("gen");
  ASSERT_EQ(run(tiny_generate("--set length=30 --trajectory " + source_path("configs/trajectories/circle_r1.csv"), gen)).code, 0);
  RunResult ex = run("export " + gen + " --format bvh,json --out " + tmp.file("ex"));
  ASSERT_EQ(ex.code, 0) << ex.out;
  // The BVH reads back with lf's reader: 30 frames at 30 fps, 22 joints + end sites per person.
  auto bvh = lf::io::read_bvh(tmp.file("ex/person1.bvh"));
  EXPECT_EQ(bvh.frames, 30);
  EXPECT_NEAR(bvh.frame_time, 1.0 / 30, 1e-6);
  auto js = lf::io::read_json(tmp.file("ex/joints.json"));
  EXPECT_EQ(js.at("joints").as_array().size(), 2u);
  EXPECT_EQ(js.at("joints")[0].as_array().size(), 30u);
  EXPECT_EQ(run("export " + gen + " --format fbx --out " + tmp.file("never")).code, 2);
  EXPECT_FALSE(fs::exists(tmp.file("never")));
#ifdef LF_HAVE_OPENCV
  RunResult r = run("render " + gen + " --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(fs::file_size(gen + "/render.mp4"), 1000u);
  EXPECT_GT(fs::file_size(gen + "/contact_sheet.png"), 1000u);
#endif
}

TEST(Cli, BadInputsGiveOneClearLineExitTwoAndNoOutput) {
  lf::test::TempDir tmp;
  std::string out = tmp.file("never");
  struct Case {
    std::string args, expect;
  };
  std::vector<Case> cases = {
      {"generate --set diffusion.stpes=3", "diffusion.stpes"},
      {"generate --set length=abc", "length"},
      {"generate --set length=0", "expected an integer in [1, 5000]"},
      {"generate --bogus", "unknown flag '--bogus'"},
      {"generate --config /nonexistent.yaml", "/nonexistent.yaml"},
      {"generate --config " + source_path("configs/generate/tiny.yaml") + " --checkpoint /nonexistent.pt", "/nonexistent.pt"},
      {"generate --config " + source_path("configs/generate/tiny.yaml") + " --set assets.vocab=/no/vocab.gz", "/no/vocab.gz"},
      {"verify-reference /nonexistent_dir", "/nonexistent_dir: not a directory"},
      {"nosuchcommand", "unknown command 'nosuchcommand'"},
  };
  for (const auto& c : cases) {
    bool gen = c.args.rfind("generate", 0) == 0;
    RunResult r = run(c.args + (gen ? " --out " + out : ""));
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // A checkpoint that does not fit the config names the problem tensors.
  RunResult r = run("generate --config " + source_path("configs/generate/tiny.yaml") + " --checkpoint " + converted_tiny() +
              " --set model.latent_dim=32 --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("decoder.net.motion_embed.weight"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, HelpListsEveryConfigKeyWithDefaults) {
  RunResult r = run("generate --help");
  EXPECT_EQ(r.code, 0);
  for (const char* k : {"model.num_layers (int, default 8)", "diffusion.cfg_weight (real, default 3.5)",
                        "assets.checkpoint", "length (int, default 210)", "--set", "exit codes"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << "\n" << r.out;
  EXPECT_EQ(run("info --help").code, 0);
  EXPECT_EQ(run("verify-reference --help").code, 0);
  RunResult info = run("info --config " + source_path("configs/model/tiny.yaml") + " --checkpoint " + converted_tiny());
  EXPECT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("106 tensors"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("loads into the configured model: yes"), std::string::npos) << info.out;
}

}  // namespace
