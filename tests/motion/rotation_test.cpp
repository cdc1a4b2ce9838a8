// Tests of lf/motion/rotation: round trips, agreement between quaternion / matrix / 6D / Euler /
// axis-angle forms, and finite-difference gradients.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>

#include "lf/core/error.h"
#include "lf/motion/rotation.h"
#include "tests/support/testing.h"

namespace lm = lf::motion;
using lf::test::AllClose;

namespace {

constexpr double kPi = 3.14159265358979323846;

class Rotation : public lf::test::SeedingFixture {};

/// Random unit quaternions, w >= 0, including some near 180 degrees (w ~ 0) so that every
/// branch of matrix_to_quat is exercised.
torch::Tensor random_quats(int64_t n) {
  auto q = torch::randn({n, 4}, torch::kFloat64);
  q.slice(0, 0, n / 4).select(1, 0).mul_(1e-3);
  q = q / q.norm(2, -1, true);
  return torch::where(q.slice(-1, 0, 1) < 0, -q, q);
}

torch::Tensor matvec(const torch::Tensor& R, const torch::Tensor& v) {
  return torch::matmul(R, v.unsqueeze(-1)).squeeze(-1);
}

}  // namespace

TEST_F(Rotation, QuatMatrixQuatRoundTrip) {
  auto q = random_quats(256);
  auto R = lm::quat_to_matrix(q);
  auto eye = torch::eye(3, torch::kFloat64).expand({256, 3, 3});
  EXPECT_TRUE(AllClose(torch::matmul(R, R.transpose(-1, -2)), eye, 1e-12));
  EXPECT_TRUE(AllClose(torch::det(R), torch::ones({256}, torch::kFloat64), 1e-12));
  EXPECT_TRUE(AllClose(lm::matrix_to_quat(R), q, 1e-10));
  // float32 works too
  EXPECT_TRUE(AllClose(lm::matrix_to_quat(R.to(torch::kFloat32)), q.to(torch::kFloat32), 2e-6));
}

TEST_F(Rotation, QrotMatchesMatrixAndQmulComposes) {
  auto q = random_quats(64), r = random_quats(64);
  auto v = torch::randn({64, 3}, torch::kFloat64);
  EXPECT_TRUE(AllClose(lm::qrot(q, v), matvec(lm::quat_to_matrix(q), v), 1e-12));
  EXPECT_TRUE(AllClose(lm::quat_to_matrix(lm::qmul(q, r)),
                       torch::matmul(lm::quat_to_matrix(q), lm::quat_to_matrix(r)), 1e-12));
  EXPECT_TRUE(AllClose(lm::qrot(lm::qinv(q), lm::qrot(q, v)), v, 1e-12));
  // broadcasting: one quaternion over (64, 5) vectors
  auto vs = torch::randn({64, 5, 3}, torch::kFloat64);
  auto one = lm::qrot(q.slice(0, 3, 4).reshape({4}), vs);
  EXPECT_TRUE(AllClose(one, matvec(lm::quat_to_matrix(q[3]), vs), 1e-12));
}

TEST_F(Rotation, QbetweenRotatesV0OntoV1) {
  auto v0 = torch::randn({32, 3}, torch::kFloat64) * 3, v1 = torch::randn({32, 3}, torch::kFloat64);
  auto q = lm::qbetween(v0, v1);
  EXPECT_TRUE(AllClose(q.norm(2, -1), torch::ones({32}, torch::kFloat64), 1e-12));
  auto u0 = v0 / v0.norm(2, -1, true), u1 = v1 / v1.norm(2, -1, true);
  EXPECT_TRUE(AllClose(lm::qrot(q, u0), u1, 1e-10));
  // the InterGen face-+Z case: forward +X is turned onto +Z by -90 degrees about +Y
  auto qx = lm::qbetween(torch::tensor({{1.0, 0.0, 0.0}}), torch::tensor({{0.0, 0.0, 1.0}}));
  EXPECT_TRUE(AllClose(qx, torch::tensor({{std::sqrt(0.5), 0.0, -std::sqrt(0.5), 0.0}}), 1e-7));
}

TEST_F(Rotation, SixDRoundTripAndLayout) {
  auto R = lm::quat_to_matrix(random_quats(128));
  auto d = lm::matrix_to_rot6d(R);
  ASSERT_EQ(d.sizes(), (torch::IntArrayRef{128, 6}));
  // d = [R00, R01, R10, R11, R20, R21]
  EXPECT_EQ(d[5][1].item<double>(), R[5][0][1].item<double>());
  EXPECT_EQ(d[5][4].item<double>(), R[5][2][0].item<double>());
  EXPECT_TRUE(AllClose(lm::rot6d_to_matrix(d), R, 1e-12));
  // a perturbed 6D: 6D -> matrix -> 6D -> matrix is a fixed point and c0's direction is kept
  auto dn = d + 0.1 * torch::randn_like(d);
  auto Rn = lm::rot6d_to_matrix(dn);
  EXPECT_TRUE(AllClose(torch::matmul(Rn, Rn.transpose(-1, -2)), torch::eye(3, torch::kFloat64).expand({128, 3, 3}), 1e-12));
  EXPECT_TRUE(AllClose(lm::rot6d_to_matrix(lm::matrix_to_rot6d(Rn)), Rn, 1e-12));
  auto c0 = torch::stack({dn.select(1, 0), dn.select(1, 2), dn.select(1, 4)}, -1);
  EXPECT_TRUE(AllClose(Rn.select(-1, 0), c0 / c0.norm(2, -1, true), 1e-12));
  EXPECT_TRUE(AllClose(lm::rot6d_to_matrix(lm::rot6d_identity(torch::kFloat64)), torch::eye(3, torch::kFloat64), 0));
}

TEST_F(Rotation, EulerFollowsChannelOrder) {
  // ZXY with 90 degrees about Z only: x axis -> y axis
  auto R = lm::euler_to_matrix(torch::tensor({90.0, 0.0, 0.0}, torch::kFloat64), "ZXY", true);
  EXPECT_TRUE(AllClose(matvec(R, torch::tensor({1.0, 0.0, 0.0}, torch::kFloat64)),
                       torch::tensor({0.0, 1.0, 0.0}, torch::kFloat64), 1e-12));
  // R = R_a(a0) R_b(a1) R_c(a2): compare against quaternions composed with qmul
  auto ang = torch::randn({16, 3}, torch::kFloat64);
  for (std::string order : {"XYZ", "ZXY", "yzx", "ZYX", "XZX"}) {
    auto axis_q = [&](char ax, const torch::Tensor& a) {
      auto aa = torch::zeros({16, 3}, torch::kFloat64);
      int k = std::toupper(ax) - 'X';
      aa.select(1, k).copy_(a);
      return lm::axis_angle_to_quat(aa);
    };
    auto q = lm::qmul(lm::qmul(axis_q(order[0], ang.select(1, 0)), axis_q(order[1], ang.select(1, 1))),
                      axis_q(order[2], ang.select(1, 2)));
    EXPECT_TRUE(AllClose(lm::euler_to_matrix(ang, order), lm::quat_to_matrix(q), 1e-12)) << order;
  }
  EXPECT_THROW(lm::euler_to_matrix(ang, "XYW"), lf::Error);
  EXPECT_THROW(lm::euler_to_matrix(ang, "XY"), lf::Error);
}

TEST_F(Rotation, AxisAngleRoundTripAndSmallAngles) {
  auto axis = torch::randn({32, 3}, torch::kFloat64);
  axis = axis / axis.norm(2, -1, true);
  auto angle = torch::rand({32, 1}, torch::kFloat64) * (kPi - 0.01);
  auto aa = axis * angle;
  EXPECT_TRUE(AllClose(lm::quat_to_axis_angle(lm::axis_angle_to_quat(aa)), aa, 1e-10));
  // Rodrigues vs quaternion for a rotation about Y
  auto Ry = lm::axis_rotation_matrix('Y', torch::tensor(0.7, torch::kFloat64));
  EXPECT_TRUE(AllClose(lm::axis_angle_to_matrix(torch::tensor({0.0, 0.7, 0.0}, torch::kFloat64)), Ry, 1e-12));
  EXPECT_TRUE(AllClose(lm::quat_to_matrix(lm::quat_from_yaw(torch::tensor(0.7, torch::kFloat64))), Ry, 1e-12));
  // zero and tiny vectors: identity, finite
  auto tiny = torch::tensor({{0.0, 0.0, 0.0}, {1e-9, 0.0, 0.0}}, torch::kFloat64);
  EXPECT_TRUE(AllClose(lm::axis_angle_to_matrix(tiny), torch::eye(3, torch::kFloat64).expand({2, 3, 3}), 1e-8));
}

TEST_F(Rotation, GradientsMatchFiniteDifferences) {
  auto W = torch::randn({5, 3, 3}, torch::kFloat64);
  auto d6 = lm::matrix_to_rot6d(lm::quat_to_matrix(random_quats(5))) + 0.2 * torch::randn({5, 6}, torch::kFloat64);
  double e6 = lf::test::gradcheck_error([&](const torch::Tensor& x) { return (lm::rot6d_to_matrix(x) * W).sum(); }, d6);
  EXPECT_LT(e6, 1e-6) << "rot6d_to_matrix";

  auto qv = torch::cat({random_quats(5), torch::randn({5, 3}, torch::kFloat64)}, -1);  // (5, 7)
  auto Wv = torch::randn({5, 3}, torch::kFloat64);
  double eq = lf::test::gradcheck_error(
      [&](const torch::Tensor& x) { return (lm::qrot(x.slice(-1, 0, 4), x.slice(-1, 4, 7)) * Wv).sum(); }, qv);
  EXPECT_LT(eq, 1e-6) << "qrot";

  double em = lf::test::gradcheck_error([&](const torch::Tensor& x) { return (lm::quat_to_matrix(x) * W).sum(); },
                                        random_quats(5));
  EXPECT_LT(em, 1e-6) << "quat_to_matrix";
  double ee = lf::test::gradcheck_error(
      [&](const torch::Tensor& x) { return (lm::euler_to_matrix(x, "ZXY") * W).sum(); },
      torch::randn({5, 3}, torch::kFloat64));
  EXPECT_LT(ee, 1e-6) << "euler_to_matrix";
  RecordProperty("gradcheck_rot6d", fmt::format("{:.3e}", e6));
  RecordProperty("gradcheck_qrot", fmt::format("{:.3e}", eq));
  RecordProperty("gradcheck_quat_to_matrix", fmt::format("{:.3e}", em));
  RecordProperty("gradcheck_euler", fmt::format("{:.3e}", ee));
}

TEST_F(Rotation, ShapeErrorsAreReported) {
  EXPECT_THROW(lm::qrot(torch::zeros({4}), torch::zeros({2})), lf::Error);
  EXPECT_THROW(lm::rot6d_to_matrix(torch::zeros({3, 5})), lf::Error);
  EXPECT_THROW(lm::matrix_to_quat(torch::zeros({3, 2})), lf::Error);
}
