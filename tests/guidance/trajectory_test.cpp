// tests/guidance/trajectory_test.cpp — Trajectory constructors, resampling, masks, shapes, files
// (CSV / JSON / NPY round trips through a TempDir) and every file error class.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

#include "lf/core/error.h"
#include "lf/guidance/shapes.h"
#include "lf/guidance/trajectory.h"
#include "lf/io/npy.h"
#include "tests/support/testing.h"

namespace lf::guidance {
namespace {

using lf::test::AllClose;
using lf::test::TempDir;

constexpr double kPi = 3.14159265358979323846;

torch::Tensor t2(std::vector<std::vector<double>> rows) {
  auto t = torch::empty({static_cast<int64_t>(rows.size()), static_cast<int64_t>(rows[0].size())},
                        torch::kFloat64);
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t c = 0; c < rows[i].size(); ++c) t[i][c] = rows[i][c];
  return t;
}
torch::Tensor t1(std::vector<double> v) { return torch::tensor(v, torch::kFloat64); }

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

double step(const Trajectory& t, int64_t f) {  // distance between frames f and f + 1
  return (t.points[f + 1] - t.points[f]).norm().item<double>();
}

bool same(const Trajectory& a, const Trajectory& b, double tol = 1e-6) {
  return a.points.sizes() == b.points.sizes() && torch::equal(a.mask, b.mask) &&
         (a.points - b.points).abs().max().item<double>() <= tol;
}

TEST(Trajectory, DenseGroundPlaneAndMasks) {
  const auto pts = t2({{0, 0}, {1, 2}, {3, 4}});
  const Trajectory t = from_dense(pts);
  ASSERT_EQ(t.frames(), 3);
  EXPECT_TRUE(AllClose(t.points, t2({{0, 0, 0}, {1, 0, 2}, {3, 0, 4}}).to(torch::kFloat32), 0));
  EXPECT_TRUE(torch::equal(t.mask.select(1, 1), torch::zeros({3}, torch::kBool)));
  EXPECT_TRUE(t.mask.select(1, 0).all().item<bool>() && t.mask.select(1, 2).all().item<bool>());

  const auto row_mask = torch::tensor({true, false, true});
  const Trajectory m = from_dense(pts, kNaturalLength, row_mask);
  EXPECT_TRUE(torch::equal(m.frame_mask(), row_mask));

  auto coord_mask = torch::ones({3, 3}, torch::kBool);
  coord_mask[1][1] = false;  // y of frame 1 only
  const Trajectory c = from_dense(t2({{0, 1, 0}, {1, 1, 2}, {3, 1, 4}}), kNaturalLength, coord_mask);
  EXPECT_TRUE(torch::equal(c.mask, coord_mask));
  EXPECT_THROW(from_dense(pts, kNaturalLength, torch::ones({2}, torch::kBool)), lf::Error);
  EXPECT_THROW(from_dense(t2({{0, 0, 0, 0}})), lf::Error);
  EXPECT_THROW(from_dense(t2({{0, NAN}})), lf::Error);
}

TEST(Trajectory, ResampleLinearPathIsExactAndMasksBlend) {
  const int64_t n = 10, m = 37;
  auto pts = torch::empty({n, 3}, torch::kFloat64);
  for (int64_t i = 0; i < n; ++i) {
    pts[i][0] = 0.5 + 0.25 * i;
    pts[i][1] = 0.9;
    pts[i][2] = -1.0 * i;
  }
  const Trajectory r = resample(from_dense(pts), m);
  ASSERT_EQ(r.frames(), m);
  for (int64_t j = 0; j < m; ++j) {
    const double s = static_cast<double>(j) * (n - 1) / (m - 1);
    EXPECT_NEAR(r.points[j][0].item<double>(), 0.5 + 0.25 * s, 1e-6);
    EXPECT_NEAR(r.points[j][1].item<double>(), 0.9, 1e-6);
    EXPECT_NEAR(r.points[j][2].item<double>(), -s, 1e-6);
  }
  EXPECT_TRUE(r.mask.all().item<bool>());
  // from_dense with frames resamples the same way.
  EXPECT_TRUE(same(from_dense(pts, m), r, 0));

  // Source frame 3 unconstrained: output frames blending it (source position in (2, 4)) lose it.
  auto row_mask = torch::ones({n}, torch::kBool);
  row_mask[3] = false;
  const Trajectory rm = resample(from_dense(pts, kNaturalLength, row_mask), m);
  for (int64_t j = 0; j < m; ++j) {
    const double s = static_cast<double>(j) * (n - 1) / (m - 1);
    EXPECT_EQ(rm.frame_mask()[j].item<bool>(), !(s > 2 && s < 4)) << "frame " << j;
  }
  EXPECT_THROW(resample(r, 0), lf::Error);
}

TEST(Trajectory, WaypointsPassThroughEveryWaypointAtItsTime) {
  const auto times = t1({0.0, 1.0, 2.5, 4.0});
  const auto pts = t2({{0, 0}, {1, 1.5}, {-0.5, 3}, {2, 2.5}});
  const Trajectory t = from_waypoints(times, pts, 150, 30.0);
  ASSERT_EQ(t.frames(), 150);
  const int64_t at[] = {0, 30, 75, 120};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(t.points[at[i]][0].item<double>(), pts[i][0].item<double>(), 1e-6);
    EXPECT_NEAR(t.points[at[i]][2].item<double>(), pts[i][1].item<double>(), 1e-6);
  }
  // Frames 0..120 constrained in x, z; y never; frames after 4 s masked out.
  for (int64_t f = 0; f < 150; ++f) {
    EXPECT_EQ(t.mask[f][0].item<bool>(), f <= 120) << f;
    EXPECT_FALSE(t.mask[f][1].item<bool>());
  }
  // Smooth: no frame-to-frame jump larger than a few cm (largest segment speed ~1.8 m/s).
  for (int64_t f = 0; f < 120; ++f) EXPECT_LT(step(t, f), 0.12) << f;
  EXPECT_EQ(from_waypoints(times, pts).frames(), 121);  // natural length: up to the last time

  // Collinear, evenly spaced, evenly timed waypoints: Catmull–Rom reproduces the straight line.
  const Trajectory lin = from_waypoints(t1({0, 1, 2, 3}), t2({{0, 0, 0}, {1, 0.5, 2}, {2, 1, 4},
                                                              {3, 1.5, 6}}), 91, 30.0);
  for (int64_t f = 0; f <= 90; ++f) {
    const double s = f / 30.0;
    EXPECT_NEAR(lin.points[f][0].item<double>(), s, 1e-5);
    EXPECT_NEAR(lin.points[f][1].item<double>(), 0.5 * s, 1e-5);
    EXPECT_NEAR(lin.points[f][2].item<double>(), 2 * s, 1e-5);
  }
  EXPECT_TRUE(lin.mask.all().item<bool>());

  // Starting later than frame 0: earlier frames masked out.
  const Trajectory late = from_waypoints(t1({0.5, 1.0}), t2({{0, 0}, {1, 0}}), 40, 30.0);
  EXPECT_EQ(late.frame_mask().sum().item<int64_t>(), 31 - 15);
  EXPECT_FALSE(late.frame_mask()[14].item<bool>());
  EXPECT_TRUE(late.frame_mask()[15].item<bool>());

  EXPECT_THROW(from_waypoints(t1({0}), t2({{0, 0}})), lf::Error);
  EXPECT_THROW(from_waypoints(t1({0, 1, 1}), t2({{0, 0}, {1, 0}, {2, 0}})), lf::Error);
  EXPECT_THROW(from_waypoints(t1({0, 1}), t2({{0, 0}, {1, 0}, {2, 0}})), lf::Error);
}

TEST(Trajectory, PolylineWalksAtTheGivenSpeedAndHoldsTheEnd) {
  // L-shape of 1.2 m + 0.8 m at 1.2 m/s, 30 fps: 0.04 m per frame, corner at frame 30, end at 50.
  const auto pts = t2({{0, 0}, {0, 1.2}, {0.8, 1.2}});
  const Trajectory t = from_polyline(pts, 1.2, 70, 30.0);
  ASSERT_EQ(t.frames(), 70);
  for (int64_t f = 0; f + 1 < 70; ++f) EXPECT_NEAR(step(t, f), f < 50 ? 0.04 : 0.0, 1e-4) << f;
  EXPECT_NEAR(t.points[30][2].item<double>(), 1.2, 1e-6);
  EXPECT_NEAR(t.points[30][0].item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(t.points[69][0].item<double>(), 0.8, 1e-6);
  EXPECT_TRUE(t.mask.select(1, 0).all().item<bool>());
  EXPECT_EQ(from_polyline(pts, 1.2).frames(), 51);
  EXPECT_THROW(from_polyline(pts, -1.0), lf::Error);
  EXPECT_THROW(from_polyline(pts, 0.0), lf::Error);
  EXPECT_THROW(from_polyline(t2({{0, 0}}), 1.0), lf::Error);
}

TEST(Trajectory, Shapes) {
  const double r = 1.5;
  const Trajectory c = circle(r, 121, 2.0);
  EXPECT_NEAR(c.points[0].norm().item<double>(), 0.0, 1e-7);
  EXPECT_NEAR(c.points[120].norm().item<double>(), 0.0, 1e-5);
  const auto centre = torch::tensor({r, 0.0, 0.0}, torch::kFloat32);
  EXPECT_NEAR((c.points - centre).norm(2, 1).sub(r).abs().max().item<double>(), 0.0, 1e-5);
  double swept = 0;  // signed angle around the centre
  for (int64_t f = 0; f < 120; ++f) {
    const auto a = c.points[f] - centre, b = c.points[f + 1] - centre;
    swept += std::atan2((a[2] * b[0] - a[0] * b[2]).item<double>() * -1.0,
                        (a[0] * b[0] + a[2] * b[2]).item<double>());
  }
  EXPECT_NEAR(std::abs(swept), 2 * 2 * kPi, 1e-4);
  EXPECT_GT(c.points[1][2].item<double>(), 0.0);  // heads +Z first
  EXPECT_FALSE(c.mask.select(1, 1).any().item<bool>());

  // Zig-zag: vertices (0,0), (0.5,1), (-0.5,2), (0.5,3), (-0.5,4); first leg sqrt(1.25) m, the
  // others sqrt(2) m; 81 frames at constant arc-length speed ending on the last vertex.
  const Trajectory z = zigzag(4.0, 0.5, 4, 81);
  const double total = std::sqrt(1.25) + 3 * std::sqrt(2.0);
  EXPECT_TRUE(same(z, from_polyline(t2({{0, 0}, {0.5, 1}, {-0.5, 2}, {0.5, 3}, {-0.5, 4}}),
                                    total * 30.0 / 80, 81), 1e-5));
  EXPECT_NEAR(z.points[0].norm().item<double>(), 0.0, 1e-7);
  EXPECT_NEAR(z.points[80][0].item<double>(), -0.5, 1e-5);
  EXPECT_NEAR(z.points[80][2].item<double>(), 4.0, 1e-5);
  EXPECT_NEAR(step(z, 3), total / 80, 1e-5);   // inside leg 1
  EXPECT_NEAR(step(z, 45), total / 80, 1e-5);  // inside leg 3
  EXPECT_NEAR(z.points.select(1, 0).max().item<double>(), 0.5, total / 80);
  EXPECT_FALSE(z.mask.select(1, 1).any().item<bool>());

  const Trajectory l = line(3.0, 31, kPi / 2);
  EXPECT_NEAR(l.points[30][0].item<double>(), 3.0, 1e-6);
  EXPECT_NEAR(l.points[30][2].item<double>(), 0.0, 1e-6);
  for (int64_t f = 0; f < 30; ++f) EXPECT_NEAR(step(l, f), 0.1, 1e-6);
  EXPECT_THROW(circle(-1.0, 10), lf::Error);
  EXPECT_THROW(line(1.0, 1), lf::Error);
}

TEST(Trajectory, FromMotionTakesTheRootPath) {
  torch::manual_seed(0);
  const auto feat = torch::randn({12, 262});
  const Trajectory t = from_motion(feat);
  EXPECT_TRUE(AllClose(t.points, feat.slice(1, 0, 3), 0));
  EXPECT_TRUE(t.mask.all().item<bool>());
  const Trajectory g = from_motion(feat, false);
  EXPECT_FALSE(g.mask.select(1, 1).any().item<bool>());
  EXPECT_TRUE(g.mask.select(1, 2).all().item<bool>());
  EXPECT_THROW(from_motion(torch::zeros({12, 261})), lf::Error);
}

TEST(TrajectoryFiles, CsvRoundTrips) {
  TempDir dir;
  write_text(dir.file("dense.csv"), "# ground path\nx,z\n0,0\n0.05,0.1\n\n0.1,0.2\n");
  EXPECT_TRUE(same(read_trajectory(dir.file("dense.csv")), from_dense(t2({{0, 0}, {0.05, 0.1}, {0.1, 0.2}}))));
  EXPECT_EQ(read_trajectory(dir.file("dense.csv"), 9).frames(), 9);

  write_text(dir.file("sparse.csv"), "frame,x,y,z,mask\n2,1,0.9,1,1\n5,2,0.9,3,0\n");
  const Trajectory s = read_trajectory(dir.file("sparse.csv"), 8);
  ASSERT_EQ(s.frames(), 8);
  EXPECT_TRUE(torch::equal(s.frame_mask(), torch::tensor({false, false, true, false, false, false,
                                                          false, false})));
  EXPECT_NEAR(s.points[2][1].item<double>(), 0.9, 1e-6);
  EXPECT_EQ(read_trajectory(dir.file("sparse.csv")).frames(), 6);

  write_text(dir.file("wp.csv"), "t,x,z\n0,0,0\n1,1,1.5\n2.5,-0.5,3\n");
  EXPECT_TRUE(same(read_trajectory(dir.file("wp.csv"), 90),
                   from_waypoints(t1({0, 1, 2.5}), t2({{0, 0}, {1, 1.5}, {-0.5, 3}}), 90)));

  // write_trajectory_csv -> read_trajectory is exact, masks included.
  Trajectory wp = from_waypoints(t1({0.2, 1, 2}), t2({{0, 0, 0}, {1, 0.1, 1.5}, {2, 0, 3}}), 70);
  write_trajectory_csv(dir.file("out.csv"), wp);
  EXPECT_TRUE(same(read_trajectory(dir.file("out.csv")), wp, 0));
}

TEST(TrajectoryFiles, JsonAndNpyRoundTrips) {
  TempDir dir;
  write_text(dir.file("d.json"), R"({"type": "dense", "points": [[0,0],[0.1,0.1],[0.2,0.4]],
                                     "mask": [true, 0, 1]})");
  EXPECT_TRUE(same(read_trajectory(dir.file("d.json"), 5),
                   from_dense(t2({{0, 0}, {0.1, 0.1}, {0.2, 0.4}}), 5, torch::tensor({true, false, true}))));
  write_text(dir.file("w.json"), R"({"type": "waypoints", "fps": 20, "points": [[0,0,0],[1,1,1],[2,1,0]],
                                     "times": [0, 1, 3]})");
  EXPECT_TRUE(same(read_trajectory(dir.file("w.json"), 70),
                   from_waypoints(t1({0, 1, 3}), t2({{0, 0, 0}, {1, 1, 1}, {2, 1, 0}}), 70, 20.0)));
  write_text(dir.file("p.json"), R"({"type": "polyline", "speed": 1.2, "points": [[0,0],[0,2],[1,2]]})");
  EXPECT_TRUE(same(read_trajectory(dir.file("p.json"), 100),
                   from_polyline(t2({{0, 0}, {0, 2}, {1, 2}}), 1.2, 100)));

  const auto p2 = 0.1 * torch::rand({17, 2});  // at most 4.2 m/s (check_target)
  lf::io::write_npy(dir.file("a.npy"), p2);
  EXPECT_TRUE(same(read_trajectory(dir.file("a.npy")), from_dense(p2), 0));
  const auto p3 = 0.1 * torch::rand({9, 3}, torch::kFloat64);
  lf::io::write_npy(dir.file("b.npy"), p3);
  EXPECT_TRUE(same(read_trajectory(dir.file("b.npy"), 30), from_dense(p3, 30), 0));

  // A motion.npy (T, 2, 262): the chosen person's root path (dims 0..2), all coordinates constrained.
  const auto pair = 0.1 * torch::rand({12, 2, 262});
  lf::io::write_npy(dir.file("motion.npy"), pair);
  for (int64_t p : {0, 1}) {
    auto t = read_trajectory(dir.file("motion.npy"), kNaturalLength, kDefaultFps, p);
    EXPECT_TRUE(torch::equal(t.points, pair.select(1, p).slice(1, 0, 3))) << p;
    EXPECT_TRUE(t.mask.all().item<bool>());
    EXPECT_TRUE(same(read_trajectory(dir.file("motion.npy"), 30, kDefaultFps, p), resample(t, 30), 0));
  }
  EXPECT_THROW(read_trajectory(dir.file("motion.npy"), 30, kDefaultFps, 2), lf::Error);
  const auto one = 0.1 * torch::rand({7, 262});
  lf::io::write_npy(dir.file("one.npy"), one);
  EXPECT_TRUE(torch::equal(read_trajectory(dir.file("one.npy")).points, one.slice(1, 0, 3)));
}

TEST(TrajectoryFiles, ShippedExamplesLoadAndStartAtTheOrigin) {
  const char* names[] = {"circle_r1.csv", "walk_and_turn.json", "l_path.json", "checkpoints.csv",
                         "dense_wave.json"};
  for (const char* name : names) {
    const Trajectory t = read_trajectory(lf::test::source_path(std::string("configs/trajectories/") + name), 120);
    ASSERT_EQ(t.frames(), 120) << name;
    EXPECT_NEAR(t.points[0][0].item<double>(), 0.0, 1e-6) << name;
    EXPECT_NEAR(t.points[0][2].item<double>(), 0.0, 1e-6) << name;
    EXPECT_TRUE(t.mask[0][0].item<bool>()) << name;
  }
  // checkpoints.csv constrains frames 0, 60, 119 only, and y only at frame 60.
  const Trajectory c = read_trajectory(lf::test::source_path("configs/trajectories/checkpoints.csv"), 120);
  EXPECT_EQ(c.frame_mask().sum().item<int64_t>(), 3);
  EXPECT_EQ(c.mask.select(1, 1).sum().item<int64_t>(), 1);
  EXPECT_TRUE(c.mask[60][1].item<bool>());
}

/// read_trajectory(file) must throw one single-line lf::Error naming the file and containing `what`.
void expect_file_error(const std::string& path, const std::string& what) {
  try {
    read_trajectory(path, 60);
    ADD_FAILURE() << path << ": no error, expected one mentioning '" << what << "'";
  } catch (const lf::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    if (std::getenv("LF_PRINT_ERRORS")) std::printf("%s\n", msg.c_str());
  }
}

TEST(TrajectoryFiles, EveryBadFileIsOneClearError) {
  TempDir dir;
  struct Case {
    const char* name;
    const char* text;
    const char* what;
  };
  const Case cases[] = {
      {"empty.csv", "\n# only a comment\n", "empty file"},
      {"header_only.csv", "x,z\n", "no data rows"},
      {"no_z.csv", "x,y\n1,2\n", "must name columns x and z"},
      {"unknown_col.csv", "x,q,z\n1,2,3\n", "unknown column 'q'"},
      {"count.csv", "x,z\n1,2\n1,2,3\n", ":3: expected 2 comma-separated values"},
      {"text.csv", "x,z\n1,abc\n", ":2: column 'z' value 'abc' is not a number"},
      {"nan.csv", "x,z\n1,nan\n", "not a finite number"},
      {"times.csv", "t,x,z\n0,0,0\n2,1,1\n1,2,2\n", ":4: times must be strictly increasing"},
      {"one_wp.csv", "t,x,z\n0,0,0\n", "at least 2 waypoints"},
      {"frames.csv", "frame,x,z\n3,0,0\n3,1,1\n", "frames must be strictly increasing"},
      {"frame_range.csv", "frame,x,z\n0,0,0\n99,1,1\n", "outside the generation of 60 frames"},
      {"mask.csv", "x,z,mask\n0,0,2\n", "must be 0 or 1"},
      {"type.json", R"({"type": "spline", "points": [[0,0],[1,1]]})", "unknown \"type\" \"spline\""},
      {"key.json", R"({"type": "dense", "points": [[0,0]], "colour": 1})", "unknown key \"colour\""},
      {"width.json", R"({"type": "dense", "points": [[0,0],[1,1,1]]})", "\"points\"[1]"},
      {"num.json", R"({"type": "dense", "points": [[0,0],[1,"a"]]})", "\"points\"[1][1] must be a number"},
      {"one_wp.json", R"({"type": "waypoints", "points": [[0,0]], "times": [0]})", "at least 2 waypoints"},
      {"no_times.json", R"({"type": "waypoints", "points": [[0,0],[1,1]]})", "needs \"times\""},
      {"times.json", R"({"type": "waypoints", "points": [[0,0],[1,1]], "times": [1, 1]})",
       "strictly increasing"},
      {"speed.json", R"({"type": "polyline", "points": [[0,0],[1,1]], "speed": -1})", "\"speed\" must be > 0"},
      {"fps_dense.json", R"({"type": "dense", "fps": 30, "points": [[0,0],[1,1]]})", "\"fps\" is not used"},
      {"syntax.json", R"({"type": "dense", )", "syntax.json"},
      {"bad.traj", "x,z\n0,0\n", "unknown trajectory file type"},
      // Wrong units: 2 m in centimetres is 200 m; over 60 frames that is 100 m/s.
      {"centimetres.csv", "x,z\n0,0\n100,0\n200,0\n", "the path moves 101.7 m/s between frames 0 and 1"},
      {"teleport.csv", "frame,x,z\n0,0,0\n10,5,0\n", "15.0 m/s between frames 0 and 10"},
      {"zone.csv", "x,z\n0,0\n# zone: circle 1 2\n0.1,0\n", "zone.csv:3: zone: \"circle 1 2\": expected \"circle X Z R\""},
      {"zones.json", R"({"type": "dense", "points": [[0,0],[0.1,0]], "zones": ["square 1"]})", "\"zones\"[0]"},
      {"zones_type.json", R"({"type": "dense", "points": [[0,0],[0.1,0]], "zones": "circle 1 1 1"})",
       "\"zones\" must be an array"},
  };
  for (const auto& c : cases) {
    write_text(dir.file(c.name), c.text);
    expect_file_error(dir.file(c.name), c.what);
  }
  lf::io::write_npy(dir.file("wide.npy"), torch::zeros({4, 4}));
  expect_file_error(dir.file("wide.npy"), "expected an (N, 2) [x, z] or (N, 3) [x, y, z] path, or a (T, 262)");
  lf::io::write_npy(dir.file("int.npy"), torch::zeros({4, 2}, torch::kInt32));
  expect_file_error(dir.file("int.npy"), "float32 or float64");
  auto nan = torch::zeros({4, 2});
  nan[2][1] = NAN;
  lf::io::write_npy(dir.file("nan.npy"), nan);
  expect_file_error(dir.file("nan.npy"), "row 2 column 1 is nan");
  expect_file_error(dir.file("missing.csv"), "missing.csv");
}

TEST(TrajectoryFiles, ZonesComeWithThePathFromCsvCommentsAndJson) {
  TempDir dir;
  write_text(dir.file("z.csv"), "# a path round an obstacle\nx,z\n0,0\n# Zone: circle 1.5 2 0.4\n0.1,0.1\n"
                                "#zone:polygon 3 3 4 3 4 4\n");
  const auto t = lf::guidance::read_trajectory(dir.file("z.csv"), 30);
  EXPECT_EQ(t.frames(), 30);
  EXPECT_EQ(t.zones, (std::vector<std::string>{"circle 1.5 2 0.4", "polygon 3 3 4 3 4 4"}));
  write_text(dir.file("z.json"), R"({"type": "polyline", "speed": 1, "points": [[0,0],[2,0]], "zones": ["circle 1 1 0.5"]})");
  EXPECT_EQ(lf::guidance::read_trajectory(dir.file("z.json")).zones, std::vector<std::string>{"circle 1 1 0.5"});
  write_text(dir.file("none.csv"), "x,z\n0,0\n0.1,0\n");
  EXPECT_TRUE(lf::guidance::read_trajectory(dir.file("none.csv")).zones.empty());
}

TEST(TrajectoryFiles, APathStretchedInTimeIsNotedAndOneRowPerFrameIsNot) {
  TempDir dir;
  write_text(dir.file("p.csv"), "x,z\n0,0\n0.1,0\n0.2,0\n0.3,0\n");  // 4 rows, 0.1 m apart
  std::vector<std::string> notes;
  Trajectory t = read_trajectory(dir.file("p.csv"), 7, kDefaultFps, 0, &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("4 rows stretched to 7 frames, so the path's speeds are scaled by 0.50"), std::string::npos)
      << notes[0];
  EXPECT_NEAR(t.points[1][0].item<double>(), 0.05, 1e-6);  // the speed the note states: half of 0.1 m per frame
  notes.clear();
  read_trajectory(dir.file("p.csv"), 4, kDefaultFps, 0, &notes);
  EXPECT_TRUE(notes.empty());
  write_text(dir.file("w.csv"), "t,x,z\n0,0,0\n1,1,0\n");  // timed: not stretched, never noted
  read_trajectory(dir.file("w.csv"), 60, kDefaultFps, 0, &notes);
  EXPECT_TRUE(notes.empty());
}

TEST(Trajectory, CheckTargetRefusesWrongLengthsNonFiniteAndInhumanSpeed) {
  const auto walk = from_polyline(torch::tensor({0.0, 0.0, 3.0, 0.0}).view({2, 2}), 1.5, 60);
  EXPECT_NO_THROW(check_target(walk, 60, kDefaultFps, "walk"));
  auto expect = [](const Trajectory& t, int64_t frames, const std::string& what) {
    try {
      check_target(t, frames, kDefaultFps, "target");
      ADD_FAILURE() << "no error, expected '" << what << "'";
    } catch (const lf::Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect(walk, 59, "target: 60 rows, expected one per generated frame (59)");
  const auto sprint = from_polyline(torch::tensor({0.0, 0.0, 30.0, 0.0}).view({2, 2}), 13.0, 60);
  expect(sprint, 60, "target: the path moves 13.0 m/s between frames 0 and 1");
  Trajectory bad = walk;
  bad.points = walk.points.clone();
  bad.points[3][0] = std::numeric_limits<float>::infinity();
  expect(bad, 60, "NaN or Inf");
  // An unconstrained gap is not a speed: the frames in between are free.
  Trajectory gap = from_dense(torch::tensor({0.0, 0.0, 0.0, 0.0, 10.0, 0.0}).view({3, 2}), 3,
                              torch::tensor({true, false, true}));
  EXPECT_NO_THROW(check_target(gap, 3, 1.0, "gap"));  // 10 m in 2 s
}

}  // namespace
}  // namespace lf::guidance
