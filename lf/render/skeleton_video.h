// lf/render/skeleton_video.h — renders a two-person generation (or a mocap clip) as an MP4 video
// and a PNG contact sheet: the SMPL-22 skeletons (lf::motion::bones()) in distinct colours seen
// from a perspective camera that follows the pair smoothly, a ground grid, a top-down inset with
// the leader's target trajectory and achieved root path, frames flagged as interpenetrating
// highlighted (red border + label), a frame counter and the prompt as caption.
//
// Input is plain tensors; the caller computes the collision flags (lf::motion::penetration) and
// reads trajectories, so lf::render depends on core, io and motion only. Files are written to a
// temporary name beside the target and renamed into place. Needs OpenCV (render_available()).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <array>
#include <string>
#include <vector>

#include "lf/core/config.h"

namespace lf::render {

struct RenderInput {
  torch::Tensor joints;       ///< (P, T, 22, 3) or (T, 22, 3) metres, Y up; P = 1 or 2
  torch::Tensor target;       ///< optional (T, 3) leader target root path, metres (filler where unmasked)
  torch::Tensor target_mask;  ///< optional (T, 3) or (T) bool: constrained frames of `target` (absent = all)
  int64_t leader = -1;        ///< person whose achieved root path is drawn in the inset; -1 = none
  torch::Tensor colliding;    ///< optional (T) bool: frames with detected interpenetration
  /// optional keep-out zones: each a closed outline of >= 3 (x, z) floor points, metres (a circle as
  /// a polygon), drawn on the floor and in the inset
  std::vector<std::vector<std::array<double, 2>>> zones;
  std::string caption;        ///< drawn at the top (wrapped); usually the prompt
};

struct RenderOptions : lf::Config {
  int64_t width = 640, height = 480;  ///< pixels (even, for the MP4 encoder)
  double fps = 30;
  double fov_deg = 50;                ///< vertical field of view
  double azimuth_deg = 30;            ///< camera direction about +Y, 0 = looking from +Z towards -Z
  double elevation_deg = 15;          ///< camera height angle above the horizon
  double min_distance_m = 3.5;        ///< the camera never comes closer than this to the pair's centre
  double frame_margin_m = 1.2;        ///< horizontal room kept around the pair
  double smooth_s = 0.5;              ///< Gaussian smoothing (sigma, seconds) of the camera path
  double grid_step_m = 0.5;
  double grid_extent_m = 6;           ///< half-size of the drawn ground grid around the camera focus
  bool inset = true;                  ///< draw the top-down inset
  int64_t inset_px = 170;
  int64_t sheet_frames = 8;           ///< frames in the contact sheet, evenly spaced
  int64_t sheet_columns = 4;
  double sheet_scale = 0.5;           ///< contact sheet tile size relative to a video frame

  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// Validates `in` (shapes, dtypes, finiteness, leader index); throws one lf::Error line.
void check_render_input(const RenderInput& in);

/// Frame t drawn exactly as in the video: (height, width, 3) uint8 RGB.
torch::Tensor render_frame(const RenderInput& in, const RenderOptions& opt, int64_t t);

struct VideoStats {
  int64_t frames = 0;
  int64_t width = 0, height = 0;
  double seconds = 0;  ///< wall time spent drawing + encoding
};

/// Writes all T frames as MP4 (mp4v, opt.fps) to `mp4_path` (temp name, then rename).
VideoStats render_video(const std::string& mp4_path, const RenderInput& in, const RenderOptions& opt);

/// Writes a PNG grid of opt.sheet_frames evenly spaced frames (opt.sheet_columns per row).
void render_contact_sheet(const std::string& png_path, const RenderInput& in, const RenderOptions& opt);

}  // namespace lf::render
