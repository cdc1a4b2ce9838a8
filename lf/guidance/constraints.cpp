#include "lf/guidance/constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "lf/core/error.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"
#include "lf/motion/temporal.h"

namespace lf::guidance {
namespace {

using lf::motion::kFeatDim;
using lf::motion::kNumJoints;
using lf::motion::kParents;
using lf::motion::kPersons;

constexpr double kTiny = 1e-9;       ///< guards a normalisation of a zero vector
constexpr double kNoRequest = 1e-7;  ///< a limb request below this (m) leaves the pose as it is
constexpr int64_t kZonePasses = 4;   ///< pushes out of the zones per step

/// Joints that move only with the body: the pelvis, spine, hips' and collars' roots of the chains.
bool chain_anchor(int64_t j) { return j == 0 || j == 1 || j == 2 || j == 9 || j == 13 || j == 14; }
bool has_chain(int64_t j) { return !(chain_anchor(j) || j == 3 || j == 6); }

/// [anchor, ..., joint] along kParents; empty for joints without a chain.
std::vector<int64_t> chain_of(int64_t joint) {
  if (!has_chain(joint)) return {};
  std::vector<int64_t> c{joint};
  while (!chain_anchor(c.back())) c.push_back(kParents[static_cast<size_t>(c.back())]);
  std::reverse(c.begin(), c.end());
  return c;
}

bool descends_from(int64_t j, int64_t ancestor) {
  for (int64_t a = kParents[static_cast<size_t>(j)]; a >= 0; a = kParents[static_cast<size_t>(a)])
    if (a == ancestor) return true;
  return false;
}

torch::Tensor unit(const torch::Tensor& v) { return v / v.norm(2, -1, true).clamp_min(kTiny); }

torch::Tensor horizontal(const torch::Tensor& v) {  // (..., 3) with y = 0
  auto h = v.clone();
  h.select(-1, 1).zero_();
  return h;
}

}  // namespace

torch::Tensor contact_violation(const torch::Tensor& joints, const std::vector<ContactRow>& rows, torch::Tensor* in_range) {
  LF_CHECK(joints.dim() == 5 && joints.size(1) == kPersons && joints.size(3) == kNumJoints && joints.size(4) == 3,
           "contact_violation: joints: got {}, expected (B, 2, T, 22, 3)", lf::detail::shape_str(joints.sizes().vec()));
  const int64_t T = joints.size(2);
  auto range = torch::zeros({static_cast<int64_t>(rows.size()), T}, torch::kBool);
  std::vector<torch::Tensor> per_row;
  for (size_t r = 0; r < rows.size(); ++r) {
    const auto& c = rows[r];
    const int64_t lo = std::min(c.start, T), hi = std::min(c.end + 1, T);
    if (hi > lo) range[static_cast<int64_t>(r)].slice(0, lo, hi).fill_(true);
    auto d = (joints.select(1, 1).select(2, c.joint2) - joints.select(1, 0).select(2, c.joint1)).norm(2, -1);  // (B, T)
    auto v = c.together ? (d - c.dist_m).clamp_min(0) : (c.dist_m - d).clamp_min(0);
    per_row.push_back(v * range[static_cast<int64_t>(r)].to(v.device(), v.scalar_type()));
  }
  if (in_range) *in_range = range;
  if (per_row.empty()) return torch::zeros({joints.size(0), 0, T}, joints.options());
  return torch::stack(per_row, 1);  // (B, R, T)
}

torch::Tensor zone_depth(const torch::Tensor& points, const std::vector<Zone>& zones, torch::Tensor* outward) {
  LF_CHECK(points.dim() >= 1 && points.size(-1) == 3, "zone_depth: points: got {}, expected (..., 3)",
           lf::detail::shape_str(points.sizes().vec()));
  const auto x = points.select(-1, 0), z = points.select(-1, 2);
  auto best = torch::full_like(x, -std::numeric_limits<double>::infinity());
  auto out_x = torch::zeros_like(x), out_z = torch::zeros_like(x);
  for (const auto& zone : zones) {
    torch::Tensor depth, ox, oz;
    if (zone.circle) {
      auto dx = x - zone.cx, dz = z - zone.cz;
      auto r = torch::sqrt(dx * dx + dz * dz);
      depth = zone.radius - r;
      auto safe = r.clamp_min(kTiny);
      ox = torch::where(r > kTiny, dx / safe, torch::ones_like(dx));  // at the centre: out along +x
      oz = torch::where(r > kTiny, dz / safe, torch::zeros_like(dz));
    } else {
      auto nearest = torch::full_like(x, std::numeric_limits<double>::infinity());
      auto nx = torch::zeros_like(x), nz = torch::zeros_like(x);  // from the nearest edge point to the point
      auto inside = torch::zeros_like(x, torch::kBool);
      const size_t n = zone.vertices.size();
      for (size_t i = 0; i < n; ++i) {
        const auto& a = zone.vertices[i];
        const auto& b = zone.vertices[(i + 1) % n];
        const double ex = b[0] - a[0], ez = b[1] - a[1], len2 = ex * ex + ez * ez;
        auto t = (((x - a[0]) * ex + (z - a[1]) * ez) / len2).clamp(0, 1);
        auto px = x - (a[0] + t * ex), pz = z - (a[1] + t * ez);
        auto d = torch::sqrt(px * px + pz * pz);
        auto closer = d < nearest;
        nearest = torch::where(closer, d, nearest);
        nx = torch::where(closer, px, nx);
        nz = torch::where(closer, pz, nz);
        // Crossing-number test, vectorised over the points (a horizontal edge never crosses).
        const double ez_safe = ez != 0 ? ez : 1.0;
        inside = inside ^ (((z < a[1]) != (z < b[1])) & (x < a[0] + (z - a[1]) * ex / ez_safe));
      }
      depth = torch::where(inside, nearest, -nearest);
      auto safe = nearest.clamp_min(kTiny);
      auto sign = torch::where(inside, -torch::ones_like(x), torch::ones_like(x));  // inside: out is toward the edge
      ox = sign * nx / safe;
      oz = sign * nz / safe;
    }
    auto deeper = depth > best;
    best = torch::where(deeper, depth, best);
    out_x = torch::where(deeper, ox, out_x);
    out_z = torch::where(deeper, oz, out_z);
  }
  if (outward) *outward = torch::stack({out_x, torch::zeros_like(out_x), out_z}, -1);
  return best;
}

torch::Tensor reach(const torch::Tensor& poses, int64_t joint, const torch::Tensor& target, int64_t iters) {
  LF_CHECK(poses.dim() == 3 && poses.size(1) == kNumJoints && poses.size(2) == 3 && target.dim() == 2 &&
               target.size(0) == poses.size(0) && target.size(1) == 3 && joint >= 0 && joint < kNumJoints,
           "reach: poses {} / target {} / joint {}: expected (N, 22, 3), (N, 3) and a joint in [0, 22)",
           lf::detail::shape_str(poses.sizes().vec()), lf::detail::shape_str(target.sizes().vec()), joint);
  const auto chain = chain_of(joint);
  if (chain.size() < 2) return poses;
  const size_t m = chain.size() - 1;
  std::vector<torch::Tensor> p, len;  // p: (N, 3) per chain joint; len: (N, 1) per bone
  for (auto j : chain) p.push_back(poses.select(1, j));
  for (size_t i = 0; i < m; ++i) len.push_back((p[i + 1] - p[i]).norm(2, -1, true));
  const auto root = p[0];
  for (int64_t it = 0; it < iters; ++it) {
    p[m] = target;
    for (size_t i = m; i-- > 0;) p[i] = p[i + 1] + len[i] * unit(p[i] - p[i + 1]);
    p[0] = root;
    for (size_t i = 0; i < m; ++i) p[i + 1] = p[i] + len[i] * unit(p[i + 1] - p[i]);
  }
  auto out = poses.clone();
  for (size_t i = 1; i <= m; ++i) out.select(1, chain[i]).copy_(p[i]);
  const auto moved = p[m] - poses.select(1, joint);  // the joint's children follow it rigidly
  for (int64_t d = 0; d < kNumJoints; ++d)
    if (descends_from(d, joint)) out.select(1, d).add_(moved);
  return out;
}

ConstraintTerm::ConstraintTerm(ConstraintConfig cfg, Constraints constraints, lf::motion::Normalizer normalizer,
                               const std::vector<int64_t>& timestep_map, int64_t diffusion_steps, int64_t leader)
    : cfg_(std::move(cfg)), c_(std::move(constraints)), norm_(std::move(normalizer)), leader_(leader) {
  cfg_.validate();
  LF_CHECK(leader >= -1 && leader <= 1, "constraints: leader: got {}, expected -1, 0 or 1", leader);
  in_window_ = window_steps(cfg_.window, cfg_.window_unit, timestep_map, diffusion_steps);
}

torch::Tensor ConstraintTerm::edit(const torch::Tensor& joints) const {
  LF_CHECK(joints.dim() == 5 && joints.size(1) == kPersons && joints.size(3) == kNumJoints,
           "constraints: joints: got {}, expected (B, 2, T, 22, 3)", lf::detail::shape_str(joints.sizes().vec()));
  const double w = cfg_.weight;
  auto P = joints.clone();                                   // (B, 2, T, 22, 3)
  auto body = torch::zeros({P.size(0), kPersons, P.size(2), 3}, P.options());  // (B, 2, T, 3)
  auto limb = torch::zeros_like(P);                           // (B, 2, T, 22, 3) requested joint moves
  const double bs0 = leader_ == 0 ? 0.0 : leader_ == 1 ? 1.0 : 0.5;
  const double bs1 = 1.0 - bs0;
  std::set<std::pair<int64_t, int64_t>> requested;  // (person, joint) moved by a chain
  torch::Tensor range;
  auto viol = contact_violation(P, c_.contacts, &range);       // (B, R, T)
  range = range.to(P.device(), P.scalar_type());
  for (size_t r = 0; r < c_.contacts.size(); ++r) {
    const auto& c = c_.contacts[r];
    auto v = P.select(1, 1).select(2, c.joint2) - P.select(1, 0).select(2, c.joint1);  // (B, T, 3) from j1 to j2
    auto amount = (w * viol.select(1, static_cast<int64_t>(r))).unsqueeze(-1);         // (B, T, 1)
    auto delta = (c.together ? 1.0 : -1.0) * amount * unit(v);  // joint1's move toward (apart: away from) joint2
    auto d_body = cfg_.body_share * horizontal(delta);
    auto d_limb = delta - d_body;
    body.select(1, 0).add_(bs0 * d_body);
    body.select(1, 1).sub_(bs1 * d_body);
    for (int64_t p : {0, 1}) {
      const int64_t j = p == 0 ? c.joint1 : c.joint2;
      const double sign = p == 0 ? 0.5 : -0.5;
      if (has_chain(j)) {
        limb.select(1, p).select(2, j).add_(sign * d_limb);
        requested.insert({p, j});
      } else {
        body.select(1, p).add_(sign * horizontal(d_limb));  // a pelvis / spine row moves the body
      }
    }
  }
  if (!c_.contacts.empty() && cfg_.min_root_distance > 0) {
    // Pelvises apart (InterControl's collision term), except where a row brings the trunks together.
    auto free = torch::ones({P.size(2)}, P.options());  // (T)
    for (size_t r = 0; r < c_.contacts.size(); ++r) {
      const auto& c = c_.contacts[r];
      if (c.together && !has_chain(c.joint1) && !has_chain(c.joint2))
        free.masked_fill_(range[static_cast<int64_t>(r)] > 0, 0);
    }
    auto v = horizontal(P.select(1, 1).select(2, 0) - P.select(1, 0).select(2, 0));  // (B, T, 3) p1 -> p2 pelvis
    auto gap = (cfg_.min_root_distance - v.norm(2, -1, true)).clamp_min(0) * free.view({1, -1, 1});
    auto apart = 0.5 * w * gap * unit(v);
    body.select(1, 0).sub_(2 * bs0 * apart);  // the shares of the body moves: a guided leader's goes to its partner
    body.select(1, 1).add_(2 * bs1 * apart);
  }
  auto smooth = [&](const torch::Tensor& x) {  // over frames (dim 2)
    return cfg_.smooth_sigma > 0 ? lf::motion::gaussian_filter(x, cfg_.smooth_sigma, 2) : x;
  };
  P.add_(smooth(body).unsqueeze(3));
  // Zones: push each person out along its deepest joint's outward direction; a few passes, since
  // the next joint in may lie elsewhere.
  for (int64_t pass = 0; pass < (c_.zones.empty() ? 0 : kZonePasses); ++pass) {
    auto push = torch::zeros_like(body);  // (B, 2, T, 3)
    for (int64_t p : {0, 1}) {
      torch::Tensor out;
      auto depth = (zone_depth(P.select(1, p), c_.zones, &out) + cfg_.zone_margin).clamp_min(0);  // (B, T, 22)
      auto deepest = std::get<1>(depth.max(-1, true));                                          // (B, T, 1)
      auto d = depth.gather(-1, deepest);                                                        // (B, T, 1)
      auto dir = out.gather(2, deepest.unsqueeze(-1).expand({-1, -1, 1, 3})).squeeze(2);        // (B, T, 3)
      push.select(1, p).copy_(w * d * dir);
    }
    P.add_(smooth(push).unsqueeze(3));
  }
  limb = smooth(limb);
  const int64_t B = P.size(0), T = P.size(2);
  for (const auto& pj : requested) {
    const int64_t p = pj.first, j = pj.second;
    auto req = limb.select(1, p).select(2, j);                 // (B, T, 3)
    auto poses = P.select(1, p);                               // (B, T, 22, 3)
    auto moved = reach(poses.reshape({B * T, kNumJoints, 3}), j, (poses.select(2, j) + req).reshape({B * T, 3}))
                     .view({B, T, kNumJoints, 3});
    auto active = (req.norm(2, -1) > kNoRequest).view({B, T, 1, 1});
    P.select(1, p).copy_(torch::where(active, moved, poses));
  }
  return P;
}

void ConstraintTerm::after_model(lf::diffusion::StepState& s) {
  if (c_.empty() || s.k < cfg_.min_step || s.k >= static_cast<int64_t>(in_window_.size()) || !in_window_[s.k]) return;
  LF_CHECK(s.x0.dim() == 3 && s.x0.size(2) == kPersons * kFeatDim, "constraints: x0: got {}, expected (B, T, {})",
           lf::detail::shape_str(s.x0.sizes().vec()), kPersons * kFeatDim);
  const int64_t B = s.x0.size(0), T = s.x0.size(1);
  if (norm_.mean().device() != s.x0.device()) norm_ = norm_.to(s.x0.device());  // once per device
  const auto& norm = norm_;
  auto feat = norm.denormalize(s.x0.view({B, T, kPersons, kFeatDim}));  // (B, T, 2, 262)
  auto J = lf::motion::positions(feat).permute({0, 2, 1, 3, 4});         // (B, 2, T, 22, 3)
  auto J2 = edit(J);
  auto delta = torch::zeros_like(feat);                                  // (B, T, 2, 262)
  lf::motion::positions(delta).copy_((J2 - J).permute({0, 2, 1, 3, 4}));
  auto dx0 = (delta / norm.std()).view({B, T, kPersons * kFeatDim});     // (B, T, 524) normalised
  auto x0 = s.x0 + dx0;
  if (cfg_.carry_edit) s.x_t = s.x_t + dx0 * std::sqrt(s.alpha_bar);
  // Contact error (mean over covered row-frames) and frames in a zone, before and after: one read.
  auto measure = [&](const torch::Tensor& j) {
    torch::Tensor range;
    auto v = contact_violation(j, c_.contacts, &range);                   // (B, R, T)
    auto covered = range.to(v.device(), v.scalar_type()).sum() * B;
    auto err = c_.contacts.empty() ? torch::zeros({}, j.options()) : v.sum() / covered.clamp_min(1);
    auto inside = c_.zones.empty() ? torch::zeros({}, j.options())
                                   : (zone_depth(j, c_.zones) > 0).any(-1).sum().to(j.scalar_type());
    return torch::stack({err, inside});
  };
  auto sums = torch::stack({measure(J), measure(J2)}).to(torch::kCPU, torch::kFloat64);
  auto a = sums.accessor<double, 2>();
  auto st = StepStats::at("constraints", s.iteration, s.k, s.t);
  st.optimised = true;
  st.loss_before = a[0][0];
  st.loss_after = a[1][0];
  st.collision_frames_before = static_cast<int64_t>(a[0][1]);
  st.collision_frames_after = static_cast<int64_t>(a[1][1]);
  stats_.push_back(st);
  s.x0 = x0;
}

}  // namespace lf::guidance
