// lf/guidance/shapes.h — built-in leader root paths for demos and tests: circle, zig-zag and
// straight line on the ground plane (x, z; y unconstrained). Every shape starts at the origin,
// like person 1's root in the canonical frame at frame 0, and initially heads along +Z
// (line: along its heading). Frames are spread uniformly over the path (constant speed).
#pragma once

#include <cstdint>

#include "lf/guidance/trajectory.h"

namespace lf::guidance {

/// `laps` full turns of a circle of `radius_m` centred at (x, z) = (radius, 0), counter-clockwise
/// seen from above (+Z first, bending towards +X): p(θ) = (r - r cos θ, 0, r sin θ),
/// θ = 2π laps f / (frames - 1). frames >= 2, radius > 0, laps > 0.
Trajectory circle(double radius_m, int64_t frames, double laps = 1.0);

/// Zig-zag along +Z: vertices (0, 0), (±amplitude, k length / legs) alternating +, -, + ... for
/// k = 1..legs, walked at constant speed over `frames`. legs >= 1, length > 0, amplitude >= 0.
Trajectory zigzag(double length_m, double amplitude_m, int64_t legs, int64_t frames);

/// Straight line of `length_m` from the origin at heading `heading_rad` (0 = +Z, π/2 = +X),
/// constant speed over `frames` (>= 2). length >= 0.
Trajectory line(double length_m, int64_t frames, double heading_rad = 0.0);

}  // namespace lf::guidance
