// lf/data/bvh_export.cpp — SMPL-22 joints -> BVH (skeleton fit, rotation solve, text writer).
#include "lf/data/bvh_export.h"

#include <cmath>
#include <functional>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/io/atomic_file.h"
#include "lf/motion/skeleton.h"

namespace lf::data {
namespace {

using motion::kNumJoints;
using motion::kParents;
constexpr double kEps = 1e-9;
constexpr int kKabschIters = 4;       ///< alternations of (offsets <- mean, frames <- Kabsch)
constexpr double kEndSiteFraction = 0.5;  ///< End Site = this fraction of the leaf joint's own offset

/// Joints with several children: (joint, x-axis from child a minus child b, y-axis child).
struct Hub {
  int joint, left, right, up;
};
constexpr Hub kHubs[] = {{0, 1, 2, 3}, {9, 13, 14, 12}};
bool is_hub(int j) { return j == 0 || j == 9; }

/// Rest direction (unit, rest frame: facing +Z, Y up, left at +X) of joint j's offset, for
/// children of single-child joints.
std::array<double, 3> rest_direction(int j, const std::string& rest) {
  const bool down = rest == "apose_down";
  switch (j) {
    case 4: case 5: case 7: case 8: return {0, -1, 0};           // knees, ankles
    case 10: case 11: return {0, 0, 1};                         // feet point forward
    case 6: case 9: case 15: return {0, 1, 0};                  // spine2, spine3, head
    case 16: case 18: case 20: return down ? std::array<double, 3>{0, -1, 0} : std::array<double, 3>{1, 0, 0};
    case 17: case 19: case 21: return down ? std::array<double, 3>{0, -1, 0} : std::array<double, 3>{-1, 0, 0};
    default: LF_INTERNAL_ASSERT(false, "joint {} has no template direction", j);
  }
  return {};
}

torch::Tensor normalize(const torch::Tensor& v) {  // (..., 3)
  return v / v.norm(2, -1, true).clamp_min(kEps);
}

/// Frames from two vectors: x along a, y = b orthogonalised, z = x cross y. (T, 3, 3), columns.
torch::Tensor frame_from(const torch::Tensor& a, const torch::Tensor& b) {
  auto x = normalize(a);
  auto y = normalize(b - (b * x).sum(-1, true) * x);
  auto z = torch::cross(x, y, -1);
  return torch::stack({x, y, z}, -1);
}

/// Least-squares rotation R (T, 3, 3) with R a_k ~ b_k: a (K, 3) rest vectors, b (T, K, 3).
torch::Tensor kabsch(const torch::Tensor& a, const torch::Tensor& b) {
  auto h = torch::einsum("ki,tkj->tij", {a, b});  // (T, 3, 3) = sum_k a_k b_k^T
  auto usv = torch::linalg_svd(h, false);
  auto u = std::get<0>(usv), vh = std::get<2>(usv);
  auto v = vh.transpose(-1, -2);
  auto d = torch::det(torch::matmul(v, u.transpose(-1, -2)));  // (T)
  auto fix = torch::ones({h.size(0), 3}, h.options());
  fix.select(1, 2).copy_(d.sign());
  return torch::matmul(v * fix.unsqueeze(1), u.transpose(-1, -2));
}

/// Smallest rotation taking unit u (T, 3) to unit v (T, 3): Rodrigues, (T, 3, 3). Antiparallel
/// vectors turn about an axis perpendicular to u.
torch::Tensor swing(const torch::Tensor& u, const torch::Tensor& v) {
  auto axis = torch::cross(u, v, -1);
  auto s = axis.norm(2, -1), c = (u * v).sum(-1);
  auto perp = torch::cross(u, torch::tensor({1.0, 0.0, 0.0}, u.options()).expand_as(u), -1);
  auto perp2 = torch::cross(u, torch::tensor({0.0, 0.0, 1.0}, u.options()).expand_as(u), -1);
  perp = torch::where(perp.norm(2, -1, true) > 0.1, perp, perp2);
  auto k = torch::where((s > 1e-8).unsqueeze(-1), axis / s.clamp_min(kEps).unsqueeze(-1), normalize(perp));
  auto angle = torch::atan2(s, c);  // (T)
  auto K = torch::zeros({u.size(0), 3, 3}, u.options());
  K.select(1, 0).select(1, 1).copy_(-k.select(1, 2));
  K.select(1, 0).select(1, 2).copy_(k.select(1, 1));
  K.select(1, 1).select(1, 0).copy_(k.select(1, 2));
  K.select(1, 1).select(1, 2).copy_(-k.select(1, 0));
  K.select(1, 2).select(1, 0).copy_(-k.select(1, 1));
  K.select(1, 2).select(1, 1).copy_(k.select(1, 0));
  auto eye = torch::eye(3, u.options()).expand({u.size(0), 3, 3});
  auto sa = angle.sin().view({-1, 1, 1}), ca = angle.cos().view({-1, 1, 1});
  return eye + sa * K + (1 - ca) * torch::matmul(K, K);
}

/// R = Rz(z) Rx(x) Ry(y) -> degrees (T, 3) as (z, x, y), unwrapped along the frames.
torch::Tensor euler_zxy(const torch::Tensor& r) {
  auto r01 = r.select(1, 0).select(1, 1), r11 = r.select(1, 1).select(1, 1), r21 = r.select(1, 2).select(1, 1);
  auto r20 = r.select(1, 2).select(1, 0), r22 = r.select(1, 2).select(1, 2);
  auto r10 = r.select(1, 1).select(1, 0), r00 = r.select(1, 0).select(1, 0);
  auto x = torch::asin(r21.clamp(-1, 1));
  auto gimbal = (1 - r21.abs()) < 1e-10;
  auto z = torch::where(gimbal, torch::atan2(r10, r00), torch::atan2(-r01, r11));
  auto y = torch::where(gimbal, torch::zeros_like(x), torch::atan2(-r20, r22));
  auto e = torch::stack({z, x, y}, -1) * (180.0 / kPi);  // (T, 3)
  auto acc = e.accessor<double, 2>();
  for (int64_t t = 1; t < e.size(0); ++t)
    for (int c = 0; c < 3; ++c) acc[t][c] += 360.0 * std::round((acc[t - 1][c] - acc[t][c]) / 360.0);
  return e;
}

std::vector<std::vector<int>> children() {
  std::vector<std::vector<int>> ch(kNumJoints);
  for (int j = 1; j < kNumJoints; ++j) ch[kParents[j]].push_back(j);
  return ch;
}

void check_joints(const torch::Tensor& j, const char* what) {
  LF_CHECK(j.defined() && j.dim() == 3 && j.size(0) >= 1 && j.size(1) == kNumJoints && j.size(2) == 3,
           "{}: joints have shape {}, expected (T, 22, 3) with T >= 1", what,
           j.defined() ? lf::detail::shape_str(j.sizes().vec()) : std::string("(undefined)"));
  LF_CHECK(j.is_floating_point() && torch::isfinite(j).all().item<bool>(),
           "{}: joints must be finite floating-point values", what);
}

}  // namespace

BvhFit fit_bvh(const torch::Tensor& joints_in, const BvhExportOptions& opt) {
  check_joints(joints_in, "BVH export");
  LF_CHECK(opt.rest == "tpose" || opt.rest == "apose_down", "BVH export: rest = \"{}\", expected tpose or apose_down",
           opt.rest);
  const auto p = joints_in.to(torch::kFloat64).contiguous();  // (T, 22, 3)
  const int64_t T = p.size(0);
  const auto ch = children();
  std::vector<torch::Tensor> rec(kNumJoints), world(kNumJoints);  // (T, 3), (T, 3, 3)
  BvhFit fit;
  auto obs = [&](int j) { return p.select(1, j); };  // (T, 3)

  for (int j = 0; j < kNumJoints; ++j) {
    const int par = kParents[j];
    if (j == 0) rec[0] = obs(0);
    if (is_hub(j)) {
      const Hub& h = j == 0 ? kHubs[0] : kHubs[1];
      // Observed child vectors from the (reconstructed) hub position; the root may also move.
      std::vector<torch::Tensor> bv;
      for (int c : ch[j]) bv.push_back(obs(c) - rec[j]);
      auto b = torch::stack(bv, 1);  // (T, K, 3)
      auto w = frame_from(obs(h.left) - obs(h.right), obs(h.up) - rec[j]);  // (T, 3, 3)
      torch::Tensor a, shift = torch::zeros({T, 3}, p.options());
      for (int it = 0; it < kKabschIters; ++it) {
        // Offsets: mean of the child vectors in the joint's frame; then refit the frames.
        a = torch::einsum("tji,tkj->tki", {w, b}).mean(0);  // (K, 3)
        if (j == 0) {
          // Rigid fit of {pelvis, children} (pelvis local 0) with translation: spreads the residual.
          auto pts_a = torch::cat({torch::zeros({1, 3}, p.options()), a});                    // (K+1, 3)
          auto pts_b = torch::cat({torch::zeros({T, 1, 3}, p.options()), b}, 1);            // (T, K+1, 3)
          auto ca = pts_a.mean(0), cb = pts_b.mean(1);                                        // (3), (T, 3)
          w = kabsch(pts_a - ca, pts_b - cb.unsqueeze(1));
          shift = cb - torch::matmul(w, ca.view({3, 1})).squeeze(-1);  // new root - observed pelvis
          b = torch::stack(bv, 1) - shift.unsqueeze(1);
        } else {
          w = kabsch(a, b);
        }
      }
      a = torch::einsum("tji,tkj->tki", {w, b}).mean(0);
      if (j == 0) rec[0] = obs(0) + shift;
      world[j] = w;
      for (size_t k = 0; k < ch[j].size(); ++k) {
        const int c = ch[j][k];
        for (int d = 0; d < 3; ++d) fit.offsets[c][d] = a[k][d].item<double>();
        rec[c] = rec[j] + torch::matmul(w, a[k].view({3, 1})).squeeze(-1);
      }
    } else if (ch[j].size() == 1) {
      const int c = ch[j][0];
      const auto dir = rest_direction(c, opt.rest);
      const double len = (obs(c) - obs(j)).norm(2, -1).mean().item<double>();
      auto u = torch::matmul(world[par], torch::tensor({dir[0], dir[1], dir[2]}, p.options()).view({3, 1})).squeeze(-1);
      auto v = normalize(obs(c) - rec[j]);
      world[j] = torch::matmul(swing(u, v), world[par]);
      for (int d = 0; d < 3; ++d) fit.offsets[c][d] = dir[d] * len;
      rec[c] = rec[j] + len * v;
    } else {
      world[j] = world[par];  // leaf: no rotation of its own
    }
  }
  fit.root_position = rec[0];
  std::vector<torch::Tensor> eul;
  for (int j = 0; j < kNumJoints; ++j) {
    auto local = j == 0 ? world[0] : torch::matmul(world[kParents[j]].transpose(-1, -2), world[j]);
    eul.push_back(euler_zxy(local.contiguous()));
  }
  fit.euler_zxy = torch::stack(eul, 1);  // (T, 22, 3)
  return fit;
}

std::string bvh_text(const torch::Tensor& joints, const BvhExportOptions& opt) {
  LF_CHECK(joints.defined() && (joints.dim() == 3 || joints.dim() == 4),
           "BVH export: joints have shape {}, expected (T, 22, 3) or (P, T, 22, 3)",
           joints.defined() ? lf::detail::shape_str(joints.sizes().vec()) : std::string("(undefined)"));
  LF_CHECK(opt.fps > 0 && std::isfinite(opt.fps), "BVH export: fps = {}, expected > 0", opt.fps);
  LF_CHECK(opt.precision >= 1 && opt.precision <= 12, "BVH export: precision = {}, expected 1..12", opt.precision);
  const auto all = joints.dim() == 3 ? joints.unsqueeze(0) : joints;  // (P, T, 22, 3)
  const int64_t P = all.size(0);
  LF_CHECK(opt.prefixes.empty() || static_cast<int64_t>(opt.prefixes.size()) == P,
           "BVH export: {} name prefixes for {} characters", opt.prefixes.size(), P);
  std::vector<BvhFit> fits;
  for (int64_t i = 0; i < P; ++i) fits.push_back(fit_bvh(all[i], opt));
  const auto ch = children();
  const int prec = opt.precision;
  std::string out = "HIERARCHY\n";
  for (int64_t i = 0; i < P; ++i) {
    const std::string prefix = !opt.prefixes.empty() ? opt.prefixes[i] : P > 1 ? fmt::format("p{}_", i + 1) : "";
    // Depth-first, children in index order: the order of the motion columns below.
    std::function<void(int, int)> emit = [&](int j, int depth) {
      const std::string ind(static_cast<size_t>(depth) * 2, ' ');
      const auto& o = fits[i].offsets[j];
      out += fmt::format("{}{} {}{}\n{}{{\n", ind, j == 0 ? "ROOT" : "JOINT", prefix, motion::kJointNames[j], ind);
      out += fmt::format("{}  OFFSET {:.{}f} {:.{}f} {:.{}f}\n", ind, o[0], prec, o[1], prec, o[2], prec);
      out += fmt::format("{}  CHANNELS {}\n", ind,
                         j == 0 ? "6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
                                : "3 Zrotation Xrotation Yrotation");
      for (int c : ch[j]) emit(c, depth + 1);
      if (ch[j].empty()) {
        const double f = kEndSiteFraction;
        out += fmt::format("{}  End Site\n{}  {{\n{}    OFFSET {:.{}f} {:.{}f} {:.{}f}\n{}  }}\n", ind, ind, ind,
                           o[0] * f, prec, o[1] * f, prec, o[2] * f, prec, ind);
      }
      out += ind + "}\n";
    };
    emit(0, 0);
  }
  const int64_t T = all.size(1);
  out += fmt::format("MOTION\nFrames: {}\nFrame Time: {:.8f}\n", T, 1.0 / opt.fps);
  std::vector<int> order;  // depth-first joint order
  std::function<void(int)> dfs = [&](int j) {
    order.push_back(j);
    for (int c : ch[j]) dfs(c);
  };
  dfs(0);
  std::vector<torch::TensorAccessor<double, 2>> roots;
  std::vector<torch::TensorAccessor<double, 3>> eulers;
  for (auto& f : fits) roots.push_back(f.root_position.accessor<double, 2>()), eulers.push_back(f.euler_zxy.accessor<double, 3>());
  const double scale = std::pow(10.0, prec);
  auto num = [&](double v) {  // rounded to the written precision, without "-0.000000"
    v = std::round(v * scale) / scale;
    return fmt::format("{:.{}f} ", v == 0 ? 0.0 : v, prec);
  };
  for (int64_t t = 0; t < T; ++t) {
    std::string line;
    for (int64_t i = 0; i < P; ++i) {
      for (int d = 0; d < 3; ++d) line += num(roots[i][t][d]);
      for (int j : order)
        for (int d = 0; d < 3; ++d) line += num(eulers[i][t][j][d]);
    }
    line.back() = '\n';
    out += line;
  }
  return out;
}

void write_bvh(const std::string& path, const torch::Tensor& joints, const BvhExportOptions& opt) {
  io::write_file_atomic(path, bvh_text(joints, opt));
}

}  // namespace lf::data
