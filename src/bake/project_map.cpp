// SPDX-License-Identifier: MIT
#include "bake/project_map.h"

#include <memory>

#include "core/error.h"
#include "io/files.h"

namespace shbake::bake {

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

ProjectedMap project_map(const MapInput& input, const envmap::ProjectOptions& options) {
  ProjectedMap out;
  const std::vector<std::string> files = input_files(input);
  // Every header is read and checked before any pixel.
  std::vector<std::unique_ptr<io::ImageReader>> readers;
  for (const std::string& f : files) {
    readers.push_back(std::make_unique<io::ImageReader>(f, input.read));
    for (const auto& w : readers.back()->header().warnings) out.warnings.push_back(f + ": " + w);
  }
  const io::ImageHeader& h = readers.front()->header();
  const LayoutRequest request{input.layout, input.cube_convention, files.size() == 6};
  const ChosenLayout chosen = choose_layout(files.front(), request, h, out.warnings);
  for (std::size_t k = 1; k < readers.size(); ++k) {
    const io::ImageHeader& hk = readers[k]->header();
    if (hk.width != h.width || hk.height != h.height) {
      throw Error(ErrorKind::invalid_input,
                  files[k] + ": reading header: face is " + std::to_string(hk.width) + "x" +
                      std::to_string(hk.height) + ", expected " + std::to_string(h.width) +
                      "x" + std::to_string(h.height) + " like " + files.front());
    }
  }
  out.notes.push_back((files.size() == 6 ? input.path : files.front()) + ": layout " +
                      std::string(chosen.layout->name()) + " (" + chosen.reason + ")");

  envmap::Projector projector(*chosen.layout, options);
  std::vector<float> rgb;
  bool poisoned = false;  // a non-finite value is pending an error: stop projecting
  std::size_t bad_file = 0;
  int row0 = 0;  // first layout row of the current file
  for (std::size_t k = 0; k < readers.size(); ++k) {
    io::ImageReader& reader = *readers[k];
    const int width = reader.header().width, height = reader.header().height;
    const int strip = reader.strip_rows();
    for (int y0 = 0; y0 < height; y0 += strip) {
      const int y1 = std::min(height, y0 + strip);
      rgb.resize(static_cast<std::size_t>(3) * static_cast<std::size_t>(width) *
                 static_cast<std::size_t>(y1 - y0));
      reader.read_rgb_rows(y0, y1, rgb);
      const std::int64_t negative_before = out.texels.negative;
      envmap::apply_texel_policy(rgb, width, y0, input.texels, out.texels);
      if (negative_before == 0 && out.texels.negative > 0) out.negative_file = files[k];
      if (input.texels.nonfinite == envmap::NonFinitePolicy::error &&
          out.texels.nonfinite() > 0 && !poisoned) {
        poisoned = true;
        bad_file = k;
      }
      if (!poisoned) projector.add_rows(row0 + y0, y1 - y0, rgb);
    }
    row0 += height;
  }
  if (poisoned) {
    const auto& t = out.texels;
    throw Error(ErrorKind::invalid_input,
                files[bad_file] + ": checking texels: " + std::to_string(t.nan) + " NaN and " +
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
  doc.color_space.working = "lin_rec709";
  doc.color_space.input = h.color_space.empty() ? "unknown" : h.color_space;
  doc.color_space.input_source = h.color_space.empty() ? "none" : "oiio:ColorSpace metadata";
  doc.color_space.conversion = "none";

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
  doc.projection = pr;
  return out;
}

}  // namespace shbake::bake
