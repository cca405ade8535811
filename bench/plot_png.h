// SPDX-License-Identifier: MIT
// A small log-log scatter/line plot rasteriser for the benchmarks: axes with decade ticks,
// labels, series with markers and lines, a legend and optional horizontal reference lines,
// written as a PNG with OpenImageIO (text through ImageBufAlgo::render_text, which needs
// a TrueType font such as Debian's fonts-dejavu-core).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace shbake::bench {

enum class Marker { circle, square, triangle, diamond, cross };

struct Series {
  std::string label;
  std::array<float, 3> colour{0, 0, 0};  ///< linear 0..1, written as 8-bit
  Marker marker = Marker::circle;
  bool line = true;   ///< join the points in order
  std::vector<std::pair<double, double>> points;  ///< (x, y), both > 0
  std::vector<std::string> point_labels;          ///< optional text next to each point
};

struct Panel {
  std::string title;
  std::string x_label;
  std::string y_label;
  double x_min = 1e-3, x_max = 1.0;  ///< log10 axes; rounded out to whole decades
  double y_min = 1e-6, y_max = 1.0;
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>> y_lines;  ///< dashed horizontal lines
};

/// Renders the panels side by side, each panel_width x panel_height pixels, and writes the
/// PNG. Throws std::runtime_error when the file or the font cannot be written or found.
void write_plot_png(const std::string& path, const std::vector<Panel>& panels, int panel_width = 900,
                    int panel_height = 640);

}  // namespace shbake::bench
