// lf/guidance/shapes.cpp — circle / zig-zag / line leader paths (see shapes.h).
#include "lf/guidance/shapes.h"

#include <cmath>
#include <vector>

#include "lf/core/error.h"
#include "lf/guidance/trajectory_detail.h"

namespace lf::guidance {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
const std::array<bool, 3> kGroundMask{true, false, true};

Trajectory ground(const detail::Rows& rows) {
  return detail::make(rows, std::vector<std::array<bool, 3>>(rows.size(), kGroundMask));
}

}  // namespace

Trajectory circle(double radius_m, int64_t frames, double laps) {
  LF_CHECK(std::isfinite(radius_m) && radius_m > 0, "circle: radius must be > 0 metres, got {}",
           radius_m);
  LF_CHECK(frames >= 2, "circle: frames must be >= 2, got {}", frames);
  LF_CHECK(std::isfinite(laps) && laps > 0, "circle: laps must be > 0, got {}", laps);
  detail::Rows rows(static_cast<size_t>(frames));
  for (int64_t f = 0; f < frames; ++f) {
    const double theta = kTwoPi * laps * static_cast<double>(f) / static_cast<double>(frames - 1);
    rows[f] = {radius_m - radius_m * std::cos(theta), 0.0, radius_m * std::sin(theta)};
  }
  return ground(rows);
}

Trajectory zigzag(double length_m, double amplitude_m, int64_t legs, int64_t frames) {
  LF_CHECK(std::isfinite(length_m) && length_m > 0, "zigzag: length must be > 0 metres, got {}",
           length_m);
  LF_CHECK(std::isfinite(amplitude_m) && amplitude_m >= 0,
           "zigzag: amplitude must be >= 0 metres, got {}", amplitude_m);
  LF_CHECK(legs >= 1, "zigzag: legs must be >= 1, got {}", legs);
  LF_CHECK(frames >= 2, "zigzag: frames must be >= 2, got {}", frames);
  auto verts = torch::zeros({legs + 1, 2}, torch::kFloat64);  // (legs + 1, 2) x, z
  double total = 0;
  for (int64_t k = 1; k <= legs; ++k) {
    verts[k][0] = (k % 2 == 1) ? amplitude_m : -amplitude_m;
    verts[k][1] = length_m * static_cast<double>(k) / static_cast<double>(legs);
    const double dx = (verts[k][0] - verts[k - 1][0]).item<double>();
    const double dz = length_m / static_cast<double>(legs);
    total += std::sqrt(dx * dx + dz * dz);
  }
  // Constant speed so that the last frame lands exactly on the last vertex.
  const double fps = kDefaultFps;
  const double speed = total * fps / static_cast<double>(frames - 1);
  return from_polyline(verts, speed, frames, fps);
}

Trajectory line(double length_m, int64_t frames, double heading_rad) {
  LF_CHECK(std::isfinite(length_m) && length_m >= 0, "line: length must be >= 0 metres, got {}",
           length_m);
  LF_CHECK(frames >= 2, "line: frames must be >= 2, got {}", frames);
  LF_CHECK(std::isfinite(heading_rad), "line: heading must be finite, got {}", heading_rad);
  detail::Rows rows(static_cast<size_t>(frames));
  for (int64_t f = 0; f < frames; ++f) {
    const double s = length_m * static_cast<double>(f) / static_cast<double>(frames - 1);
    rows[f] = {s * std::sin(heading_rad), 0.0, s * std::cos(heading_rad)};
  }
  return ground(rows);
}

}  // namespace lf::guidance
