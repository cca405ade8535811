// SPDX-License-Identifier: MIT
#include "bake/project_map.h"

#include <cstdio>
#include <memory>

#include "bake/rotate_coeffs.h"
#include "core/error.h"
#include "envmap/latlong.h"
#include "io/files.h"

namespace shbake::bake {
namespace {

struct ChosenLayout {
  std::unique_ptr<envmap::Layout> layout;
  std::string source;  // why this layout
};

ChosenLayout choose_layout(const MapInput& input, const io::ImageHeader& h,
                           std::vector<std::string>& warnings) {
  const std::string size = std::to_string(h.width) + "x" + std::to_string(h.height);
  switch (input.layout) {
    case LayoutChoice::latlong:
      if (h.width != 2 * h.height) {
        warnings.push_back(input.path + ": lat-long map is " + size +
                           ", not 2:1; texels are not square in angle");
      }
      return {std::make_unique<envmap::LatLongLayout>(h.width, h.height), "flag"};
    case LayoutChoice::automatic:
      if (h.texture_format == "LatLong Environment") {
        return {std::make_unique<envmap::LatLongLayout>(h.width, h.height), "envmap attribute"};
      }
      if (!h.texture_format.empty() && h.texture_format != "Plain Texture") {
        throw Error(ErrorKind::unsupported,
                    input.path + ": choosing the layout: the file says '" + h.texture_format +
                        "', which this version cannot read (supported: latlong)");
      }
      if (h.width == 2 * h.height) {
        return {std::make_unique<envmap::LatLongLayout>(h.width, h.height), "aspect ratio"};
      }
      throw Error(ErrorKind::invalid_input,
                  input.path + ": choosing the layout: cannot tell the layout of a " + size +
                      " image (latlong needs 2:1); give --layout");
  }
  throw Error(ErrorKind::internal, "choose_layout: unknown layout choice");
}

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

ProjectedMap project_map(const MapInput& input, const envmap::ProjectOptions& base_options,
                         std::span<const RotationSpec> rotations) {
  envmap::ProjectOptions options = base_options;
  for (const RotationSpec& r : rotations) options.rotation = r.matrix * options.rotation;
  ProjectedMap out;
  const io::ColorContext colour_context(input.color);
  io::ImageReader reader(input.path, input.read);
  const io::ImageHeader& h = reader.header();
  for (const auto& w : h.warnings) out.warnings.push_back(input.path + ": " + w);
  ChosenLayout chosen = choose_layout(input, h, out.warnings);
  const io::ColorConversion colour = colour_context.conversion(io::file_color(h), input.path);

  envmap::Projector projector(*chosen.layout, options);
  const int strip = reader.strip_rows();
  std::vector<float> rgb;
  bool poisoned = false;  // a non-finite value is pending an error: stop projecting
  std::int64_t saturated = 0;  // values the colour conversion took beyond the float range
  for (int y0 = 0; y0 < h.height; y0 += strip) {
    const int y1 = std::min(h.height, y0 + strip);
    rgb.resize(static_cast<std::size_t>(3) * static_cast<std::size_t>(h.width) *
               static_cast<std::size_t>(y1 - y0));
    reader.read_rgb_rows(y0, y1, rgb);
    if (!condition_strip(rgb, h.width, y0, input, colour, options.exec, out, saturated)) {
      poisoned = true;
    }
    if (!poisoned) projector.add_rows(y0, y1 - y0, rgb);
  }
  if (poisoned) {
    const auto& t = out.texels;
    throw Error(ErrorKind::invalid_input,
                input.path + ": checking texels: " + std::to_string(t.nan) + " NaN and " +
                    std::to_string(t.inf) + " infinite values, the first at pixel (" +
                    std::to_string(t.first_nonfinite.x) + ", " +
                    std::to_string(t.first_nonfinite.y) +
                    "); expected finite radiance (use --nonfinite zero|clamp to repair)");
  }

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
  doc.color_space = colour.record();
  if (saturated > 0) {
    out.warnings.push_back(input.path + ": the colour conversion " + colour.record().input +
                           " -> " + colour.record().working + " took " +
                           std::to_string(saturated) +
                           " values beyond the float range; they were saturated to +-FLT_MAX");
  }

  io::SourceRecord src;
  src.path = input.path;
  src.sha256 = io::sha256_file(input.path);
  src.width = h.width;
  src.height = h.height;
  src.subimage = h.subimage;
  src.layout = std::string(chosen.layout->name());
  src.layout_source = chosen.source;
  src.channels = h.channel_mapping;
  doc.source = src;

  io::ProjectionRecord pr;
  pr.texels = projector.texel_count();
  pr.solid_angle_sum = projector.solid_angle_sum();
  pr.negative_values = out.texels.negative;
  pr.negative_policy = std::string(envmap::policy_name(input.texels.negative));
  pr.nonfinite_values = out.texels.nonfinite();
  pr.nonfinite_policy = std::string(envmap::policy_name(input.texels.nonfinite));
  doc.projection = pr;
  return out;
}

}  // namespace shbake::bake
