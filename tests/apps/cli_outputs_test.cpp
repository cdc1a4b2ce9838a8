// End-to-end tests of what lf generate writes: one seed gives the same bytes in two processes and
// the written config.yaml replays the run (provenance in report.json), and every written file reads
// back with the field's tools (NumPy, Python's JSON, a BVH channel count).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lf/io/json.h"
#include "tests/apps/cli_support.h"

namespace fs = std::filesystem;
using lf::test::source_path;
using namespace lf::test::cli;

namespace {

TEST(Cli, ASeedGivesBitIdenticalFilesAcrossProcessesAndTheResolvedConfigReplaysIt) {
  lf::test::TempDir tmp;
  const std::string guided = "--set length=30 --trajectory " + source_path("configs/trajectories/circle_r1.csv");
  ASSERT_EQ(run(tiny_generate(guided, tmp.file("a"))).code, 0);
  ASSERT_EQ(run(tiny_generate(guided, tmp.file("b"))).code, 0);
  // The resolved config.yaml of run a, given back alone, is the same run (seed, length, trajectory, weights).
  RunResult c = run("generate --config " + tmp.file("a/config.yaml") + " --quiet --out " + tmp.file("c"));
  ASSERT_EQ(c.code, 0) << c.out;
  ASSERT_EQ(run(tiny_generate(guided + " --seed 4", tmp.file("d"))).code, 0);
  for (const char* f : {"motion.npy", "joints.npy", "trajectory_1.csv"}) {
    const std::string a = file_bytes(tmp.file(std::string("a/") + f));
    ASSERT_GT(a.size(), 100u) << f;
    EXPECT_EQ(a, file_bytes(tmp.file(std::string("b/") + f))) << f;
    EXPECT_EQ(a, file_bytes(tmp.file(std::string("c/") + f))) << f;
  }
  EXPECT_NE(file_bytes(tmp.file("a/motion.npy")), file_bytes(tmp.file("d/motion.npy")));
  const auto ra = lf::io::read_json(tmp.file("a/report.json")), rc = lf::io::read_json(tmp.file("c/report.json"));
  EXPECT_EQ(ra.at("metrics").dump(-1), rc.at("metrics").dump(-1));
  EXPECT_EQ(ra.at("config").dump(-1), rc.at("config").dump(-1));
  // Provenance: seed, versions with the commit, device and the resolved config are recorded.
  EXPECT_EQ(ra.at("seed").as_int(), 3);
  EXPECT_EQ(lf::io::read_json(tmp.file("d/report.json")).at("seed").as_int(), 4);
  EXPECT_EQ(ra.at("device").as_string(), "cpu");
  EXPECT_FALSE(ra.at("versions").at("git_commit").as_string().empty());
  EXPECT_FALSE(ra.at("versions").at("libtorch").as_string().empty());
  EXPECT_EQ(ra.at("config").at("length").as_int(), 30);
}

TEST(Cli, WrittenFilesReadBackWithNumpyAndPythonsJson) {
  // Whatever lf accepts, its files are valid in their own formats for the field's tools: NumPy
  // reads the NPY and CSV files, Python's strict UTF-8 JSON reader the report, and the BVH's motion
  // lines carry exactly the channels its hierarchy declares.
  lf::test::TempDir tmp;
  const std::string gen = tmp.file("gen"), ex = tmp.file("ex");
  RunResult g = run(tiny_generate("--set length=30 --text 'caf\xc3\xa9 \xe2\x80\x94 \"hug\"' --trajectory " +
                                  source_path("configs/trajectories/circle_r1.csv"), gen));
  ASSERT_EQ(g.code, 0) << g.out;
  ASSERT_EQ(run("export " + gen + " --format bvh --out " + ex).code, 0);
  const std::string script = tmp.file("check.py");
  std::ofstream(script) << R"(import json, sys, numpy as np
gen, ex = sys.argv[1], sys.argv[2]
m = np.load(gen + "/motion.npy"); j = np.load(gen + "/joints.npy")
assert m.shape == (30, 2, 262) and m.dtype == np.float32, (m.shape, m.dtype)
assert j.shape == (2, 30, 22, 3) and np.isfinite(j).all(), j.shape
t = np.loadtxt(gen + "/trajectory_1.csv", delimiter=",", skiprows=1)
assert t.shape == (30, 7) and (t[:, 0] == np.arange(30)).all(), t.shape
r = json.load(open(gen + "/report.json", encoding="utf-8"))
assert r["text"] == "caf\u00e9 \u2014 \"hug\"", r["text"]
for p in (1, 2):
    lines = open(ex + "/person%d.bvh" % p).read().split("\n")
    channels = sum(int(l.split()[1]) for l in lines if l.strip().startswith("CHANNELS"))
    k = next(i for i, l in enumerate(lines) if l.strip() == "MOTION")
    frames = int(lines[k + 1].split(":")[1])
    rows = [l for l in lines[k + 3:] if l.strip()]
    assert frames == 30 and len(rows) == 30, (frames, len(rows))
    assert all(len(l.split()) == channels for l in rows), channels
    [float(v) for l in rows for v in l.split()]
print("ok")
)";
  RunResult py = run_command(std::string(LF_PYTHON) + " " + script + " " + gen + " " + ex);
  EXPECT_EQ(py.code, 0) << py.out;
  EXPECT_NE(py.out.find("ok"), std::string::npos) << py.out;
}

}  // namespace
