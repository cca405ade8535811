// SPDX-License-Identifier: MIT
// Direction grids over which per-texel tables are written (`shbake rotation-table --kind
// frames`), and the tangent frame of each direction.
//
// A grid of resolution R is W x H texels, texel (i, j) = column i from the left, row j
// from the top, standing for the direction of its centre (conventions.md, "Texels"):
//  * paraboloid: R x R, the upper hemisphere z >= 0 of the Heidrich-Seidel map exactly as
//    envmap/paraboloid.h defines it (the BRDF textures use the same texels); texel centres
//    outside the unit disk stand for the nearest rim direction.
//  * octahedral: R x R, the whole sphere [1]: u = 2 (i + 0.5) / R - 1 (right = +u),
//    v = 1 - 2 (j + 0.5) / R (up = +v); p = (u, v, 1 - |u| - |v|); where p_z < 0 the
//    corners fold over: (p_x, p_y) = ((1 - |v|) sgn u, (1 - |u|) sgn v) with sgn 0 = +1;
//    direction = p / |p|. The centre is +z, the four corners are -z.
//  * cube: R x 6R, OpenEXR's cube-map strip (ImfEnvmap.h): faces +X, -X, +Y, -Y, +Z, -Z
//    from the top, each R x R with u = 2 (i + 0.5) / R - 1 and v = 1 - 2 (j mod R + 0.5) / R:
//      +X (1, v, u)   -X (-1, v, -u)   +Y (u, 1, v)   -Y (u, -1, -v)   +Z (-u, v, 1)
//      -Z (u, v, -1),  normalised.
//    Tested against Imf::CubeMap::direction.
//
// Tangent frame of a unit normal n (world-to-local rotation W, local +z = n): the rows of
// W are the tangent t, bitangent b and n, where (t, b, n) is (x, y, z) turned by the
// shortest-arc rotation taking +z to n (about the axis z x n):
//   t = (1 - nx^2 / (1 + nz), -nx ny / (1 + nz), -nx),
//   b = (-nx ny / (1 + nz), 1 - ny^2 / (1 + nz), -ny).
// For nz < 0, 1 / (1 + nz) is computed as (1 - nz) / (nx^2 + ny^2) (equal for unit n),
// which does not cancel. The frame is smooth everywhere except at n = -z, where it is
// defined as the limit approached from +x: t = -x, b = +y (W = diag(-1, 1, -1)); close to
// -z the frame turns quickly with n.
// In ZYZ angles, with theta = atan2(hypot(nx, ny), nz) and phi = atan2(ny, nx) (phi = 0
// when nx = ny = 0): W = Rz(phi + pi) Ry(theta) Rz(-phi - pi).
//
// [1] Z. H. Cigolle et al., "A Survey of Efficient Representations for Independent Unit
//     Vectors", JCGT 3(2), 2014 (the octahedral map).
#pragma once

#include <string_view>

#include "core/mat3.h"
#include "core/rotation.h"
#include "core/vec3.h"
#include "core/word_table.h"

namespace shbake::envmap {

enum class DirectionGrid { paraboloid, octahedral, cube };

/// Every grid by name, in declaration order: "paraboloid", "octahedral", "cube" (--grid, a
/// manifest table's grid, the tables' grid.type).
const WordTable<DirectionGrid>& direction_grids();
std::string_view grid_name(DirectionGrid grid) noexcept;
int grid_width(DirectionGrid grid, int resolution) noexcept;
int grid_height(DirectionGrid grid, int resolution) noexcept;

/// Unit direction of texel (i, j). Preconditions: 0 <= i < width, 0 <= j < height.
Vec3 grid_texel_dir(DirectionGrid grid, int i, int j, int resolution) noexcept;

/// The octahedral map of (u, v) in [-1, 1]^2, and its inverse.
Vec3 octahedral_to_dir(double u, double v) noexcept;
void dir_to_octahedral(Vec3 dir, double& u, double& v) noexcept;

/// World-to-local rotation W of the tangent frame of unit normal n (rows t, b, n).
Mat3 tangent_frame(Vec3 n) noexcept;
/// The same rotation as ZYZ angles.
EulerZyz tangent_frame_zyz(Vec3 n) noexcept;

}  // namespace shbake::envmap
