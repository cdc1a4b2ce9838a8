// lf/data/pairing.cpp — canonical starts, formations and the clearance check (see pairing.h).
#include "lf/data/pairing.h"

#include <algorithm>
#include <cmath>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/data/cleanup.h"
#include "lf/motion/skeleton.h"

namespace lf::data {

torch::Tensor canonical_start(const torch::Tensor& joints) {
  LF_CHECK(joints.dim() == 3 && joints.size(1) == motion::kNumJoints && joints.size(2) == 3 && joints.size(0) >= 1,
           "canonical_start: got joints of shape {}, expected (T, 22, 3)", shape_of(joints));
  auto j = joints.to(torch::kFloat64);
  auto f = facing_xz(j[0]);                                   // (3) frame-0 facing
  const double yaw = std::atan2(-f[0].item<double>(), f[2].item<double>());  // turns f onto +Z
  auto root = j[0][0];
  auto out = yaw_shift(j - torch::stack({root[0], torch::zeros({}, j.options()), root[2]}), yaw, 0, 0);
  out.select(-1, 1).sub_(out.select(-1, 1).min());
  return out;
}

torch::Tensor yaw_shift(const torch::Tensor& joints, double yaw, double x, double z) {
  LF_CHECK(joints.size(-1) == 3, "yaw_shift: got shape {}, expected (..., 3)", shape_of(joints));
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto px = joints.select(-1, 0), py = joints.select(-1, 1), pz = joints.select(-1, 2);
  return torch::stack({px * c + pz * s + x, py, -px * s + pz * c + z}, -1);
}

double facing_heading(const torch::Tensor& joints) {
  auto f = facing_xz(joints[0]);  // (3)
  return std::atan2(f[0].item<double>(), f[2].item<double>());
}

double travel_heading(const torch::Tensor& joints, double min_travel_m) {
  const int64_t T = joints.size(0);
  auto d = joints[T - 1][0] - joints[0][0];
  const double dx = d[0].item<double>(), dz = d[2].item<double>();
  return std::hypot(dx, dz) < min_travel_m ? facing_heading(joints) : std::atan2(dx, dz);
}

Placement formation_placement(Formation f, double distance, double side, double yaw_jitter) {
  switch (f) {
    case Formation::kSideBySide: return {yaw_jitter, side * distance, 0};
    case Formation::kFollowing: return {yaw_jitter, 0, -distance};
    case Formation::kFacing: return {kPi + yaw_jitter, 0, distance};
  }
  return {};
}

double min_capsule_gap(const torch::Tensor& a, const torch::Tensor& b, const motion::CapsuleSet& caps) {
  return motion::capsule_gaps(a, b, caps).min().item<double>();
}

std::optional<Pair> make_pair(const torch::Tensor& a, const torch::Tensor& b, const PairingOptions& o,
                              const motion::CapsuleSet& caps) {
  LF_CHECK(o.tries >= 1 && o.distance > 0 && o.distance_step_m >= 0, "make_pair: bad options (tries {}, distance {})",
           o.tries, o.distance);
  const int64_t T = std::min(a.size(0), b.size(0));
  auto pa = a.slice(0, 0, T).to(torch::kFloat64);
  auto pb = b.slice(0, 0, T).to(torch::kFloat64);
  const double ha = o.align_travel ? travel_heading(pa, o.min_travel_m) : facing_heading(pa);
  const double hb = o.align_travel ? travel_heading(pb, o.min_travel_m) : facing_heading(pb);
  auto ra = pa[0][0], rb = pb[0][0];
  // b with its frame-0 root at the origin (heights kept).
  auto b0 = pb - torch::stack({rb[0], torch::zeros({}, pb.options()), rb[2]});
  double d = o.distance;
  for (int64_t k = 0; k < o.tries; ++k, d += o.distance_step_m) {
    const auto pl = formation_placement(o.formation, d, o.side, o.yaw_jitter);
    // The offset (x lateral = +X of a +Z-facing frame, z ahead) turned by a's heading.
    const double c = std::cos(ha), s = std::sin(ha);
    const double ox = pl.x * c + pl.z * s, oz = -pl.x * s + pl.z * c;
    auto placed = yaw_shift(b0, ha - hb + pl.yaw, ra[0].item<double>() + ox, ra[2].item<double>() + oz);
    const double gap = min_capsule_gap(pa, placed, caps);
    if (gap >= o.clearance_m) return Pair{pa, placed, d, gap, k + 1};
  }
  return std::nullopt;
}

}  // namespace lf::data
