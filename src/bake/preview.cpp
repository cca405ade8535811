// SPDX-License-Identifier: MIT
#include "bake/preview.h"
#include "bake/preview_glossy.h"
#include "bake/preview_irradiance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/axes.h"
#include "core/error.h"
#include "io/brdf_texture_read.h"
#include "io/coeff_json.h"

namespace shbake::bake {
namespace {

constexpr const char* kToneCurve =
    "x * 2^stops, then x / (1 + x) (Reinhard), then the sRGB encoding (IEC 61966-2-1), 8 bits; negative values "
    "show as 0";
constexpr const char* kHeatColors =
    "log10 of the largest channel's relative error from log10_min to log10_max runs black, blue, green, yellow, "
    "red in equal steps, clamped at both ends";
constexpr const char* kLatLongView =
    "lat-long texels in the base frame (formats/conventions.md): centre +Z, top +Y, moving right turns towards -X";
constexpr const char* kSphereView =
    "two orthographic views of a white Lambertian sphere, left seen from +Z (+Y up, +X right), right seen from -Z "
    "(+Y up, -X right); A = 1 on the disks";

double srgb_encode(double t) noexcept {
  return t <= 0.0031308 ? 12.92 * t : 1.055 * std::pow(t, 1.0 / 2.4) - 0.055;
}

}  // namespace

io::PreviewImage new_preview_image(const std::string& name, const std::string& view, const std::string& quantity,
                                   const std::string& description, int w, int h, bool alpha) {
  if (std::find(kPreviewImageNames.begin(), kPreviewImageNames.end(), name) == kPreviewImageNames.end()) {
    throw Error(ErrorKind::internal, "preview image " + name + " is not in kPreviewImageNames");
  }
  io::PreviewImage im;
  im.name = name;
  im.view = view;
  im.quantity = quantity;
  im.description = description;
  im.width = w;
  im.height = h;
  im.alpha = alpha;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * (alpha ? 4u : 3u);
  im.exact.assign(n, 0.0f);
  im.display.assign(n, 0);
  return im;
}

bool sphere_normal(int i, int j, int s, Vec3& n, bool& back) noexcept {
  back = i >= s;
  const int ii = back ? i - s : i;
  const double u = (2.0 * ii + 1.0 - s) / s, v = (s - 2.0 * j - 1.0) / s;
  const double r2 = u * u + v * v;
  if (r2 > 1.0) return false;
  const double nz = std::sqrt(1.0 - r2);
  n = back ? Vec3{-u, v, -nz} : Vec3{u, v, nz};
  return true;
}

namespace {

/// A display value in [0, 1] as the byte a PNG stores: the float value times 255, rounded
/// to nearest (halves away from 0), as OpenImageIO converts float pixels to 8 bits.
std::uint8_t display_byte(double v) noexcept {
  const float f = static_cast<float>(std::clamp(v, 0.0, 1.0));
  return static_cast<std::uint8_t>(std::round(f * 255.0f));
}

// Finishes the display values of a radiance-like image or a heat map from its exact values.
void encode(io::PreviewImage& im, double stops) {
  const std::size_t nch = im.alpha ? 4 : 3;
  const bool heat = im.quantity == "relative error";
  im.display_encoding = heat ? kHeatColors : kToneCurve;
  for (std::size_t p = 0; p < im.exact.size() / nch; ++p) {
    const float* e = &im.exact[p * nch];
    std::uint8_t* d = &im.display[p * nch];
    if (im.alpha && e[3] == 0.0f) continue;
    if (heat) {
      const auto rgb = heat_color(std::max({e[0], e[1], e[2]}));
      for (std::size_t c = 0; c < 3; ++c) d[c] = display_byte(rgb[c]);
    } else {
      for (std::size_t c = 0; c < 3; ++c) d[c] = display_byte(tone_map(e[c], stops));
    }
    if (im.alpha) d[3] = display_byte(e[3]);
  }
}

void check_size(const std::string& option, int value, int lo, int hi, bool even) {
  if (value < lo || value > hi || (even && value % 2 != 0)) {
    throw Error(ErrorKind::invalid_argument, option + " must be " + (even ? "an even number " : "") + "from " +
                                                 std::to_string(lo) + " to " + std::to_string(hi) + ", not " +
                                                 std::to_string(value));
  }
}

}  // namespace

double tone_map(double x, double stops) noexcept {
  const double v = std::max(0.0, x * std::exp2(stops));
  return std::clamp(srgb_encode(v / (1.0 + v)), 0.0, 1.0);
}

std::array<double, 3> heat_color(double relative_error) noexcept {
  static constexpr std::array<std::array<double, 3>, 5> kStops{{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}};
  const double l = relative_error > 0.0 ? std::log10(relative_error) : kErrorLog10Min;
  const double s = std::clamp((l - kErrorLog10Min) / (kErrorLog10Max - kErrorLog10Min), 0.0, 1.0) * 4.0;
  const auto i = static_cast<std::size_t>(std::min(3.0, std::floor(s)));
  const double f = s - static_cast<double>(i);
  std::array<double, 3> out{};
  for (std::size_t c = 0; c < 3; ++c) out[c] = kStops[i][c] + f * (kStops[i + 1][c] - kStops[i][c]);
  return out;
}

std::int64_t preview_memory(const PreviewOptions& options, std::int64_t texture_bytes) noexcept {
  const std::int64_t w = options.width, s = options.sphere_size;
  const std::int64_t leaves = std::int64_t{2} << (2 * std::clamp(options.max_level, 0, envmap::kMaxReferenceLevel));
  std::int64_t bytes = kLatLongTexelBytes * w * (w / 2) + kSpherePixelBytes * 2 * s * s + kReferenceLeafBytes * leaves;
  if (options.material) {
    const std::int64_t cells = std::int64_t{2} << (2 * std::clamp(options.glossy_level, 0, brdf::kMaxGlossyLevel));
    bytes += kSpherePixelBytes * 2 * s * s + texture_bytes + brdf::kGlossyCellBytes * cells;
  }
  return bytes;
}

namespace {

// The lighting must reach the texture's degree and hold radiance (checked before the map and
// the layers are read).
void check_glossy_lighting(const io::BrdfSidecar& sidecar, const std::optional<ShFile>& file, int lmax) {
  const std::string lighting = file ? file->path : "the map's projection (--lmax)";
  if (file && file->kind != "radiance") {
    throw Error(ErrorKind::invalid_input, file->path + ": glossy shading with " + sidecar.path +
                                              " needs radiance coefficients, not " + file->kind);
  }
  if (sidecar.lmax > lmax) {
    throw Error(ErrorKind::invalid_input,
                sidecar.path + ": the BRDF texture has lmax " + std::to_string(sidecar.lmax) + ", more than the " +
                    "lighting's lmax " + std::to_string(lmax) + " (" + lighting + "); give lighting of lmax " +
                    std::to_string(sidecar.lmax) + " or more");
  }
}

void check_sizes(const PreviewOptions& options) {
  check_size("--width", options.width, 8, 16384, true);
  check_size("--sphere-size", options.sphere_size, 8, 8192, false);
  check_size("--glossy-reference-level", options.glossy_level, 0, brdf::kMaxGlossyLevel, false);
}

// Error(limit) when preview_memory exceeds the budget.
void check_memory(const PreviewOptions& options, const std::optional<io::BrdfSidecar>& sidecar) {
  const std::int64_t texture_bytes = sidecar ? io::brdf_layers_memory(*sidecar) : 0;
  if (const std::int64_t need = preview_memory(options, texture_bytes); need > options.max_memory) {
    const auto mib = [](std::int64_t bytes) { return std::to_string((bytes + (std::int64_t{1} << 20) - 1) >> 20); };
    throw Error(ErrorKind::limit,
                "preview: images " + std::to_string(options.width) + " wide with spheres of " +
                    std::to_string(options.sphere_size) + " need about " + mib(need) + " MiB (" +
                    std::to_string(kLatLongTexelBytes) + " bytes a lat-long texel, " +
                    std::to_string(kSpherePixelBytes) + " a sphere pixel, the brute-force cells" +
                    (sidecar ? " and the BRDF texture" : "") + "), more than "
                    "the memory budget of " + mib(options.max_memory) +
                    " MiB; use a smaller width or sphere size, or a larger budget");
  }
}

// What the glossy spheres need besides the lighting: the sidecar's texture and material,
// and the brute-force cells the map's texels go into.
struct GlossyInputs {
  brdf::LobeTable texels;
  std::optional<brdf::Material> material;
  std::optional<brdf::GlossyCells> cells;
};

GlossyInputs read_glossy_inputs(const io::BrdfSidecar& sidecar, const std::optional<ShFile>& file, int lmax,
                                const PreviewOptions& options) {
  check_glossy_lighting(sidecar, file, lmax);
  GlossyInputs g;
  g.texels = io::read_brdf_layers(sidecar, options.exec.cancel);
  g.material.emplace(io::sidecar_material(sidecar));
  g.cells.emplace(options.glossy_level);
  return g;
}

// What the preview keeps of the map's texels as they are read: their box sums for the
// map image, the solid-angle weighted sum of their grey values, and (glossy) their cells.
struct MapTexels {
  MapTexels(int w, int h) : pyramid(w, h) {}
  LatLongPyramid pyramid;
  double grey_sum = 0.0, omega_sum = 0.0;
};

MapPass read_map_texels(const MapInput& input, int lmax, const std::optional<ShFile>& file,
                        const PreviewOptions& options, MapTexels& seen, std::optional<brdf::GlossyCells>& cells) {
  const Exec& exec = options.exec;
  std::vector<int> index;
  auto observe = [&](int, std::span<const Vec3> base, std::span<const Vec3>, std::span<const double> omega,
                     std::span<const float> rgb) {
    index.resize(base.size());
    constexpr std::size_t kPart = 4096;
    parallel_for(exec, (base.size() + kPart - 1) / kPart, [&](std::size_t part) {
      const std::size_t end = std::min(base.size(), (part + 1) * kPart);
      for (std::size_t i = part * kPart; i < end; ++i) index[i] = seen.pyramid.index_of(base[i]);
    });
    for (std::size_t i = 0; i < base.size(); ++i) {
      if (omega[i] == 0.0) continue;
      seen.pyramid.add(index[i], omega[i], &rgb[3 * i]);
      seen.grey_sum += (static_cast<double>(rgb[3 * i]) + rgb[3 * i + 1] + rgb[3 * i + 2]) / 3.0 * omega[i];
      seen.omega_sum += omega[i];
    }
    if (cells) cells->add(base, omega, rgb);
  };
  MapPass pass = read_map_in_frame(input, lmax, file ? &*file : nullptr, options.max_level, exec, observe);
  seen.pyramid.build();
  return pass;
}

// The map's own projection as the SH file of a preview without one.
ShFile projection_file(const MapPass& pass) {
  ShFile own;
  own.path = "";
  own.kind = "radiance";
  own.format = io::kCoeffFormat;
  own.coeffs = pass.projected.document.coeffs;
  own.color_space = pass.projected.document.color_space;
  return own;
}

// The document's record of its inputs, exposure and conventions; the images come later.
void describe(io::PreviewDocument& doc, const MapPass& pass, const ShFile& file, bool projected, int lmax,
              const MapTexels& seen, const PreviewOptions& options, std::vector<std::string>& notes) {
  doc.map = *pass.projected.document.source;
  doc.color_space = pass.projected.document.color_space;
  doc.projected = projected;
  doc.sh_path = file.path;
  doc.sh_sha256 = file.sha256;
  doc.sh_format = file.format;
  doc.sh_kind = file.kind;
  doc.lmax = lmax;
  doc.axes = Axes::parse(file.axes).to_string();
  doc.frame_rotation = file.frame_rotation;
  doc.map_mean = seen.omega_sum > 0.0 ? seen.grey_sum / seen.omega_sum : 0.0;
  doc.middle_grey = kMiddleGrey;
  if (options.exposure) {
    doc.exposure_stops = *options.exposure;
    doc.exposure_source = "--exposure";
  } else {
    doc.exposure_source = "auto";
    if (doc.map_mean > 0.0) {
      doc.exposure_stops = std::log2(kMiddleGrey / doc.map_mean);
    } else {
      notes.push_back("the map's mean is not positive; exposure 0 stops");
    }
  }
  doc.tone_curve = kToneCurve;
  doc.error_log10_min = kErrorLog10Min;
  doc.error_log10_max = kErrorLog10Max;
  doc.relative_floor = kRelativeFloor;
  doc.error_colors = kHeatColors;
  doc.width = options.width;
  doc.height = options.width / 2;
  doc.sphere_size = options.sphere_size;
  doc.latlong_view = kLatLongView;
  doc.sphere_view = kSphereView;
  doc.reference_columns = pass.reference.leaf_columns();
  doc.reference_rows = pass.reference.leaf_rows();
}

// The glossy spheres and their record in the document.
GlossySpheres glossy_spheres(const io::BrdfSidecar& sidecar, GlossyInputs& in, const ShFile& file,
                             const Mat3& frame, int s, const Exec& exec, io::PreviewDocument& doc) {
  in.cells->finish(frame);
  GlossyScene scene;
  scene.lighting = &file.coeffs;
  scene.texture = {&in.texels, sidecar.width};
  scene.material = &*in.material;
  scene.samples = in.cells->samples();
  scene.frame = frame;
  scene.relative_floor = kRelativeFloor;
  GlossySpheres glossy = render_glossy_spheres(scene, s, exec);
  io::PreviewGlossy& g = doc.glossy.emplace();
  g.sidecar = sidecar.path;
  g.sidecar_sha256 = sidecar.sha256;
  g.texture = sidecar.texture_path;
  g.model = std::string(brdf::model_name(sidecar.model));
  g.lmax = sidecar.lmax;
  g.pixel_type = word_of(io::pixel_types(), sidecar.pixel_type);
  g.resolution = sidecar.width;
  g.reference_columns = in.cells->columns();
  g.reference_rows = in.cells->rows();
  g.mean_relative_error = glossy.mean_relative_error;
  g.max_relative_error = glossy.max_relative_error;
  return glossy;
}

}  // namespace

PreviewResult make_preview(const MapInput& input, const std::optional<std::string>& sh_path,
                           const PreviewOptions& options) {
  check_sizes(options);
  std::optional<io::BrdfSidecar> sidecar;
  if (options.material) sidecar = io::read_brdf_sidecar(*options.material);
  check_memory(options, sidecar);
  const Exec& exec = options.exec;

  std::optional<ShFile> file;
  if (sh_path) file = read_sh_file(*sh_path, {}, exec.cancel);
  const int lmax = file ? file->coeffs.lmax() : options.lmax.value_or(sidecar ? sidecar->lmax : 2);
  GlossyInputs glossy_in;
  if (sidecar) glossy_in = read_glossy_inputs(*sidecar, file, lmax, options);

  MapTexels seen(options.width, options.width / 2);
  const MapPass pass = read_map_texels(input, lmax, file, options, seen, glossy_in.cells);

  PreviewResult out;
  out.warnings = pass.projected.warnings;
  out.notes = pass.projected.notes;
  if (!file) file = projection_file(pass);
  const FileFunction fn(*file);
  const Mat3 frame = file->frame();
  io::PreviewDocument& doc = out.document;
  describe(doc, pass, *file, !sh_path, lmax, seen, options, out.notes);

  const IrradianceComparison cmp{fn, frame, pass.reference, exec};
  LatLongPreview ll = render_latlong_images(cmp, seen.pyramid, options.width, lmax);
  SpherePreview sph = render_sphere_images(cmp, options.sphere_size, ll.peak);
  doc.reference_bound = std::max(ll.bound, sph.bound);
  std::optional<GlossySpheres> glossy;
  if (sidecar) glossy = glossy_spheres(*sidecar, glossy_in, *file, frame, options.sphere_size, exec, doc);

  doc.images.push_back(std::move(ll.map));
  if (fn.radiance()) {
    doc.images.push_back(std::move(ll.reconstruction));
  } else {
    out.notes.push_back(file->path + " holds irradiance: no radiance reconstruction image");
  }
  for (io::PreviewImage* im : {&ll.irradiance, &ll.reference, &ll.error, &sph.irradiance, &sph.reference, &sph.error}) {
    doc.images.push_back(std::move(*im));
  }
  if (glossy) {
    for (io::PreviewImage* im : {&glossy->shaded, &glossy->reference, &glossy->error}) {
      doc.images.push_back(std::move(*im));
    }
  }
  for (io::PreviewImage& im : doc.images) encode(im, doc.exposure_stops);
  return out;
}

}  // namespace shbake::bake
