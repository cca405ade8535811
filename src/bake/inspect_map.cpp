// SPDX-License-Identifier: MIT
#include "bake/inspect_map.h"

#include <cmath>
#include <limits>
#include <memory>

#include "core/error.h"
#include "io/color.h"

namespace shbake::bake {
namespace {

struct Accumulator {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
};

// What the statistics sum over the map as it is read.
struct Sums {
  std::array<Accumulator, 3> acc;
  std::array<double, 3> weighted{0.0, 0.0, 0.0};
};

using Readers = std::vector<std::unique_ptr<io::ImageReader>>;

// A reader per file (a cube's faces must be of one size), with their headers' warnings and
// notes; info.header is the first file's.
Readers open_files(MapInfo& info, const MapInput& input, const CancelToken& cancel) {
  Readers readers;
  io::ReadOptions read = input.read;
  read.cancel = cancel;
  for (const std::string& f : info.files) {
    readers.push_back(std::make_unique<io::ImageReader>(f, read));
    for (const auto& w : readers.back()->header().warnings) info.warnings.push_back(f + ": " + w);
    for (const auto& n : readers.back()->header().notes) info.notes.push_back(f + ": " + n);
  }
  info.header = readers.front()->header();
  const io::ImageHeader& h = info.header;
  for (std::size_t k = 1; k < readers.size(); ++k) {
    const io::ImageHeader& hk = readers[k]->header();
    if (hk.width != h.width || hk.height != h.height) {
      throw Error(ErrorKind::invalid_input,
                  info.files[k] + ": reading header: face is " + std::to_string(hk.width) + "x" +
                      std::to_string(hk.height) + ", expected " + std::to_string(h.width) +
                      "x" + std::to_string(h.height) + " like " + info.files.front());
    }
  }
  return readers;
}

// The layout that would be chosen, recorded in info.layout; null (and layout.error) when it
// cannot be told.
std::unique_ptr<envmap::Layout> describe_layout(MapInfo& info, const MapInput& input) {
  std::unique_ptr<envmap::Layout> layout;
  try {
    const LayoutRequest request{input.layout, input.cube_convention, info.files.size() == 6};
    ChosenLayout chosen = choose_layout(info.files.front(), request, info.header, info.warnings);
    info.layout.name = std::string(chosen.layout->name());
    info.layout.source = chosen.source;
    info.layout.reason = chosen.reason;
    info.layout.cube_convention = chosen.cube_convention;
    layout = std::move(chosen.layout);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::invalid_input) throw;
    info.layout.error = e.what();
  }
  return layout;
}

// Each file's colour conversion (with its note), the first one's recorded in info.
std::vector<io::ColorConversion> describe_colour(MapInfo& info, const io::ColorContext& colour_context,
                                                 const Readers& readers) {
  std::vector<io::ColorConversion> colours;
  for (std::size_t k = 0; k < readers.size(); ++k) {
    colours.push_back(colour_context.conversion(io::file_color(readers[k]->header()), info.files[k]));
    if (!colours.back().note().empty()) info.notes.push_back(info.files[k] + ": " + colours.back().note());
  }
  const io::ColorSpaceRecord& colour = colours.front().record();
  info.color_space.name = colour.input;
  info.color_space.source = colour.input_source;
  info.color_space.working = colour.working;
  info.color_space.conversion = colour.conversion;
  return colours;
}

// The strip's values as projected: after the non-finite policy, in the working colour
// space, after the negative policy (the texel policy's own counts are not needed here).
// Texels still holding a non-finite value are zeroed for the conversion and left out of
// the mean (usable 0).
void police(std::span<const float> rgb, int width, int y0, const MapInput& input, const io::ColorConversion& colour,
            std::vector<float>& policed, std::vector<char>& usable) {
  policed.assign(rgb.begin(), rgb.end());
  envmap::TexelReport ignored;
  envmap::apply_nonfinite_policy(policed, width, y0, input.texels, ignored);
  usable.assign(policed.size() / 3, 1);
  for (std::size_t t = 0; t < usable.size(); ++t) {
    if (!std::isfinite(policed[3 * t]) || !std::isfinite(policed[3 * t + 1]) ||
        !std::isfinite(policed[3 * t + 2])) {
      usable[t] = 0;
      policed[3 * t] = policed[3 * t + 1] = policed[3 * t + 2] = 0.0f;
    }
  }
  colour.apply(policed);
  envmap::apply_negative_policy(policed, width, y0, input.texels, ignored);
}

// One row of w texels: statistics of the values as read (px), and with a layout (omega,
// else empty) the solid-angle weighted sum of the usable values as projected (pp).
void add_row(const float* px, const float* pp, const char* usable, std::size_t w, std::span<const double> omega,
             MapInfo& info, Sums& sums) {
  const bool layout = !omega.empty();
  std::array<double, 3> row_sum{0.0, 0.0, 0.0};
  std::array<double, 3> row_weighted{0.0, 0.0, 0.0};
  double row_omega = 0.0;
  for (std::size_t x = 0; x < w; ++x) {
    bool nan = false, inf = false, negative = false;
    for (std::size_t c = 0; c < 3; ++c) {
      const double v = px[3 * x + c];
      io::ChannelStats& s = info.channels[c];
      if (std::isnan(v)) {
        ++s.nan;
        nan = true;
        continue;
      }
      if (std::isinf(v)) {
        ++s.inf;
        inf = true;
        continue;
      }
      ++s.finite;
      if (v < 0.0) {
        ++s.negative;
        negative = true;
      }
      sums.acc[c].min = std::min(sums.acc[c].min, v);
      sums.acc[c].max = std::max(sums.acc[c].max, v);
      row_sum[c] += v;
    }
    info.nan_texels += nan ? 1 : 0;
    info.inf_texels += (inf && !nan) ? 1 : 0;
    info.negative_texels += negative ? 1 : 0;
    const bool finite = usable[x] != 0;
    if (layout && finite && omega[x] > 0.0) {
      for (std::size_t c = 0; c < 3; ++c) row_weighted[c] += omega[x] * pp[3 * x + c];
      row_omega += omega[x];
      ++info.weighted_texels;
    }
  }
  for (std::size_t c = 0; c < 3; ++c) {
    sums.acc[c].sum += row_sum[c];
    sums.weighted[c] += row_weighted[c];
  }
  info.solid_angle_sum += row_omega;
}

// Every strip of every file, in order.
void read_statistics(MapInfo& info, const MapInput& input, Readers& readers,
                     const std::vector<io::ColorConversion>& colours, const envmap::Layout* layout,
                     const CancelToken& cancel, Sums& sums) {
  const io::ImageHeader& h = info.header;
  std::vector<float> rgb, policed;
  std::vector<char> usable;  // per texel of the strip: finite after the non-finite policy
  std::vector<Vec3> dirs(static_cast<std::size_t>(h.width));
  std::vector<double> omega(static_cast<std::size_t>(h.width));
  int row0 = 0;
  for (std::size_t k = 0; k < readers.size(); ++k) {
    io::ImageReader& reader = *readers[k];
    const auto w = static_cast<std::size_t>(h.width);
    for (int y0 = 0; y0 < h.height; y0 += reader.strip_rows()) {
      cancel.check();
      const int y1 = std::min(h.height, y0 + reader.strip_rows());
      rgb.resize(3 * w * static_cast<std::size_t>(y1 - y0));
      reader.read_rgb_rows(y0, y1, rgb);
      police(rgb, h.width, y0, input, colours[k], policed, usable);
      for (int y = y0; y < y1; ++y) {
        if (layout) layout->row_geometry(row0 + y, dirs, omega);
        const auto row = static_cast<std::size_t>(y - y0) * w;
        add_row(rgb.data() + row * 3, policed.data() + row * 3, usable.data() + row, w,
                layout ? std::span<const double>(omega) : std::span<const double>(), info, sums);
      }
      info.texels += static_cast<std::int64_t>(w) * (y1 - y0);
    }
    row0 += h.height;
  }
}

}  // namespace

MapInfo inspect_map(const MapInput& input, const CancelToken& cancel) {
  MapInfo info;
  const io::ColorContext colour_context(input.color);
  info.files = input_files(input);
  Readers readers = open_files(info, input, cancel);
  const std::unique_ptr<envmap::Layout> layout = describe_layout(info, input);
  const std::vector<io::ColorConversion> colours = describe_colour(info, colour_context, readers);

  Sums sums;
  read_statistics(info, input, readers, colours, layout.get(), cancel, sums);
  const io::ImageHeader& h = info.header;
  for (std::size_t c = 0; c < 3; ++c) {
    io::ChannelStats& s = info.channels[c];
    s.source = h.rgb_sources[c];
    if (s.finite > 0) {
      s.min = sums.acc[c].min;
      s.max = sums.acc[c].max;
      s.mean = sums.acc[c].sum / static_cast<double>(s.finite);
    }
  }
  if (layout && info.solid_angle_sum > 0.0) {
    info.weighted_mean = std::array<double, 3>{sums.weighted[0] / info.solid_angle_sum,
                                               sums.weighted[1] / info.solid_angle_sum,
                                               sums.weighted[2] / info.solid_angle_sum};
  }
  return info;
}

}  // namespace shbake::bake
