// lf/render/plot.h — line plots written as PNG (training curves, metric sweeps, benchmark
// tables): markers + lines, one colour per series, a legend, axes with "nice" ticks, optional
// log-scale y. Drawn with OpenCV; without it (render_available() == false) line_plot throws.
#pragma once

#include <string>
#include <vector>

namespace lf::render {

/// One curve: points (x[i], y[i]); x and y have equal length. Non-finite points are skipped.
struct Series {
  std::string label;
  std::vector<double> x, y;
};

struct PlotOptions {
  std::string title, x_label, y_label;
  bool log_y = false;  ///< log10 y axis (every finite y must then be > 0)
  int width = 800, height = 500;
};

/// False when lf was built without OpenCV: every drawing function of lf::render then throws.
bool render_available();

/// Line plot (markers + lines, legend, axes with ticks) written atomically as PNG.
/// Throws lf::Error for empty input, mismatched x/y sizes, a non-positive y with log_y, a size
/// outside [kMinPlotSize, kMaxPlotSize] or a path that cannot be written.
void line_plot(const std::string& png_path, const std::vector<Series>& series, const PlotOptions& opt);

constexpr int kMinPlotSize = 200;
constexpr int kMaxPlotSize = 8192;

}  // namespace lf::render
