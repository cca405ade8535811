// SPDX-License-Identifier: MIT
// The images of `shbake preview`: the map, its SH reconstruction, SH and brute-force
// irradiance and the irradiance error, as lat-long images and as lit spheres.
//
// Views (all in the base frame, formats/conventions.md "Frame"; a file's own frame is
// applied to every direction before its SH is evaluated, as in bake/verify.h):
//  * latlong: W x W/2 texels in the lat-long convention of conventions.md, so the map's
//    image has the layout of a lat-long input. The map's image is the solid-angle weighted
//    box average of the map's texels whose centre direction falls in each texel (exact,
//    streaming, any layout); a preview texel holding no map texel (a map coarser than the
//    preview) takes the average of the smallest block of 2^k x 2^k preview texels around
//    it that holds one. Every other image is evaluated at the preview texel centres.
//  * spheres: 2S x S, two orthographic views of a unit sphere, each S x S: on the left seen
//    from +Z (camera on the +Z axis looking along -Z, +Y up, +X to the right: pixel
//    (u, v) in [-1, 1]^2, right and up, has normal (u, v, sqrt(1 - u^2 - v^2))), on the
//    right seen from -Z (+Y up, -X to the right: normal (-u, v, -sqrt(1 - u^2 - v^2))),
//    together every normal once. The disks' A is 1, the rest is 0 in every channel. A
//    white Lambertian sphere shows E(n) / pi, its radiance for albedo 1 (no shadowing).
//
// Images (NAME: what each pixel holds, in the working colour space):
//  latlong_map                  map radiance
//  latlong_reconstruction       f(d), the SH radiance (radiance files and projections)
//  latlong_irradiance           E(n) / pi of the SH (with an irradiance file's lights)
//  latlong_irradiance_reference E_ref(n) / pi, brute force (envmap/irradiance_reference.h)
//  latlong_irradiance_error     |E - E_ref| / max(E_ref, kRelativeFloor * peak) per channel,
//                               peak = max of E_ref over the lat-long texels
//  spheres_irradiance, spheres_irradiance_reference, spheres_irradiance_error: the same
//                               quantities at the spheres' normals
//  with a BRDF texture (PreviewOptions::material, bake/preview_glossy.h), at the spheres'
//  normals, each disk seen by its own camera (v = +Z left, -Z right):
//  spheres_glossy               G = sum (R L)_lm B_lm(w_o), the run-time shaders' formula
//                               (brdf/glossy_shading.h) on the texture's stored texels
//  spheres_glossy_reference     G_ref, brute force over the map's cells
//                               (brdf/glossy_reference.h, 2^(k+1) x 2^k, k = glossy_level)
//  spheres_glossy_error         |G - G_ref| / max(G_ref, kRelativeFloor * peak) per channel,
//                               peak = max of G_ref over the disks
//
// Display (PNG): radiance-like images x 2^exposure, then the Reinhard curve x / (1 + x),
// then the sRGB encoding (IEC 61966-2-1), rounded to 8 bits; negative values show as 0.
// The exposure is --exposure, else "auto": the map's solid-angle weighted mean of
// (R + G + B) / 3 maps to kMiddleGrey. Error images are heat maps of the largest channel:
// log10 of it from kErrorLog10Min to kErrorLog10Max runs black, blue, green, yellow, red
// (one decade each at the default range), clamped at both ends. EXR files hold the exact
// values, no exposure, no curve.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "brdf/glossy_reference.h"
#include "bake/project_map.h"
#include "bake/verify.h"
#include "core/parallel.h"
#include "io/preview_files.h"

namespace shbake::bake {

/// Every image a preview may hold (NAME.png and NAME.exr; which of them it holds depends
/// on the SH file), so that the outputs can be claimed before any work.
inline constexpr std::array<std::string_view, 11> kPreviewImageNames{
    "latlong_map",        "latlong_reconstruction",       "latlong_irradiance",
    "latlong_irradiance_reference", "latlong_irradiance_error",
    "spheres_irradiance", "spheres_irradiance_reference", "spheres_irradiance_error",
    "spheres_glossy",     "spheres_glossy_reference",     "spheres_glossy_error",
};
// Memory (preview_memory), upper bounds of what each phase holds:
//  * per lat-long texel (W x W/2): while rendering, the map's box-sum pyramid (4 doubles
//    over 4/3 levels, 43 bytes), five images of 3 floats and 3 display bytes (75) and the
//    reference's bound (3 floats) until the error image is finished: 130 bytes; encoding
//    then replaces the images one by one by their files (EXR at most 12 bytes a texel,
//    held up to three times over while it is written into memory), which stays below;
//  * per sphere pixel (2S x S): three images of 4 floats and 4 display bytes (60), and while
//    one is encoded its EXR (at most 16 bytes a pixel, up to three times over) beside the
//    files before it: 100 bytes;
//  * the brute-force cells: kReferenceLeafBytes per leaf at the finest level;
//  * with a BRDF texture: the glossy spheres, three more images (kSpherePixelBytes per
//    sphere pixel again), the texture (io::brdf_layers_memory) and the glossy cells
//    (brdf::kGlossyCellBytes each).
// Measured peak resident memory grows by 115 bytes per lat-long texel at W = 4096 and 78
// per sphere pixel at S = 2048 (tests/cli/preview_cli_test.cpp checks the bounds).
inline constexpr std::int64_t kLatLongTexelBytes = 130;
inline constexpr std::int64_t kSpherePixelBytes = 100;
inline constexpr std::int64_t kReferenceLeafBytes = 235;
/// The default of PreviewOptions::max_memory: 8 GiB (width 8192 with spheres of 4096 fit).
inline constexpr std::int64_t kDefaultPreviewMemory = std::int64_t{8192} << 20;

inline constexpr double kMiddleGrey = 0.18;
inline constexpr double kErrorLog10Min = -4.0;
inline constexpr double kErrorLog10Max = 0.0;

struct PreviewOptions {
  int width = 512;        ///< lat-long images are width x width / 2; even, 8 .. 16384
  int sphere_size = 256;  ///< spheres images are 2 sphere_size x sphere_size; 8 .. 8192
  /// Without an SH file: degree of the map's own projection; unset: 2, or the BRDF
  /// texture's lmax with one.
  std::optional<int> lmax;
  std::optional<double> exposure;  ///< stops; unset: auto
  int max_level = 7;      ///< finest brute-force cell grid (envmap/irradiance_reference.h)
  std::int64_t max_memory = kDefaultPreviewMemory;  ///< bytes preview_memory may reach
  /// The sidecar JSON of a BRDF texture `shbake brdf` wrote (io/brdf_texture_read.h): adds
  /// the glossy spheres. The lighting (SH file or projection) needs lmax >= the texture's.
  std::optional<std::string> material;
  int glossy_level = 5;   ///< glossy reference cells 2^(k+1) x 2^k; 0 .. brdf::kMaxGlossyLevel
  Exec exec;
};

/// The memory the images, their work arrays and the brute-force cells take at most for
/// these options (the map streams in strips and is not counted, nor is the projection of
/// a map without an SH file): kLatLongTexelBytes W W/2 + kSpherePixelBytes 2 S^2 +
/// kReferenceLeafBytes 2^(2 max_level + 1), and with options.material
/// kSpherePixelBytes 2 S^2 + texture_bytes + brdf::kGlossyCellBytes 2^(2 glossy_level + 1).
std::int64_t preview_memory(const PreviewOptions& options, std::int64_t texture_bytes = 0) noexcept;

struct PreviewResult {
  io::PreviewDocument document;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
};

/// Reads the map (as project does) and, if sh_path is set, the SH file (read_sh_file; its
/// frame and colour spaces as verify checks them), and renders every image. Throws
/// Error(invalid_argument) for sizes outside the ranges above, Error(limit) when
/// preview_memory exceeds options.max_memory (before anything but a BRDF sidecar is read
/// or allocated), and the errors of read_sh_file and read_map_in_frame. With a material:
/// the errors of io::read_brdf_sidecar, read_brdf_layers and sidecar_material, and
/// Error(invalid_input) naming the files for an SH file of irradiance, a texture whose lmax
/// exceeds the SH file's (or --lmax), or BRDF colour channels the lighting lacks, before
/// the map or the layers are read.
PreviewResult make_preview(const MapInput& input, const std::optional<std::string>& sh_path,
                           const PreviewOptions& options);

/// The display transfer of radiance-like images: sRGB(reinhard(x * 2^stops)), in [0, 1].
double tone_map(double x, double stops) noexcept;

/// The heat-map colour of a relative error (R, G, B in [0, 1]).
std::array<double, 3> heat_color(double relative_error) noexcept;

}  // namespace shbake::bake
