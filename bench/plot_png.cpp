// SPDX-License-Identifier: MIT
#include "plot_png.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace shbake::bench {
namespace {

namespace IBA = OIIO::ImageBufAlgo;
using Colour = std::array<float, 3>;

constexpr Colour kBlack{0, 0, 0};
constexpr Colour kGrid{0.85f, 0.85f, 0.85f};
constexpr int kFont = 17;
constexpr int kSmallFont = 14;

class Canvas {
 public:
  Canvas(int w, int h) : buf_(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)) {
    const float white[3] = {1, 1, 1};
    IBA::fill(buf_, white);
  }
  OIIO::ImageBuf& buf() { return buf_; }

  void pixel(int x, int y, const Colour& c) {
    if (x < 0 || y < 0 || x >= buf_.spec().width || y >= buf_.spec().height) return;
    buf_.setpixel(x, y, c.data(), 3);
  }
  void dot(int x, int y, int r, const Colour& c) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) pixel(x + dx, y + dy, c);
    }
  }
  // A line of half-width r (pixels), optionally dashed (on/off every 6 pixels).
  void line(double x0, double y0, double x1, double y1, const Colour& c, int r = 0, bool dashed = false) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int steps = std::max(1, static_cast<int>(std::ceil(len)));
    for (int i = 0; i <= steps; ++i) {
      if (dashed && (i / 6) % 2 == 1) continue;
      const double t = static_cast<double>(i) / steps;
      dot(static_cast<int>(std::lround(x0 + t * (x1 - x0))), static_cast<int>(std::lround(y0 + t * (y1 - y0))), r, c);
    }
  }
  void marker(int x, int y, Marker m, const Colour& c) {
    constexpr int s = 6;
    for (int dy = -s; dy <= s; ++dy) {
      for (int dx = -s; dx <= s; ++dx) {
        bool in = false;
        switch (m) {
          case Marker::circle: in = dx * dx + dy * dy <= s * s; break;
          case Marker::square: in = std::abs(dx) <= s - 1 && std::abs(dy) <= s - 1; break;
          case Marker::triangle: in = dy >= -s && dy <= s && 2 * std::abs(dx) <= dy + s; break;
          case Marker::diamond: in = std::abs(dx) + std::abs(dy) <= s; break;
          case Marker::cross: in = std::abs(std::abs(dx) - std::abs(dy)) <= 1; break;
        }
        if (in) pixel(x + dx, y + dy, c);
      }
    }
  }
  void text(int x, int y, const std::string& s, int size = kFont,
            IBA::TextAlignX ax = IBA::TextAlignX::Left, IBA::TextAlignY ay = IBA::TextAlignY::Center) {
    const float black[3] = {0, 0, 0};
    if (!IBA::render_text(buf_, x, y, s, size, "DejaVuSans", black, ax, ay)) {
      throw std::runtime_error("plot: cannot render text (" + buf_.geterror() +
                               "); install a TrueType font, e.g. Debian's fonts-dejavu-core");
    }
  }
  // Text turned 90 degrees counter-clockwise, centred on (x, y).
  void vertical_text(int x, int y, const std::string& s) {
    const OIIO::ROI size = IBA::text_size(s, kFont, "DejaVuSans");
    if (!size.defined()) throw std::runtime_error("plot: cannot measure text; install fonts-dejavu-core");
    const int w = size.width() + 8, h = kFont + 10;
    OIIO::ImageBuf label(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
    const float white[3] = {1, 1, 1}, black[3] = {0, 0, 0};
    IBA::fill(label, white);
    IBA::render_text(label, w / 2, h / 2, s, kFont, "DejaVuSans", black, IBA::TextAlignX::Center,
                     IBA::TextAlignY::Center);
    const OIIO::ImageBuf turned = IBA::rotate270(label);
    IBA::paste(buf_, x - h / 2, y - w / 2, 0, 0, turned);
  }

 private:
  OIIO::ImageBuf buf_;
};

std::string decade_label(int e) {
  if (e == 0) return "1";
  if (e == 1) return "10";
  if (e == -1) return "0.1";
  return "1e" + std::to_string(e);
}

void draw_panel(Canvas& cv, const Panel& p, int ox, int w, int h) {
  const int left = ox + 90, right = ox + w - 20, top = 50, bottom = h - 70;
  const int ex0 = static_cast<int>(std::floor(std::log10(p.x_min))), ex1 = static_cast<int>(std::ceil(std::log10(p.x_max)));
  const int ey0 = static_cast<int>(std::floor(std::log10(p.y_min))), ey1 = static_cast<int>(std::ceil(std::log10(p.y_max)));
  const auto px = [&](double x) { return left + (std::log10(x) - ex0) / (ex1 - ex0) * (right - left); };
  const auto py = [&](double y) { return bottom - (std::log10(y) - ey0) / (ey1 - ey0) * (bottom - top); };

  // Grid, ticks and tick labels at every decade (minor ticks at 2..9).
  for (int e = ex0; e <= ex1; ++e) {
    for (int k = 1; k <= 9 && (k == 1 || e < ex1); ++k) {
      const double x = px(k * std::pow(10.0, e));
      if (k == 1) cv.line(x, top, x, bottom, kGrid);
      cv.line(x, bottom, x, bottom - (k == 1 ? 8 : 4), kBlack);
    }
    cv.text(static_cast<int>(px(std::pow(10.0, e))), bottom + 18, decade_label(e), kSmallFont,
            IBA::TextAlignX::Center);
  }
  for (int e = ey0; e <= ey1; ++e) {
    for (int k = 1; k <= 9 && (k == 1 || e < ey1); ++k) {
      const double y = py(k * std::pow(10.0, e));
      if (k == 1) cv.line(left, y, right, y, kGrid);
      cv.line(left, y, left + (k == 1 ? 8 : 4), y, kBlack);
    }
    cv.text(left - 8, static_cast<int>(py(std::pow(10.0, e))), decade_label(e), kSmallFont,
            IBA::TextAlignX::Right);
  }
  for (const auto& [y, label] : p.y_lines) {
    cv.line(left, py(y), right, py(y), {0.6f, 0.1f, 0.1f}, 0, true);
    cv.text(right - 6, static_cast<int>(py(y)) - 10, label, kSmallFont, IBA::TextAlignX::Right);
  }
  // Frame and labels.
  cv.line(left, top, right, top, kBlack);
  cv.line(left, bottom, right, bottom, kBlack);
  cv.line(left, top, left, bottom, kBlack);
  cv.line(right, top, right, bottom, kBlack);
  cv.text((left + right) / 2, 24, p.title, kFont, IBA::TextAlignX::Center);
  cv.text((left + right) / 2, h - 24, p.x_label, kFont, IBA::TextAlignX::Center);
  cv.vertical_text(ox + 24, (top + bottom) / 2, p.y_label);

  // Series: lines under markers.
  for (const Series& s : p.series) {
    if (s.line) {
      for (std::size_t i = 1; i < s.points.size(); ++i) {
        cv.line(px(s.points[i - 1].first), py(s.points[i - 1].second), px(s.points[i].first),
                py(s.points[i].second), s.colour, 1);
      }
    }
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const int x = static_cast<int>(std::lround(px(s.points[i].first)));
      const int y = static_cast<int>(std::lround(py(s.points[i].second)));
      cv.marker(x, y, s.marker, s.colour);
      if (i < s.point_labels.size() && !s.point_labels[i].empty()) {
        cv.text(x + 9, y - 9, s.point_labels[i], kSmallFont);
      }
    }
  }
  // Legend, top right, one line per series.
  int ly = top + 18;
  int lw = 0;
  for (const Series& s : p.series) {
    const OIIO::ROI r = IBA::text_size(s.label, kSmallFont, "DejaVuSans");
    if (r.defined()) lw = std::max(lw, r.width());
  }
  const int lx = right - lw - 50;
  for (const Series& s : p.series) {
    if (s.line) cv.line(lx, ly, lx + 30, ly, s.colour, 1);
    cv.marker(lx + 15, ly, s.marker, s.colour);
    cv.text(lx + 40, ly, s.label, kSmallFont);
    ly += 22;
  }
}

}  // namespace

void write_plot_png(const std::string& path, const std::vector<Panel>& panels, int panel_width,
                    int panel_height) {
  Canvas cv(panel_width * static_cast<int>(panels.size()), panel_height);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    draw_panel(cv, panels[i], static_cast<int>(i) * panel_width, panel_width, panel_height);
  }
  OIIO::ImageBuf out = cv.buf();
  out.set_write_format(OIIO::TypeDesc::UINT8);
  if (!out.write(path)) throw std::runtime_error("plot: cannot write " + path + ": " + out.geterror());
}

}  // namespace shbake::bench
