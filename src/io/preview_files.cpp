// SPDX-License-Identifier: MIT
#include "io/preview_files.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/version.h"
#include "io/json_text.h"
#include "io/image_encode.h"
#include "io/records.h"

namespace shbake::io {
namespace {

namespace fs = std::filesystem;

std::string shortest(double v) { return Json(v).dump(); }

bool radiance_like(const PreviewImage& im) { return im.quantity != "relative error"; }

std::vector<std::pair<std::string, std::string>> metadata(const PreviewDocument& doc, const PreviewImage& im,
                                                          bool png) {
  std::vector<std::pair<std::string, std::string>> m;
  m.emplace_back("ImageDescription", im.description);
  m.emplace_back("Software", std::string(kToolName) + " " + kToolVersion);
  m.emplace_back("shbake:quantity", im.quantity);
  m.emplace_back("shbake:view", im.view);
  if (radiance_like(im)) m.emplace_back("shbake:exposure_stops", shortest(doc.exposure_stops));
  m.emplace_back("shbake:display", png ? im.display_encoding : "none: exact linear values");
  if (radiance_like(im)) m.emplace_back("shbake:working_colorspace", doc.color_space.working);
  return m;
}

Json glossy_json(const PreviewGlossy& g) {
  Json gl;
  gl["sidecar"] = portable_path(g.sidecar);
  gl["sidecar_sha256"] = g.sidecar_sha256;
  gl["texture"] = portable_path(g.texture);
  gl["model"] = g.model;
  gl["lmax"] = g.lmax;
  gl["pixel_type"] = g.pixel_type;
  gl["resolution"] = g.resolution;
  gl["shading"] = "sum over l <= lmax of (R L)_lm B_lm(w_o): the lighting rotated into the tangent frame, B "
                  "bilinear from the stored texels (brdf/glossy_shading.h, shaders/shbake_glossy.glsl)";
  gl["reference"] = "sum over the cells of L f(w_i, w_o) max(0, cos theta_i) dOmega";
  gl["reference_columns"] = g.reference_columns;
  gl["reference_rows"] = g.reference_rows;
  gl["error"] = "max over R, G, B of |G - G_ref| / max(G_ref, relative_floor * peak), over the disks' pixels";
  gl["mean_relative_error"] = finite_number(g.mean_relative_error, "glossy error");
  gl["max_relative_error"] = finite_number(g.max_relative_error, "glossy error");
  return gl;
}

Json images_json(const std::vector<PreviewImage>& list) {
  Json images = Json::array();
  for (const PreviewImage& im : list) {
    Json i;
    i["name"] = im.name;
    i["png"] = im.name + ".png";
    i["exr"] = im.name + ".exr";
    i["view"] = im.view;
    i["quantity"] = im.quantity;
    i["description"] = im.description;
    i["width"] = im.width;
    i["height"] = im.height;
    i["channels"] = im.alpha ? Json::array({"R", "G", "B", "A"}) : Json::array({"R", "G", "B"});
    i["display"] = im.display_encoding;
    images.push_back(std::move(i));
  }
  return images;
}

}  // namespace

std::string format_preview_json(const PreviewDocument& doc) {
  Json j;
  j["format"] = kPreviewFormat;
  j["schema_version"] = kPreviewSchemaVersion;
  j["map"] = source_json(doc.map);
  j["color_space"] = color_space_json(doc.color_space);
  Json sh;
  sh["projected"] = doc.projected;
  if (!doc.projected) {
    sh["path"] = portable_path(doc.sh_path);
    sh["sha256"] = doc.sh_sha256;
    sh["format"] = doc.sh_format;
  }
  sh["kind"] = doc.sh_kind;
  sh["lmax"] = doc.lmax;
  sh["convention"] = convention_json(doc.axes, doc.frame_rotation);
  j["sh"] = std::move(sh);
  Json exposure;
  exposure["stops"] = finite_number(doc.exposure_stops, "exposure");
  exposure["source"] = doc.exposure_source;
  exposure["map_mean"] = finite_number(doc.map_mean, "map mean");
  exposure["middle_grey"] = finite_number(doc.middle_grey, "middle grey");
  exposure["tone_curve"] = doc.tone_curve;
  j["exposure"] = std::move(exposure);
  Json heat;
  heat["quantity"] = "max over R, G, B of |E - E_ref| / max(E_ref, relative_floor * peak)";
  heat["relative_floor"] = finite_number(doc.relative_floor, "relative floor");
  heat["log10_min"] = finite_number(doc.error_log10_min, "heat map range");
  heat["log10_max"] = finite_number(doc.error_log10_max, "heat map range");
  heat["colors"] = doc.error_colors;
  j["error_scale"] = std::move(heat);
  Json views;
  views["latlong"] = doc.latlong_view;
  views["latlong_size"] = Json::array({doc.width, doc.height});
  views["spheres"] = doc.sphere_view;
  views["sphere_size"] = doc.sphere_size;
  j["views"] = std::move(views);
  Json ref;
  ref["columns"] = doc.reference_columns;
  ref["rows"] = doc.reference_rows;
  ref["bound_relative"] = finite_number(doc.reference_bound, "reference bound");
  j["reference"] = std::move(ref);
  if (doc.glossy) j["glossy"] = glossy_json(*doc.glossy);
  j["images"] = images_json(doc.images);
  j["tool"] = tool_json();
  return to_json_text(j);
}

std::vector<std::string> preview_file_paths(const std::string& dir, std::span<const std::string_view> image_names) {
  const fs::path folder(dir);
  std::vector<std::string> paths{(folder / kPreviewIndexName).string()};
  for (const std::string_view name : image_names) {
    paths.push_back((folder / (std::string(name) + ".exr")).string());
    paths.push_back((folder / (std::string(name) + ".png")).string());
  }
  return paths;
}

std::vector<OutputFile> encode_preview(const std::string& dir, PreviewDocument&& doc, const CancelToken& cancel) {
  std::vector<std::string_view> names;
  for (const PreviewImage& im : doc.images) names.push_back(im.name);
  const std::vector<std::string> paths = preview_file_paths(dir, names);
  std::vector<OutputFile> files;
  files.push_back({paths[0], format_preview_json(doc)});
  for (std::size_t k = 0; k < doc.images.size(); ++k) {
    PreviewImage& im = doc.images[k];
    ImageData data;
    data.width = im.width;
    data.height = im.height;
    data.channels = im.alpha ? std::vector<std::string>{"R", "G", "B", "A"} : std::vector<std::string>{"R", "G", "B"};
    data.encoding = ImageEncoding::exr_float;
    data.cancel = cancel;
    data.pixels = std::move(im.exact);
    im.exact = {};
    data.metadata = metadata(doc, im, false);
    const std::string& exr = paths[1 + 2 * k];
    files.push_back({exr, encode_image(exr, data)});
    data.encoding = ImageEncoding::png8;
    // The PNG encoder rounds (k / 255) x 255 back to the byte k, whatever the float rounding.
    data.pixels.resize(im.display.size());
    for (std::size_t i = 0; i < im.display.size(); ++i) data.pixels[i] = static_cast<float>(im.display[i]) / 255.0f;
    std::vector<std::uint8_t>().swap(im.display);
    data.metadata = metadata(doc, im, true);
    data.color_space = "sRGB";
    const std::string& png = paths[2 + 2 * k];
    files.push_back({png, encode_image(png, data)});
  }
  return files;
}

}  // namespace shbake::io
