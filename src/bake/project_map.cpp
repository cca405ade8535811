// SPDX-License-Identifier: MIT
#include "bake/project_map.h"

#include <cstdio>
#include <functional>
#include <memory>

#include "bake/quality_projection.h"
#include "bake/rotate_coeffs.h"
#include "core/error.h"
#include "io/color.h"
#include "io/files.h"

namespace shbake::bake {
namespace {

// File values -> working-space values for one strip: the non-finite policy on the file's
// values (so counts and coordinates are the file's), the colour conversion, then the
// negative policy on working-space values (what is integrated). Returns false, converting
// nothing, once a non-finite value waits for an error.
bool condition_strip(std::span<float> rgb, int width, int y0, const MapInput& input,
                     const io::ColorConversion& colour, const Exec& exec, ProjectedMap& out,
                     std::int64_t& saturated) {
  envmap::apply_nonfinite_policy(rgb, width, y0, input.texels, out.texels);
  if (input.texels.nonfinite == envmap::NonFinitePolicy::error && out.texels.nonfinite() > 0) {
    return false;
  }
  saturated += colour.apply(rgb, exec);
  envmap::apply_negative_policy(rgb, width, y0, input.texels, out.texels);
  return true;
}

std::string matrix_text(const Mat3& m) {
  std::string s = "matrix:";
  char buf[32];
  for (int k = 0; k < 9; ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", m(k / 3, k % 3));
    s += (k ? "," : "") + std::string(buf);
  }
  return s;
}

}  // namespace

std::vector<std::string> input_files(const MapInput& input) {
  if (input.face_paths.size() == 6) return input.face_paths;
  if (!input.face_paths.empty()) {
    throw Error(ErrorKind::invalid_argument,
                "give one input image, or six face images for --layout faces");
  }
  if (input.layout == LayoutChoice::automatic || input.layout == LayoutChoice::faces) {
    std::vector<std::string> faces = expand_face_pattern(input.path);
    if (!faces.empty()) return faces;
  }
  if (input.layout == LayoutChoice::faces) {
    throw Error(ErrorKind::invalid_argument,
                input.path + ": --layout faces needs six face files or a pattern holding "
                             "{face} (replaced by px, nx, py, ny, pz, nz)");
  }
  return {input.path};
}

namespace {

// The files of a map with their readers, the chosen layout and each file's colour
// conversion: everything decided before the first pixel is read.
struct OpenedMap {
  std::vector<std::string> files;
  std::vector<std::unique_ptr<io::ImageReader>> readers;
  ChosenLayout chosen;
  std::vector<io::ColorConversion> colours;
};

OpenedMap open_map(const MapInput& input, std::vector<std::string>& warnings,
                   std::vector<std::string>& notes) {
  const io::ColorContext colour_context(input.color);
  OpenedMap m;
  m.files = input_files(input);
  // Every header is read and checked before any pixel.
  for (const std::string& f : m.files) {
    m.readers.push_back(std::make_unique<io::ImageReader>(f, input.read));
    for (const auto& w : m.readers.back()->header().warnings) warnings.push_back(f + ": " + w);
  }
  const io::ImageHeader& h = m.readers.front()->header();
  const LayoutRequest request{input.layout, input.cube_convention, m.files.size() == 6};
  m.chosen = choose_layout(m.files.front(), request, h, warnings);
  for (std::size_t k = 1; k < m.readers.size(); ++k) {
    const io::ImageHeader& hk = m.readers[k]->header();
    if (hk.width != h.width || hk.height != h.height) {
      throw Error(ErrorKind::invalid_input,
                  m.files[k] + ": reading header: face is " + std::to_string(hk.width) + "x" +
                      std::to_string(hk.height) + ", expected " + std::to_string(h.width) +
                      "x" + std::to_string(h.height) + " like " + m.files.front());
    }
  }
  notes.push_back((m.files.size() == 6 ? input.path : m.files.front()) + ": layout " +
                  std::string(m.chosen.layout->name()) + " (" + m.chosen.reason + ")");
  // Each file's own metadata decides its input colour space (face files may differ).
  for (std::size_t k = 0; k < m.readers.size(); ++k) {
    m.colours.push_back(
        colour_context.conversion(io::file_color(m.readers[k]->header()), m.files[k]));
  }
  return m;
}

// Reads every strip of every file, conditions it and hands the clean ones to visit(layout
// row, rows, rgb); six face files are the rows of one virtual strip. After the last strip,
// throws for non-finite texels under NonFinitePolicy::error. Returns the number of values
// the colour conversion saturated.
std::int64_t stream_map(OpenedMap& m, const MapInput& input, const Exec& exec, ProjectedMap& out,
                        const std::function<void(int, int, std::span<const float>)>& visit) {
  std::vector<float> rgb;
  bool poisoned = false;  // a non-finite value is pending an error: stop passing strips on
  std::int64_t saturated = 0;  // values the colour conversion took beyond the float range
  std::size_t bad_file = 0;
  int row0 = 0;  // first layout row of the current file
  for (std::size_t k = 0; k < m.readers.size(); ++k) {
    io::ImageReader& reader = *m.readers[k];
    const int width = reader.header().width, height = reader.header().height;
    const int strip = reader.strip_rows();
    for (int y0 = 0; y0 < height; y0 += strip) {
      const int y1 = std::min(height, y0 + strip);
      rgb.resize(static_cast<std::size_t>(3) * static_cast<std::size_t>(width) *
                 static_cast<std::size_t>(y1 - y0));
      reader.read_rgb_rows(y0, y1, rgb);
      const std::int64_t negative_before = out.texels.negative;
      if (!poisoned &&
          !condition_strip(rgb, width, y0, input, m.colours[k], exec, out, saturated)) {
        poisoned = true;
        bad_file = k;
      }
      if (negative_before == 0 && out.texels.negative > 0) out.negative_file = m.files[k];
      if (!poisoned) visit(row0 + y0, y1 - y0, rgb);
    }
    row0 += height;
  }
  if (poisoned) {
    const auto& t = out.texels;
    throw Error(ErrorKind::invalid_input,
                m.files[bad_file] + ": checking texels: " + std::to_string(t.nan) + " NaN and " +
                    std::to_string(t.inf) + " infinite values, the first at pixel (" +
                    std::to_string(t.first_nonfinite.x) + ", " +
                    std::to_string(t.first_nonfinite.y) +
                    "); expected finite radiance (use --nonfinite zero|clamp to repair)");
  }
  return saturated;
}

}  // namespace

void scan_map(const MapInput& input, const StripObserver& observer, const Exec& exec) {
  ProjectedMap scratch;
  OpenedMap m = open_map(input, scratch.warnings, scratch.notes);
  stream_map(m, input, exec, scratch, [&](int y0, int rows, std::span<const float> rgb) {
    observer(*m.chosen.layout, y0, rows, rgb);
  });
}

ProjectedMap project_map(const MapInput& input, const envmap::ProjectOptions& base_options,
                         std::span<const RotationSpec> rotations, const StripObserver& observer) {
  envmap::ProjectOptions options = base_options;
  for (const RotationSpec& r : rotations) options.rotation = r.matrix * options.rotation;
  ProjectedMap out;
  OpenedMap m = open_map(input, out.warnings, out.notes);
  const std::vector<std::string>& files = m.files;
  const io::ImageHeader& h = m.readers.front()->header();
  const ChosenLayout& chosen = m.chosen;
  MapProjector projector(*chosen.layout, options, input.quality);  // quality: see quality_projection.h
  const std::int64_t saturated =
      stream_map(m, input, options.exec, out, [&](int y0, int rows, std::span<const float> rgb) {
        if (observer) observer(*chosen.layout, y0, rows, rgb);
        projector.add_rows(y0, rows, rgb);
      });

  io::CoeffDocument& doc = out.document;
  doc.kind = "radiance";
  doc.channels = {"R", "G", "B"};
  doc.coeffs = projector.result();
  doc.axes = options.axes.to_string();
  if (!(base_options.rotation == Mat3::identity())) {
    record_frame_rotation(doc, {matrix_text(base_options.rotation), base_options.rotation,
                                "project", "texel directions"});
  }
  for (const RotationSpec& r : rotations) {
    record_frame_rotation(doc, {r.text, r.matrix, "project", "texel directions"});
  }
  doc.color_space = m.colours.front().record();
  if (saturated > 0) {
    out.warnings.push_back(input.path + ": the colour conversion " + doc.color_space.input +
                           " -> " + doc.color_space.working + " took " +
                           std::to_string(saturated) +
                           " values beyond the float range; they were saturated to +-FLT_MAX");
  }

  io::SourceRecord src;
  src.path = files.front();
  src.sha256 = io::sha256_file(files.front());
  src.width = h.width;
  src.height = h.height;
  src.subimage = h.subimage;
  src.layout = std::string(chosen.layout->name());
  src.layout_source = chosen.source;
  src.cube_convention = chosen.cube_convention;
  src.channels = h.channel_mapping;
  if (files.size() == 6) {
    for (const std::string& f : files) src.faces.push_back({f, io::sha256_file(f)});
  }
  doc.source = src;

  io::ProjectionRecord pr;
  pr.texels = projector.texel_count();
  pr.solid_angle_sum = projector.solid_angle_sum();
  pr.negative_values = out.texels.negative;
  pr.negative_policy = std::string(envmap::policy_name(input.texels.negative));
  pr.nonfinite_values = out.texels.nonfinite();
  pr.nonfinite_policy = std::string(envmap::policy_name(input.texels.nonfinite));
  projector.record(pr);
  doc.projection = pr;
  return out;
}

}  // namespace shbake::bake
