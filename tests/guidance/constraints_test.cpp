// tests/guidance/constraints_test.cpp — the constraint term's pieces on hand-made poses: FABRIK reach
// (bone lengths kept, anchors fixed), contact violations, zone depths, one edit of the term (contact
// met, apart met, zone left, bones kept), and the plan / zone readers' errors.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <fstream>
#include <string>

#include "lf/core/error.h"
#include "lf/guidance/constraints.h"
#include "lf/motion/bone_lengths.h"
#include "lf/motion/normalizer.h"
#include "lf/motion/skeleton.h"
#include "tests/support/testing.h"

namespace lf::guidance {
namespace {

constexpr int64_t kRightWrist = 21, kLeftWrist = 20, kHead = 15, kPelvis = 0;

/// A standing skeleton, arms hanging (22, 3) in metres: each joint offset from its parent.
torch::Tensor standing(double x = 0, double z = 0) {
  static const double off[22][3] = {{0, 0.9, 0},     {0.1, -0.05, 0},  {-0.1, -0.05, 0}, {0, 0.1, 0},
                                    {0, -0.4, 0},    {0, -0.4, 0},     {0, 0.15, 0},     {0, -0.4, 0},
                                    {0, -0.4, 0},    {0, 0.05, 0},     {0, -0.05, 0.1},  {0, -0.05, 0.1},
                                    {0, 0.15, 0},    {0.08, 0.1, 0},   {-0.08, 0.1, 0},  {0, 0.1, 0},
                                    {0.12, 0, 0},    {-0.12, 0, 0},    {0, -0.25, 0},    {0, -0.25, 0},
                                    {0, -0.25, 0},   {0, -0.25, 0}};  // arms hanging
  auto p = torch::zeros({22, 3}, torch::kFloat64);
  for (int j = 0; j < 22; ++j) {
    const int par = lf::motion::kParents[static_cast<size_t>(j)];
    for (int c = 0; c < 3; ++c) p[j][c] = (par < 0 ? 0.0 : p[par][c].item<double>()) + off[j][c];
  }
  p.select(1, 0).add_(x);
  p.select(1, 2).add_(z);
  return p;
}

/// (1, 2, T, 22, 3): person 1 at the origin, person 2 at (x2, 0), still for T frames.
torch::Tensor pair(int64_t T, double x2) {
  auto a = standing().expand({T, 22, 3});
  auto b = standing(x2).expand({T, 22, 3});
  return torch::stack({a, b}).unsqueeze(0).contiguous();
}

TEST(Constraints, ReachKeepsEveryBoneAndMeetsAReachableTarget) {
  auto pose = standing().unsqueeze(0);  // (1, 22, 3)
  const auto bones = lf::motion::tree_bone_lengths(pose);
  auto target = pose.select(1, kRightWrist) + torch::tensor({{0.15, 0.1, 0.2}}, torch::kFloat64);
  auto out = reach(pose, kRightWrist, target);
  EXPECT_LT((out.select(1, kRightWrist) - target).norm().item<double>(), 1e-4);
  EXPECT_LT((lf::motion::tree_bone_lengths(out) - bones).abs().max().item<double>(), 1e-9);
  // Only the right arm's chain below the collar moves.
  for (int64_t j : {0, 1, 2, 3, 6, 9, 12, 13, 14, 15, 16, 18, 20})
    EXPECT_LT((out.select(1, j) - pose.select(1, j)).abs().max().item<double>(), 1e-12) << j;
  // Out of reach: the arm straightens toward it, bones kept; pelvis / spine joints have no chain.
  auto far = reach(pose, kRightWrist, pose.select(1, kRightWrist) + torch::tensor({{-3.0, 0.0, 0.0}}, torch::kFloat64));
  EXPECT_LT((lf::motion::tree_bone_lengths(far) - bones).abs().max().item<double>(), 1e-9);
  EXPECT_LT(far.select(1, kRightWrist)[0][0].item<double>(), pose.select(1, kRightWrist)[0][0].item<double>() - 0.01);
  EXPECT_TRUE(torch::equal(reach(pose, kPelvis, target), pose));
  // The knee's child (ankle, foot) follows the knee rigidly.
  auto knee = reach(pose, 4, pose.select(1, 4) + torch::tensor({{0.0, 0.05, 0.2}}, torch::kFloat64));
  EXPECT_LT((lf::motion::tree_bone_lengths(knee) - bones).abs().max().item<double>(), 1e-9);
}

TEST(Constraints, ContactViolationIsTheHingeInsideTheRowsFrames) {
  auto j = pair(10, 1.0);  // wrists: p1's left wrist at x = 0.2, p2's right wrist at x = 1 - 0.2 = 0.8
  const double d = (j[0][1][0][kRightWrist] - j[0][0][0][kLeftWrist]).norm().item<double>();
  std::vector<ContactRow> rows = {{kLeftWrist, kRightWrist, 2, 4, true, 0.05}, {kHead, kHead, 0, 20, false, 2.0},
                                  {kHead, kHead, 0, 9, false, 0.5}};
  torch::Tensor range;
  auto v = contact_violation(j, rows, &range);  // (1, 3, 10)
  ASSERT_EQ(v.sizes(), (std::vector<int64_t>{1, 3, 10}));
  EXPECT_NEAR(v[0][0][3].item<double>(), d - 0.05, 1e-9);
  EXPECT_EQ(v[0][0][5].item<double>(), 0);  // outside frames 2..4
  EXPECT_EQ(range[0].sum().item<int64_t>(), 3);
  EXPECT_EQ(range[1].sum().item<int64_t>(), 10);  // end clipped to the last frame
  EXPECT_NEAR(v[0][1][0].item<double>(), 1.0, 1e-9);  // heads 1 m apart, 2 m wanted
  EXPECT_EQ(v[0][2].abs().sum().item<double>(), 0);   // 0.5 m wanted: met
}

TEST(Constraints, ZoneDepthOfCirclesAndPolygons) {
  auto pts = torch::tensor({{0.0, 0.0, 0.0}, {0.3, 1.0, 0.0}, {2.0, 0.0, 0.0}}, torch::kFloat64);  // (3, 3)
  torch::Tensor out;
  auto c = zone_depth(pts, {Zone{true, 0, 0, 0.5, {}}}, &out);
  EXPECT_NEAR(c[0].item<double>(), 0.5, 1e-12);
  EXPECT_NEAR(c[1].item<double>(), 0.2, 1e-12);
  EXPECT_NEAR(c[2].item<double>(), -1.5, 1e-12);
  EXPECT_NEAR(out[1][0].item<double>(), 1.0, 1e-12);  // out along +x, y ignored
  Zone square{false, 0, 0, 0, {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
  auto s = zone_depth(pts, {square}, &out);
  EXPECT_NEAR(s[0].item<double>(), 1.0, 1e-12);
  EXPECT_NEAR(s[1].item<double>(), 0.7, 1e-12);
  EXPECT_NEAR(out[1][0].item<double>(), 1.0, 1e-12);  // nearest edge x = 1
  EXPECT_NEAR(s[2].item<double>(), -1.0, 1e-12);
  // Reversed winding: the same depths.
  Zone rev{false, 0, 0, 0, {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}}};
  EXPECT_TRUE(torch::allclose(zone_depth(pts, {rev}), s));
}

ConstraintTerm term(const Constraints& c, double weight, double body_share, int64_t leader = -1) {
  ConstraintConfig cfg;
  cfg.weight = weight;
  cfg.body_share = body_share;
  cfg.smooth_sigma = 0;
  lf::motion::Normalizer norm(torch::zeros({262}), torch::ones({262}));
  return ConstraintTerm(cfg, c, norm, {0, 1}, 1000, leader);
}

TEST(Constraints, OneEditMeetsContactsAndDistancesLeavesZonesAndKeepsBones) {
  auto j = pair(8, 1.0);
  const auto bones = lf::motion::tree_bone_lengths(j);
  Constraints c;
  c.contacts = {{kLeftWrist, kRightWrist, 0, 3, true, 0.05}, {kHead, kHead, 4, 7, false, 1.6}};
  auto before = contact_violation(j, c.contacts);
  ASSERT_GT(before[0][0][0].item<double>(), 0.3);
  ASSERT_GT(before[0][1][5].item<double>(), 0.3);
  auto e = term(c, 1.0, 0.5).edit(j);
  auto after = contact_violation(e, c.contacts);
  EXPECT_LT(after.select(1, 0).max().item<double>(), 0.01) << after;  // the hanging arms swing to the contact
  // The heads: the body takes its share, the neck bends as far as it reaches (not all of its share).
  EXPECT_LT(after.select(1, 1).max().item<double>(), 0.1 * before.select(1, 1).max().item<double>()) << after;
  EXPECT_LT((lf::motion::tree_bone_lengths(e) - bones).abs().max().item<double>(), 1e-6);
  // A partial weight makes a partial step.
  auto half = contact_violation(term(c, 0.5, 0.5).edit(j), c.contacts);
  EXPECT_NEAR(half[0][0][0].item<double>(), 0.5 * before[0][0][0].item<double>(), 0.05);
  // A guided leader (person 1) keeps its root: its body share is the partner's.
  auto led = term(c, 1.0, 0.5, 0).edit(j);
  EXPECT_LT((led.select(1, 0).select(2, 0) - j.select(1, 0).select(2, 0)).abs().max().item<double>(), 1e-12);
  EXPECT_GT((led.select(1, 1).select(2, 0) - j.select(1, 1).select(2, 0)).abs().max().item<double>(), 0.05);
  // A person standing in a zone is pushed out of it (and its margin).
  Constraints z;
  z.zones = {Zone{true, 1.0, 0.0, 0.3, {}}};
  ASSERT_GT(zone_depth(j.select(1, 1), z.zones).max().item<double>(), 0.29);
  auto out = term(z, 1.0, 0.5).edit(j);
  EXPECT_LT(zone_depth(out.select(1, 1), z.zones).max().item<double>(), -0.04);
  EXPECT_LT(zone_depth(out.select(1, 0), z.zones).max().item<double>(), 0);  // person 1 was outside: untouched
  EXPECT_TRUE(torch::equal(out.select(1, 0), j.select(1, 0)));
}

void expect_plan_error(const std::string& text, const std::string& what, int64_t index = 0) {
  lf::test::TempDir d;
  const auto path = d.file("plan.json");
  std::ofstream(path) << text;
  try {
    read_plan(path, index);
    ADD_FAILURE() << "no error for " << text;
  } catch (const lf::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(Constraints, PlanFilesReadInInterControlsFormAndEachBadOneIsOneError) {
  lf::test::TempDir d;
  std::ofstream(d.file("p.json")) << R"([{"text_person1": "a", "steps": [[21, 17, 30, 40, 1, 0.07]]},
    {"steps": [[0, 0, 0, 10, 0, 0.5]], "zones": ["circle 1 2 0.5", "polygon 0 0 1 0 1 1"]}])";
  auto p = read_plan(d.file("p.json"), 1);
  EXPECT_EQ(p.plans, 2);
  ASSERT_EQ(p.constraints.contacts.size(), 1u);
  EXPECT_FALSE(p.constraints.contacts[0].together);
  ASSERT_EQ(p.constraints.zones.size(), 2u);
  EXPECT_EQ(p.constraints.zones[1].vertices.size(), 3u);
  EXPECT_EQ(read_plan(d.file("p.json"), 0).text_person1, "a");
  expect_plan_error(R"([{"steps": []}])", "plan index 3 is outside the file's 1 plan(s)", 3);
  expect_plan_error(R"({"steps": [[21, 17, 30, 40, 2, 0.07]]})", "steps[0][4] (type): got 2");
  expect_plan_error(R"({"steps": [[22, 17, 30, 40, 1, 0.07]]})", "expected SMPL-22 indices");
  expect_plan_error(R"({"steps": [[21, 17, 40, 30, 1, 0.07]]})", "expected 0 <= start_frame <= end_frame");
  expect_plan_error(R"({"steps": [[21, 17, 30, 40, 1]]})", "expected [joint_p1, joint_p2, start_frame");
  expect_plan_error(R"({"steps": [[21.5, 17, 30, 40, 1, 0.1]]})", "steps[0][0] (joint_p1): expected an integer");
  expect_plan_error(R"({"stepz": []})", "unknown key \"stepz\"");
  expect_plan_error(R"({"zones": ["square 1 2"]})", "expected \"circle X Z R\" or \"polygon");
  expect_plan_error(R"({"zones": ["polygon 0 0 1 1 2 2"]})", "enclose no area");
  EXPECT_THROW(parse_zone("circle 1 two 3", "zones[0]"), lf::Error);
  Constraints late;
  late.contacts = {{0, 0, 120, 130, true, 0.1}};
  EXPECT_THROW(check_constraints(late, 100, "plan"), lf::Error);
}

TEST(Constraints, ZonesFormatBackToWhatParsesAndOutlineTheirBoundary) {
  for (const char* text : {"circle 1.5 -2 0.25", "polygon 0 0 2 0 2 1.125"}) {
    const Zone z = parse_zone(text, "zone");
    EXPECT_EQ(format_zone(z), text);
    const Zone again = parse_zone(format_zone(z), "zone");
    EXPECT_EQ(again.circle, z.circle);
    EXPECT_EQ(again.vertices, z.vertices);
  }
  const auto ring = zone_outline(parse_zone("circle 1 2 0.5", "zone"), 24);
  ASSERT_EQ(ring.size(), 24u);
  for (const auto& q : ring) EXPECT_NEAR(std::hypot(q[0] - 1, q[1] - 2), 0.5, 1e-12);
  EXPECT_EQ(zone_outline(parse_zone("polygon 0 0 2 0 2 1", "zone")).size(), 3u);
}

}  // namespace
}  // namespace lf::guidance
