// SPDX-License-Identifier: MIT
// The error of an SH file against the environment map it stands for (`shbake verify`),
// and the pieces `shbake preview` shares: reading a coefficient or irradiance file, and
// reading the map once in that file's frame with a brute-force irradiance reference.
//
// Frame. A file's coefficients are those of the base-frame environment in coordinates
// w' = Q A w (convention.frame: axes A, rotation Q; formats/conventions.md "Frame record").
// The map is projected with exactly that frame (envmap::ProjectOptions axes A, rotation
// Q), and the file's function is evaluated at Q A n for a base-frame normal n, so every
// comparison is made in the file's frame; directions reported are in it too. The normals
// and the brute-force cells are those of the base frame, so a bake gives the same figures
// whichever frame its file is written in (native, --axes, or an engine target's).
//
// Engine-target files (io/target_read.h) are read back into this form exactly: the
// engine's numbers through targets::irradiance_from_engine (E_lm, shbake's basis, the
// engine frame), kind irradiance_over_pi where the engine computes E/pi, the lights
// through targets::light_from_engine, and the frame A = the target's axes (frame.axes of
// its provenance, else --target-axes, else the preset) with Q = A R A^T for the
// provenance's environment rotation R (base frame), so that Q A = A R.
//
// Quantities (per channel R, G, B; f the file's function, E its irradiance):
//  * radiance RMS (radiance files): sqrt(sum_t (L_t - f(d_t))^2 dOmega_t / sum_t dOmega_t)
//    over every texel with dOmega_t > 0, the texel-centre quadrature of the RMS over the
//    sphere; and the map's own RMS sqrt(sum_t L_t^2 dOmega_t / sum_t dOmega_t).
//    Cost O(texels (lmax + 1)^2), like the projection.
//  * irradiance: E(n) = sum_lm A_l c_lm Y_lm(n) for radiance files; for irradiance files
//    the file's E_lm (times pi for irradiance_over_pi) plus every light,
//    irradiance max(0, n . direction). E_ref(n) is the brute force of
//    envmap/irradiance_reference.h. Over N Fibonacci normals
//    n_k = (r cos(k g), r sin(k g), z), z = 1 - (2k + 1)/N, r = sqrt(1 - z^2),
//    g = pi (3 - sqrt 5): relative error |E - E_ref| / max(E_ref, kRelativeFloor * peak)
//    (peak = max_k E_ref), its max and mean, and max |E - E_ref| / peak.
//  * minimum over the sphere (sh/sphere_min.h) of f and of the SH part of E, lmax <= 128.
//  * projection difference: |c - p| / |p| with p the map's own projection at the file's
//    lmax (for irradiance files A_l p, over pi for irradiance_over_pi): 0 for a file that
//    `shbake project` (or `irradiance`, no window, no lights) wrote from this map.
//
// Determinism: every sum is over fixed parts in a fixed order; the report is identical for
// any thread count.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "envmap/irradiance_reference.h"
#include "bake/project_map.h"
#include "core/axes.h"
#include "core/mat3.h"
#include "core/parallel.h"
#include "io/coeff_json.h"
#include "io/irradiance_json.h"
#include "io/verify_report.h"
#include "sh/basis.h"
#include "sh/coeffs.h"
#include "targets/targets.h"

namespace shbake::bake {

/// Relative errors divide by max(E_ref, kRelativeFloor * peak): irradiance below 1e-3 of
/// the brightest direction (10 stops down) is measured against that level, so black
/// hemispheres give finite, meaningful numbers.
inline constexpr double kRelativeFloor = 1e-3;

/// A coefficient, irradiance or engine-target file as verify and preview use it.
struct ShFile {
  std::string path;
  std::string sha256;
  std::string format;  ///< io::kCoeffFormat, io::kIrradianceFormat or io::kTargetFormat
  std::string target;  ///< engine target files: the target's name (else empty)
  bool provenance = true;  ///< false for a target file without shbake's record
  std::vector<std::string> assumptions;  ///< what was assumed for what the file does not say
  std::string kind;    ///< radiance, irradiance or irradiance_over_pi
  sh::ShCoeffs coeffs{0, 3};
  std::string axes = "x,y,z";
  std::optional<Mat3> frame_rotation;
  io::ColorSpaceRecord color_space;
  std::optional<io::SourceRecord> source;
  std::vector<io::LightRecord> lights;
  std::string window;

  bool radiance() const noexcept { return kind == "radiance"; }
  /// Q A: file-frame direction = frame() * base-frame direction.
  Mat3 frame() const;
};

/// What the caller knows of a file that does not say it itself.
struct ShFileOptions {
  std::optional<targets::Target> target;  ///< the file is this target's (a native file is refused)
  std::optional<Axes> target_axes;        ///< a target file's frame (base -> engine) when it records none
  bool divide_by_pi = false;              ///< a directx file that does not say its scale holds E/pi
};

/// Reads a native coefficient file (kind radiance), irradiance file or engine-target file
/// (io/target_read.h; converted as above). Throws Error(io) if it cannot be read,
/// Error(invalid_input) naming the file for anything else (another format or kind, not R,
/// G, B, another target than options.target), Error(invalid_argument) when an option
/// contradicts what the file records or does not apply to it; Cancelled once `cancel` is
/// set (parsing and hashing a file of lmax 2800, 580 MB, take seconds: both check it).
ShFile read_sh_file(const std::string& path, const ShFileOptions& options = {}, const CancelToken& cancel = {});

/// An SH file's own function f (radiance, E or E/pi, as stored) and its irradiance E with
/// lights, evaluated at file-frame directions. Thread-safe: scratch is the caller's, of
/// scratch_size() doubles.
class FileFunction {
 public:
  explicit FileFunction(const ShFile& file);
  int scratch_size() const noexcept { return basis_.size(); }
  std::array<double, 3> stored(Vec3 d, std::span<double> scratch) const noexcept;
  std::array<double, 3> irradiance(Vec3 n, std::span<double> scratch) const noexcept;
  /// The same at many directions at once, out[k] for d[k] (sh::evaluate's many-direction
  /// form: the same bits, O(lmax) memory, several times faster at high lmax).
  /// Precondition: out.size() >= d.size().
  void stored(std::span<const Vec3> d, std::span<std::array<double, 3>> out) const;
  void irradiance(std::span<const Vec3> n, std::span<std::array<double, 3>> out) const;
  /// Radiance coefficients, when the file holds radiance.
  const std::optional<sh::ShCoeffs>& radiance() const noexcept { return radiance_; }
  /// E_lm in irradiance units (the SH part of irradiance()).
  const sh::ShCoeffs& irradiance_coeffs() const noexcept { return irradiance_; }

 private:
  sh::Basis basis_;
  sh::ShCoeffs stored_;
  std::optional<sh::ShCoeffs> radiance_;
  sh::ShCoeffs irradiance_;
  std::vector<io::LightRecord> lights_;
};

/// Sees each strip of the map (working-space values after the texel policy, `width`
/// texels a row) with every texel's base-frame direction, its direction in the file's
/// frame and its solid angle, on the calling thread, in row order.
using TexelObserver =
    std::function<void(int width, std::span<const Vec3> base_dirs, std::span<const Vec3> frame_dirs,
                       std::span<const double> omega, std::span<const float> rgb)>;

struct MapPass {
  ProjectedMap projected;          ///< the map's projection at the requested lmax and frame
  envmap::IrradianceReference reference;   ///< texels binned in the file frame, finished
};

/// Reads the map once as project_map does (same options, same errors), projecting it at
/// `lmax` in the frame of `file` (the base frame when file is null) and binning every
/// texel's base-frame direction into a brute-force reference whose leaf level suits the
/// map (at most max_level);
/// `observer` also sees each strip. With a file, throws Error(invalid_input) naming both
/// spaces and the option to use if the working colour space differs from the file's
/// (before any pixel is read) or the map's input colour space differs from the one the
/// file records (after reading).
MapPass read_map_in_frame(const MapInput& input, int lmax, const ShFile* file, int max_level,
                          const Exec& exec, const TexelObserver& observer = {});

/// N Fibonacci directions (formula above, base frame), in the order k = 0 .. N - 1.
std::vector<Vec3> fibonacci_sphere(int count);

struct VerifyOptions {
  int normals = 16384;  ///< Fibonacci normals of the irradiance comparison
  int max_level = 9;    ///< finest brute-force cell grid: 2^(k+1) x 2^k (1024 x 512)
  Exec exec;
  ShFileOptions file;   ///< what FILE does not say itself
};

struct VerifyResult {
  io::VerifyDocument document;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
};

/// Verifies the file at `sh_path` against the map. Errors are those of read_sh_file and
/// read_map_in_frame; Error(invalid_argument) for normals < 1.
VerifyResult verify_map(const MapInput& input, const std::string& sh_path, const VerifyOptions& options);

}  // namespace shbake::bake
