// lf/render/skeleton_video.cpp — options, input validation, MP4 and contact-sheet writers.
#include "lf/render/skeleton_video.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "lf/core/error.h"
#include "lf/motion/skeleton.h"
#include "lf/render/detail.h"
#include "lf/render/scene.h"

#ifdef LF_HAVE_OPENCV
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#endif

namespace lf::render {

namespace fs = std::filesystem;

void RenderOptions::visit_fields(lf::FieldVisitor& v) {
  v.field("width", width, {"frame width in pixels (even)", lf::Range{64, 4096}});
  v.field("height", height, {"frame height in pixels (even)", lf::Range{64, 4096}});
  v.field("fps", fps, {"video frame rate", lf::Range{1, 240}});
  v.field("fov_deg", fov_deg, {"vertical field of view, degrees", lf::Range{10, 120}});
  v.field("azimuth_deg", azimuth_deg, {"camera direction about +Y (0 = from +Z)", lf::Range{-360, 360}});
  v.field("elevation_deg", elevation_deg, {"camera angle above the horizon", lf::Range{-10, 89}});
  v.field("min_distance_m", min_distance_m, {"closest camera distance to the pair's centre", lf::Range{0.5, 100}});
  v.field("frame_margin_m", frame_margin_m, {"horizontal room kept around the pair", lf::Range{0, 20}});
  v.field("smooth_s", smooth_s, {"camera path smoothing (Gaussian sigma, seconds; 0 = none)", lf::Range{0, 10}});
  v.field("grid_step_m", grid_step_m, {"ground grid spacing", lf::Range{0.05, 10}});
  v.field("grid_extent_m", grid_extent_m, {"ground grid half-size around the camera focus", lf::Range{0.5, 100}});
  v.field("inset", inset, {"draw the top-down inset (trajectory, root paths)"});
  v.field("inset_px", inset_px, {"inset size in pixels", lf::Range{40, 2048}});
  v.field("sheet_frames", sheet_frames, {"frames in the contact sheet", lf::Range{1, 64}});
  v.field("sheet_columns", sheet_columns, {"contact sheet columns", lf::Range{1, 16}});
  v.field("sheet_scale", sheet_scale, {"contact sheet tile size relative to a frame", lf::Range{0.1, 1}});
}

void RenderOptions::validate() const {
  LF_CHECK(width % 2 == 0 && height % 2 == 0, "render: width x height = {}x{}, expected even sizes (MP4 encoder)",
           width, height);
  LF_CHECK(!inset || (inset_px + 20 <= width && inset_px + 20 <= height),
           "render: inset_px = {} does not fit a {}x{} frame (expected <= min(width, height) - 20)", inset_px, width,
           height);
}

void check_render_input(const RenderInput& in) {
  LF_CHECK(in.joints.defined(), "render: no joints given");
  const auto& j = in.joints;
  const bool shape_ok = (j.dim() == 3 || (j.dim() == 4 && j.size(0) >= 1 && j.size(0) <= kMaxPersons)) &&
                        j.size(-2) == motion::kNumJoints && j.size(-1) == 3 && j.size(-3) >= 1;
  LF_CHECK(shape_ok, "render: joints have shape {}, expected (P, T, 22, 3) with 1 <= P <= 10, or (T, 22, 3)",
           lf::detail::shape_str(j.sizes().vec()));
  LF_CHECK(j.is_floating_point(), "render: joints must be floating point, got {}", std::string(j.dtype().name()));
  LF_CHECK(torch::isfinite(j).all().item<bool>(), "render: joints contain NaN or infinite values");
  const int64_t P = j.dim() == 3 ? 1 : j.size(0), T = j.size(-3);
  LF_CHECK(in.leader >= -1 && in.leader < P, "render: leader = {}, expected -1 (none) or a person index in [0, {}]",
           in.leader, P - 1);
  if (in.target.defined()) {
    LF_CHECK(in.target.dim() == 2 && in.target.size(0) == T && in.target.size(1) == 3,
             "render: target has shape {}, expected ({}, 3) (one point per frame)",
             lf::detail::shape_str(in.target.sizes().vec()), T);
    LF_CHECK(torch::isfinite(in.target).all().item<bool>(), "render: target contains NaN or infinite values");
  }
  if (in.target_mask.defined()) {
    LF_CHECK(in.target.defined(), "render: target_mask given without a target");
    const auto& m = in.target_mask;
    LF_CHECK((m.dim() == 1 && m.size(0) == T) || (m.dim() == 2 && m.size(0) == T && m.size(1) == 3),
             "render: target_mask has shape {}, expected ({}) or ({}, 3)", lf::detail::shape_str(m.sizes().vec()), T, T);
  }
  if (in.colliding.defined())
    LF_CHECK(in.colliding.dim() == 1 && in.colliding.size(0) == T,
             "render: collision flags have shape {}, expected ({}) (one per frame)",
             lf::detail::shape_str(in.colliding.sizes().vec()), T);
  for (size_t i = 0; i < in.zones.size(); ++i) {
    LF_CHECK(in.zones[i].size() >= 3, "render: zone {} has {} outline points, expected at least 3", i, in.zones[i].size());
    for (const auto& q : in.zones[i])
      LF_CHECK(std::isfinite(q[0]) && std::isfinite(q[1]), "render: zone {} has a non-finite outline point", i);
  }
}

#ifndef LF_HAVE_OPENCV

torch::Tensor render_frame(const RenderInput&, const RenderOptions&, int64_t) {
  detail::throw_no_opencv("render_frame");
}
VideoStats render_video(const std::string&, const RenderInput&, const RenderOptions&) {
  detail::throw_no_opencv("render_video");
}
void render_contact_sheet(const std::string&, const RenderInput&, const RenderOptions&) {
  detail::throw_no_opencv("render_contact_sheet");
}

#else

namespace {

detail::Scene prepared(const RenderInput& in, const RenderOptions& opt) {
  RenderOptions o = opt;
  validate_all(o);
  return detail::make_scene(in, o);
}

}  // namespace

torch::Tensor render_frame(const RenderInput& in, const RenderOptions& opt, int64_t t) {
  const detail::Scene s = prepared(in, opt);
  LF_CHECK(t >= 0 && t < s.frames, "render_frame: frame {} out of range [0, {})", t, s.frames);
  cv::Mat bgr, rgb;
  detail::draw_frame(s, t, bgr);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return torch::from_blob(rgb.data, {rgb.rows, rgb.cols, 3}, torch::kUInt8).clone();  // (H, W, 3)
}

VideoStats render_video(const std::string& mp4_path, const RenderInput& in, const RenderOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  const detail::Scene s = prepared(in, opt);
  const fs::path out(mp4_path);
  LF_CHECK(out.extension() == ".mp4", "render_video: {}: expected a .mp4 file name", mp4_path);
  std::error_code ec;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  LF_CHECK(!ec, "render_video: cannot create the folder of {}: {}", mp4_path, ec.message());
  // The temporary keeps the .mp4 extension: OpenCV picks the container from it.
  const fs::path tmp = out.parent_path() / fmt::format(".{}.tmp.{}.mp4", out.stem().string(), ::getpid());
  const cv::Size size(static_cast<int>(s.opt.width), static_cast<int>(s.opt.height));
  cv::VideoWriter writer(tmp.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), s.opt.fps, size);
  LF_CHECK(writer.isOpened(),
           "render_video: {}: OpenCV cannot open an mp4v video writer (is its FFmpeg backend installed?)", mp4_path);
  try {
    cv::Mat img;
    for (int64_t t = 0; t < s.frames; ++t) {
      detail::draw_frame(s, t, img);
      writer.write(img);
    }
    writer.release();
    fs::rename(tmp, out);
  } catch (const fs::filesystem_error& e) {
    fs::remove(tmp, ec);
    throw Error(fmt::format("render_video: cannot write {}: {}", mp4_path, e.what()));
  } catch (...) {
    writer.release();
    fs::remove(tmp, ec);
    throw;
  }
  VideoStats st;
  st.frames = s.frames, st.width = s.opt.width, st.height = s.opt.height;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return st;
}

void render_contact_sheet(const std::string& png_path, const RenderInput& in, const RenderOptions& opt) {
  const detail::Scene s = prepared(in, opt);
  const int64_t n = std::min(s.opt.sheet_frames, s.frames), cols = std::min(s.opt.sheet_columns, n);
  const int64_t rows = (n + cols - 1) / cols;
  const int tw = static_cast<int>(std::lround(s.opt.width * s.opt.sheet_scale));
  const int th = static_cast<int>(std::lround(s.opt.height * s.opt.sheet_scale));
  constexpr int kGap = 4;
  cv::Mat sheet(static_cast<int>(rows) * (th + kGap) + kGap, static_cast<int>(cols) * (tw + kGap) + kGap, CV_8UC3,
                cv::Scalar(255, 255, 255));
  cv::Mat img, tile;
  for (int64_t i = 0; i < n; ++i) {
    const int64_t t = n == 1 ? 0 : i * (s.frames - 1) / (n - 1);
    detail::draw_frame(s, t, img);
    cv::resize(img, tile, {tw, th}, 0, 0, cv::INTER_AREA);
    const int r = static_cast<int>(i / cols), c = static_cast<int>(i % cols);
    tile.copyTo(sheet(cv::Rect(kGap + c * (tw + kGap), kGap + r * (th + kGap), tw, th)));
  }
  detail::write_png(png_path, sheet, "render_contact_sheet");
}

#endif

}  // namespace lf::render
