// SPDX-License-Identifier: MIT
#include "bake/preview.h"
#include "bake/preview_glossy.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/axes.h"
#include "core/constants.h"
#include "core/error.h"
#include "envmap/latlong.h"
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

// Solid-angle weighted box sums of texels over a lat-long grid and its coarser levels
// (level k + 1 has ceil(w/2) x ceil(h/2) texels; texel (x, y) is the parent of 2x, 2x+1 and
// 2y, 2y+1 below it).
class LatLongPyramid {
 public:
  LatLongPyramid(int w, int h) {
    for (;;) {
      levels_.push_back({w, h, std::vector<double>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)});
      if (w == 1 && h == 1) break;
      w = (w + 1) / 2;
      h = (h + 1) / 2;
    }
  }
  int index_of(Vec3 d) const noexcept {
    const Level& l = levels_.front();
    const envmap::LatLongUv uv = envmap::dir_to_latlong(d);
    const int x = std::clamp(static_cast<int>(uv.u * l.w), 0, l.w - 1);
    const int y = std::clamp(static_cast<int>(uv.v * l.h), 0, l.h - 1);
    return y * l.w + x;
  }
  void add(int index, double omega, const float* rgb) noexcept {
    double* s = &levels_.front().sums[static_cast<std::size_t>(index) * 4];
    for (int c = 0; c < 3; ++c) s[c] += static_cast<double>(rgb[c]) * omega;
    s[3] += omega;
  }
  void build() {
    for (std::size_t k = 0; k + 1 < levels_.size(); ++k) {
      const Level& child = levels_[k];
      Level& parent = levels_[k + 1];
      for (int y = 0; y < child.h; ++y) {
        for (int x = 0; x < child.w; ++x) {
          const double* s = &child.sums[(static_cast<std::size_t>(y) * static_cast<std::size_t>(child.w) +
                                         static_cast<std::size_t>(x)) * 4];
          double* p = &parent.sums[(static_cast<std::size_t>(y / 2) * static_cast<std::size_t>(parent.w) +
                                    static_cast<std::size_t>(x / 2)) * 4];
          for (int c = 0; c < 4; ++c) p[c] += s[c];
        }
      }
    }
  }
  /// Average radiance of texel (x, y), from the finest level that holds a map texel.
  std::array<double, 3> value(int x, int y) const noexcept {
    for (const Level& l : levels_) {
      const double* s = &l.sums[(static_cast<std::size_t>(y) * static_cast<std::size_t>(l.w) +
                                 static_cast<std::size_t>(x)) * 4];
      if (s[3] > 0.0) return {s[0] / s[3], s[1] / s[3], s[2] / s[3]};
      x /= 2;
      y /= 2;
    }
    return {};
  }

 private:
  struct Level {
    int w, h;
    std::vector<double> sums;  // R, G, B (sum L dOmega), sum dOmega
  };
  std::vector<Level> levels_;
};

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

}  // namespace

PreviewResult make_preview(const MapInput& input, const std::optional<std::string>& sh_path,
                           const PreviewOptions& options) {
  check_size("--width", options.width, 8, 16384, true);
  check_size("--sphere-size", options.sphere_size, 8, 8192, false);
  check_size("--glossy-reference-level", options.glossy_level, 0, brdf::kMaxGlossyLevel, false);
  std::optional<io::BrdfSidecar> sidecar;
  if (options.material) sidecar = io::read_brdf_sidecar(*options.material);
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
  const int w = options.width, h = options.width / 2, s = options.sphere_size;
  const Exec& exec = options.exec;

  std::optional<ShFile> file;
  if (sh_path) file = read_sh_file(*sh_path, {}, exec.cancel);
  const int lmax = file ? file->coeffs.lmax() : options.lmax.value_or(sidecar ? sidecar->lmax : 2);
  brdf::LobeTable brdf_texels;
  std::optional<brdf::Material> material;
  std::optional<brdf::GlossyCells> cells;
  if (sidecar) {
    check_glossy_lighting(*sidecar, file, lmax);
    brdf_texels = io::read_brdf_layers(*sidecar, exec.cancel);
    material.emplace(io::sidecar_material(*sidecar));
    cells.emplace(options.glossy_level);
  }

  LatLongPyramid pyramid(w, h);
  double grey_sum = 0.0, omega_sum = 0.0;
  std::vector<int> index;
  auto observe = [&](int, std::span<const Vec3> base, std::span<const Vec3>, std::span<const double> omega,
                     std::span<const float> rgb) {
    index.resize(base.size());
    constexpr std::size_t kPart = 4096;
    parallel_for(exec, (base.size() + kPart - 1) / kPart, [&](std::size_t part) {
      const std::size_t end = std::min(base.size(), (part + 1) * kPart);
      for (std::size_t i = part * kPart; i < end; ++i) index[i] = pyramid.index_of(base[i]);
    });
    for (std::size_t i = 0; i < base.size(); ++i) {
      if (omega[i] == 0.0) continue;
      pyramid.add(index[i], omega[i], &rgb[3 * i]);
      grey_sum += (static_cast<double>(rgb[3 * i]) + rgb[3 * i + 1] + rgb[3 * i + 2]) / 3.0 * omega[i];
      omega_sum += omega[i];
    }
    if (cells) cells->add(base, omega, rgb);
  };
  MapPass pass = read_map_in_frame(input, lmax, file ? &*file : nullptr, options.max_level, exec, observe);
  pyramid.build();

  PreviewResult out;
  out.warnings = pass.projected.warnings;
  out.notes = pass.projected.notes;
  if (!file) {
    ShFile own;
    own.path = "";
    own.kind = "radiance";
    own.format = io::kCoeffFormat;
    own.coeffs = pass.projected.document.coeffs;
    own.color_space = pass.projected.document.color_space;
    file = own;
  }
  const FileFunction fn(*file);
  const Mat3 frame = file->frame();

  io::PreviewDocument& doc = out.document;
  doc.map = *pass.projected.document.source;
  doc.color_space = pass.projected.document.color_space;
  doc.projected = !sh_path;
  doc.sh_path = file->path;
  doc.sh_sha256 = file->sha256;
  doc.sh_format = file->format;
  doc.sh_kind = file->kind;
  doc.lmax = lmax;
  doc.axes = Axes::parse(file->axes).to_string();
  doc.frame_rotation = file->frame_rotation;
  doc.map_mean = omega_sum > 0.0 ? grey_sum / omega_sum : 0.0;
  doc.middle_grey = kMiddleGrey;
  if (options.exposure) {
    doc.exposure_stops = *options.exposure;
    doc.exposure_source = "--exposure";
  } else {
    doc.exposure_source = "auto";
    if (doc.map_mean > 0.0) {
      doc.exposure_stops = std::log2(kMiddleGrey / doc.map_mean);
    } else {
      out.notes.push_back("the map's mean is not positive; exposure 0 stops");
    }
  }
  doc.tone_curve = kToneCurve;
  doc.error_log10_min = kErrorLog10Min;
  doc.error_log10_max = kErrorLog10Max;
  doc.relative_floor = kRelativeFloor;
  doc.error_colors = kHeatColors;
  doc.width = w;
  doc.height = h;
  doc.sphere_size = s;
  doc.latlong_view = kLatLongView;
  doc.sphere_view = kSphereView;
  doc.reference_columns = pass.reference.leaf_columns();
  doc.reference_rows = pass.reference.leaf_rows();

  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  io::PreviewImage map_im = new_preview_image("latlong_map", "latlong", "radiance",
                                      "the map's radiance, solid-angle weighted box average into " + size, w, h, false);
  io::PreviewImage rec_im = new_preview_image("latlong_reconstruction", "latlong", "radiance",
                                      "SH radiance reconstruction f(d), lmax " + std::to_string(lmax), w, h, false);
  io::PreviewImage irr_im = new_preview_image("latlong_irradiance", "latlong", "irradiance / pi",
                                      "SH irradiance E(n) / pi (white Lambertian radiance)", w, h, false);
  io::PreviewImage ref_im = new_preview_image("latlong_irradiance_reference", "latlong", "irradiance / pi",
                                      "brute-force irradiance E_ref(n) / pi of the map's texels", w, h, false);
  io::PreviewImage err_im = new_preview_image("latlong_irradiance_error", "latlong", "relative error",
                                      "|E - E_ref| / max(E_ref, floor * peak), per channel", w, h, false);

  // Lat-long images, a row at a time. The error needs the peak of E_ref over every texel,
  // so this pass keeps |E - E_ref| in the error image and the reference's bound aside, as
  // floats (the error image is float anyway; the bound is an estimate), and the next pass
  // divides, with E_ref read back from its float image (a relative change of 6e-8).
  const std::size_t texels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<float> ll_bound(3 * texels);
  std::vector<std::array<double, 3>> row_peak(static_cast<std::size_t>(h));
  parallel_for(exec, static_cast<std::size_t>(h), [&](std::size_t yr) {
    const int y = static_cast<int>(yr);
    std::vector<double> scratch(static_cast<std::size_t>(fn.scratch_size()));
    // Two evaluations of 4 n multiply-adds and a brute-force estimate per texel: a row of
    // a wide preview at a high lmax is seconds of work.
    CancelPoll poll(exec.cancel, 8 * scratch.size());
    std::array<double, 3> peak{};
    for (int x = 0; x < w; ++x) {
      poll.step();
      const std::size_t p = yr * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      const Vec3 base = envmap::latlong_to_dir((x + 0.5) / w, (y + 0.5) / h);
      const Vec3 d = frame * base;
      const auto m = pyramid.value(x, y);
      const auto f = fn.stored(d, scratch);
      const auto e = fn.irradiance(d, scratch);
      const envmap::IrradianceEstimate r = pass.reference.evaluate(base);
      for (std::size_t c = 0; c < 3; ++c) {
        map_im.exact[3 * p + c] = static_cast<float>(m[c]);
        rec_im.exact[3 * p + c] = static_cast<float>(f[c]);
        irr_im.exact[3 * p + c] = static_cast<float>(e[c] / kPi);
        ref_im.exact[3 * p + c] = static_cast<float>(r.value[c] / kPi);
        err_im.exact[3 * p + c] = static_cast<float>(std::fabs(e[c] - r.value[c]));
        ll_bound[3 * p + c] = static_cast<float>(r.bound[c]);
        peak[c] = std::max(peak[c], r.value[c]);
      }
    }
    row_peak[yr] = peak;
  });
  std::array<double, 3> peak{};
  for (const auto& rp : row_peak) {
    for (std::size_t c = 0; c < 3; ++c) peak[c] = std::max(peak[c], rp[c]);
  }
  // |E - E_ref| / max(E_ref, kRelativeFloor * peak) per channel into dst; returns the
  // largest bound / denominator.
  auto relative = [&](const std::array<double, 3>& diff, const std::array<double, 3>& ref,
                      const std::array<double, 3>& ref_bound, float* dst) {
    double b = 0.0;
    for (std::size_t c = 0; c < 3; ++c) {
      const double denom = std::max(ref[c], kRelativeFloor * peak[c]);
      dst[c] = static_cast<float>(denom > 0.0 ? diff[c] / denom : diff[c]);
      if (denom > 0.0) b = std::max(b, ref_bound[c] / denom);
    }
    return b;
  };
  std::vector<double> row_bound(static_cast<std::size_t>(std::max(h, s)), 0.0);
  parallel_for(exec, static_cast<std::size_t>(h), [&](std::size_t yr) {
    for (std::size_t p = yr * static_cast<std::size_t>(w); p < (yr + 1) * static_cast<std::size_t>(w); ++p) {
      std::array<double, 3> diff{}, ref{}, ref_bound{};
      for (std::size_t c = 0; c < 3; ++c) {
        diff[c] = err_im.exact[3 * p + c];
        ref[c] = kPi * static_cast<double>(ref_im.exact[3 * p + c]);
        ref_bound[c] = ll_bound[3 * p + c];
      }
      row_bound[yr] = std::max(row_bound[yr], relative(diff, ref, ref_bound, &err_im.exact[3 * p]));
    }
  });
  std::vector<float>().swap(ll_bound);
  double bound = *std::max_element(row_bound.begin(), row_bound.end());

  // Spheres: normals of the two views; the lat-long peak is known, so one pass.
  io::PreviewImage sph_irr = new_preview_image("spheres_irradiance", "spheres", "irradiance / pi",
                                       "white Lambertian sphere lit by the SH irradiance, E(n) / pi", 2 * s, s, true);
  io::PreviewImage sph_ref = new_preview_image("spheres_irradiance_reference", "spheres", "irradiance / pi",
                                       "white Lambertian sphere lit by the map (brute force), E_ref(n) / pi", 2 * s, s,
                                       true);
  io::PreviewImage sph_err = new_preview_image("spheres_irradiance_error", "spheres", "relative error",
                                       "|E - E_ref| / max(E_ref, floor * peak) at the spheres' normals", 2 * s, s, true);
  std::fill(row_bound.begin(), row_bound.end(), 0.0);
  parallel_for(exec, static_cast<std::size_t>(s), [&](std::size_t jr) {
    const int j = static_cast<int>(jr);
    std::vector<double> scratch(static_cast<std::size_t>(fn.scratch_size()));
    CancelPoll poll(exec.cancel, 4 * scratch.size());
    for (int i = 0; i < 2 * s; ++i) {
      poll.step();
      Vec3 n;
      bool back = false;
      if (!sphere_normal(i, j, s, n, back)) continue;
      const std::size_t p = jr * static_cast<std::size_t>(2 * s) + static_cast<std::size_t>(i);
      const Vec3 d = frame * n;
      const auto e = fn.irradiance(d, scratch);
      const envmap::IrradianceEstimate r = pass.reference.evaluate(n);
      std::array<double, 3> diff{};
      for (std::size_t c = 0; c < 3; ++c) {
        sph_irr.exact[4 * p + c] = static_cast<float>(e[c] / kPi);
        sph_ref.exact[4 * p + c] = static_cast<float>(r.value[c] / kPi);
        diff[c] = std::fabs(e[c] - r.value[c]);
      }
      row_bound[jr] = std::max(row_bound[jr], relative(diff, r.value, r.bound, &sph_err.exact[4 * p]));
      sph_irr.exact[4 * p + 3] = sph_ref.exact[4 * p + 3] = sph_err.exact[4 * p + 3] = 1.0f;
    }
  });
  bound = std::max(bound, *std::max_element(row_bound.begin(), row_bound.end()));
  doc.reference_bound = bound;

  std::optional<GlossySpheres> glossy;
  if (sidecar) {
    cells->finish(frame);
    GlossyScene scene;
    scene.lighting = &file->coeffs;
    scene.texture = {&brdf_texels, sidecar->width};
    scene.material = &*material;
    scene.samples = cells->samples();
    scene.frame = frame;
    scene.relative_floor = kRelativeFloor;
    glossy = render_glossy_spheres(scene, s, exec);
    io::PreviewGlossy& g = doc.glossy.emplace();
    g.sidecar = sidecar->path;
    g.sidecar_sha256 = sidecar->sha256;
    g.texture = sidecar->texture_path;
    g.model = std::string(brdf::model_name(sidecar->model));
    g.lmax = sidecar->lmax;
    g.pixel_type = sidecar->pixel_type == io::PixelType::half ? "half" : "float";
    g.resolution = sidecar->width;
    g.reference_columns = cells->columns();
    g.reference_rows = cells->rows();
    g.mean_relative_error = glossy->mean_relative_error;
    g.max_relative_error = glossy->max_relative_error;
  }

  doc.images.push_back(std::move(map_im));
  if (fn.radiance()) {
    doc.images.push_back(std::move(rec_im));
  } else {
    out.notes.push_back(file->path + " holds irradiance: no radiance reconstruction image");
  }
  for (io::PreviewImage* im : {&irr_im, &ref_im, &err_im, &sph_irr, &sph_ref, &sph_err}) {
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
