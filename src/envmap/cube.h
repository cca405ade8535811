// SPDX-License-Identifier: MIT
// Cube-map layouts: horizontal and vertical crosses, 6x1 and 1x6 strips (the OpenEXR cube
// strip is the 1x6 one) and six separate face images, in the frame of envmap/layout.h.
//
// A face of n x n texels has face coordinates (a, b) in [-1, 1]^2, a growing to the right of
// the face image and b downwards; texel (i, j) of the face has its centre at
// a = (2i + 1 - n) / n, b = (2j + 1 - n) / n. Every face is described by a FaceFrame:
// the texel direction is normalize(centre + a right + b down). The frames of both face
// conventions and of the cross cells are tabulated in formats/conventions.md:
//  * CubeConvention::openexr is ImfEnvmap's CubeMap (checked against CubeMap::direction and
//    CubeMap::pixelPosition in tests/unit/envmap/cube_test.cpp). Every face is unmirrored
//    when seen from the cube's centre (right x down = centre), and the side faces are
//    upright with +Y up; +Y has +Z at the top of its image, -Y at the bottom.
//  * CubeConvention::gl is the face orientation of the OpenGL / Direct3D / Vulkan cube-map
//    specification (OpenGL 4.6, table 8.19; KTX and DDS files). Those faces are also seen
//    from the inside, unmirrored, but in a left-handed frame: shbake maps that frame to its
//    own by x -> -x, so the face stored as "+X" covers shbake's -X (three.js flips x the same
//    way for its CubeTexture). Faces rendered with the literal table directions in a
//    right-handed world need --axes=-x,y,z on top.
//  * Crosses are cubes unfolded and seen from the inside: the middle row is a 360-degree
//    panorama turning right (+X, +Z, -X, -Z for the horizontal cross), +Y above and -Y
//    below the +Z cell, and in the vertical cross -Z below -Y, upside down. They need no
//    convention: folding fixes every orientation.
//
// Exact texel solid angle: the square [a0, a1] x [b0, b1] of the plane at distance 1
// subtends Omega = A(a0, b0) - A(a0, b1) - A(a1, b0) + A(a1, b1) with
// A(x, y) = atan2(x y, sqrt(x^2 + y^2 + 1)) (docs/numerics.md#cube-solid-angle). Those four
// terms nearly cancel (in double the per-texel error exceeds 4e-9 at n = 4096), so shbake
// evaluates the same exact value as two triangles with Van Oosterom and Strackee's formula
// (IEEE Trans. Biomed. Eng. 30(2), 1983): tan(Omega / 2) = |R1.(R2 x R3)| / (r1 r2 r3 +
// (R1.R2) r3 + (R1.R3) r2 + (R2.R3) r1), whose numerator here is exactly (a1-a0)(b1-b0)
// and whose denominator is a sum of positive terms: a few ulp per texel at any n.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "core/word_table.h"
#include "envmap/layout.h"

namespace shbake::envmap {

/// Face labels in file order (OpenEXR's CubeMapFace order, and the order of strips and of
/// six face files).
enum class CubeFace { pos_x, neg_x, pos_y, neg_y, pos_z, neg_z };

enum class CubeConvention { openexr, gl };
/// Every convention with its name, in declaration order (--cube-convention, a manifest's
/// cube_convention, the records).
const WordTable<CubeConvention>& cube_conventions();
std::string_view convention_name(CubeConvention c) noexcept;

enum class CubeArrangement { cross_h, cross_v, strip_h, strip_v, faces };

/// The direction of face coordinates (a, b) is normalize(centre + a right + b down).
struct FaceFrame {
  Vec3 centre;
  Vec3 right;
  Vec3 down;
};

/// The frame of the face stored as `face` in `convention`.
FaceFrame cube_face_frame(CubeFace face, CubeConvention convention) noexcept;

/// Unit direction of face coordinates (a, b) in `frame`.
Vec3 face_dir(const FaceFrame& frame, double a, double b) noexcept;

/// Exact solid angle (sr) of texel (i, j) of an n x n face. Preconditions: 0 <= i, j < n.
double cube_texel_solid_angle(int i, int j, int n) noexcept;

/// Texels across and down, in face units, of an arrangement (4x3 for cross-h, ...).
/// `faces` counts as a 1x6 strip: six files project as the rows of one virtual image.
struct CellGrid {
  int columns;
  int rows;
};
CellGrid cell_grid(CubeArrangement arrangement) noexcept;

class CubeLayout final : public Layout {
 public:
  /// Throws Error(invalid_argument) unless face_size >= 1 and the image fits in an int.
  CubeLayout(CubeArrangement arrangement, int face_size, CubeConvention convention);

  /// Face size of a width x height image in this arrangement, or 0 if it does not fit
  /// exactly (square faces, whole cells).
  static int face_size_for(CubeArrangement arrangement, int width, int height) noexcept;

  std::string_view name() const noexcept override;
  int width() const noexcept override { return face_size_ * grid_.columns; }
  int height() const noexcept override { return face_size_ * grid_.rows; }
  void row_geometry(int y, std::span<Vec3> dirs,
                    std::span<double> solid_angles) const noexcept override;

  int face_size() const noexcept { return face_size_; }
  CubeArrangement arrangement() const noexcept { return arrangement_; }
  CubeConvention convention() const noexcept { return convention_; }

 private:
  struct Cell {
    bool used = false;
    FaceFrame frame{};
  };
  CubeArrangement arrangement_;
  CubeConvention convention_;
  int face_size_;
  CellGrid grid_;
  std::vector<Cell> cells_;  // row-major, grid_.columns x grid_.rows
};

}  // namespace shbake::envmap
