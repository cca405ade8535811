// SPDX-License-Identifier: MIT
// The integration stage of a projection (bake::project_map): conditioned strips in,
// coefficients in the requested frame out, by one of three methods that compute the same quadrature
// (formats/conventions.md, "Projection"):
//
//  * per-texel (Projector with ProjectionMethod::per_texel): the basis at every texel
//    direction, O(W H lmax^2), any layout, any frame; rotations act on the texel directions.
//    The reference the others are tested against.
//  * row-kernel (Projector's lat-long kernel, envmap/latlong_rows.h; lat-long,
//    lmax <= kMaxRowKernelLmax): the separable transform cut down for small lmax,
//    per-row Fourier sums over four-texel symmetry units in SIMD, then one rotation of the
//    coefficients into the frame (Ivanic-Ruedenberg band matrices). Runs near the memory
//    bandwidth (docs/performance.md#kernel).
//  * separable (LatLongTransform, lat-long only): per-row real FFTs, ring pairs
//    folded by the equatorial symmetry and vectorised Legendre recurrences,
//    O(W H log W + H lmax^2). It yields coefficients c_g in the grid frame g = P d (P the
//    --axes permutation "z,x,y", whose polar axis is the image's +Y); the requested frame
//    w' = Q A d (A = --axes, Q = the product of the rotations) is reached by rotating the
//    coefficients: c = D(M) c_g with M = Q A P^T (sh/rotation.h). When M is a signed
//    permutation keeping the polar axis (the grid frame itself, or a Z-up frame such as
//    --axes x,-z,y) D(M) only swaps and negates values (sh/polar_permutation.h), exactly.
//    Otherwise D(M) is applied by zxzxz with its 90-degree factor generated band by band
//    (sh/rotation_banded.h): any lmax up to sh::kMaxLmax in O(lmax^2) memory and
//    O(lmax^3) time, exact quarter turns for --axes permutations.
//
// All agree to rounding: tests/unit/envmap/projection_method_test.cpp checks 1e-10 of
// the largest coefficient (max |a - b| / max |b| over every index and channel) at several
// lmax, sizes (odd widths included) and frames. Both are deterministic (rows dealt to
// lanes fixed by lmax, envmap/project.h), so results are byte-identical for any --threads.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/mat3.h"
#include "core/rgb_layout.h"
#include "envmap/latlong_rows.h"
#include "envmap/layout.h"
#include "envmap/project.h"
#include "sh/coeffs.h"

namespace shbake::envmap {

/// Lowest lmax at which `auto` chooses the separable method for a lat-long map: above the
/// row kernel's range. Measured with `bench_separable --crossover` and `bench_kernel`
/// (docs/performance.md#separable, #kernel): the separable method beats per-texel at every lmax (4 to 13 times at lmax 0 to
/// 4 on 2048 x 1024), and the row kernel beats the separable method by about 10 times where
/// it applies.
inline constexpr int kSeparableMinLmax = kMaxRowKernelLmax + 1;

/// The frame the separable transform computes in, as an --axes spec.
inline constexpr std::string_view kGridAxes = "z,x,y";

/// M = Q A P^T: the rotation from the grid frame to the requested one (see above).
Mat3 grid_to_frame(const ProjectOptions& options);

/// The method that integrates `layout` under `options`: `requested` unless automatic;
/// automatic picks, for a lat-long layout, row-kernel up to kMaxRowKernelLmax and
/// separable above (every lmax, every frame); per-texel otherwise. Throws
/// Error(invalid_argument) when separable or row-kernel is requested for a layout other
/// than lat-long (`file` names the map) or row-kernel above its lmax.
ProjectionMethod resolve_projection_method(ProjectionMethod requested,
                                           const Layout& layout,
                                           const ProjectOptions& options,
                                           const std::string& file);

/// Strips of float RGB rows in ascending order (Projector's contract), then the
/// coefficients in the frame w' = options.rotation options.axes d.
class Integrator {
 public:
  virtual ~Integrator() = default;
  /// The texel layout add_rows takes (core/rgb_layout.h): planar rows for the row kernel,
  /// interleaved otherwise. The coefficients do not depend on it.
  virtual RgbLayout strip_layout() const noexcept = 0;
  /// The next strip. Throws Error(internal) unless its layout is strip_layout() or
  /// interleaved (which every integrator takes).
  virtual void add_rows(const Strip& strip) = 0;
  /// The coefficients (3 channels). Throws Error(internal) before every row was added.
  virtual sh::ShCoeffs result() const = 0;
  /// Texels with non-zero solid angle seen so far, and the sum of their solid angles.
  virtual std::int64_t texel_count() const = 0;
  virtual double solid_angle_sum() const = 0;
  virtual ProjectionMethod method() const noexcept = 0;
  /// How the frame's rotations reached the coefficients, as recorded in a rotation step:
  /// "texel directions", "zxzxz" or "signed permutation".
  virtual std::string rotation_method() const = 0;
};

/// An integrator of `method` (per_texel or separable, as resolve_projection_method
/// returned it). `layout` must outlive it.
std::unique_ptr<Integrator> make_integrator(ProjectionMethod method,
                                               const Layout& layout,
                                               const ProjectOptions& options);

}  // namespace shbake::envmap
