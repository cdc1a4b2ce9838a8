// Parity of lf/motion/preprocess with the upstream InterGen pipeline (golden intergen-tiny:
// process_motion_np, relative + rigid_transform, swap_left_right). Tolerance 1e-5 max abs;
// the measured errors are recorded as test properties (max_abs_err) and printed.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <iostream>

#include "lf/io/npy.h"
#include "lf/motion/preprocess.h"
#include "tests/support/testing.h"

namespace lm = lf::motion;

namespace {

constexpr double kTol = 1e-5;

torch::Tensor golden(const std::string& name) {
  return lf::io::read_npy(lf::test::shared_path("golden/intergen-tiny/" + name + ".npy"));
}

/// Asserts parity and records / prints the max abs error under `what`.
void expect_parity(const std::string& what, const torch::Tensor& actual, const torch::Tensor& expected) {
  ASSERT_EQ(actual.sizes(), expected.sizes()) << what;
  auto d = lf::test::diff(actual, expected);
  ::testing::Test::RecordProperty(what + "_max_abs_err", fmt::format("{:.3e}", d.max_abs));
  std::cout << "[ parity   ] " << what << ": max abs err " << d.max_abs << ", max rel " << d.max_rel << "\n";
  SCOPED_TRACE(what);
  EXPECT_LE(d.max_abs, kTol) << what << " max rel " << d.max_rel;
}

struct Pipeline {
  lm::ProcessedPerson p1, p2;
  torch::Tensor relative;
};

const Pipeline& pipeline() {
  static const Pipeline pl = [] {
    Pipeline p;
    p.p1 = lm::process_person(golden("proc_raw_p1"), 0.001);
    p.p2 = lm::process_person(golden("proc_raw_p2"), 0.001);
    p.relative = lm::relative_transform(p.p1, p.p2);
    return p;
  }();
  return pl;
}

}  // namespace

TEST(PreprocessGolden, ProcessPerson1MatchesProcessMotionNp) {
  const auto& pl = pipeline();
  auto expected = golden("proc_out_p1");
  ASSERT_EQ(expected.sizes(), (torch::IntArrayRef{75, 262}));
  expect_parity("proc_out_p1", pl.p1.features, expected);
  // the contacts are thresholds: they must agree exactly, not only within tolerance
  EXPECT_TRUE(torch::equal(pl.p1.features.slice(1, 258), expected.slice(1, 258)));
}

TEST(PreprocessGolden, RootQuatAndPosInit) {
  const auto& pl = pipeline();
  auto q = golden("proc_root_quat_init");
  auto p = golden("proc_root_pos_init");
  EXPECT_EQ(p.scalar_type(), torch::kFloat64);
  EXPECT_EQ(pl.p1.root_pos_init_xz.scalar_type(), torch::kFloat64);
  expect_parity("proc_root_quat_init", torch::stack({pl.p1.root_quat_init, pl.p2.root_quat_init}), q);
  expect_parity("proc_root_pos_init", torch::stack({pl.p1.root_pos_init_xz, pl.p2.root_pos_init_xz}), p);
}

TEST(PreprocessGolden, RelativeTransform) {
  expect_parity("proc_relative", pipeline().relative, golden("proc_relative"));
}

TEST(PreprocessGolden, Person2InPerson1Frame) {
  const auto& pl = pipeline();
  auto out = lm::rigid_transform(pl.relative, pl.p2.features);
  auto expected = golden("proc_out_p2");
  expect_parity("proc_out_p2", out, expected);
  EXPECT_TRUE(torch::equal(out.slice(1, 258), expected.slice(1, 258)));
  // also when fed the golden relative directly (isolates rigid_transform)
  expect_parity("proc_out_p2_from_golden_relative", lm::rigid_transform(golden("proc_relative"), pl.p2.features),
                expected);
}

TEST(PreprocessGolden, MirrorOfRawPerson1) {
  expect_parity("proc_mirror_p1", lm::swap_left_right(golden("proc_raw_p1")), golden("proc_mirror_p1"));
}
