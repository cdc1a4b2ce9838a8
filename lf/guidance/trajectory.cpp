// lf/guidance/trajectory.cpp — Trajectory constructors (dense, waypoints, polyline, motion) and
// linear resampling. Arithmetic is done in double on small per-frame arrays, then stored float32.
#include "lf/guidance/trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "lf/core/error.h"
#include "lf/guidance/trajectory_detail.h"
#include "lf/motion/features.h"

namespace lf::guidance {
namespace {

constexpr double kCatmullRomAlpha = 0.5;  // centripetal
/// Knot spacing floor, so coincident neighbouring waypoints do not divide by zero.
constexpr double kMinKnotSpacing = 1e-9;
/// Time / distance slack when deciding whether a frame lies inside a span.
constexpr double kSpanEps = 1e-9;

using detail::Rows;
using detail::Vec3;

Vec3 lerp(const Vec3& a, const Vec3& b, double w) {
  return {a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w, a[2] + (b[2] - a[2]) * w};
}
Vec3 blend(const Vec3& a, double wa, const Vec3& b, double wb) {
  return {a[0] * wa + b[0] * wb, a[1] * wa + b[1] * wb, a[2] * wa + b[2] * wb};
}
double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// Barry–Goldman evaluation of the centripetal Catmull–Rom segment p1 -> p2 at s in [0, 1].
Vec3 catmull_rom(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double s) {
  const double d12 = std::pow(dist(p1, p2), kCatmullRomAlpha);
  if (d12 < kMinKnotSpacing) return p1;  // a pause: both ends coincide
  if (s == 0.0) return p1;  // exact at the waypoints (the blends are exact only up to rounding)
  if (s == 1.0) return p2;
  const double d01 = std::max(std::pow(dist(p0, p1), kCatmullRomAlpha), kMinKnotSpacing);
  const double d23 = std::max(std::pow(dist(p2, p3), kCatmullRomAlpha), kMinKnotSpacing);
  const double k0 = -d01, k1 = 0.0, k2 = d12, k3 = d12 + d23;
  const double u = s * d12;
  const Vec3 a1 = blend(p0, (k1 - u) / (k1 - k0), p1, (u - k0) / (k1 - k0));
  const Vec3 a2 = blend(p1, (k2 - u) / (k2 - k1), p2, (u - k1) / (k2 - k1));
  const Vec3 a3 = blend(p2, (k3 - u) / (k3 - k2), p3, (u - k2) / (k3 - k2));
  const Vec3 b1 = blend(a1, (k2 - u) / (k2 - k0), a2, (u - k0) / (k2 - k0));
  const Vec3 b2 = blend(a2, (k3 - u) / (k3 - k1), a3, (u - k1) / (k3 - k1));
  return blend(b1, (k2 - u) / (k2 - k1), b2, (u - k1) / (k2 - k1));
}

void check_frames_fps(int64_t frames, double fps, const char* ctx) {
  LF_CHECK(frames == kNaturalLength || frames >= 1,
           "{}: frames must be >= 1 (or kNaturalLength = -1), got {}", ctx, frames);
  LF_CHECK(std::isfinite(fps) && fps > 0, "{}: fps must be a positive number, got {}", ctx, fps);
}

}  // namespace

namespace detail {

Rows to_rows(const torch::Tensor& pts, const std::string& ctx, const std::string& field,
             std::vector<std::array<bool, 3>>* given) {
  LF_CHECK(pts.defined() && pts.dim() == 2 && (pts.size(1) == 2 || pts.size(1) == 3),
           "{}: {} must have shape (N, 2) for (x, z) or (N, 3) for (x, y, z), got {}", ctx, field,
           pts.defined() ? lf::detail::shape_str(pts.sizes().vec()) : std::string("undefined"));
  LF_CHECK(pts.size(0) >= 1, "{}: {} is empty (expected at least 1 row)", ctx, field);
  LF_CHECK(pts.is_floating_point(), "{}: {} must be float32 or float64, got {}", ctx, field,
           std::string(c10::toString(pts.scalar_type())));
  const auto p = pts.to(torch::kCPU, torch::kFloat64).contiguous();
  const auto acc = p.accessor<double, 2>();
  const bool planar = pts.size(1) == 2;
  Rows rows(static_cast<size_t>(pts.size(0)));
  if (given) given->assign(rows.size(), {true, !planar, true});
  for (int64_t i = 0; i < pts.size(0); ++i) {
    for (int64_t c = 0; c < pts.size(1); ++c)
      LF_CHECK(std::isfinite(acc[i][c]), "{}: {} row {} column {} is {} (expected a finite number)",
               ctx, field, i, c, acc[i][c]);
    rows[i] = planar ? Vec3{acc[i][0], 0.0, acc[i][1]} : Vec3{acc[i][0], acc[i][1], acc[i][2]};
  }
  return rows;
}

Trajectory make(const Rows& rows, const std::vector<std::array<bool, 3>>& mask) {
  LF_INTERNAL_ASSERT(rows.size() == mask.size() && !rows.empty(), "rows {} vs mask {}",
                     rows.size(), mask.size());
  const auto n = static_cast<int64_t>(rows.size());
  Trajectory t;
  t.points = torch::empty({n, 3}, torch::kFloat32);  // (T, 3)
  t.mask = torch::empty({n, 3}, torch::kBool);       // (T, 3)
  auto pa = t.points.accessor<float, 2>();
  auto ma = t.mask.accessor<bool, 2>();
  for (int64_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      pa[i][c] = static_cast<float>(rows[i][c]);
      ma[i][c] = mask[i][c];
    }
  return t;
}

}  // namespace detail

torch::Tensor Trajectory::frame_mask() const { return mask.any(1); }  // (T)

Trajectory resample(const Trajectory& traj, int64_t frames) {
  LF_CHECK(frames >= 1, "resample: frames must be >= 1, got {}", frames);
  LF_CHECK_SHAPE(traj.points, {-1, 3}, "resample: points");
  LF_CHECK_SHAPE(traj.mask, {traj.points.size(0), 3}, "resample: mask");
  const int64_t n = traj.points.size(0);
  LF_CHECK(n >= 1, "resample: the trajectory is empty");
  const auto p = traj.points.to(torch::kCPU, torch::kFloat64).contiguous();
  const auto m = traj.mask.to(torch::kCPU, torch::kBool).contiguous();
  const auto pa = p.accessor<double, 2>();
  const auto ma = m.accessor<bool, 2>();
  Rows rows(static_cast<size_t>(frames));
  std::vector<std::array<bool, 3>> mask(static_cast<size_t>(frames));
  for (int64_t j = 0; j < frames; ++j) {
    const double pos = frames == 1 ? 0.0 : static_cast<double>(j) * (n - 1) / (frames - 1);
    int64_t i0 = std::min<int64_t>(static_cast<int64_t>(std::floor(pos)), n - 1);
    double w = pos - static_cast<double>(i0);
    if (w < kSpanEps || i0 == n - 1) w = 0.0;
    const int64_t i1 = w == 0.0 ? i0 : i0 + 1;
    for (int c = 0; c < 3; ++c) {
      rows[j][c] = pa[i0][c] + (pa[i1][c] - pa[i0][c]) * w;
      mask[j][c] = ma[i0][c] && ma[i1][c];
    }
  }
  return detail::make(rows, mask);
}

Trajectory from_dense(const torch::Tensor& pts, int64_t frames, const torch::Tensor& mask) {
  check_frames_fps(frames, kDefaultFps, "from_dense");
  std::vector<std::array<bool, 3>> given;
  const Rows rows = detail::to_rows(pts, "from_dense", "points", &given);
  if (mask.defined()) {
    const int64_t n = pts.size(0);
    const bool per_row = mask.dim() == 1 && mask.size(0) == n;
    LF_CHECK(mask.scalar_type() == torch::kBool &&
                 (per_row || (mask.dim() == 2 && mask.size(0) == n && mask.size(1) == pts.size(1))),
             "from_dense: mask must be bool of shape ({}) or ({}, {}), got {} {}", n, n,
             pts.size(1), std::string(c10::toString(mask.scalar_type())),
             lf::detail::shape_str(mask.sizes().vec()));
    const auto m = mask.to(torch::kCPU).contiguous();
    const bool planar = pts.size(1) == 2;
    for (int64_t i = 0; i < n; ++i) {
      if (per_row) {
        if (!m[i].item<bool>()) given[i] = {false, false, false};
        continue;
      }
      const auto row = m[i];
      given[i][0] = given[i][0] && row[0].item<bool>();
      given[i][1] = given[i][1] && (planar ? false : row[1].item<bool>());
      given[i][2] = given[i][2] && row[planar ? 1 : 2].item<bool>();
    }
  }
  Trajectory t = detail::make(rows, given);
  if (frames == kNaturalLength || frames == t.frames()) return t;
  return resample(t, frames);
}

Trajectory from_waypoints(const torch::Tensor& times_s, const torch::Tensor& pts, int64_t frames,
                          double fps) {
  const char* ctx = "from_waypoints";
  check_frames_fps(frames, fps, ctx);
  const Rows p = detail::to_rows(pts, ctx, "points", nullptr);
  const auto k = static_cast<int64_t>(p.size());
  LF_CHECK(k >= 2, "{}: need at least 2 waypoints, got {}", ctx, k);
  LF_CHECK(times_s.defined() && times_s.dim() == 1 && times_s.size(0) == k,
           "{}: times must have shape ({}) (one per waypoint), got {}", ctx, k,
           times_s.defined() ? lf::detail::shape_str(times_s.sizes().vec()) : "undefined");
  const auto tt = times_s.to(torch::kCPU, torch::kFloat64).contiguous();
  std::vector<double> t(tt.data_ptr<double>(), tt.data_ptr<double>() + k);
  for (int64_t i = 0; i < k; ++i) {
    LF_CHECK(std::isfinite(t[i]), "{}: times[{}] is {} (expected a finite number of seconds)", ctx,
             i, t[i]);
    LF_CHECK(i == 0 || t[i] > t[i - 1],
             "{}: times must be strictly increasing, got times[{}] = {} after times[{}] = {}", ctx,
             i, t[i], i - 1, t[std::max<int64_t>(i - 1, 0)]);
  }
  LF_CHECK(t[0] >= 0, "{}: times[0] must be >= 0 seconds, got {}", ctx, t[0]);
  if (frames == kNaturalLength)
    frames = static_cast<int64_t>(std::floor(t[k - 1] * fps + kSpanEps)) + 1;

  // Neighbours with reflected end points: P(-1) = 2 P0 - P1, P(K) = 2 P(K-1) - P(K-2).
  auto at = [&](int64_t i) -> Vec3 {
    if (i < 0) return blend(p[0], 2.0, p[1], -1.0);
    if (i >= k) return blend(p[k - 1], 2.0, p[k - 2], -1.0);
    return p[i];
  };
  Rows rows(static_cast<size_t>(frames));
  std::vector<std::array<bool, 3>> mask(static_cast<size_t>(frames));
  const bool planar = pts.size(1) == 2;
  for (int64_t f = 0; f < frames; ++f) {
    const double time = static_cast<double>(f) / fps;
    if (time < t[0] - kSpanEps || time > t[k - 1] + kSpanEps) {
      rows[f] = time < t[0] ? p[0] : p[k - 1];
      mask[f] = {false, false, false};
      continue;
    }
    // Segment i with t[i] <= time < t[i+1] (the last segment includes its end).
    int64_t i = std::upper_bound(t.begin(), t.end(), time) - t.begin() - 1;
    i = std::clamp<int64_t>(i, 0, k - 2);
    double s = std::clamp((time - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0);
    if (std::abs(time - t[i]) <= kSpanEps) s = 0.0;
    if (std::abs(time - t[i + 1]) <= kSpanEps) s = 1.0;
    rows[f] = catmull_rom(at(i - 1), at(i), at(i + 1), at(i + 2), s);
    mask[f] = {true, !planar, true};
  }
  return detail::make(rows, mask);
}

Trajectory from_polyline(const torch::Tensor& pts, double speed_mps, int64_t frames, double fps) {
  const char* ctx = "from_polyline";
  check_frames_fps(frames, fps, ctx);
  LF_CHECK(std::isfinite(speed_mps) && speed_mps > 0,
           "{}: speed must be a positive number of metres per second, got {}", ctx, speed_mps);
  const Rows p = detail::to_rows(pts, ctx, "points", nullptr);
  const auto k = static_cast<int64_t>(p.size());
  LF_CHECK(k >= 2, "{}: need at least 2 polyline points, got {}", ctx, k);
  std::vector<double> cum(static_cast<size_t>(k), 0.0);  // arc length at each vertex
  for (int64_t i = 1; i < k; ++i) cum[i] = cum[i - 1] + dist(p[i - 1], p[i]);
  const double total = cum[k - 1];
  const double step = speed_mps / fps;  // metres per frame
  if (frames == kNaturalLength)
    frames = static_cast<int64_t>(std::ceil(total / step - kSpanEps)) + 1;
  Rows rows(static_cast<size_t>(frames));
  const bool planar = pts.size(1) == 2;
  std::vector<std::array<bool, 3>> mask(static_cast<size_t>(frames), {true, !planar, true});
  for (int64_t f = 0; f < frames; ++f) {
    const double s = static_cast<double>(f) * step;
    if (s >= total) {
      rows[f] = p[k - 1];
      continue;
    }
    int64_t i = std::upper_bound(cum.begin(), cum.end(), s) - cum.begin() - 1;
    i = std::clamp<int64_t>(i, 0, k - 2);
    const double len = cum[i + 1] - cum[i];
    rows[f] = len > 0 ? lerp(p[i], p[i + 1], (s - cum[i]) / len) : p[i];
  }
  return detail::make(rows, mask);
}

Trajectory from_motion(const torch::Tensor& feat, bool include_height) {
  LF_CHECK_SHAPE(feat, {-1, lf::motion::kFeatDim}, "from_motion: feat");
  LF_CHECK(feat.size(0) >= 1, "from_motion: feat has no frames");
  Trajectory t;
  t.points = feat.slice(1, 0, 3).to(torch::kCPU, torch::kFloat32).contiguous().clone();  // (T, 3)
  LF_CHECK(torch::isfinite(t.points).all().item<bool>(),
           "from_motion: the root path (dims 0..2) contains NaN or Inf");
  t.mask = torch::ones({feat.size(0), 3}, torch::kBool);  // (T, 3)
  if (!include_height) t.mask.select(1, 1).fill_(false);
  return t;
}

void check_target(const Trajectory& traj, int64_t frames, double fps, const std::string& what) {
  LF_CHECK(traj.points.defined() && traj.mask.defined() && traj.points.dim() == 2 && traj.points.size(1) == 3 &&
               traj.mask.sizes() == traj.points.sizes(),
           "{}: expected points (T, 3) and a mask of the same shape", what);
  LF_CHECK(frames == kNaturalLength || traj.frames() == frames, "{}: {} rows, expected one per generated frame ({})",
           what, traj.frames(), frames);
  const auto p = traj.points.to(torch::kCPU, torch::kFloat64).contiguous();  // (T, 3)
  const auto m = traj.mask.to(torch::kCPU, torch::kBool).contiguous();      // (T, 3)
  LF_CHECK(torch::isfinite(p).all().item<bool>(), "{}: points hold NaN or Inf (expected finite metres)", what);
  const auto pa = p.accessor<double, 2>();
  const auto ma = m.accessor<bool, 2>();
  int64_t prev = -1;  // last frame with x and z constrained
  for (int64_t f = 0; f < traj.frames(); ++f) {
    if (!(ma[f][0] && ma[f][2])) continue;
    if (prev >= 0) {
      const double d = std::hypot(pa[f][0] - pa[prev][0], pa[f][2] - pa[prev][2]);
      const double speed = d * fps / static_cast<double>(f - prev);
      LF_CHECK(speed <= kMaxTargetSpeedMps,
               "{}: the path moves {:.1f} m/s between frames {} and {} (at {:g} fps), faster than a person can "
               "(at most {} m/s); coordinates are metres - is the file in centimetres, or too short for the length?",
               what, speed, prev, f, fps, kMaxTargetSpeedMps);
    }
    prev = f;
  }
}

}  // namespace lf::guidance
