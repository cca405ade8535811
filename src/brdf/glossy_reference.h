// SPDX-License-Identifier: MIT
// Brute-force glossy shading: the outgoing radiance of a surface lit by the radiance samples
// of a map, by direct summation, the reference the SH glossy path (brdf/glossy_shading.h)
// is measured against (`shbake preview --material`, the render tests):
//   L_o,c(n, v) = sum over samples t of L_c(t) f_c(W d_t, W v) max(0, (W d_t).z) dOmega_t,
// with W = envmap::tangent_frame(n) the world-to-local rotation the SH path uses, f the
// material's BRDF (component c of a colour BRDF, the scalar one for every channel c).
//
// GlossyCells bins a map's texels into the 2^(k+1) x 2^k cells of the lat-long grid of
// formats/conventions.md (by texel-centre direction) and keeps per cell the flux
// sum L dOmega, the solid angle sum dOmega and the direction moment sum dOmega d; as
// samples, a cell has the mean radiance flux / solid angle, the solid angle, and the
// normalised moment as its direction. A cell holding one texel is that texel (up to a
// rounding of its direction and radiance), so
// for a map no finer than the grid the sum is the texel sum; for a finer map it is the
// texel sum of the map box-averaged into the cells (the midpoint rule on each cell; its
// error falls as 4^-k for a BRDF smooth at the cell's scale).
//
// Determinism: texels are added in the order given, evaluation is a fixed loop; results do
// not depend on the thread count.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "brdf/material.h"
#include "core/mat3.h"
#include "core/vec3.h"

namespace shbake::brdf {

/// Radiance samples: unit directions, solid angles and R, G, B radiances (3 per sample).
struct RadianceSamples {
  std::span<const Vec3> dirs;
  std::span<const double> omega;
  std::span<const double> rgb;
};

/// L_o per channel R, G, B at unit normal n seen from unit direction v (towards the viewer),
/// n, v and the sample directions in one frame.
std::array<double, 3> brute_force_glossy(const brdf::Material& material, const RadianceSamples& samples, Vec3 n,
                                         Vec3 v);

/// Finest level accepted by GlossyCells: 2^(k+1) x 2^k cells, 56 bytes each.
inline constexpr int kMaxGlossyLevel = 8;
/// Bytes a cell takes at most: its sums (7 doubles) and, while finish() runs, its sample (7 more).
inline constexpr std::int64_t kGlossyCellBytes = 112;

class GlossyCells {
 public:
  /// Throws Error(invalid_argument) for level outside [0, kMaxGlossyLevel].
  explicit GlossyCells(int level);
  /// Adds texels (base-frame unit directions, solid angles, R, G, B floats); omega 0 skipped.
  void add(std::span<const Vec3> dirs, std::span<const double> omega, std::span<const float> rgb);
  /// Turns the sums into samples, their directions mapped by `frame` (the frame the normals
  /// will be given in); empty cells are dropped. Call once, after the last add.
  void finish(const Mat3& frame);
  /// The samples (after finish).
  RadianceSamples samples() const noexcept { return {dirs_, omega_, rgb_}; }
  int columns() const noexcept { return 2 << level_; }
  int rows() const noexcept { return 1 << level_; }

 private:
  int level_;
  std::vector<std::array<double, 7>> sums_;  // flux R, G, B, omega, moment x, y, z
  std::vector<Vec3> dirs_;
  std::vector<double> omega_;
  std::vector<double> rgb_;
};

}  // namespace shbake::brdf
