// SPDX-License-Identifier: MIT
#include "bake/project_map.h"

#include <memory>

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

// Reads every strip of `reader`, applies the texel policy and calls on_strip on the clean
// ones; after the whole image, throws for non-finite texels under NonFinitePolicy::error.
void stream_strips(const MapInput& input, io::ImageReader& reader, envmap::TexelReport& report,
                   const std::function<void(int, int, std::span<const float>)>& on_strip) {
  const io::ImageHeader& h = reader.header();
  const int strip = reader.strip_rows();
  std::vector<float> rgb;
  bool poisoned = false;  // a non-finite value is pending an error: stop passing strips on
  for (int y0 = 0; y0 < h.height; y0 += strip) {
    const int y1 = std::min(h.height, y0 + strip);
    rgb.resize(static_cast<std::size_t>(3) * static_cast<std::size_t>(h.width) *
               static_cast<std::size_t>(y1 - y0));
    reader.read_rgb_rows(y0, y1, rgb);
    envmap::apply_texel_policy(rgb, h.width, y0, input.texels, report);
    if (input.texels.nonfinite == envmap::NonFinitePolicy::error && report.nonfinite() > 0) {
      poisoned = true;
    }
    if (!poisoned) on_strip(y0, y1 - y0, rgb);
  }
  if (poisoned) {
    throw Error(ErrorKind::invalid_input,
                input.path + ": checking texels: " + std::to_string(report.nan) + " NaN and " +
                    std::to_string(report.inf) + " infinite values, the first at pixel (" +
                    std::to_string(report.first_nonfinite.x) + ", " +
                    std::to_string(report.first_nonfinite.y) +
                    "); expected finite radiance (use --nonfinite zero|clamp to repair)");
  }
}

}  // namespace

void scan_map(const MapInput& input, const StripObserver& observer) {
  io::ImageReader reader(input.path, input.read);
  std::vector<std::string> warnings;
  ChosenLayout chosen = choose_layout(input, reader.header(), warnings);
  envmap::TexelReport report;
  stream_strips(input, reader, report, [&](int y0, int rows, std::span<const float> rgb) {
    observer(*chosen.layout, y0, rows, rgb);
  });
}

ProjectedMap project_map(const MapInput& input, const envmap::ProjectOptions& options,
                         const StripObserver& observer) {
  ProjectedMap out;
  io::ImageReader reader(input.path, input.read);
  const io::ImageHeader& h = reader.header();
  for (const auto& w : h.warnings) out.warnings.push_back(input.path + ": " + w);
  ChosenLayout chosen = choose_layout(input, h, out.warnings);

  envmap::Projector projector(*chosen.layout, options);
  stream_strips(input, reader, out.texels, [&](int y0, int rows, std::span<const float> rgb) {
    if (observer) observer(*chosen.layout, y0, rows, rgb);
    projector.add_rows(y0, rows, rgb);
  });

  io::CoeffDocument& doc = out.document;
  doc.kind = "radiance";
  doc.channels = {"R", "G", "B"};
  doc.coeffs = projector.result();
  doc.axes = options.axes.to_string();
  doc.color_space.working = "lin_rec709";
  doc.color_space.input = h.color_space.empty() ? "unknown" : h.color_space;
  doc.color_space.input_source = h.color_space.empty() ? "none" : "oiio:ColorSpace metadata";
  doc.color_space.conversion = "none";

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
