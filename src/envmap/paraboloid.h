// SPDX-License-Identifier: MIT
// The Heidrich-Seidel paraboloid map of the upper hemisphere (z >= 0) of a local frame,
// used for BRDF coefficient textures over the outgoing direction and for per-texel
// rotation tables [1].
//
//   forward:  (s, t) = (x, y) / (1 + z)          fills the unit disk s^2 + t^2 <= 1
//   inverse:  d = (2s, 2t, 1 - s^2 - t^2) / (1 + s^2 + t^2)
//   Jacobian: dOmega = 4 / (1 + s^2 + t^2)^2 ds dt   (integrates to 2 pi over the disk;
//             the centre subtends 4x the solid angle per unit area of the rim)
//
// Texels: an R x R image covers the square [-1, 1]^2. Texel (i, j), column i from the left
// and row j from the top, has its centre at
//   s = 2 (i + 0.5) / R - 1,   t = 1 - 2 (j + 0.5) / R,
// so +s is the image's right (+x of the local frame) and +t its top (+y). Texel centres
// outside the unit disk (the square's corners) stand for the nearest rim direction:
// (s, t) / |(s, t)|, which lies on the horizon z = 0.
//
// [1] W. Heidrich, H.-P. Seidel, "View-independent Environment Maps",
//     Eurographics/SIGGRAPH Workshop on Graphics Hardware 1998.
#pragma once

#include "core/vec3.h"

namespace shbake::envmap {

struct ParaboloidSt {
  double s = 0.0;
  double t = 0.0;
};

/// Direction of (s, t); points outside the unit disk are first moved to the rim.
Vec3 paraboloid_to_dir(ParaboloidSt st) noexcept;

/// (s, t) of a direction with z >= 0 (for z < 0 the result lies outside the unit disk).
ParaboloidSt dir_to_paraboloid(Vec3 dir) noexcept;

/// Texel centre (s, t) of texel (i, j) of an R x R paraboloid image.
ParaboloidSt paraboloid_texel_centre(int i, int j, int resolution) noexcept;

/// True if the texel's centre lies inside the closed unit disk.
bool paraboloid_texel_inside(int i, int j, int resolution) noexcept;

/// dOmega / (ds dt) = 4 / (1 + s^2 + t^2)^2 (meaningful inside the disk).
double paraboloid_jacobian(ParaboloidSt st) noexcept;

}  // namespace shbake::envmap
