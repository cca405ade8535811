// SPDX-License-Identifier: MIT
// Separable SH transform of lat-long maps: cost O(H W log W + H lmax^2) instead of the
// per-texel O(H W lmax^2) of envmap::Projector.
//
// A lat-long grid is regular in angles about its own polar axis, +Y (the image's top). In
// the grid-aligned frame g = (d_z, d_x, d_y) (the --axes permutation "z,x,y"), row y has
// polar angle theta_y = pi (y + 0.5) / H and texel x has azimuth
// phi_x = atan2(g_y, g_x) = longitude = pi - 2 pi (x + 0.5) / W, so every basis function
// factors into a row part and a column part:
//   Y_l,+-m(g) = sqrt(2) P̄_lm(cos theta_y) {cos, sin}(m phi_x).
// Then, with dOmega_y the exact row solid angle (envmap/latlong.h),
//   C_l0 = sum_y dOmega_y P̄_l0 Re F_0(y),  C_l,m = sqrt(2) sum_y dOmega_y P̄_lm Re F_m(y),
//   C_l,-m = sqrt(2) sum_y dOmega_y P̄_lm Im F_m(y),  F_m(y) = sum_x L_x e^{i m phi_x}.
// The result equals the per-texel projection with axes "z,x,y" up to rounding
// (tests/unit/envmap/latlong_transform_test.cpp); any other frame follows by an SH
// rotation (envmap/projection_method.h). See the separable transforms of SHTOOLS [1] and
// the ring-based transforms of libsharp/ducc0 [2] and SHTns [3].
//
// Steps:
//  1. Fourier: F_m(y) = e^{i m phi_0} X_(m mod W)(y) with X the forward DFT of the row
//     (core/real_fft.h, each channel a real sequence, 8 per batch) and
//     e^{i m phi_0} = e^{i pi m (W - 1) / W} a root of unity reduced exactly; for m mod W
//     above W/2, X_k = conj X_(W-k). Only the bins k <= min(lmax, W/2) are kept, each row's
//     multiplied by its dOmega_y. The phase and the conjugation do not depend on y, so
//     they are applied once per (l, m) to the finished sums.
//  2. Equatorial symmetry: rows y and H-1-y have cos theta = +-z and
//     P̄_lm(-z) = (-1)^(l+m) P̄_lm(z), so the pair contributes P̄_lm(z) S (l + m even) or
//     P̄_lm(z) D (odd) with S, D the sum and difference of the two rows' coefficients: one
//     Legendre recurrence for two rows (envmap/ring_legendre.h, vectorised over pairs).
//     The equator row of an odd height is a pair of its own.
//  3. Rows arrive top to bottom: the upper half's coefficients wait (O(H/2 min(lmax, W/2))
//     doubles) for their mirror rows; pairs are completed bottom-half row by row and
//     summed in chunks of kChunkPairs pairs as soon as a chunk is complete.
//
// Memory: O(lmax^2) for the recurrence factors (2 doubles per (l, m)) and the sums (6),
// the waiting upper-half coefficients and a chunk's lower rows (6 doubles per row and
// bin), 24 KiB per task for the bin being summed and O(W) per thread (at most 16) for the
// FFT: at lmax 2000 on 4096 x 2048, 31 + 92 + 94 + 23 MiB (and the result, 92). The large
// arrays are first written by the parallel stages, not zeroed in advance.
//
// Determinism: the pairs of a chunk are fixed by the map size, each order m is summed by
// one task over the chunk's pairs in a fixed order, the orders are split into tasks by
// lmax alone, and chunks are added in order: the result is the same bytes for any thread
// count and any strip sizes.
//
// [1] M. A. Wieczorek, M. Meschede, "SHTools: Tools for Working with Spherical
//     Harmonics", Geochem. Geophys. Geosyst. 19 (2018), sec. 3 (SHExpandDH).
// [2] M. Reinecke, D. S. Seljebotn, "Libsharp - spherical harmonic transforms revisited",
//     A&A 554 (2013) A112, sec. 3-4 (ring pairs, vectorised Legendre recurrences).
// [3] N. Schaeffer, "Efficient spherical harmonic transforms aimed at pseudospectral
//     numerical simulations", Geochem. Geophys. Geosyst. 14 (2013) 751-758.
#pragma once

#include <memory>
#include <span>

#include "core/parallel.h"
#include "core/rgb_layout.h"
#include "envmap/ring_legendre.h"
#include "sh/coeffs.h"

namespace shbake::envmap {

/// Ring pairs summed together (one chunk); a multiple of kRingLanes.
inline constexpr int kChunkPairs = 256;

struct LatLongTransformOptions {
  Exec exec{};
  /// The build of the vector code, FFT and Legendre sums (core/isa.h; tests compare
  /// them, all give the same bytes).
  IsaChoice isa = IsaChoice::best;
};

class LatLongTransform {
 public:
  /// Throws Error(invalid_argument) for a non-positive size or lmax outside
  /// [0, sh::kMaxLmax].
  LatLongTransform(int width, int height, int lmax, const LatLongTransformOptions& options = {});
  ~LatLongTransform();
  LatLongTransform(const LatLongTransform&) = delete;
  LatLongTransform& operator=(const LatLongTransform&) = delete;

  /// Adds a strip of interleaved float R, G, B rows (core/rgb_layout.h), in ascending
  /// contiguous order from row 0; values must be finite. Throws Error(internal) for an
  /// out-of-order strip or another texel layout.
  void add_rows(const Strip& strip);
  bool complete() const noexcept;

  /// Coefficients in the grid-aligned frame g = (d_z, d_x, d_y). Throws Error(internal)
  /// unless complete().
  sh::ShCoeffs result() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace shbake::envmap
