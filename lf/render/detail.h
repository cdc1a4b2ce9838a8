// lf/render/detail.h — internals shared by the lf::render sources (not part of the public API):
// the "built without OpenCV" error and, with OpenCV, colour conversion, PNG writing and text.
#pragma once

#include <string>

#include "lf/render/colors.h"

#ifdef LF_HAVE_OPENCV
#include <opencv2/core.hpp>
#endif

namespace lf::render::detail {

/// Throws lf::Error "<what>: lf was built without OpenCV ...".
[[noreturn]] void throw_no_opencv(const char* what);

#ifdef LF_HAVE_OPENCV
inline cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }
/// Mix of colour c with white: t = 0 -> c, t = 1 -> white.
cv::Scalar tint(Rgb c, double t);
/// PNG-encodes `img` (8-bit BGR) and writes it atomically; `what` names the caller in errors.
void write_png(const std::string& path, const cv::Mat& img, const char* what);
/// Anti-aliased Hershey-simplex text with its baseline-left corner at `org`.
void text(cv::Mat& img, const std::string& s, cv::Point org, double scale, cv::Scalar color, int thickness = 1);
/// Width in pixels of `s` drawn by text() at `scale`.
int text_width(const std::string& s, double scale, int thickness = 1);
#endif

}  // namespace lf::render::detail
