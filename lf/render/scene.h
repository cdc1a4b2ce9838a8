// lf/render/scene.h — internal to lf::render (included only by its .cpp files): a clip prepared
// for drawing (joints as flat floats, the smoothed follow-camera path, the floor height, the
// top-down inset mapping) and the per-frame drawing into an OpenCV image.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lf/render/skeleton_video.h"

#ifdef LF_HAVE_OPENCV
#include <opencv2/core.hpp>
#endif

namespace lf::render::detail {

using Vec3 = std::array<double, 3>;

struct Scene {
  RenderOptions opt;
  int64_t persons = 0, frames = 0;
  std::vector<float> joints;          ///< (P, T, 22, 3) flattened
  std::vector<Vec3> target;           ///< (T) target points (empty: none)
  std::vector<uint8_t> target_on;     ///< (T) constrained frames
  std::vector<uint8_t> colliding;     ///< (T) (empty: none flagged)
  std::vector<std::vector<std::array<double, 2>>> zones;  ///< keep-out outlines, (x, z) metres
  int64_t leader = -1;
  std::string caption;
  std::vector<Vec3> focus;            ///< (T) smoothed camera look-at point
  std::vector<double> distance;       ///< (T) smoothed camera distance
  double floor_y = 0;
  // Top-down inset: world (x, z) -> inset pixel = centre + scale * (x - cx, z - cz).
  double inset_cx = 0, inset_cz = 0, inset_scale = 1;

  Vec3 joint(int64_t p, int64_t t, int j) const {
    const float* q = &joints[static_cast<size_t>(((p * frames + t) * 22 + j) * 3)];
    return {q[0], q[1], q[2]};
  }
};

/// Validated input + options -> scene (camera path, floor, inset bounds).
Scene make_scene(const RenderInput& in, const RenderOptions& opt);

#ifdef LF_HAVE_OPENCV
/// Draws frame t into img (opt.height x opt.width, CV_8UC3 BGR; overwritten).
void draw_frame(const Scene& s, int64_t t, cv::Mat& img);
#endif

}  // namespace lf::render::detail
