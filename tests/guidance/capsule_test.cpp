// tests/guidance/capsule_test.cpp — segment distance vs brute force, gradients of the capsule
// distance and the KSA losses, penetration on a real pose and its translated copy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lf/core/error.h"
#include "lf/motion/capsule.h"
#include "lf/guidance/ksa_losses.h"
#include "lf/guidance/ksa_objective.h"
#include "lf/io/npy.h"
#include "tests/support/testing.h"

namespace lg = lf::guidance;
using torch::indexing::Slice;

namespace {

const char* kPosePath =
    "data/two_person/cmu_18_01_19_01_walk_shake_hands/derived_smpl22_approx/person1_18_01.npy";

torch::Tensor v3(double x, double y, double z) { return torch::tensor({x, y, z}, torch::kFloat64); }

/// Min distance between two segments by dense grid sampling of (s, t) ∈ [0,1]², zooming 6 times
/// around the grid minimum (the distance is convex in (s, t), so the zoom cannot lose the minimum).
double brute_distance(const torch::Tensor& p0, const torch::Tensor& p1, const torch::Tensor& q0,
                      const torch::Tensor& q1) {
  constexpr int64_t kN = 201;
  constexpr int kLevels = 6;
  constexpr double kWindowCells = 4;
  double s_lo = 0, s_hi = 1, t_lo = 0, t_hi = 1, best = 0;
  for (int level = 0; level < kLevels; ++level) {
    auto s = torch::linspace(s_lo, s_hi, kN, torch::kFloat64).view({kN, 1, 1});
    auto t = torch::linspace(t_lo, t_hi, kN, torch::kFloat64).view({1, kN, 1});
    auto d = ((p0 + s * (p1 - p0)) - (q0 + t * (q1 - q0))).norm(2, -1);  // (kN, kN)
    int64_t arg = d.argmin().item<int64_t>();
    best = d.min().item<double>();
    double sb = s_lo + (s_hi - s_lo) * static_cast<double>(arg / kN) / (kN - 1);
    double tb = t_lo + (t_hi - t_lo) * static_cast<double>(arg % kN) / (kN - 1);
    double hs = kWindowCells * (s_hi - s_lo) / (kN - 1), ht = kWindowCells * (t_hi - t_lo) / (kN - 1);
    s_lo = std::max(0.0, sb - hs), s_hi = std::min(1.0, sb + hs);
    t_lo = std::max(0.0, tb - ht), t_hi = std::min(1.0, tb + ht);
  }
  return best;
}

struct Seg4 {
  torch::Tensor p0, p1, q0, q1;
};

std::vector<Seg4> special_cases() {
  std::vector<Seg4> c;
  c.push_back({v3(0, 0, 0), v3(1, 0, 0), v3(0, 1, 0), v3(1, 1, 0)});           // parallel, overlapping
  c.push_back({v3(0, 0, 0), v3(1, 0, 0), v3(2, 0.5, 0), v3(3, 0.5, 0)});       // parallel, disjoint
  c.push_back({v3(0, 0, 0), v3(1, 0, 0), v3(1, 0.3, 0), v3(0, 0.3, 0)});       // anti-parallel
  c.push_back({v3(-1, 0, 0), v3(1, 0, 0), v3(0, -1, 0), v3(0, 1, 0)});         // crossing (d = 0)
  c.push_back({v3(-1, 0, 0), v3(1, 0, 0), v3(0, -1, 0.2), v3(0, 1, 0.2)});     // skew, crossing in projection
  c.push_back({v3(0, 0, 0), v3(1, 0, 0), v3(0.5, 0, 0), v3(2, 0, 0)});         // collinear overlapping
  c.push_back({v3(0, 0, 0), v3(1, 0, 0), v3(1.5, 0, 0), v3(2, 0, 0)});         // collinear disjoint
  c.push_back({v3(0.3, 0.4, 0), v3(0.3, 0.4, 0), v3(0, 0, 0), v3(1, 0, 0)});   // first zero-length
  c.push_back({v3(0, 0, 0), v3(1, 1, 0), v3(2, 0, 1), v3(2, 0, 1)});           // second zero-length
  c.push_back({v3(0.1, 0.2, 0.3), v3(0.1, 0.2, 0.3), v3(1, 1, 1), v3(1, 1, 1)});  // both zero-length
  c.push_back({v3(0, 0, 0), v3(1, 0, 0), v3(0.5, 0.2, -0.3), v3(0.5, 0.2, 0.4)});  // perpendicular, interior
  return c;
}

}  // namespace

TEST(SegmentDistance, SpecialCasesMatchBruteForce) {
  auto cases = special_cases();
  std::vector<torch::Tensor> p0, p1, q0, q1;
  for (const auto& c : cases) {
    p0.push_back(c.p0), p1.push_back(c.p1), q0.push_back(c.q0), q1.push_back(c.q1);
  }
  // Batched over the leading dim in one call.
  auto d = lf::motion::segment_distance(torch::stack(p0), torch::stack(p1), torch::stack(q0), torch::stack(q1));  // (N)
  ASSERT_EQ(d.sizes(), torch::IntArrayRef({static_cast<int64_t>(cases.size())}));
  const std::vector<double> exact = {1.0, std::sqrt(1.0 + 0.25), 0.3, 0.0, 0.2, 0.0, 0.5, 0.4,
                                     std::sqrt(3.0), std::sqrt(0.81 + 0.64 + 0.49), 0.2};
  for (size_t i = 0; i < cases.size(); ++i) {
    double bf = brute_distance(cases[i].p0, cases[i].p1, cases[i].q0, cases[i].q1);
    EXPECT_NEAR(d[i].item<double>(), bf, 1e-4) << "case " << i;
    EXPECT_NEAR(d[i].item<double>(), exact[i], 1e-4) << "case " << i;
  }
  EXPECT_FALSE(torch::isnan(d).any().item<bool>());
}

TEST(SegmentDistance, RandomMatchBruteForceAndFloat32) {
  torch::manual_seed(0);
  constexpr int64_t kCases = 40;
  auto x = torch::randn({4, kCases, 3}, torch::kFloat64);
  auto d = lf::motion::segment_distance(x[0], x[1], x[2], x[3]);  // (kCases)
  auto d32 = lf::motion::segment_distance(x[0].to(torch::kFloat32), x[1].to(torch::kFloat32), x[2].to(torch::kFloat32),
                                  x[3].to(torch::kFloat32));
  double max_err = 0;
  for (int64_t i = 0; i < kCases; ++i)
    max_err = std::max(max_err, std::abs(d[i].item<double>() - brute_distance(x[0][i], x[1][i], x[2][i], x[3][i])));
  EXPECT_LT(max_err, 1e-4);
  EXPECT_TRUE(lf::test::AllClose(d32.to(torch::kFloat64), d, 1e-5));
  // Broadcasting: one segment against all others.
  auto db = lf::motion::segment_distance(x[0][0], x[1][0], x[2], x[3]);
  ASSERT_EQ(db.size(0), kCases);
  EXPECT_NEAR(db[5].item<double>(), lf::motion::segment_distance(x[0][0], x[1][0], x[2][5], x[3][5]).item<double>(), 1e-12);
}

TEST(SegmentDistance, GradientsFiniteAndCorrect) {
  torch::manual_seed(1);
  auto x = torch::randn({4, 6, 3}, torch::kFloat64);
  auto w = torch::rand({6}, torch::kFloat64) + 0.5;
  auto f = [&](const torch::Tensor& y) { return (lf::motion::segment_distance(y[0], y[1], y[2], y[3]) * w).sum(); };
  EXPECT_LT(lf::test::gradcheck_error(f, x), 1e-6);
  // Degenerate inputs (parallel, crossing, zero-length) give finite gradients.
  for (const auto& c : special_cases()) {
    auto y = torch::stack({c.p0, c.p1, c.q0, c.q1}).requires_grad_(true);
    auto g = torch::autograd::grad({lf::motion::segment_distance(y[0], y[1], y[2], y[3])}, {y})[0];
    EXPECT_TRUE(torch::isfinite(g).all().item<bool>());
  }
}

TEST(CapsuleConfig, RadiiAndValidation) {
  lf::motion::CapsuleConfig cfg;
  auto r = cfg.bone_radii();
  ASSERT_EQ(r.size(0), 21);
  EXPECT_DOUBLE_EQ(r[lf::motion::kHeadBone].item<double>(), 0.10);
  cfg.head_radius = 0.12;
  EXPECT_DOUBLE_EQ(cfg.bone_radii()[lf::motion::kHeadBone].item<double>(), 0.12);
  EXPECT_EQ(lf::motion::bones()[lf::motion::kHeadBone], lf::motion::Bone(12, 15));
  cfg.radii.pop_back();
  EXPECT_THROW(cfg.validate(), lf::Error);
}

class PenetrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    LF_REQUIRE_SHARED();
    pose_ = lf::io::read_npy(lf::test::shared_path(kPosePath)).to(torch::kFloat64);  // (76, 22, 3)
  }
  torch::Tensor pose_;
};

TEST_F(PenetrationTest, FarCopyHasNoPenetration) {
  auto a = pose_.index({Slice(0, 30)});  // (30, 22, 3)
  auto b = a + v3(2.0, 0, 0);
  lf::motion::CapsuleConfig cfg;
  auto p = lf::motion::penetration(a, b, cfg);
  ASSERT_EQ(p.depth_per_frame.sizes(), torch::IntArrayRef({30}));
  EXPECT_EQ(p.depth_per_frame.abs().max().item<double>(), 0.0);
  EXPECT_FALSE(p.colliding.any().item<bool>());
  auto s = lf::motion::summarize(p);
  EXPECT_EQ(s.frames, 30);
  EXPECT_EQ(s.penetrating_frames, 0);
  EXPECT_EQ(s.max_depth_m, 0.0);
  EXPECT_EQ(lg::capsule_hinge_loss(a, b, cfg, 0.05).item<double>(), 0.0);
  // The gaps themselves: at least 2 m minus the body's x extent minus two radii.
  EXPECT_GT(lf::motion::capsule_gaps(a, b, cfg).min().item<double>(), 1.0);
}

TEST_F(PenetrationTest, NearCopyPenetratesEveryFrame) {
  auto frame0 = pose_[0].unsqueeze(0).expand({10, 22, 3});
  auto a = torch::cat({frame0, pose_.index({Slice(0, 40)})});  // (50, 22, 3): frame 0 repeated, then the clip
  auto b = a + v3(0.1, 0, 0);
  lf::motion::CapsuleConfig cfg;
  auto p = lf::motion::penetration(a, b, cfg);
  // Each bone is 0.1 m from its own copy, so depth >= 2·0.14 − 0.1 (thickest bone, 0.14 m); <= 0.28.
  EXPECT_TRUE(p.colliding.all().item<bool>());
  EXPECT_GE(p.depth_per_frame.min().item<double>(), 0.18 - 1e-6);
  EXPECT_LE(p.depth_per_frame.max().item<double>(), 0.28);
  auto s = lf::motion::summarize(p);
  EXPECT_EQ(s.penetrating_frames, 50);
  EXPECT_DOUBLE_EQ(s.penetrating_ratio, 1.0);
  EXPECT_GE(s.max_depth_m, 0.18 - 1e-6);
  // Batched: the same result with a leading batch dim.
  auto pb = lf::motion::penetration(torch::stack({a, a + v3(2, 0, 0)}), torch::stack({b, b}), cfg);
  EXPECT_TRUE(lf::test::AllClose(pb.depth_per_frame[0], p.depth_per_frame, 1e-12));
  EXPECT_FALSE(pb.colliding[1].any().item<bool>());
}

TEST_F(PenetrationTest, BadShapesThrow) {
  lf::motion::CapsuleConfig cfg;
  EXPECT_THROW(lf::motion::penetration(pose_.index({Slice(), Slice(0, 21)}), pose_, cfg), lf::Error);
  EXPECT_THROW(lg::joint_hinge_loss(pose_, pose_.index({Slice(0, 3)}), 0.2), lf::Error);
  EXPECT_THROW(lg::joint_hinge_loss(pose_, pose_, -0.1), lf::Error);
}

TEST_F(PenetrationTest, CapsuleHingeGradcheck) {
  torch::manual_seed(2);
  auto a = pose_.index({Slice(0, 2)});
  auto b = a + v3(0.25, 0, 0.05) + 0.02 * torch::randn_like(a);
  lf::motion::CapsuleConfig cfg;
  auto mask = torch::tensor({1.0, 0.5}, torch::kFloat64);
  auto f = [&](const torch::Tensor& y) { return lg::capsule_hinge_loss(y[0], y[1], cfg, 0.05, mask); };
  auto x = torch::stack({a, b});
  ASSERT_GT(f(x).item<double>(), 0.0);
  EXPECT_LT(lf::test::gradcheck_error(f, x), 1e-5);
}

TEST(KsaLosses, JointHingeValuesMaskAndGradient) {
  constexpr int64_t kT = 3;
  auto a = torch::zeros({kT, 22, 3}, torch::kFloat64);
  auto b = a + v3(0.1, 0, 0);
  // Every joint 0.1 m apart, δ = 0.3: 22 joints × (0.2)² per frame.
  EXPECT_NEAR(lg::joint_hinge_loss(a, b, 0.3).item<double>(), kT * 22 * 0.04, 1e-9);
  EXPECT_NEAR(lg::joint_hinge_loss(a, b, 0.05).item<double>(), 0.0, 1e-12);
  auto mask = torch::tensor({true, false, true});
  EXPECT_NEAR(lg::joint_hinge_loss(a, b, 0.3, mask).item<double>(), 2 * 22 * 0.04, 1e-9);
  torch::manual_seed(3);
  auto ja = 0.3 * torch::randn({kT, 22, 3}, torch::kFloat64);
  auto jb = ja + 0.2 * torch::randn({kT, 22, 3}, torch::kFloat64);
  auto f = [&](const torch::Tensor& y) { return lg::joint_hinge_loss(y[0], y[1], 0.3); };
  auto x = torch::stack({ja, jb});
  ASSERT_GT(f(x).item<double>(), 0.0);
  EXPECT_LT(lf::test::gradcheck_error(f, x), 1e-6);
  // Coincident joints: finite gradient.
  auto y = torch::stack({a, a}).requires_grad_(true);
  auto g = torch::autograd::grad({lg::joint_hinge_loss(y[0], y[1], 0.3)}, {y})[0];
  EXPECT_TRUE(torch::isfinite(g).all().item<bool>());
}

TEST(KsaLosses, VelocitySimilarityValuesAndGradient) {
  constexpr int64_t kT = 6;
  torch::manual_seed(4);
  auto a = torch::cumsum(0.03 * torch::randn({kT, 22, 3}, torch::kFloat64), 0);
  // Same velocities -> cosine ≈ 1 per term; opposite -> ≈ −1; sum over (T−1)·22 terms.
  const double n = (kT - 1) * 22;
  EXPECT_NEAR(lg::velocity_similarity_loss(a, a + 1.0).item<double>(), n, 0.05 * n);
  EXPECT_NEAR(lg::velocity_similarity_loss(a, -a).item<double>(), -n, 0.05 * n);
  EXPECT_NEAR(lg::velocity_similarity_loss(a, a + 1.0, {}, 1e-15).item<double>(), n, 1e-6);
  // Perpendicular velocities (x vs z motion) -> 0.
  auto t = torch::arange(kT, torch::kFloat64).view({kT, 1, 1}) * 0.05;
  auto px = torch::zeros({kT, 22, 3}, torch::kFloat64), pz = torch::zeros({kT, 22, 3}, torch::kFloat64);
  px.select(2, 0).copy_(t.view({kT, 1}).expand({kT, 22}));
  pz.select(2, 2).copy_(t.view({kT, 1}).expand({kT, 22}));
  EXPECT_NEAR(lg::velocity_similarity_loss(px, pz).item<double>(), 0.0, 1e-12);
  // Mask: velocity t counts only where frames t−1 and t are on; frames 0..2 on -> 2 velocities.
  auto mask = torch::tensor({true, true, true, false, false, false});
  EXPECT_NEAR(lg::velocity_similarity_loss(a, a + 1.0, mask, 1e-15).item<double>(), 2 * 22, 1e-6);
  auto b = a + 0.02 * torch::randn_like(a);
  auto f = [&](const torch::Tensor& y) { return lg::velocity_similarity_loss(y[0], y[1]); };
  EXPECT_LT(lf::test::gradcheck_error(f, torch::stack({a, b})), 1e-5);
}

// --------------------------------------------- the adapter objective's closed-form gradient

TEST_F(PenetrationTest, RigidOffsetGradientIsAutogradsOfTheThreeLosses) {
  torch::manual_seed(5);
  constexpr int64_t kT = 8;
  auto ja = pose_.index({Slice(0, kT)}).unsqueeze(0).repeat({2, 1, 1, 1});         // (2, T, 22, 3)
  auto jb = ja + v3(0.2, 0, 0.05) + 0.02 * torch::randn_like(ja);                  // overlapping
  jb[1] = jb[1] + v3(0.1, 0, -0.1);
  auto frames = torch::tensor({{true, true, false, true, true, true, true, false},
                               {true, true, true, true, false, true, true, true}});  // (2, T)
  lf::motion::CapsuleSet caps(lf::motion::CapsuleConfig{}, ja.device(), ja.scalar_type());
  const lg::KsaWeights w{0.25, 0.03, 0.7};
  lg::RigidOffsetObjective objective(ja, jb, frames, caps, w);
  auto loss = [&](const torch::Tensor& o) {  // the adapter's S(o), through autograd
    auto b = jb + o.unsqueeze(-2);
    return lg::joint_hinge_loss(ja, b, w.delta, frames) + lg::capsule_hinge_loss(ja, b, caps, w.capsule_margin, frames) +
           w.lambda_velocity * lg::velocity_similarity_loss(ja, b, frames);
  };
  for (int trial = 0; trial < 3; ++trial) {
    auto o = (0.05 * trial * torch::randn({2, kT, 3}, torch::kFloat64)).requires_grad_(true);
    auto l = loss(o);
    ASSERT_GT(lg::capsule_hinge_loss(ja, jb + o.detach().unsqueeze(-2), caps, w.capsule_margin, frames).item<double>(), 0);
    auto g_auto = torch::autograd::grad({l}, {o})[0];
    auto g = objective.grad(o.detach());
    EXPECT_LT((g - g_auto).abs().max().item<double>(), 1e-9 * std::max(1.0, g_auto.abs().max().item<double>()))
        << "trial " << trial;
    // Frames off in the mask get no joint/capsule gradient: frame 2 of sample 0 has both
    // neighbouring velocities off too (frame 2 off), so its gradient is exactly 0.
    EXPECT_EQ(g[0][2].abs().max().item<double>(), 0.0);
  }
  // λ = 0 drops the velocity term: the gradient is that of the two hinges only.
  lg::RigidOffsetObjective hinges(ja, jb, frames, caps, {w.delta, w.capsule_margin, 0.0});
  auto o = torch::zeros({2, kT, 3}, torch::kFloat64).requires_grad_(true);
  auto b = jb + o.unsqueeze(-2);
  auto l = lg::joint_hinge_loss(ja, b, w.delta, frames) + lg::capsule_hinge_loss(ja, b, caps, w.capsule_margin, frames);
  EXPECT_LT((hinges.grad(o.detach()) - torch::autograd::grad({l}, {o})[0]).abs().max().item<double>(), 1e-9);
  EXPECT_THROW(objective.grad(torch::zeros({2, kT - 1, 3}, torch::kFloat64)), lf::Error);
  EXPECT_THROW(lg::RigidOffsetObjective(ja, jb, frames.narrow(1, 0, 4), caps, w), lf::Error);
  // The hinged velocity term (velocity_margin > -1) is autograd's of the hinged loss too, and only
  // the terms above the margin count.
  const lg::KsaWeights wm{0.25, 0.03, 0.7, 0.2};
  lg::RigidOffsetObjective hinged(ja, jb, frames, caps, wm);
  for (int trial = 0; trial < 3; ++trial) {
    auto o2 = (0.05 * (trial + 1) * torch::randn({2, kT, 3}, torch::kFloat64)).requires_grad_(true);
    auto b2 = jb + o2.unsqueeze(-2);
    auto l2 = lg::joint_hinge_loss(ja, b2, wm.delta, frames) + lg::capsule_hinge_loss(ja, b2, caps, wm.capsule_margin, frames) +
              wm.lambda_velocity * lg::velocity_similarity_loss(ja, b2, frames, lg::kVelocityCosEps, wm.velocity_margin);
    auto g_auto = torch::autograd::grad({l2}, {o2})[0];
    EXPECT_LT((hinged.grad(o2.detach()) - g_auto).abs().max().item<double>(),
              1e-9 * std::max(1.0, g_auto.abs().max().item<double>())) << "hinged trial " << trial;
  }
}

TEST(VelocitySimilarity, TheMarginPenalisesOnlyNearCopies) {
  // Person b walks exactly like a (cos = 1 everywhere), against it (cos = -1), or across (cos = 0).
  auto t = torch::arange(6, torch::kFloat64).view({6, 1, 1});
  auto a = torch::cat({t * 0.05, torch::zeros({6, 1, 1}, torch::kFloat64), torch::zeros({6, 1, 1}, torch::kFloat64)}, -1)
               .expand({6, 22, 3}).contiguous();                                         // (T, 22, 3) along +x
  auto across = a.index_select(-1, torch::tensor({2, 1, 0}));                           // along +z
  const double n = 5 * 22;
  EXPECT_NEAR(lg::velocity_similarity_loss(a, a + 1.0, {}, 1e-15, 0.9).item<double>(), 0.1 * n, 1e-6);
  EXPECT_EQ(lg::velocity_similarity_loss(a, -a, {}, 1e-15, 0.9).item<double>(), 0.0);  // no reward for opposing
  EXPECT_EQ(lg::velocity_similarity_loss(a, across, {}, 1e-15, 0.9).item<double>(), 0.0);
  EXPECT_NEAR(lg::velocity_similarity_loss(a, -a, {}, 1e-15, -1).item<double>(), -n, 1e-6);  // plain cosines
}

TEST(SegmentDistance, SegmentPairsGiveTheClosestPointsOfSegmentDistance) {
  // closest() on c = d1·r, f = d2·r reproduces segment_distance's parameters: the distance of the
  // closest points equals segment_distance (which is sqrt(d² + 1e-12)), for the special cases and
  // random segments.
  torch::manual_seed(6);
  std::vector<Seg4> cases = special_cases();
  for (int i = 0; i < 20; ++i)
    cases.push_back({torch::randn({3}, torch::kFloat64), torch::randn({3}, torch::kFloat64),
                     torch::randn({3}, torch::kFloat64), torch::randn({3}, torch::kFloat64)});
  for (const auto& c : cases) {
    auto d1 = c.p1 - c.p0, d2 = c.q1 - c.q0, r = c.p0 - c.q0;
    auto st = lf::motion::SegmentPairs(d1, d2).closest((d1 * r).sum(-1), (d2 * r).sum(-1));
    auto dist = ((c.p0 + st.first * d1) - (c.q0 + st.second * d2)).norm(2, -1).item<double>();
    EXPECT_NEAR(std::sqrt(dist * dist + 1e-12), lf::motion::segment_distance(c.p0, c.p1, c.q0, c.q1).item<double>(), 1e-12);
    EXPECT_NEAR(dist, brute_distance(c.p0, c.p1, c.q0, c.q1), 1e-6);
  }
}
