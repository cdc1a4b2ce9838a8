// lf/render/plot.cpp — line_plot, the palette and the shared OpenCV helpers of lf/render/detail.h.
#include "lf/render/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "lf/core/error.h"
#include "lf/io/atomic_file.h"
#include "lf/render/colors.h"
#include "lf/render/detail.h"

#ifdef LF_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif

namespace lf::render {

namespace {
constexpr std::array<Rgb, 10> kTab10 = {{{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                                         {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                         {188, 189, 34}, {23, 190, 207}}};
}  // namespace

Rgb series_color(size_t i) { return kTab10[i % kTab10.size()]; }
Rgb person_color(size_t p) { return series_color(p); }

bool render_available() {
#ifdef LF_HAVE_OPENCV
  return true;
#else
  return false;
#endif
}

namespace detail {

void throw_no_opencv(const char* what) {
  throw Error(fmt::format("{}: lf was built without OpenCV, so it cannot draw images or videos (install "
                          "libopencv-dev and reconfigure with -DLF_WITH_OPENCV=ON)",
                          what));
}

#ifdef LF_HAVE_OPENCV
cv::Scalar tint(Rgb c, double t) {
  auto mix = [t](uint8_t v) { return v + (255.0 - v) * t; };
  return cv::Scalar(mix(c.b), mix(c.g), mix(c.r));
}

void write_png(const std::string& path, const cv::Mat& img, const char* what) {
  std::vector<uchar> buf;
  LF_INTERNAL_ASSERT(cv::imencode(".png", img, buf), "{}: PNG encoding failed", what);
  io::write_file_atomic(path, std::string(buf.begin(), buf.end()));
}

void text(cv::Mat& img, const std::string& s, cv::Point org, double scale, cv::Scalar color, int thickness) {
  cv::putText(img, s, org, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

int text_width(const std::string& s, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline).width;
}
#endif

}  // namespace detail

#ifdef LF_HAVE_OPENCV
namespace {

constexpr int kMarginLeft = 80, kMarginRight = 20, kMarginTop = 40, kMarginBottom = 55;
constexpr double kPadFraction = 0.05;  ///< data range padding on each side
constexpr int kTargetTicks = 6;
constexpr double kFontTick = 0.4, kFontLabel = 0.5, kFontTitle = 0.6;
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrid(225, 225, 225), kDarkGray(80, 80, 80);

struct Range1 {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
  bool empty() const { return !(lo <= hi); }
  void pad() {
    if (hi - lo <= 0) {
      const double d = std::max(0.5, std::abs(lo) * kPadFraction);
      lo -= d, hi += d;
    } else {
      const double d = (hi - lo) * kPadFraction;
      lo -= d, hi += d;
    }
  }
};

/// Ticks at multiples of a 1/2/5 x 10^k step inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi) {
  const double raw = (hi - lo) / kTargetTicks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step)
    t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return t;
}

std::string tick_label(double v) { return fmt::format("{:.4g}", v); }

}  // namespace
#endif

void line_plot(const std::string& png_path, const std::vector<Series>& series, const PlotOptions& opt) {
  LF_CHECK(!series.empty(), "line_plot {}: no series given", png_path);
  LF_CHECK(opt.width >= kMinPlotSize && opt.width <= kMaxPlotSize && opt.height >= kMinPlotSize &&
               opt.height <= kMaxPlotSize,
           "line_plot {}: size {}x{}, expected width and height in [{}, {}]", png_path, opt.width, opt.height,
           kMinPlotSize, kMaxPlotSize);
  for (const auto& s : series) {
    LF_CHECK(s.x.size() == s.y.size(), "line_plot {}: series \"{}\" has {} x values but {} y values", png_path,
             s.label, s.x.size(), s.y.size());
    if (opt.log_y)
      for (double y : s.y)
        LF_CHECK(!(std::isfinite(y) && y <= 0), "line_plot {}: series \"{}\" has y = {} on a log axis (expected > 0)",
                 png_path, s.label, y);
  }
#ifndef LF_HAVE_OPENCV
  detail::throw_no_opencv("line_plot");
#else
  auto ty = [&](double y) { return opt.log_y ? std::log10(y) : y; };
  Range1 rx, ry;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) rx.add(s.x[i]), ry.add(ty(s.y[i]));
  LF_CHECK(!rx.empty(), "line_plot {}: no finite points in any series", png_path);
  rx.pad(), ry.pad();

  cv::Mat img(opt.height, opt.width, CV_8UC3, kWhite);
  const cv::Rect area(kMarginLeft, kMarginTop, opt.width - kMarginLeft - kMarginRight,
                      opt.height - kMarginTop - kMarginBottom);
  auto px = [&](double x) { return area.x + (x - rx.lo) / (rx.hi - rx.lo) * area.width; };
  auto py = [&](double y) { return area.y + area.height - (y - ry.lo) / (ry.hi - ry.lo) * area.height; };
  constexpr int kShift = 4;  // sub-pixel precision for lines and circles
  auto pt = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(px(x) * (1 << kShift))),
                     static_cast<int>(std::lround(py(y) * (1 << kShift))));
  };

  // Grid and ticks.
  for (double t : nice_ticks(rx.lo, rx.hi)) {
    const int x = static_cast<int>(std::lround(px(t)));
    cv::line(img, {x, area.y}, {x, area.y + area.height}, kGrid, 1);
    cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + 4}, kBlack, 1);
    const std::string l = tick_label(t);
    detail::text(img, l, {x - detail::text_width(l, kFontTick) / 2, area.y + area.height + 18}, kFontTick, kBlack);
  }
  std::vector<double> yt;
  if (opt.log_y && ry.hi - ry.lo >= 1.0) {
    for (double e = std::ceil(ry.lo); e <= ry.hi; e += 1) yt.push_back(e);
  } else {
    yt = nice_ticks(ry.lo, ry.hi);
  }
  for (double t : yt) {
    const int y = static_cast<int>(std::lround(py(t)));
    cv::line(img, {area.x, y}, {area.x + area.width, y}, kGrid, 1);
    cv::line(img, {area.x - 4, y}, {area.x, y}, kBlack, 1);
    const std::string l = tick_label(opt.log_y ? std::pow(10.0, t) : t);
    detail::text(img, l, {area.x - 7 - detail::text_width(l, kFontTick), y + 4}, kFontTick, kBlack);
  }
  cv::rectangle(img, area, kBlack, 1);

  // Series: lines then markers, clipped to the plot area.
  cv::Mat plot = img(area);
  const cv::Point off(area.x << kShift, area.y << kShift);
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const cv::Scalar c = detail::bgr(series_color(k));
    bool have_prev = false;
    cv::Point prev;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!(std::isfinite(s.x[i]) && std::isfinite(s.y[i]))) {
        have_prev = false;
        continue;
      }
      const cv::Point p = pt(s.x[i], ty(s.y[i])) - off;
      if (have_prev) cv::line(plot, prev, p, c, 2, cv::LINE_AA, kShift);
      prev = p, have_prev = true;
    }
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        cv::circle(plot, pt(s.x[i], ty(s.y[i])) - off, 3 << kShift, c, cv::FILLED, cv::LINE_AA, kShift);
  }

  // Legend (top right, inside the plot area) for labelled series.
  int legend_w = 0, legend_n = 0;
  for (const auto& s : series)
    if (!s.label.empty()) legend_w = std::max(legend_w, detail::text_width(s.label, kFontTick)), ++legend_n;
  if (legend_n > 0) {
    constexpr int kRow = 18, kSample = 24;
    const cv::Rect box(area.x + area.width - legend_w - kSample - 24, area.y + 8, legend_w + kSample + 16,
                       legend_n * kRow + 8);
    cv::rectangle(img, box, kWhite, cv::FILLED);
    cv::rectangle(img, box, kDarkGray, 1);
    int row = 0;
    for (size_t k = 0; k < series.size(); ++k) {
      if (series[k].label.empty()) continue;
      const int y = box.y + 4 + row * kRow + kRow / 2;
      const cv::Scalar c = detail::bgr(series_color(k));
      cv::line(img, {box.x + 6, y}, {box.x + 6 + kSample, y}, c, 2, cv::LINE_AA);
      cv::circle(img, {box.x + 6 + kSample / 2, y}, 3, c, cv::FILLED, cv::LINE_AA);
      detail::text(img, series[k].label, {box.x + kSample + 12, y + 4}, kFontTick, kBlack);
      ++row;
    }
  }

  // Title, x label, rotated y label.
  if (!opt.title.empty())
    detail::text(img, opt.title, {(opt.width - detail::text_width(opt.title, kFontTitle)) / 2, 26}, kFontTitle,
                 kBlack, 1);
  if (!opt.x_label.empty())
    detail::text(img, opt.x_label, {area.x + (area.width - detail::text_width(opt.x_label, kFontLabel)) / 2,
                                    opt.height - 12},
                 kFontLabel, kBlack);
  if (!opt.y_label.empty()) {
    const int w = std::min(detail::text_width(opt.y_label, kFontLabel) + 4, opt.height);
    cv::Mat label(22, w, CV_8UC3, kWhite);
    detail::text(label, opt.y_label, {2, 16}, kFontLabel, kBlack);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int top = std::max(0, area.y + (area.height - rotated.rows) / 2);
    const int h = std::min(rotated.rows, opt.height - top);
    rotated(cv::Rect(0, 0, rotated.cols, h)).copyTo(img(cv::Rect(6, top, rotated.cols, h)));
  }
  detail::write_png(png_path, img, "line_plot");
#endif
}

}  // namespace lf::render
